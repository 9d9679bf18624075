#include "analysis/profile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "base/field_error.h"
#include "base/files.h"
#include "evaluator/weights.h"
#include "tuner/run_config.h"
#include "tuner/stored_run.h"

namespace teamtune::analysis {

std::int64_t TrialProfile::decisions() const {
  std::int64_t total = 0;
  for (const auto& [situation, kinds] : cells) {
    for (const auto& [kind, counts] : kinds) total += counts.decisions;
  }
  return total;
}

std::int64_t TrialProfile::decisions_in(const std::string& situation) const {
  std::int64_t total = 0;
  const auto found = cells.find(situation);
  if (found == cells.end()) return 0;
  for (const auto& [kind, counts] : found->second) total += counts.decisions;
  return total;
}

TrialProfile profile_of(const std::vector<db::MatchRow>& matches, const std::string& source) {
  TrialProfile profile;
  for (const db::MatchRow& match : matches) {
    ++profile.matches;
    const std::string where = source + ": match of seed " + std::to_string(match.seed) + " against " + match.opponent;
    const nlohmann::json stats = base::parse_json_text(match.stats_json, where + ": matches.stats_json");
    const char* ours = match.side == db::Side::kLeft ? "left" : "right";
    const auto team = stats.find(ours);
    const nlohmann::json* cells = nullptr;
    if (team != stats.end() && team->is_object()) {
      const auto found = team->find("profile");
      if (found != team->end()) cells = &*found;
    }
    if (cells == nullptr || cells->empty()) {
      ++profile.matches_without;
      continue;
    }
    const std::string key = std::string(ours) + ".profile";
    if (!cells->is_object()) {
      throw base::field_error(where + ": matches.stats_json", key, base::shown_json(*cells), "must be an object");
    }
    for (const auto& [situation, kinds] : cells->items()) {
      if (!kinds.is_object()) {
        throw base::field_error(where + ": matches.stats_json", key + "." + situation, base::shown_json(kinds),
                                "must be an object of kinds");
      }
      for (const auto& [kind, cell] : kinds.items()) {
        const bool counts = cell.is_array() && cell.size() == 4 &&
                            std::all_of(cell.begin(), cell.end(), [](const nlohmann::json& n) {
                              return n.is_number_unsigned() || (n.is_number_integer() && n.get<std::int64_t>() >= 0);
                            });
        if (!counts) {
          throw base::field_error(where + ": matches.stats_json", key + "." + situation + "." + kind,
                                  base::shown_json(cell), "must be [decisions, kicks, kept, on_target], counts");
        }
        ProfileCounts& sum = profile.cells[situation][kind];
        sum.decisions += cell[0].get<std::int64_t>();
        sum.kicks += cell[1].get<std::int64_t>();
        sum.kept += cell[2].get<std::int64_t>();
        sum.on_target += cell[3].get<std::int64_t>();
      }
    }
  }
  return profile;
}

std::optional<double> success_rate(const std::string& kind, const ProfileCounts& counts) {
  if (counts.kicks == 0) return std::nullopt;
  const std::int64_t hits = kind == "shoot" ? counts.on_target : counts.kept;
  return static_cast<double>(hits) / static_cast<double>(counts.kicks);
}

std::optional<std::int64_t> default_weights_trial(const db::Reader& reader, std::int64_t run_id) {
  const std::uint64_t wanted = db::params_hash(tuner::trial_params(evaluator::Weights::defaults()));
  for (const db::TrialSummary& trial : reader.trials(run_id, db::TrialOrder::kNumber)) {
    if (trial.params_hash == wanted) return trial.id;
  }
  return std::nullopt;
}

std::optional<BesideTrial> beside_trial(const db::Reader& reader, const db::TrialSummary& trial,
                                        std::optional<std::int64_t> asked) {
  if (asked) return BesideTrial{*asked, false};
  const std::optional<std::int64_t> default_trial = default_weights_trial(reader, trial.run_id);
  if (!default_trial || *default_trial == trial.id) return std::nullopt;
  return BesideTrial{*default_trial, true};
}

ProfileComparison compare_profiles(const db::Reader& reader, const db::TrialDetail& trial,
                                   std::optional<std::int64_t> asked, const std::string& source) {
  ProfileComparison comparison;
  comparison.ours = profile_of(trial.matches, source);
  comparison.beside_trial = beside_trial(reader, trial.summary, asked);
  if (!comparison.beside_trial) return comparison;
  const std::int64_t id = comparison.beside_trial->id;
  const std::optional<db::TrialDetail> beside = reader.trial(id);
  if (!beside) {
    throw std::invalid_argument(reader.file().string() + ": --beside " + std::to_string(id) + ": no trial with that id");
  }
  comparison.beside = profile_of(beside->matches, reader.file().string() + ": trial " + std::to_string(id));
  comparison.beside_run = beside->run_name;
  comparison.contrasts = profile_contrasts(comparison.ours, *comparison.beside);
  return comparison;
}

namespace {

double share(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

const ProfileCounts* find_cell(const TrialProfile& profile, const std::string& situation, const std::string& kind) {
  const auto s = profile.cells.find(situation);
  if (s == profile.cells.end()) return nullptr;
  const auto k = s->second.find(kind);
  return k == s->second.end() ? nullptr : &k->second;
}

// "shoots", "passes", ...: what the team does, for the sentences
std::string verb(const std::string& kind) {
  if (kind == "pass") return "passes";
  if (kind == "dribble") return "dribbles";
  if (kind == "shoot") return "shoots";
  if (kind == "clear") return "clears";
  if (kind == "press") return "presses";
  if (kind == "formation") return "holds its formation";
  return "chooses " + kind;
}

}  // namespace

std::vector<ProfileRow> profile_rows(const TrialProfile& ours, const TrialProfile* beside) {
  std::set<std::pair<std::string, std::string>> keys;
  for (const TrialProfile* profile : {&ours, beside}) {
    if (profile == nullptr) continue;
    for (const auto& [situation, kinds] : profile->cells) {
      for (const auto& [kind, counts] : kinds) keys.insert({situation, kind});
    }
  }
  const ProfileCounts none;
  std::vector<ProfileRow> rows;
  for (const auto& [situation, kind] : keys) {
    ProfileRow row;
    row.situation = situation;
    row.kind = kind;
    const ProfileCounts* mine = find_cell(ours, situation, kind);
    const ProfileCounts& m = mine != nullptr ? *mine : none;
    row.situation_share = share(ours.decisions_in(situation), ours.decisions());
    row.choice_share = share(m.decisions, ours.decisions_in(situation));
    row.kicks = m.kicks;
    row.success = success_rate(kind, m);
    if (beside != nullptr) {
      const ProfileCounts* theirs = find_cell(*beside, situation, kind);
      const ProfileCounts& t = theirs != nullptr ? *theirs : none;
      row.beside_situation_share = share(beside->decisions_in(situation), beside->decisions());
      row.beside_choice_share = share(t.decisions, beside->decisions_in(situation));
      row.beside_kicks = t.kicks;
      row.beside_success = success_rate(kind, t);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<std::string> profile_contrasts(const TrialProfile& ours, const TrialProfile& beside) {
  constexpr double kMinSituationShare = 0.02;
  constexpr double kMinRelative = 0.25;
  constexpr double kMinPoints = 0.02;
  std::vector<std::string> sentences;
  for (const auto& [situation, kinds] : ours.cells) {
    const std::int64_t mine = ours.decisions_in(situation);
    const std::int64_t theirs = beside.decisions_in(situation);
    if (share(mine, ours.decisions()) < kMinSituationShare || share(theirs, beside.decisions()) < kMinSituationShare) {
      continue;
    }
    std::set<std::string> all;
    for (const auto& [kind, counts] : kinds) all.insert(kind);
    if (const auto other = beside.cells.find(situation); other != beside.cells.end()) {
      for (const auto& [kind, counts] : other->second) all.insert(kind);
    }
    struct Change {
      double size;  // |log ratio|, or infinite for a kind only one of them chose
      std::string text;
    };
    std::vector<Change> changes;
    for (const std::string& kind : all) {
      const ProfileCounts* a = find_cell(ours, situation, kind);
      const ProfileCounts* b = find_cell(beside, situation, kind);
      const double p = share(a != nullptr ? a->decisions : 0, mine);
      const double q = share(b != nullptr ? b->decisions : 0, theirs);
      if (std::abs(p - q) < kMinPoints) continue;
      char text[96];
      if (q == 0) {
        std::snprintf(text, sizeof text, "%s in %.0f %% of its decisions (never before)", verb(kind).c_str(), 100 * p);
        changes.push_back({INFINITY, text});
        continue;
      }
      if (p == 0) {
        std::snprintf(text, sizeof text, "never %s (%.0f %% before)", verb(kind).c_str(), 100 * q);
        changes.push_back({INFINITY, text});
        continue;
      }
      const double ratio = p / q;
      if (ratio >= 1 + kMinRelative) {
        if (ratio >= 2) {
          std::snprintf(text, sizeof text, "%s %.1f× as often", verb(kind).c_str(), ratio);
        } else {
          std::snprintf(text, sizeof text, "%s %.0f %% more", verb(kind).c_str(), 100 * (ratio - 1));
        }
      } else if (ratio <= 1 - kMinRelative) {
        std::snprintf(text, sizeof text, "%s %.0f %% less", verb(kind).c_str(), 100 * (1 - ratio));
      } else {
        continue;
      }
      changes.push_back({std::abs(std::log(ratio)), text});
    }
    if (changes.empty()) continue;
    std::stable_sort(changes.begin(), changes.end(), [](const Change& x, const Change& y) { return x.size > y.size; });
    if (changes.size() > 3) changes.resize(3);
    std::string sentence = "in " + situation + " it ";
    for (std::size_t i = 0; i < changes.size(); ++i) {
      if (i > 0) sentence += i + 1 == changes.size() ? " and " : ", ";
      sentence += changes[i].text;
    }
    sentences.push_back(std::move(sentence));
  }
  return sentences;
}

}  // namespace teamtune::analysis
