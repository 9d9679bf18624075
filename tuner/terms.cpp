#include "tuner/terms.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "base/field_error.h"
#include "base/text.h"

namespace teamtune::tuner {
namespace {

constexpr std::array<const char*, kTermCount> kNames{"goals", "xg", "shots_on_target", "territory", "possession",
                                                     "tie_break"};

}  // namespace

const char* term_name(Term term) { return kNames[static_cast<std::size_t>(term)]; }

std::string term_names() {
  std::string list;
  for (const char* name : kNames) list += (list.empty() ? "" : ", ") + std::string(name);
  return list;
}

std::optional<Term> term_from_name(std::string_view name) {
  for (int t = 0; t < kTermCount; ++t) {
    if (name == kNames[static_cast<std::size_t>(t)]) return static_cast<Term>(t);
  }
  return std::nullopt;
}

Objective Objective::defaults() {
  Objective objective;
  objective.weights[static_cast<std::size_t>(Term::kGoals)] = 1;
  objective.weights[static_cast<std::size_t>(Term::kExpectedGoals)] = 1;
  objective.weights[static_cast<std::size_t>(Term::kTerritory)] = 1;
  return objective;
}

Objective Objective::legacy() {
  Objective objective;
  objective.weights[static_cast<std::size_t>(Term::kGoals)] = 1;
  objective.weights[static_cast<std::size_t>(Term::kTieBreak)] = 1;
  return objective;
}

Objective Objective::parse(std::string_view text, std::string_view flag) {
  Objective objective;
  std::stringstream list{std::string(text)};
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t equals = item.find('=');
    const std::string name = item.substr(0, equals);
    const auto term = term_from_name(name);
    if (!term) throw base::field_error("", flag, item, "unknown term (expected one of: " + term_names() + ")");
    double weight = 1;
    if (equals != std::string::npos) {
      const std::string number = item.substr(equals + 1);
      const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), weight);
      if (error != std::errc() || end != number.data() + number.size() || !std::isfinite(weight)) {
        throw base::field_error("", flag, item, "the weight must be a finite number (e.g. xg=0.5)");
      }
    }
    if (objective.uses(*term)) throw base::field_error("", flag, item, "names the term twice");
    objective.weights[static_cast<std::size_t>(*term)] = weight;
  }
  bool any = false;
  for (const double w : objective.weights) any = any || w != 0;
  if (!any) throw base::field_error("", flag, text, "weighs no term (e.g. goals, or xg=1,goals=0.5)");
  return objective;
}

std::string Objective::text() const {
  std::string out;
  for (int t = 0; t < kTermCount; ++t) {
    const double w = weights[static_cast<std::size_t>(t)];
    if (w == 0) continue;
    if (!out.empty()) out += ',';
    out.append(kNames[static_cast<std::size_t>(t)]).append("=").append(base::exact_text(w));
  }
  return out;
}

double Objective::value(const MatchTerms& terms) const {
  double sum = 0;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    if (weights[t] != 0) sum += weights[t] * terms[t];
  }
  return sum;
}

}  // namespace teamtune::tuner
