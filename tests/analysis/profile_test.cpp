// Which trial a trial's behaviour profile is set beside (analysis/profile.h), on a real
// database file: the one asked for, else the run's trial of the default weights unless it
// is the trial itself.
#include "analysis/profile.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "db/writer.h"
#include "evaluator/weights.h"
#include "tests/db/temp_dir.h"
#include "tuner/stored_run.h"

namespace teamtune::analysis {
namespace {

// one match whose tuned (left) side shot `shots` and passed `passes` times in ours_attack
db::MatchRow match(int shots, int passes) {
  db::MatchRow row;
  row.seed = 1;
  row.opponent = "simple";
  row.side = db::Side::kLeft;
  row.stats_json = nlohmann::json{{"left", {{"profile", {{"ours_attack", {{"shoot", {shots, 0, 0, 0}},
                                                                           {"pass", {passes, 0, 0, 0}}}}}}}}}
                       .dump();
  return row;
}

class BesideTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db::Writer writer(file(), db::Durability::kProcessCrashSafe);
    db::RunSpec spec;
    spec.name = "p";
    spec.algorithm = "LN_COBYLA";
    const std::int64_t run = writer.create_or_find_run(spec).id;
    evaluator::Weights other = evaluator::Weights::defaults();
    other.set(evaluator::TacticalSituation::kOursAttack, evaluator::GoalId::kBallNearOpponentGoal, 0.25);
    const evaluator::Weights* weights[] = {&evaluator::Weights::defaults(), &other, &other};
    const int shots[] = {20, 80, 50};
    for (int number = 1; number <= 3; ++number) {
      db::TrialRecord trial;
      trial.number = number;
      trial.params = tuner::trial_params(*weights[number - 1]);
      trial.objective = 0;
      trial.matches = {match(shots[number - 1], 100 - shots[number - 1])};
      ids_[number] = writer.record_trial(run, trial);
    }
  }
  std::filesystem::path file() const { return dir_.path() / "p.db"; }
  db::TrialDetail trial(int number) const { return *db::Reader(file()).trial(ids_[number]); }

  db::testing::TempDir dir_;
  std::int64_t ids_[4] = {};
};

TEST_F(BesideTest, ATrialIsSetBesideTheDefaultWeightsUnlessItPlaysThem) {
  const db::Reader reader(file());
  const ProfileComparison third = compare_profiles(reader, trial(2), std::nullopt, "p.db: trial 2");
  ASSERT_TRUE(third.beside_trial);
  EXPECT_EQ(third.beside_trial->id, ids_[1]);
  EXPECT_TRUE(third.beside_trial->default_weights);
  EXPECT_EQ(third.beside_run, "p");
  ASSERT_TRUE(third.beside);
  EXPECT_EQ(third.ours.cells.at("ours_attack").at("shoot").decisions, 80);
  EXPECT_EQ(third.beside->cells.at("ours_attack").at("shoot").decisions, 20);
  ASSERT_FALSE(third.contrasts.empty());
  EXPECT_NE(third.contrasts[0].find("ours_attack"), std::string::npos) << third.contrasts[0];

  const ProfileComparison first = compare_profiles(reader, trial(1), std::nullopt, "p.db: trial 1");
  EXPECT_FALSE(first.beside_trial) << "the default weights' own trial";
  EXPECT_FALSE(first.beside);
  EXPECT_TRUE(first.contrasts.empty());
  EXPECT_EQ(first.ours.matches, 1);
}

TEST_F(BesideTest, TheTrialAskedForComesFirstAndMustExist) {
  const db::Reader reader(file());
  const ProfileComparison asked = compare_profiles(reader, trial(1), ids_[3], "p.db: trial 1");
  ASSERT_TRUE(asked.beside_trial);
  EXPECT_EQ(asked.beside_trial->id, ids_[3]);
  EXPECT_FALSE(asked.beside_trial->default_weights);
  EXPECT_EQ(asked.beside->cells.at("ours_attack").at("shoot").decisions, 50);
  try {
    compare_profiles(reader, trial(2), 999, "p.db: trial 2");
    FAIL() << "a trial that is not stored passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), reader.file().string() + ": --beside 999: no trial with that id");
  }
  const std::optional<BesideTrial> none = beside_trial(reader, trial(1).summary, std::nullopt);
  EXPECT_FALSE(none);
}

}  // namespace
}  // namespace teamtune::analysis
