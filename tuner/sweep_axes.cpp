#include "tuner/sweep_axes.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "base/text.h"

namespace teamtune::tuner {

std::pair<evaluator::TacticalSituation, evaluator::GoalId> parse_weight_name(std::string_view text,
                                                                               std::string_view flag) {
  const std::size_t dot = text.find('.');
  const auto situation = dot == std::string_view::npos ? std::nullopt : evaluator::situation_from_name(text.substr(0, dot));
  const auto goal = dot == std::string_view::npos ? std::nullopt : evaluator::goal_from_name(text.substr(dot + 1));
  if (situation && goal) return {*situation, *goal};
  std::string situations;
  for (int i = 0; i < evaluator::kSituationCount; ++i) {
    situations += (i > 0 ? ", " : "") + std::string(evaluator::situation_name(static_cast<evaluator::TacticalSituation>(i)));
  }
  std::string goals;
  for (int i = 0; i < evaluator::kGoalCount; ++i) {
    goals += (i > 0 ? ", " : "") + std::string(evaluator::goal_name(static_cast<evaluator::GoalId>(i)));
  }
  throw std::invalid_argument(std::string(flag) + " = '" + base::shortened(std::string(text)) +
                              "': not a weight (SITUATION.GOAL; situations: " + situations + "; goals: " + goals + ")");
}

std::string weight_name(evaluator::TacticalSituation situation, evaluator::GoalId goal) {
  return std::string(evaluator::situation_name(situation)) + "." + evaluator::goal_name(goal);
}

SweepAxis parse_sweep_axis(std::string_view text, std::string_view flag) {
  const std::string shown = std::string(flag) + " = '" + base::shortened(std::string(text)) + "'";
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos) {
    throw std::invalid_argument(shown + ": must be SITUATION.GOAL=FROM:TO:N, e.g. ours_attack.shot_chance=0:2:9");
  }
  SweepAxis axis;
  std::tie(axis.situation, axis.goal) = parse_weight_name(text.substr(0, equals), flag);
  const std::string range(text.substr(equals + 1));
  double from = 0, to = 0;
  char end = 0;
  // N as what it is, a count: read as 64 bits, so 4294967299 is not taken for 3
  const std::size_t last_colon = range.rfind(':');
  const std::string count_text = last_colon == std::string::npos ? "" : range.substr(last_colon + 1);
  std::uint64_t count_read = 0;
  const auto [count_end, count_error] =
      std::from_chars(count_text.data(), count_text.data() + count_text.size(), count_read);
  if (last_colon == std::string::npos ||
      std::sscanf(range.substr(0, last_colon).c_str(), "%lf:%lf%c", &from, &to, &end) != 2 || count_text.empty() ||
      count_end != count_text.data() + count_text.size() ||
      (count_error != std::errc() && count_error != std::errc::result_out_of_range)) {
    throw std::invalid_argument(shown + ": the range must be FROM:TO:N, e.g. 0:2:9");
  }
  if (count_error == std::errc::result_out_of_range || count_read > static_cast<std::uint64_t>(kMaxSweepValues)) {
    throw std::invalid_argument(shown + ": N must be at most " + std::to_string(kMaxSweepValues) + " values");
  }
  const int count = static_cast<int>(count_read);
  if (!(std::isfinite(from) && std::isfinite(to) && from >= 0)) {
    throw std::invalid_argument(shown + ": FROM and TO must be finite weights >= 0");
  }
  if (!(from < to)) throw std::invalid_argument(shown + ": the range is empty (FROM must be below TO)");
  if (count < 2) throw std::invalid_argument(shown + ": N must be at least 2 values");
  for (int i = 0; i < count; ++i) {
    axis.values.push_back(i + 1 == count ? to : from + (to - from) * i / (count - 1));
  }
  return axis;
}

}  // namespace teamtune::tuner
