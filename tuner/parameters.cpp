#include "tuner/parameters.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "base/field_error.h"
#include "base/text.h"
#include "tuner/run_flags.h"

namespace teamtune::tuner {

using evaluator::GoalId;
using evaluator::kGoalCount;
using evaluator::kSituationCount;
using evaluator::TacticalSituation;

namespace {

// The catalogue entries named in `names` (all when empty), in catalogue order without
// repeats; an unknown name throws, listing the valid ones.
template <typename Id, typename NameOf, typename FromName>
std::vector<Id> parse_names(const std::vector<std::string>& names, const std::string& what, const char* kind, int count,
                            NameOf name_of, FromName from_name) {
  std::vector<bool> chosen(static_cast<std::size_t>(count), names.empty());
  for (const std::string& name : names) {
    const std::optional<Id> id = from_name(name);
    if (!id) {
      std::string valid;
      for (int i = 0; i < count; ++i) valid += (i ? ", " : "") + std::string(name_of(static_cast<Id>(i)));
      throw std::invalid_argument(what + ": unknown " + kind + " '" + name + "' (expected one of: " + valid + ")");
    }
    chosen[static_cast<std::size_t>(*id)] = true;
  }
  std::vector<Id> result;
  for (int i = 0; i < count; ++i) {
    if (chosen[static_cast<std::size_t>(i)]) result.push_back(static_cast<Id>(i));
  }
  return result;
}

}  // namespace

std::vector<TacticalSituation> parse_situations(const std::vector<std::string>& names, const std::string& what) {
  return parse_names<TacticalSituation>(names, what, "situation", kSituationCount, evaluator::situation_name,
                                        evaluator::situation_from_name);
}

std::vector<GoalId> parse_goals(const std::vector<std::string>& names, const std::string& what) {
  return parse_names<GoalId>(names, what, "goal function", kGoalCount, evaluator::goal_name, evaluator::goal_from_name);
}

ParameterSpace::ParameterSpace(const evaluator::Weights& start, std::vector<TacticalSituation> situations,
                               std::vector<GoalId> goals, double lower, double upper)
    : base_(start), lower_(lower), upper_(upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper)) {
    throw std::invalid_argument("bounds [" + base::exact_text(lower) + ", " + base::exact_text(upper) + "]: must be finite");
  }
  if (lower < 0) throw base::field_error("", kLowerFlag, base::exact_text(lower), "weights are >= 0, so the lower bound must be >= 0");
  if (!(lower < upper)) {
    throw std::invalid_argument(std::string("inverted bounds: ") + kLowerFlag + " " + base::exact_text(lower) + " must be below " +
                                kUpperFlag + " " + base::exact_text(upper));
  }
  std::sort(situations.begin(), situations.end());
  situations.erase(std::unique(situations.begin(), situations.end()), situations.end());
  std::sort(goals.begin(), goals.end());
  goals.erase(std::unique(goals.begin(), goals.end()), goals.end());
  if (situations.empty() || goals.empty()) throw std::invalid_argument("no situation or no goal function selected");

  for (const TacticalSituation s : situations) {
    std::vector<bool> selected(kGoalCount, false);
    for (const GoalId g : goals) selected[static_cast<int>(g)] = true;
    // the row's largest weight, and its largest selected one (ties to the catalogue's first)
    int largest = -1;
    int anchor = -1;
    bool scale_free = true;  // the weights the tuner may not change are all 0
    for (int g = 0; g < kGoalCount; ++g) {
      const double w = start.get(s, static_cast<GoalId>(g));
      if (!selected[g] && w != 0) scale_free = false;
      if (w > 0 && (largest < 0 || w > start.get(s, static_cast<GoalId>(largest)))) largest = g;
      if (selected[g] && w > 0 && (anchor < 0 || w > start.get(s, static_cast<GoalId>(anchor)))) anchor = g;
    }
    if (largest >= 0) {
      // the whole row times a power of two puts its largest weight into (upper/2, upper]
      // without rounding, so the start is inside the bounds and plays the same matches
      const double top = start.get(s, static_cast<GoalId>(largest));
      int exponent = 0;
      while (std::ldexp(top, exponent) > upper) --exponent;
      while (std::ldexp(top, exponent + 1) <= upper) ++exponent;
      for (int g = 0; g < kGoalCount; ++g) {
        base_.set(s, static_cast<GoalId>(g), std::ldexp(start.get(s, static_cast<GoalId>(g)), exponent));
      }
      if (scale_free && anchor >= 0) {
        anchors_.push_back({s, static_cast<GoalId>(anchor), base_.get(s, static_cast<GoalId>(anchor)), exponent});
      } else {
        anchor = -1;
      }
      if (exponent != 0) scaled_.push_back({s, exponent});
    } else {
      anchor = -1;
    }
    for (const GoalId g : goals) {
      if (static_cast<int>(g) == anchor) continue;
      coordinates_.push_back({s, g});
      const double w = base_.get(s, g);
      const double inside = std::clamp(w, lower_, upper_);
      if (inside != w) clamped_.push_back({s, g});
      start_.push_back(inside);
    }
  }
  if (coordinates_.empty()) {
    throw std::invalid_argument(
        "nothing to tune: the selection holds only the scale anchor of each situation (select more goal functions)");
  }
}

evaluator::Weights ParameterSpace::weights(std::span<const double> x) const {
  if (x.size() != coordinates_.size()) {
    throw std::invalid_argument("a point of " + std::to_string(x.size()) + " values for a space of dimension " +
                                std::to_string(coordinates_.size()));
  }
  evaluator::Weights w = base_;
  for (std::size_t i = 0; i < x.size(); ++i) w.set(coordinates_[i].situation, coordinates_[i].goal, x[i] + 0.0);
  // back to the start's units, so that the untuned weights are the start's own; exact, like
  // the scaling, and the same team
  for (const RowScale& row : scaled_) {
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      const auto goal = static_cast<evaluator::GoalId>(g);
      w.set(row.situation, goal, std::ldexp(w.get(row.situation, goal), -row.exponent));
    }
  }
  return w;
}

std::vector<double> ParameterSpace::point(const evaluator::Weights& weights) const {
  std::vector<double> x;
  x.reserve(coordinates_.size());
  for (const Coordinate& c : coordinates_) {
    int exponent = 0;
    for (const RowScale& row : scaled_) {
      if (row.situation == c.situation) exponent = row.exponent;
    }
    x.push_back(std::ldexp(weights.get(c.situation, c.goal), exponent));
  }
  return x;
}

}  // namespace teamtune::tuner
