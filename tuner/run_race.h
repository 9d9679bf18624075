// The race of a tuning run as its trial database holds it (docs/TUNING.md, "Racing"): the
// BlockSource of the run's Racing (tuner/racing.h), whose blocks are read back when
// stored and otherwise played as one batch and committed as blocks of their trials, whose
// decisions are recorded as the run's events once each (a resumed run takes them again),
// and whose final race stores its winner as the run's chosen trial.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/records.h"
#include "db/writer.h"
#include "execution/match_executor.h"
#include "process/progress.h"
#include "process/signals.h"
#include "tuner/match_budget.h"
#include "tuner/racing.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

// A stop request met where the race would have to play: the race must not decide on the
// blocks it has (an uninterrupted run would have played on), so it is left where it is
// and taken up again, decision by decision, when the run resumes.
struct RaceStopped {};

// The matches the final race of `config` may play at most (0 without a race): what
// --max-matches keeps aside from the trials and training blocks.
std::int64_t final_race_reserve(const RunConfig& config);

// The run's database, which the race reads its stored blocks from and commits new ones to.
struct RaceDatabase {
  db::Writer& writer;
  const db::Reader& reader;
  std::int64_t run_id = 0;
  std::string file;  // the database, for messages
};

class RunRace final : public BlockSource {
 public:
  // Reads the decisions the run has recorded so far. `config.race` must be set; `budget`
  // is the run's, which its trials share.
  RunRace(const RunConfig& config, const RaceDatabase& database, execution::MatchExecutor& executor,
          process::Progress& progress, const process::StopRequests* stops, MatchBudget& budget);
  // its Racing refers to it
  RunRace(const RunRace&) = delete;
  RunRace& operator=(const RunRace&) = delete;

  // The ok trials numbered first .. first + count - 1 (a batch) challenge the incumbent
  // together. @throws RaceStopped
  void challenge(int first, int count);
  // The incumbent and the trials with the highest objectives race on fresh blocks; the
  // winner is stored as the run's chosen trial and returned (none without candidates).
  // @throws RaceStopped
  std::optional<db::TrialDetail> final_race();

  // BlockSource
  std::optional<std::vector<std::vector<double>>> blocks(const std::vector<const Candidate*>& candidates,
                                                           db::BlockKind kind, int block) override;
  void decided(const std::string& kind, const nlohmann::json& detail) override;

 private:
  Candidate candidate(const db::TrialDetail& trial) const;
  std::vector<double> values_of(const std::vector<db::MatchRow>& matches) const;
  std::vector<std::vector<double>> play_blocks(const std::vector<const Candidate*>& candidates, db::BlockKind kind,
                                               int block);

  const RunConfig& config_;
  const RaceDatabase database_;
  execution::MatchExecutor& executor_;
  process::Progress& progress_;
  const process::StopRequests* stops_;
  MatchBudget& budget_;
  Racing racing_;
  std::set<std::string> recorded_decisions_;  // race events stored, as kind + detail
};

}  // namespace teamtune::tuner
