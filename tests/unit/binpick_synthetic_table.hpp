// SPDX-License-Identifier: Apache-2.0
// A synthetic bin-picking feature table from a known linear law plus Gaussian noise (fixed
// seed), with decoy variables the law does not use, shared by the unit and oracle tests.
#pragma once

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace edgepose::test {

/// Rows of named columns. Variables: the paper's names except dD2 (so "absent columns are
/// skipped" is exercised), plus "id" (not a variable). Targets X Y Z U V W follow the law
/// below; dV2, dW2, dD1 are decoys, and mS/mX/mY are mildly correlated as in real images.
struct SyntheticTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  std::vector<double> column(const std::string& name) const {
    std::size_t c = 0;
    while (columns[c] != name) ++c;
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(r[c]);
    return v;
  }

  /// CSV with %.17g numbers, so a reader gets back exactly these doubles.
  std::string csv() const {
    std::string out;
    for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
    out += "\n";
    char buf[40];
    for (const auto& r : rows) {
      for (std::size_t c = 0; c < r.size(); ++c) {
        std::snprintf(buf, sizeof buf, "%s%.17g", c ? "," : "", r[c]);
        out += buf;
      }
      out += "\n";
    }
    return out;
  }
};

/// The law (units: mm and deg on the left, pixels, degrees and ratios on the right):
inline constexpr double kLawX[] = {12.0, 0.05, -0.002};  // X = 12 + 0.05 mX - 0.002 mY + N(0, 0.3)
inline constexpr double kLawU[] = {0.5, 0.99};           // U = 0.5 + 0.99 mU + N(0, 0.2)
inline constexpr double kLawZ[] = {300.0, -0.004, 8.0};  // Z = 300 - 0.004 mS + 8 dV1 + N(0, 1)

inline SyntheticTable make_synthetic_table(std::size_t n = 120, unsigned seed = 20260512) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  SyntheticTable t;
  t.columns = {"id", "mS", "mX", "mY", "mU", "dV1", "dV2", "dW1", "dW2", "dT1", "dT2", "dD1",
               "X", "Y", "Z", "U", "V", "W"};
  for (std::size_t i = 0; i < n; ++i) {
    const double mX = 400.0 + 3000.0 * u01(rng);
    const double mY = 300.0 + 2100.0 * u01(rng);
    const double mS = 20000.0 + 2.0 * (mX - 1900.0) + 1.5 * (mY - 1350.0) + 800.0 * g(rng);
    const double mU = -90.0 + 180.0 * u01(rng);
    const double dV1 = 1.0 + 0.05 * g(rng);
    const double dV2 = 1.0 + 0.05 * g(rng);  // decoy
    const double dW1 = 1.0 + 0.03 * g(rng);
    const double dW2 = 1.0 + 0.03 * g(rng);  // decoy
    const double dT1 = 1.0 + 0.02 * g(rng);
    const double dT2 = 1.0 + 0.02 * g(rng);
    const double dD1 = 150.0 + 10.0 * g(rng);  // decoy
    const double X = kLawX[0] + kLawX[1] * mX + kLawX[2] * mY + 0.3 * g(rng);
    const double Y = -4.0 + 0.048 * mY + 0.01 * mU + 0.3 * g(rng);
    const double Z = kLawZ[0] + kLawZ[1] * mS + kLawZ[2] * dV1 + 1.0 * g(rng);
    const double U = kLawU[0] + kLawU[1] * mU + 0.2 * g(rng);
    const double V = 20.0 * (dW1 - 1.0) + 0.3 * g(rng);
    const double W = 15.0 * (dT1 - 1.0) - 10.0 * (dT2 - 1.0) + 0.3 * g(rng);
    t.rows.push_back({static_cast<double>(i), mS, mX, mY, mU, dV1, dV2, dW1, dW2, dT1, dT2, dD1, X, Y, Z, U, V, W});
  }
  return t;
}

}  // namespace edgepose::test
