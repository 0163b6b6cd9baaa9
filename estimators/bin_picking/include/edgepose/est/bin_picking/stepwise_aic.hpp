// SPDX-License-Identifier: Apache-2.0
/// Stepwise variable selection for OLS by AIC: forward, backward and both-way (R's step()).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "edgepose/est/bin_picking/ols.hpp"

namespace edgepose::est::binpick {

enum class SelectionDirection : std::uint8_t {
  forward,   ///< from the intercept-only model, add the candidate that lowers AIC most
  backward,  ///< from the model with every candidate, drop the one whose removal lowers AIC most
  both,      ///< from the intercept-only model, at each step the best single add or drop (R's step(direction = "both"))
};

std::string_view to_string(SelectionDirection d) noexcept;
std::optional<SelectionDirection> parse_selection_direction(std::string_view name) noexcept;

/// One accepted move of the search.
struct SelectionStep {
  bool added = true;   ///< false: dropped
  std::size_t column;  ///< candidate column index
  double aic;          ///< AIC of the model after the move
};

struct SelectionResult {
  std::vector<std::size_t> selected;  ///< forward/both: in order of entry; backward: in column order
  std::vector<SelectionStep> steps;   ///< the accepted moves, in order
  double start_aic = 0;               ///< AIC of the starting model
  OlsFit fit;                         ///< the final model; params(i + 1) belongs to selected[i]
  std::size_t skipped_fits = 0;       ///< candidate models that could not be fitted (rank deficient)
};

/// Selects regressors among the columns of `candidates` (n x m) for `y` by AIC, always keeping
/// the intercept. The rules (docs/bin-picking-regression.md):
///  - a move is taken only if it lowers AIC strictly below the current model's; the search
///    stops when no single move does (or after 1000 moves, R's default);
///  - ties between moves with exactly equal AIC go to the first one in this order: drops (in
///    the current model's order) before adds (in column order);
///  - a candidate model that cannot be fitted (rank deficient, no residual degree of freedom)
///    is not eligible and is counted in skipped_fits.
/// Errors: those of fit_ols for the starting model (backward: the full model must be fittable),
/// invalid_argument if `names` is given with a size other than m.
core::Result<SelectionResult> select_stepwise_aic(const Eigen::VectorXd& y, const Eigen::MatrixXd& candidates,
                                                  SelectionDirection direction,
                                                  const std::vector<std::string>* names = nullptr);

}  // namespace edgepose::est::binpick
