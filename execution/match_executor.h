// Where the matches of a trial are played. The search and the coordinator see only this
// interface: a pool of local worker processes now (worker_pool.h), MPI ranks later, an
// in-process executor for one-off work and a fake one in tests.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/team.h"
#include "simcore/match_config.h"
#include "simcore/match_result.h"

namespace teamtune::execution {

// One match to play.
struct MatchTask {
  std::uint64_t seed = 0;
  agent::TeamSpec left;
  agent::TeamSpec right;
  std::string label;  // names the match in failure reasons, e.g. "match 3 (seed 2, chaser, tuned right)"
  int group = 0;      // the trial (or block) of a batch it belongs to: a failure ends only its group
  bool record = false;  // send back the match record too (PlayedMatch::record), for the replay viewer
};

// What a played match reports back: all the tuner stores and aggregates.
struct PlayedMatch {
  std::array<int, 2> score{};          // goals left, right
  std::uint64_t hash = 0;              // the state hash (docs/DETERMINISM.md)
  std::string stats_json = "{}";       // MatchResult::to_json()["stats"]
  simcore::StatsSummary stats;         // its figures the objective is made of
  double wall_seconds = 0;             // s the match took where it ran
  // The match record (docs/FILE-FORMATS.md) when the task asked for it. Recording does not
  // change the match: score and hash are those of the same match unrecorded.
  std::optional<nlohmann::json> record;
};

struct MatchOutcome {
  std::optional<PlayedMatch> played;  // absent: the match failed twice, or was not played
  std::vector<std::string> failures;  // why each failed attempt failed, in order
};

// The second signal (Ctrl-C twice): the executor abandoned the matches in flight.
class Aborted : public std::runtime_error {
 public:
  Aborted() : std::runtime_error("aborted by a second signal") {}
};

class MatchExecutor {
 public:
  virtual ~MatchExecutor() = default;

  // Plays every task with `config` and returns one outcome per task, in task order —
  // never in completion order, so the result does not depend on how many matches ran
  // at once. A failed attempt (crash, hang, error) is retried once on a fresh worker;
  // after a second failure of one match the rest of its group (MatchTask::group: the
  // trial or block it belongs to) is not played (their outcomes are empty): one failed
  // match fails its trial, and the other trials of a batch go on.
  // @throws Aborted when told to stop at once.
  virtual std::vector<MatchOutcome> play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) = 0;

  // How many matches run at the same time.
  virtual int parallelism() const = 0;
};

// How long a worker may take for one match when no timeout is given: 60 s plus half the
// simulated seconds, generous on any machine this runs on (a match plays several times
// faster than real time).
double default_match_timeout_seconds(const simcore::MatchConfig& config);

// The result of a finished match as a PlayedMatch.
PlayedMatch played_match(const simcore::MatchResult& result);
// The same from MatchResult::to_json() (what a worker sends); throws std::invalid_argument.
PlayedMatch played_match(const nlohmann::json& result);

// Plays the tasks one after another in this process (docs/DETERMINISM.md: one match at a
// time per process). No retries: a match that throws fails at once.
class InProcessExecutor final : public MatchExecutor {
 public:
  std::vector<MatchOutcome> play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) override;
  int parallelism() const override { return 1; }
};

}  // namespace teamtune::execution
