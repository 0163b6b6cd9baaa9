#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""statsmodels oracle for `edgepose binpick fit`: fits the same CSV table with statsmodels' OLS
and selects variables by AIC with its own stepwise search (the rules of
docs/bin-picking-regression.md, written independently here), printing one JSON line per target
with the fields the CLI prints. Exit 3 if statsmodels is not installed (the test skips loudly)."""
import argparse
import csv
import json
import math
import sys
import warnings

try:
    import numpy as np
    import statsmodels.api as sm
except ImportError as e:  # pragma: no cover
    print(f"statsmodels oracle: {e}", file=sys.stderr)
    sys.exit(3)

VARIABLES = ["mS", "mX", "mY", "mU", "dV1", "dV2", "dW1", "dW2", "dT1", "dT2", "dD1", "dD2"]
MAX_STEPS = 1000  # R's step()


def fit(y, table, names):
    """statsmodels OLS of y on a constant plus the named columns (None if it cannot be fitted)."""
    n = len(y)
    X = np.column_stack([np.ones(n)] + [table[c] for c in names])
    if n <= X.shape[1] or np.linalg.matrix_rank(X) < X.shape[1]:
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # F of the constant-only model divides by zero
        return sm.OLS(y, X).fit()


def stepwise(y, table, candidates, direction):
    model = list(candidates) if direction == "backward" else []
    current = fit(y, table, model)
    start_aic = current.aic
    steps = []
    for _ in range(MAX_STEPS):
        moves = []  # drops in model order, then adds in column order; first minimum wins
        if direction != "forward":
            moves += [("drop", v, [m for m in model if m != v]) for v in model]
        if direction != "backward":
            moves += [("add", v, model + [v]) for v in candidates if v not in model]
        best = None
        for action, v, trial in moves:
            r = fit(y, table, trial)
            if r is not None and (best is None or r.aic < best[3].aic):
                best = (action, v, trial, r)
        if best is None or not best[3].aic < current.aic:
            break
        action, v, model, current = best
        steps.append({"action": action, "variable": v, "aic": current.aic})
    return model, steps, start_aic, current


def num(x):
    return float(x) if math.isfinite(x) else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--table", required=True)
    ap.add_argument("--targets", default="X,Y,Z,U,V,W")
    ap.add_argument("--select", default="both", choices=["forward", "backward", "both"])
    a = ap.parse_args()
    with open(a.table, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    table = {h: data[:, i] for i, h in enumerate(header)}
    candidates = [h for h in header if h in VARIABLES]
    for target in a.targets.split(","):
        selected, steps, start_aic, r = stepwise(table[target], table, candidates, a.select)
        names = ["const"] + selected
        print(json.dumps({
            "target": target, "select": a.select, "n": int(r.nobs), "selected": selected,
            "start_aic": start_aic, "steps": steps,
            "coefficients": [{"name": nm, "coef": float(r.params[i]), "se": float(r.bse[i]),
                              "t": float(r.tvalues[i]), "p": float(r.pvalues[i])} for i, nm in enumerate(names)],
            "r2": float(r.rsquared), "adj_r2": float(r.rsquared_adj), "f": num(r.fvalue),
            "f_p": num(r.f_pvalue), "df_model": float(r.df_model), "df_resid": float(r.df_resid),
            "llf": float(r.llf), "aic": float(r.aic)}))


if __name__ == "__main__":
    main()
