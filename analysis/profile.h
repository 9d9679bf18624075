// Behaviour profiles of trials (docs/ANALYSIS.md, "Behaviour profiles"): what a team did
// in each tactical situation — which kinds of team action its field players chose, the
// kicks made under them and how many succeeded — summed over a trial's matches from
// their stored statistics, and set beside another trial's (the default weights').
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/records.h"

namespace teamtune::analysis {

struct ProfileCounts {
  std::int64_t decisions = 0;
  std::int64_t kicks = 0;
  std::int64_t kept = 0;       // the team touched the ball next (or scored)
  std::int64_t on_target = 0;  // shot attempts on target, or goals
};

struct TrialProfile {
  int matches = 0;
  int matches_without = 0;  // matches stored before profiles existed, or of a team without a decision layer
  std::map<std::string, std::map<std::string, ProfileCounts>> cells;  // situation -> kind -> counts

  std::int64_t decisions() const;
  std::int64_t decisions_in(const std::string& situation) const;
};

// The tuned team's side of each match (MatchRow::side), summed. `source` names the matches
// in the message of a stored profile it cannot read.
TrialProfile profile_of(const std::vector<db::MatchRow>& matches, const std::string& source);

// A kick of kind `kind` succeeded: a shot when it was on target (or went in), any other
// kind when the team kept the ball. Nothing without kicks.
std::optional<double> success_rate(const std::string& kind, const ProfileCounts& counts);

// The trial of the run whose weights are the default weights (the team mrb's), if any:
// an NLopt run started from them plays them as its first trial.
std::optional<std::int64_t> default_weights_trial(const db::Reader& reader, std::int64_t run_id);

// The trial whose profile `trial`'s is set beside: the one `asked` for, else the run's
// trial of the default weights unless that is `trial` itself; none without either.
struct BesideTrial {
  std::int64_t id = 0;
  bool default_weights = false;  // found as the run's trial of the default weights
};
std::optional<BesideTrial> beside_trial(const db::Reader& reader, const db::TrialSummary& trial,
                                        std::optional<std::int64_t> asked);

// A trial's profile over its own matches, and the profile of the trial beside it
// (beside_trial) with what differs most between the two.
struct ProfileComparison {
  TrialProfile ours;
  std::optional<BesideTrial> beside_trial;
  std::optional<TrialProfile> beside;
  std::string beside_run;               // the run of the trial beside
  std::vector<std::string> contrasts;   // profile_contrasts(ours, *beside)
};
// `source` names the trial in messages (as for profile_of). @throws std::invalid_argument
// "<file>: --beside <id>: no trial with that id" when the trial asked for is not stored.
ProfileComparison compare_profiles(const db::Reader& reader, const db::TrialDetail& trial,
                                   std::optional<std::int64_t> asked, const std::string& source);

// One line of the side-by-side table: a situation and a kind of team action.
struct ProfileRow {
  std::string situation;
  std::string kind;
  double situation_share = 0;          // the situation's share of all decisions
  double choice_share = 0;             // the kind's share of the decisions in the situation
  std::int64_t kicks = 0;
  std::optional<double> success;       // success_rate
  // the same of the trial beside (absent without one)
  std::optional<double> beside_situation_share;
  std::optional<double> beside_choice_share;
  std::optional<std::int64_t> beside_kicks;
  std::optional<double> beside_success;
};
// Situations in their stored (alphabetical) order, kinds likewise; a cell that occurred
// in either profile is a row.
std::vector<ProfileRow> profile_rows(const TrialProfile& ours, const TrialProfile* beside);

// What differs most, in words, one sentence per situation that both profiles met in at
// least 2 % of their decisions, e.g. "in ours_attack it shoots 2.1× as often and passes
// 40 % less": kinds whose share of the situation's decisions changed by at least a
// quarter (and by at least 2 points), largest change first, at most three per situation.
std::vector<std::string> profile_contrasts(const TrialProfile& ours, const TrialProfile& beside);

}  // namespace teamtune::analysis
