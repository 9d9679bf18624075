// The weights file: every error names the key at fault; a valid file round-trips.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "evaluator/weights.h"

namespace teamtune::evaluator {
namespace {

nlohmann::json defaults_json() { return Weights::defaults().to_json(); }

std::string error_of(const nlohmann::json& document) {
  try {
    Weights::from_json(document, "w.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Weights, RoundTripAndDefaults) {
  const Weights& d = Weights::defaults();
  EXPECT_EQ(Weights::from_json(d.to_json(), "x"), d);
  for (int s = 0; s < kSituationCount; ++s) {
    double sum = 0;
    for (int g = 0; g < kGoalCount; ++g) sum += d.get(static_cast<TacticalSituation>(s), static_cast<GoalId>(g));
    EXPECT_GT(sum, 0) << situation_name(static_cast<TacticalSituation>(s));
  }
}

TEST(Weights, ErrorsNameTheKey) {
  nlohmann::json j = defaults_json();
  j["weights"]["ours_defence"]["possesion"] = 1.0;
  EXPECT_NE(error_of(j).find("w.json: weights.ours_defence.possesion = 1.0: unknown goal function (expected one of: "),
            std::string::npos)
      << error_of(j);

  j = defaults_json();
  j["weights"]["ours_penalty"] = j["weights"]["ours_defence"];
  EXPECT_NE(error_of(j).find("weights.ours_penalty = {"), std::string::npos) << error_of(j);
  EXPECT_NE(error_of(j).find("...: unknown situation (expected one of: "), std::string::npos) << error_of(j);

  j = defaults_json();
  j["weights"]["loose_attack"]["shot_chance"] = -0.5;
  EXPECT_NE(error_of(j).find("weights.loose_attack.shot_chance = -0.5: must be a finite number >= 0"), std::string::npos);

  j = defaults_json();
  j["weights"]["loose_attack"]["shot_chance"] = "NaN";
  EXPECT_NE(error_of(j).find("weights.loose_attack.shot_chance = \"NaN\": must be a number"), std::string::npos);

  j = defaults_json();
  j["weights"]["ours_attack"].erase("maintain");
  EXPECT_NE(error_of(j).find("weights.ours_attack.maintain: missing"), std::string::npos) << error_of(j);

  j = defaults_json();
  j["weights"].erase("their_restart");
  EXPECT_NE(error_of(j).find("weights.their_restart: missing"), std::string::npos);

  j = defaults_json();
  j["version"] = 2;
  EXPECT_NE(error_of(j).find("version = 2: this teamtune reads weights version 1"), std::string::npos) << error_of(j);

  j = defaults_json();
  j["version"] = "1";
  EXPECT_NE(error_of(j).find("version = \"1\": must be an integer"), std::string::npos) << error_of(j);

  j = defaults_json();
  j["format"] = "other";
  EXPECT_NE(error_of(j).find("format = \"other\": must be \"teamtune-weights\""), std::string::npos) << error_of(j);
}

TEST(Weights, ANaNInTheFileIsReportedByItsKey) {
  std::string text = defaults_json().dump(1);
  const std::string key = "\"defensive_shape\": ";
  const std::size_t at = text.find(key, text.find("\"theirs_attack\""));
  ASSERT_NE(at, std::string::npos);
  const std::size_t value_end = text.find_first_of(",\n}", at + key.size());
  text.replace(at + key.size(), value_end - at - key.size(), "NaN");
  const std::string path = testing::TempDir() + "nan_weights.json";
  std::ofstream(path) << text;
  try {
    Weights::from_file(path);
    FAIL() << "accepted NaN";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weights.theirs_attack.defensive_shape: not valid JSON"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teamtune::evaluator
