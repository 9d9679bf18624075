// The terms an objective may weigh (docs/TUNING.md, "Objective") and an objective's
// weights: what a run config stores and `tune --objective` takes.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace teamtune::tuner {

enum class Term : int { kGoals, kExpectedGoals, kShotsOnTarget, kTerritory, kPossession, kTieBreak };
inline constexpr int kTermCount = 6;
// "goals", "xg", "shots_on_target", "territory", "possession", "tie_break"
const char* term_name(Term term);
std::optional<Term> term_from_name(std::string_view name);
// Every term's name in catalogue order, comma-separated: what messages and the help list.
std::string term_names();

// The terms of one match, by Term, from the tuned team's side.
using MatchTerms = std::array<double, kTermCount>;

// The weights of the terms (0: not used).
struct Objective {
  std::array<double, kTermCount> weights{};

  // goals=1,xg=1,territory=1: `tune --objective`'s default, the objective that best
  // predicted held-out goal difference (docs/TUNING.md, "Which objective")
  static Objective defaults();
  // goals=1,tie_break=1: the objective of a version 1 run config, which names no terms
  static Objective legacy();
  // "goals=1,xg=0.5", "xg" (weight 1); throws std::invalid_argument naming `flag`.
  static Objective parse(std::string_view text, std::string_view flag);
  // The terms with their weights, in catalogue order ("goals=1,tie_break=1").
  std::string text() const;
  double weight(Term term) const { return weights[static_cast<std::size_t>(term)]; }
  bool uses(Term term) const { return weight(term) != 0; }
  // sum_t w_t x_t, in catalogue order, terms of weight 0 left out
  double value(const MatchTerms& terms) const;
  bool operator==(const Objective& other) const = default;
};

}  // namespace teamtune::tuner
