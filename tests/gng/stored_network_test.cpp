// The stored form of a network (gng/stored_network.h): its settings with their bounds,
// read, written and checked by one list, and its state in a file's own output layout.
#include "gng/stored_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/json_fields.h"

namespace teamtune::gng {
namespace {

// A document of the settings and a state, as a policy file nests them.
struct Document {
  GrowingNeuralGasConfig settings;
  StoredNetwork network;
};

// two outputs as an array, one as a number
constexpr OutputGroup kGroups[] = {{"pair", 2, false, base::kRequired}, {"one", 1, true, base::kOptional}};

template <class Fields, class D>
void bind(Fields& f, D& d) {
  f.section("settings", [&] { bind_settings(f, d.settings); });
  f.section("network", [&] { bind_state(f, d.network, kGroups); });
}
void bind_fields(base::JsonReader& fields, Document& d) { bind(fields, d); }
void bind_fields(base::JsonWriter& fields, const Document& d) { bind(fields, d); }

GrowingNeuralGasConfig two_by_three() {
  GrowingNeuralGasConfig config;
  config.dimension = 2;
  config.outputs = 3;
  config.max_nodes = 10;
  return config;
}

GrowingNeuralGas small_network() {
  return GrowingNeuralGas(two_by_three(), {0.0, 0.5, 1.0, -0.25, 2.0, 3.0}, {0.125, 0.0, 7.5},
                          {1, 2, 3, 4, 5, 6, 7, 8, 9}, {{0, 1, 4}, {1, 2, 0}}, 42);
}

std::string error_of(const nlohmann::json& document) {
  try {
    base::read_document<Document>(document, "f.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(StoredNetworkTest, StateIsWrittenInTheGroupsLayoutAndRestoredExactly) {
  const GrowingNeuralGas network = small_network();
  const nlohmann::json written = base::write_document(Document{network.config(), stored_network(network)});
  const nlohmann::json& node = written["network"]["nodes"][1];
  EXPECT_EQ(node["position"], nlohmann::json({1.0, -0.25}));
  EXPECT_EQ(node["error"], 0.0);
  EXPECT_EQ(node["pair"], nlohmann::json({4.0, 5.0}));
  EXPECT_EQ(node["one"], 6.0);
  EXPECT_EQ(written["network"]["edges"], nlohmann::json({{0, 1, 4}, {1, 2, 0}}));
  EXPECT_EQ(written["network"]["signals"], 42);
  EXPECT_EQ(written["settings"]["max_nodes"], 10);
  EXPECT_FALSE(written["settings"].contains("dimension")) << "the owner's to store";

  const Document read = base::read_document<Document>(written, "f.json");
  const GrowingNeuralGas restored = restored_network(two_by_three(), read.network, "f.json");
  EXPECT_EQ(restored.positions(), network.positions());
  EXPECT_EQ(restored.errors(), network.errors());
  EXPECT_EQ(restored.all_outputs(), network.all_outputs());
  EXPECT_EQ(restored.signals(), 42);
  ASSERT_EQ(restored.edges().size(), 2U);
  EXPECT_EQ(restored.edges()[0].age, 4);
  EXPECT_EQ(base::write_document(Document{restored.config(), stored_network(restored)}), written);
}

TEST(StoredNetworkTest, SettingsAreHeldToTheirBoundsWhenReadAndWhenChecked) {
  const GrowingNeuralGas network = small_network();
  nlohmann::json document = base::write_document(Document{network.config(), stored_network(network)});
  document["settings"]["winner_rate"] = 1.5;
  EXPECT_EQ(error_of(document), "f.json: settings.winner_rate = 1.5: must be in [0, 1]");

  GrowingNeuralGasConfig config = two_by_three();
  EXPECT_NO_THROW(check_settings(config, "cfg", "gng."));
  config.max_nodes = 1;
  try {
    check_settings(config, "cfg", "learner.gng.");
    FAIL() << "max_nodes 1 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cfg: learner.gng.max_nodes = 1: must be in [2, 1e+05]");
  }
  config = two_by_three();
  config.width_factor = std::nan("");
  EXPECT_THROW(check_settings(config, "cfg", ""), std::invalid_argument);
}

TEST(StoredNetworkTest, ANodeOfTheWrongShapeIsRefusedByKey) {
  const GrowingNeuralGas network = small_network();
  const nlohmann::json good = base::write_document(Document{network.config(), stored_network(network)});

  nlohmann::json short_pair = good;
  short_pair["network"]["nodes"][2]["pair"] = {7.0};
  EXPECT_EQ(error_of(short_pair), "f.json: network.nodes[2].pair = [7.0]: must be an array of 2 values");

  nlohmann::json missing_pair = good;
  missing_pair["network"]["nodes"][0].erase("pair");
  EXPECT_EQ(error_of(missing_pair), "f.json: network.nodes[0].pair: missing");

  nlohmann::json no_one = good;
  no_one["network"]["nodes"][0].erase("one");
  const Document read = base::read_document<Document>(no_one, "f.json");
  EXPECT_EQ(read.network.nodes[0].outputs, (std::vector<double>{1, 2, 0})) << "an optional group reads as 0";

  nlohmann::json unknown = good;
  unknown["network"]["nodes"][1]["other"] = 1;
  EXPECT_EQ(error_of(unknown), "f.json: network.nodes[1].other = 1: unknown key");

  Document three_d = base::read_document<Document>(good, "f.json");
  three_d.network.nodes[1].position.push_back(0.0);
  try {
    restored_network(two_by_three(), three_d.network, "f.json", " (the features)");
    FAIL() << "a 3-D position passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "f.json: network.nodes[1].position = [1.0,-0.25,0.0]: must be an array of 2 numbers (the features)");
  }

  Document bad_edge = base::read_document<Document>(good, "f.json");
  bad_edge.network.edges.push_back({2, 5, 0});
  try {
    restored_network(two_by_three(), bad_edge.network, "f.json");
    FAIL() << "an edge to node 5 of 3 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("f.json: network: growing neural gas: invalid edge 2-5", 0), 0U) << e.what();
  }
}

}  // namespace
}  // namespace teamtune::gng
