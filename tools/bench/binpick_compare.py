# SPDX-License-Identifier: Apache-2.0
"""Scores `edgepose binpick locate --json` outputs against a rendered set's exact poses.

Both methods' T is camera-from-block (regression with --cell); errors are taken in the stage
frame of cell.yaml: X, Y, Z in mm, U as the block's long-axis angle modulo its 180-degree
symmetry, tilt as the angle of its normal. A pick succeeds within 2 mm and 1 deg (issue 5).
Usage: binpick_compare.py TEST_DIR OUT.jsonl...
"""
import csv
import json
import sys

import numpy as np


def read_matrix(path, key):
    import re
    text = open(path).read()
    block = text[text.index(key):]
    data = re.search(r"data:\s*\[([^\]]*)\]", block, re.S).group(1)
    return np.array([float(v) for v in data.replace("\n", " ").split(",")]).reshape(4, 4)


def main():
    test_dir, outputs = sys.argv[1], sys.argv[2:]
    T_stage_cam = np.linalg.inv(read_matrix(test_dir + "/cell.yaml", "T_cam_stage_m"))
    truth = {}
    for row in csv.DictReader(open(test_dir + "/poses.csv")):
        truth[row["image"]] = np.array([float(row["T%d%d" % (r, c)]) for r in range(4) for c in range(4)]).reshape(4, 4)
    print("%-18s %5s %7s %7s %7s %8s %8s %9s %7s" % ("method", "found", "X mm", "Y mm", "Z mm", "U deg", "tilt deg", "success", "ms"))
    for path in outputs:
        errors, ms, ok, n = [], [], 0, 0
        for line in open(path):
            j = json.loads(line)
            n += 1
            if not j["found"]:
                continue
            est = T_stage_cam @ np.array(j["T"])
            ref = T_stage_cam @ truth[j["image"].split("/")[-1]]
            d = (est[:3, 3] - ref[:3, 3]) * 1000.0
            yaw = lambda T: np.degrees(np.arctan2(T[1, 0], T[0, 0]))
            du = (yaw(est) - yaw(ref) + 90.0) % 180.0 - 90.0
            tilt = lambda T: np.degrees(np.arccos(min(1.0, abs(T[2, 2]))))
            errors.append([d[0], d[1], d[2], du, tilt(est) - tilt(ref)])
            ms.append(j["ms"])
            ok += np.linalg.norm(d) <= 2.0 and abs(du) <= 1.0
        rmse = np.sqrt(np.mean(np.array(errors) ** 2, axis=0))
        print("%-18s %2d/%-2d %7.3f %7.3f %7.3f %8.3f %8.3f %4d/%-4d %7.1f" %
              (path, len(errors), n, *rmse, ok, n, float(np.median(ms))))


if __name__ == "__main__":
    main()
