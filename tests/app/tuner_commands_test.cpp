// teamtune best, validate and reproduce on a small stored run, and the one-line errors
// (exit 2) of the tuner's commands, which leave the database byte for byte as it was.
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "base/text.h"
#include "db/reader.h"
#include "tests/app/tuning.h"

namespace teamtune::app {
namespace {

using db::testing::TempDir;
using testing::teamtune;
using namespace testing::tuning;

TEST(TunerCommands, BestValidateAndReproduceWorkOnTheStoredRun) {
  const TempDir dir;
  const std::filesystem::path file = reference_run(dir);
  const std::string db = " --db " + file.string();
  const db::Reader reader(file);
  const auto run = reader.find_run("small");
  ASSERT_TRUE(run->best_trial_id);

  // best: a weights file that match accepts, and plays like the stored trial
  const std::string weights = (dir / "best.json").string();
  const auto best = teamtune("best" + db + " --run small -o " + weights);
  ASSERT_EQ(best.exit_code, 0) << best.err;
  const auto match = teamtune("match --seed 1 --left " + weights + " --right chaser --half-seconds 5 --json");
  ASSERT_EQ(match.exit_code, 0) << match.err;
  const db::MatchRow first = reader.trial(*run->best_trial_id)->matches.at(2);  // seed 1, chaser, tuned left
  ASSERT_EQ(first.opponent, "chaser");
  EXPECT_EQ(nlohmann::json::parse(match.out)["hash"], base::hash_hex(first.state_hash));

  // validate on demand: stored with its matches
  const std::string trial = std::to_string(*run->best_trial_id);
  const auto validate = teamtune("validate" + db + " --trial " + trial + " --matches 6 --workers 2");
  ASSERT_EQ(validate.exit_code, 0) << validate.err;
  EXPECT_NE(validate.out.find("over 6 held-out matches (seeds 1000001..1000002)"), std::string::npos) << validate.out;
  const std::vector<db::StoredValidation> validations = db::Reader(file).validations(run->id);
  ASSERT_EQ(validations.size(), 3u);  // best and default at the end, and this one
  EXPECT_EQ(validations.back().trial_id, run->best_trial_id);
  EXPECT_EQ(validations.back().matches.size(), 6u);
  // the first 4 held-out matches are those of the run's own validation of the best trial
  for (int i = 0; i < 4; ++i) EXPECT_EQ(validations.back().matches[i].state_hash, validations[0].matches[i].state_hash);

  // reproduce: identical, then a changed stored hash is found
  const auto same = teamtune("reproduce" + db + " --trial " + trial);
  EXPECT_EQ(same.exit_code, 0) << same.err;
  EXPECT_NE(same.out.find("4 matches reproduced identically"), std::string::npos) << same.out;
  {
    SQLite::Database database(file.string(), SQLite::OPEN_READWRITE);
    database.exec("UPDATE matches SET state_hash = '0123456789abcdef' WHERE trial_id = " + trial + " AND position = 3");
  }
  const auto differs = teamtune("reproduce" + db + " --trial " + trial);
  EXPECT_EQ(differs.exit_code, 1) << differs.err;
  EXPECT_NE(differs.out.find("match 3 (seed 1, chaser, tuned left): stored"), std::string::npos) << differs.out;
  EXPECT_NE(differs.out.find("hash 0123456789abcdef, now"), std::string::npos) << differs.out;
}

TEST(TunerCommands, BadInputExitsWith2AndOneLineAndLeavesTheDatabaseAsItWas) {
  const TempDir dir;
  const std::filesystem::path file = dir / "kept.db";
  const std::string db = " --db " + file.string();
  const std::string settings = " --half-seconds 2 --max-evals 1 --validation-matches 0";
  const std::string tune = "tune" + db + " --run kept --matches 2" + settings;
  const auto made = teamtune(tune + " --quiet");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::string bytes = db::testing::file_bytes(file);
  {
    std::ofstream bad(dir / "bad-weights.json");
    bad << R"({"format": "teamtune-weights", "version": 1, "weights": {"ours_attack": {"shot_chance": -1}}})";
  }
  const std::string bad_weights = (dir / "bad-weights.json").string();
  const std::vector<std::pair<std::string, std::string>> cases{
      {tune + " --algorithm LN_FOO", "--algorithm = 'LN_FOO': unknown NLopt algorithm (valid: "},
      {tune + " --algorithm LD_LBFGS", "needs gradients"},
      {tune + " --lower 0.8 --upper 0.2", "inverted bounds: --lower 0.8 must be below --upper 0.2"},
      {"tune" + db + " --run kept --matches 0" + settings, "--matches: 0: must be at least 1"},
      {tune + " --max-time 8x", "--max-time = '8x': unknown unit"},
      {tune + " --max-time 0s", "--max-time = '0s': must be longer than 0 s"},
      {tune + " --situations ours_attack,penalty", "--situations: unknown situation 'penalty' (expected one of: "},
      {tune + " --goals beauty", "--goals: unknown goal function 'beauty' (expected one of: "},
      {tune + " --start " + bad_weights, bad_weights},
      {tune + " --start " + (dir / "missing.json").string(), "missing.json"},
      {tune + " --opponents chaser,nobody", "--opponents: unknown team 'nobody'"},
      {"tune" + db + " --run kept --matches 3" + settings,
       "run 'kept' was started with other settings (objective.matches: stored 2, given 3"},
      {"tune --db " + (dir / "no-such-dir" / "x.db").string() + " --run a --max-evals 1", "no-such-dir"},
      {"validate" + db + " --trial 99", "no trial with id 99"},
      {"validate" + db + " --trial 1 --matches 0", "--matches: 0: must be at least 1"},
      {"validate" + db + " --run kept --weights " + bad_weights, bad_weights},
      {"best" + db + " --run nobody -o " + (dir / "b.json").string(), "no run named or numbered 'nobody'"},
      {"reproduce" + db + " --trial 42", "no trial with id 42"},
      {"reproduce --db " + (dir / "missing.db").string() + " --trial 1", "missing.db"},
  };
  for (const auto& [arguments, expected] : cases) {
    const auto out = teamtune(arguments);
    EXPECT_EQ(out.exit_code, 2) << arguments << "\n" << out.err;
    EXPECT_EQ(out.err_lines(), 1) << arguments << "\n" << out.err;
    EXPECT_NE(out.err.find(expected), std::string::npos) << arguments << "\n" << out.err;
    EXPECT_EQ(db::testing::file_bytes(file), bytes) << arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "b.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.db"));
}

}  // namespace
}  // namespace teamtune::app
