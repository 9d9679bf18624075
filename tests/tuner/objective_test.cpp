// Objectives (tuner/terms.h, tuner/objective.h): what --objective reads, what a run config
// stores and reads back, and the legacy objective's value.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tuner/objective.h"
#include "tuner/run_config.h"
#include "tuner/terms.h"

namespace teamtune::tuner {
namespace {

TEST(Objective, ParsesTermsAndWeightsAndWritesThemBackInCatalogueOrder) {
  const Objective o = Objective::parse("xg=1,goals=0.5", "--objective");
  EXPECT_EQ(o.weight(Term::kGoals), 0.5);
  EXPECT_EQ(o.weight(Term::kExpectedGoals), 1);
  EXPECT_FALSE(o.uses(Term::kPossession));
  EXPECT_EQ(o.text(), "goals=0.5,xg=1");
  EXPECT_EQ(Objective::parse(o.text(), "--objective"), o);
  EXPECT_EQ(Objective::parse("territory", "--objective").weight(Term::kTerritory), 1);
  EXPECT_EQ(Objective::legacy().text(), "goals=1,tie_break=1");
  // the default the validity study chose, which README and docs/TUNING.md state
  EXPECT_EQ(Objective::defaults().text(), "goals=1,xg=1,territory=1");
  EXPECT_EQ(RunConfig{}.objective, Objective::defaults());
}

TEST(Objective, TermNamesListTheCatalogueInOrder) {
  EXPECT_EQ(term_names(), "goals, xg, shots_on_target, territory, possession, tie_break");
  std::string listed;
  for (int t = 0; t < kTermCount; ++t) {
    const Term term = static_cast<Term>(t);
    EXPECT_EQ(term_from_name(term_name(term)), term);
    listed += (t > 0 ? ", " : "") + std::string(term_name(term));
  }
  EXPECT_EQ(term_names(), listed);
  try {
    Objective::parse("speed", "--objective");
    ADD_FAILURE() << "accepted 'speed'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(expected one of: " + term_names() + ")"), std::string::npos) << e.what();
  }
}

TEST(Objective, RefusesWhatIsNotAnObjectiveNamingTheFlag) {
  for (const char* bad : {"foo", "xg=abc", "xg=0", "", "xg=inf", "goals=1,,xg"}) {
    try {
      Objective::parse(bad, "--objective");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--objective"), std::string::npos) << e.what();
    }
  }
}

TEST(Objective, TheValueIsTheWeightedSumOfTheTerms) {
  MatchTerms terms{};
  terms[static_cast<std::size_t>(Term::kGoals)] = 2;
  terms[static_cast<std::size_t>(Term::kExpectedGoals)] = 0.75;
  terms[static_cast<std::size_t>(Term::kTieBreak)] = 0.01;
  EXPECT_DOUBLE_EQ(Objective::parse("xg=2,goals=0.5", "--objective").value(terms), 2 * 0.75 + 0.5 * 2);
  EXPECT_DOUBLE_EQ(Objective::legacy().value(terms), 2.01);
}

TEST(Objective, ARunConfigReadsBackTheObjectiveItStored) {
  RunConfig config;
  config.opponents = RunConfig::default_opponents();
  config.objective = Objective::parse("xg=1,territory=0.25", "--objective");
  const RunConfig back = RunConfig::from_json(config.to_json(), "test");
  // a term the stored config leaves out is 0, not the default objective's weight
  EXPECT_EQ(back.objective, config.objective);
  EXPECT_EQ(back.to_json(), config.to_json());
  // and a config that weighs xg names the model it was run with
  EXPECT_TRUE(config.to_json()["objective"]["shot_quality"].is_string());
  RunConfig without_xg;
  without_xg.opponents = RunConfig::default_opponents();
  without_xg.objective = Objective::legacy();
  EXPECT_TRUE(without_xg.to_json()["objective"]["shot_quality"].is_null());
}

}  // namespace
}  // namespace teamtune::tuner
