// The run config (what resume compares), durations, the match plan and the objective.
#include "tuner/run_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "process/duration.h"
#include "tuner/match_plan.h"
#include "tuner/objective.h"
#include "tuner/search.h"
#include "tuner/stored_run.h"

namespace teamtune::tuner {
namespace {

RunConfig sample() {
  RunConfig config;
  config.opponents = RunConfig::default_opponents();
  config.matches = 8;
  config.match_config.referee.half_seconds = 20;
  config.stopping.max_evals = 30;
  config.stopping.max_time_seconds = 3600;
  return config;
}

TEST(Duration, ParsesTheUsualForms) {
  EXPECT_EQ(process::parse_duration("90s", "--max-time"), 90);
  EXPECT_EQ(process::parse_duration("30m", "--max-time"), 1800);
  EXPECT_EQ(process::parse_duration("8h", "--max-time"), 28800);
  EXPECT_EQ(process::parse_duration("1h30m", "--max-time"), 5400);
  EXPECT_EQ(process::parse_duration("0.5h", "--max-time"), 1800);
  EXPECT_EQ(process::parse_duration("1d", "--max-time"), 86400);
  for (const char* bad : {"", "8", "8x", "h", "0s", "-5m", "1.2.3s", "5 m"}) {
    EXPECT_THROW(process::parse_duration(bad, "--max-time"), std::invalid_argument) << bad;
  }
  try {
    process::parse_duration("8x", "--max-time");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--max-time = '8x': unknown unit (a duration like 90s, 30m, 8h or 1h30m)");
  }
  EXPECT_EQ(process::format_duration(5400), "1h30m");
  EXPECT_EQ(process::format_duration(42), "42s");
  EXPECT_EQ(process::format_duration(125), "2m5s");
}

TEST(RunConfig, JsonRoundTripIsExact) {
  RunConfig config = sample();
  config.lower = 0.1;
  config.upper = 1.0 / 3.0;
  config.situations = parse_situations({"ours_attack", "loose_midfield"}, "s");
  config.goals = parse_goals({"shot_chance", "possession"}, "g");
  const nlohmann::json first = config.to_json();
  const RunConfig back = RunConfig::from_json(nlohmann::json::parse(first.dump()), "test");
  EXPECT_EQ(back.to_json(), first);
  EXPECT_EQ(back.upper, 1.0 / 3.0);
  EXPECT_EQ(back.situations, config.situations);
  EXPECT_EQ(back.opponents.size(), 2u);
  EXPECT_TRUE(back.opponents[0].decision_layer);
  EXPECT_EQ(back.opponents[0].weights.values(), evaluator::Weights::defaults().values());
}

TEST(RunConfig, AnOpponentWithTheLearnedKickKeepsItAndBadKicksAreRefused) {
  RunConfig config = sample();
  config.opponents = {agent::parse_team_spec("mrb-learned"), agent::parse_team_spec("mrb")};
  const nlohmann::json stored = config.to_json();
  EXPECT_EQ(stored.at("objective").at("opponents").at(0).at("kick"), "learned");
  EXPECT_FALSE(stored.at("objective").at("opponents").at(1).contains("kick"));
  const RunConfig back = RunConfig::from_json(stored, "test");
  EXPECT_EQ(back.opponents[0].kick_policy, agent::builtin_kick_policy());
  EXPECT_EQ(back.opponents[1].kick_policy, nullptr);
  EXPECT_EQ(back.to_json(), stored);

  nlohmann::json bad = stored;
  bad["objective"]["opponents"][0]["kick"] = "fast";
  EXPECT_THROW(
      {
        try {
          RunConfig::from_json(bad, "run.json");
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("objective.opponents[0].kick"), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("fast"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  // a policy that is not the compiled-in one (e.g. read from a file) cannot be stored:
  // workers and resumed runs would play another
  agent::TeamSpec from_file = agent::parse_team_spec("mrb");
  from_file.kick_policy = std::make_shared<const agent::KickPolicy>(*agent::builtin_kick_policy());
  EXPECT_THROW(team_to_json(from_file), std::invalid_argument);

  nlohmann::json chaser_kick = stored;
  chaser_kick["objective"]["opponents"][1] = {{"name", "chaser"}, {"kick", "learned"}};
  EXPECT_THROW(RunConfig::from_json(chaser_kick, "run.json"), std::invalid_argument);
}

TEST(RunConfig, DifferencesNameTheSettings) {
  RunConfig other = sample();
  other.algorithm = "LN_BOBYQA";
  other.matches = 4;
  const std::vector<std::string> differences = config_differences(sample().to_json(), other.to_json());
  ASSERT_EQ(differences.size(), 3u);
  EXPECT_EQ(differences[0], "algorithm: stored LN_COBYLA, given LN_BOBYQA");
  EXPECT_EQ(differences[1], "objective.matches: stored 8, given 4");
  EXPECT_EQ(differences[2], "objective.seeds: stored [1,2], given [1]");
  EXPECT_TRUE(config_differences(sample().to_json(), sample().to_json()).empty());
}

TEST(RunConfig, ChecksItsSettings) {
  RunConfig config = sample();
  config.matches = 0;
  EXPECT_THROW(config.check(), std::invalid_argument);
  config = sample();
  config.validation_first_seed = 2;  // meets the training seeds 1..2
  EXPECT_THROW(config.check(), std::invalid_argument);
  config = sample();
  config.opponents.clear();
  EXPECT_THROW(config.check(), std::invalid_argument);
  EXPECT_NO_THROW(sample().check());
}

// The one check of a search's algorithm, its local algorithm and its stopping rules.
TEST(RunConfig, ChecksTheSearchsAlgorithm) {
  const auto refusal = [](const RunConfig& config) -> std::string {
    try {
      config.check();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  RunConfig config = sample();
  config.algorithm = "LN_FOO";
  EXPECT_NE(refusal(config).find("--algorithm = 'LN_FOO': unknown NLopt algorithm"), std::string::npos) << refusal(config);
  config.algorithm = "G_MLSL_LDS";
  config.local_algorithm = "CMAES";
  EXPECT_NE(refusal(config).find("--local-algorithm = 'CMAES'"), std::string::npos) << refusal(config);
  config.local_algorithm = "LN_BOBYQA";
  EXPECT_EQ(refusal(config), "");
  config = sample();
  config.algorithm = kCmaesAlgorithm;
  config.stopping.xtol_abs = 0.01;
  EXPECT_NE(refusal(config).find("--xtol-abs = 0.01: an NLopt tolerance, which CMAES does not use"), std::string::npos)
      << refusal(config);
}

TEST(RunConfig, StoresEveryStoppingRuleByTheKeysOfTheirOneList) {
  RunConfig config = sample();
  config.stopping.ftol_abs = 0.5;
  const nlohmann::json stored = config.to_json().at("stopping");
  std::vector<std::string> keys;
  std::vector<std::string> budget;
  visit_stopping_rules(config.stopping, [&](const char* key, const auto& rule, bool of_budget) {
    keys.emplace_back(key);
    if (of_budget) budget.emplace_back(key);
    EXPECT_EQ(stored.at(key).is_null(), !rule.has_value()) << key;
  });
  EXPECT_EQ(stored.size(), keys.size());
  EXPECT_EQ(budget, (std::vector<std::string>{"max_evals", "max_matches", "max_time_seconds"}));
  EXPECT_EQ(stored.at("ftol_abs"), 0.5);
}

TEST(MatchPlan, EverySeedMeetsEveryOpponentOnBothSides) {
  const RunConfig config = sample();
  EXPECT_EQ(config.training_seeds(), (std::vector<std::uint64_t>{1, 2}));
  const std::vector<MatchSlot> plan = match_plan(config.training_seeds(), 2, 8);
  ASSERT_EQ(plan.size(), 8u);
  const int expected_opponent[] = {0, 0, 1, 1, 0, 0, 1, 1};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(plan[i].seed, i < 4 ? 1u : 2u);
    EXPECT_EQ(plan[i].opponent, expected_opponent[i]);
    EXPECT_EQ(plan[i].side, i % 2 == 0 ? db::Side::kLeft : db::Side::kRight);
  }
  const std::vector<std::uint64_t> held_out = config.validation_seeds(100);
  EXPECT_EQ(held_out.size(), 25u);
  EXPECT_EQ(held_out.front(), 1000001u);
}

TEST(Objective, TieBreakNeverOutweighsAGoal) {
  const MatchSlot left{1, 0, db::Side::kLeft};
  const MatchSlot right{1, 0, db::Side::kRight};
  execution::PlayedMatch won;
  won.score = {1, 0};
  won.stats.possession = {0.0, 1.0};  // won with no possession at all
  execution::PlayedMatch drawn;
  drawn.stats.possession = {1.0, 0.0};
  // two matches each: one goal in all against a draw with full possession
  const std::vector<MatchTerms> a{match_terms(left, won, 2), match_terms(left, drawn, 2)};
  const std::vector<MatchTerms> b{match_terms(left, drawn, 2), match_terms(left, drawn, 2)};
  const Objective legacy = Objective::legacy();
  EXPECT_GT(trial_score(legacy, a).objective, trial_score(legacy, b).objective);
  EXPECT_DOUBLE_EQ(trial_score(legacy, b).objective, 1.0 / 8.0);
  // the right side sees the score and possession the other way round
  EXPECT_EQ(match_row(right, "x", won).goals_for, 0);
  EXPECT_EQ(possession_difference(right, won), 1.0);
  const Score validation = validation_score(a);
  EXPECT_DOUBLE_EQ(validation.objective, 0.5);
  ASSERT_TRUE(validation.standard_error.has_value());
  EXPECT_DOUBLE_EQ(*validation.standard_error, 0.5);
}

TEST(Algorithms, NamesAreChecked) {
  EXPECT_NO_THROW(check_algorithm("LN_SBPLX", "--algorithm"));
  EXPECT_NO_THROW(check_algorithm("GN_ISRES", "--algorithm"));
  try {
    check_algorithm("LN_FOO", "--algorithm");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--algorithm = 'LN_FOO': unknown NLopt algorithm (valid: "), std::string::npos) << what;
    EXPECT_NE(what.find("LN_BOBYQA"), std::string::npos);
    EXPECT_EQ(what.find("LD_LBFGS"), std::string::npos);
  }
  EXPECT_THROW(check_algorithm("LD_LBFGS", "--algorithm"), std::invalid_argument);
  EXPECT_THROW(check_algorithm("GD_STOGO", "--algorithm"), std::invalid_argument);
}

TEST(Algorithms, CmaesIsThePopulationSearch) {
  EXPECT_NO_THROW(check_algorithm("CMAES", "--algorithm"));
  EXPECT_TRUE(is_population_algorithm("CMAES"));
  EXPECT_FALSE(is_population_algorithm("LN_COBYLA"));
  EXPECT_FALSE(is_population_algorithm("GN_ISRES"));
  try {
    check_algorithm("cmaes", "--algorithm");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("(valid: "), std::string::npos) << what;
    EXPECT_NE(what.find(", CMAES)"), std::string::npos) << what;
  }
  // NLopt runs the local algorithm of MLSL and AUGLAG
  EXPECT_NO_THROW(check_local_algorithm("LN_BOBYQA", "--local-algorithm"));
  try {
    check_local_algorithm("CMAES", "--local-algorithm");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--local-algorithm = 'CMAES': a population search"), std::string::npos) << what;
    EXPECT_EQ(what.find(", CMAES"), std::string::npos) << what;
  }
  // NLopt's tolerances mean nothing to CMA-ES
  StoppingRules stopping;
  stopping.max_evals = 10;
  stopping.stopval = 0.1;
  EXPECT_NO_THROW(check_stopping_rules("CMAES", stopping));
  stopping.ftol_rel = 1e-3;
  EXPECT_NO_THROW(check_stopping_rules("LN_COBYLA", stopping));
  try {
    check_stopping_rules("CMAES", stopping);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--ftol-rel = 0.001: an NLopt tolerance, which CMAES does not use"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teamtune::tuner
