// SPDX-License-Identifier: Apache-2.0
#include "edgepose/est/bin_picking/stepwise_aic.hpp"

#include <algorithm>

namespace edgepose::est::binpick {
namespace {

constexpr int kMaxSteps = 1000;  // R's step(steps = 1000)

core::Result<OlsFit> fit_subset(const Eigen::VectorXd& y, const Eigen::MatrixXd& candidates,
                                const std::vector<std::size_t>& columns, const std::vector<std::string>* names) {
  Eigen::MatrixXd X(candidates.rows(), static_cast<Eigen::Index>(columns.size()));
  std::vector<std::string> sub_names;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    X.col(static_cast<Eigen::Index>(i)) = candidates.col(static_cast<Eigen::Index>(columns[i]));
    if (names) sub_names.push_back((*names)[columns[i]]);
  }
  return fit_ols(y, X, names ? &sub_names : nullptr);
}

}  // namespace

std::string_view to_string(SelectionDirection d) noexcept {
  switch (d) {
    case SelectionDirection::forward: return "forward";
    case SelectionDirection::backward: return "backward";
    case SelectionDirection::both: return "both";
  }
  return "?";
}

std::optional<SelectionDirection> parse_selection_direction(std::string_view name) noexcept {
  for (auto d : {SelectionDirection::forward, SelectionDirection::backward, SelectionDirection::both}) {
    if (name == to_string(d)) return d;
  }
  return std::nullopt;
}

core::Result<SelectionResult> select_stepwise_aic(const Eigen::VectorXd& y, const Eigen::MatrixXd& candidates,
                                                  SelectionDirection direction,
                                                  const std::vector<std::string>* names) {
  const auto m = static_cast<std::size_t>(candidates.cols());
  if (names && names->size() != m) {
    return core::fail(core::make_error(core::Errc::invalid_argument, "stepwise_aic", "%zu names for %zu candidates",
                                       names->size(), m));
  }
  SelectionResult result;
  std::vector<std::size_t> model;
  if (direction == SelectionDirection::backward) {
    for (std::size_t j = 0; j < m; ++j) model.push_back(j);
  }
  auto start = fit_subset(y, candidates, model, names);
  if (!start) return core::fail(start.error());
  result.start_aic = start->aic;
  result.fit = std::move(*start);

  const bool may_add = direction != SelectionDirection::backward;
  const bool may_drop = direction != SelectionDirection::forward;
  for (int step = 0; step < kMaxSteps; ++step) {
    std::optional<OlsFit> best;
    std::vector<std::size_t> best_model;
    SelectionStep best_step{};
    auto consider = [&](std::vector<std::size_t> trial, SelectionStep move) {
      auto fit = fit_subset(y, candidates, trial, names);
      if (!fit) {
        ++result.skipped_fits;
        return;
      }
      // Strictly lower only: the first of equal candidates (drops, then adds) is kept.
      if (!best || fit->aic < best->aic) {
        move.aic = fit->aic;
        best_step = move;
        best_model = std::move(trial);
        best = std::move(*fit);
      }
    };
    if (may_drop) {
      for (std::size_t i = 0; i < model.size(); ++i) {
        std::vector<std::size_t> trial = model;
        trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(i));
        consider(std::move(trial), {false, model[i], 0.0});
      }
    }
    if (may_add) {
      for (std::size_t j = 0; j < m; ++j) {
        if (std::find(model.begin(), model.end(), j) != model.end()) continue;
        std::vector<std::size_t> trial = model;
        trial.push_back(j);
        consider(std::move(trial), {true, j, 0.0});
      }
    }
    if (!best || !(best->aic < result.fit.aic)) break;  // stop rule: no move lowers AIC
    model = std::move(best_model);
    result.fit = std::move(*best);
    result.steps.push_back(best_step);
  }
  result.selected = model;
  return result;
}

}  // namespace edgepose::est::binpick
