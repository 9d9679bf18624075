// The JSON field binder: one member list reads, writes and rejects unknown keys.
#include "base/json_fields.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace teamtune::base {
namespace {

struct Noise {
  double level = 1;
  int every = 10;
};

struct Point {
  double x = 0;
  double y = 0;
};

struct Sample {
  std::string name = "default";
  double radius = 0.22;
  std::uint64_t seed = 7;
  bool active = false;
  std::optional<int> limit;
  std::vector<std::string> tags;
  std::array<int, 3> edge{};
  Noise noise;
  std::vector<Point> points;
};

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.constant("format", std::string("sample"), "must be \"sample\"");
  f.field("name", c.name);
  f.field("radius", c.radius, Bounds{0.05, 2.0});
  f.field("seed", c.seed);
  f.field("active", c.active);
  f.field("limit", c.limit);
  f.field("tags", c.tags);
  f.field("edge", c.edge);
  f.section("noise", [&] {
    f.field("level", c.noise.level, Bounds{0, 100}, kRequired);
    f.field("every", c.noise.every, Bounds{1, 1000});
  });
  f.items("points", c.points, [&](auto& point) {
    f.field("x", point.x, kRequired);
    f.field("y", point.y, kRequired);
  });
}

Sample read(const nlohmann::json& document) {
  Sample sample;
  JsonReader reader(document, "sample.json");
  bind(reader, sample);
  reader.finish();
  return sample;
}

nlohmann::json write(const Sample& sample) {
  JsonWriter writer;
  bind(writer, sample);
  return std::move(writer).document();
}

std::string error_of(const nlohmann::json& document) {
  try {
    read(document);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JsonFields, WrittenDocumentReadsBackEqual) {
  Sample sample;
  sample.name = "x";
  sample.radius = 0.5;
  sample.seed = std::uint64_t{1} << 62;
  sample.active = true;
  sample.limit = 4;
  sample.tags = {"a", "b"};
  sample.edge = {1, 2, 3};
  sample.noise = {0.25, 3};
  sample.points = {{1, 2}, {3, 4}};
  const Sample again = read(write(sample));
  EXPECT_EQ(again.name, "x");
  EXPECT_EQ(again.radius, 0.5);
  EXPECT_EQ(again.seed, std::uint64_t{1} << 62);
  EXPECT_TRUE(again.active);
  EXPECT_EQ(again.limit, 4);
  EXPECT_EQ(again.tags, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(again.edge, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(again.noise.level, 0.25);
  EXPECT_EQ(again.noise.every, 3);
  ASSERT_EQ(again.points.size(), 2U);
  EXPECT_EQ(again.points[1].y, 4);
  EXPECT_EQ(write(again), write(sample));
}

TEST(JsonFields, AbsentOptionalMembersKeepTheirDefaults) {
  const Sample sample = read({{"format", "sample"}, {"noise", {{"level", 2}}}});
  EXPECT_EQ(sample.name, "default");
  EXPECT_EQ(sample.radius, 0.22);
  EXPECT_EQ(sample.noise.every, 10);
  EXPECT_FALSE(sample.limit.has_value());
  EXPECT_EQ(write(sample)["limit"], nullptr);
}

TEST(JsonFields, ErrorsNameTheSourceTheDottedKeyAndTheValue) {
  EXPECT_EQ(error_of({{"format", "sample"}, {"radius", 3}}), "sample.json: radius = 3: must be in [0.05, 2]");
  EXPECT_EQ(error_of({{"format", "sample"}, {"radius", "big"}}), "sample.json: radius = \"big\": must be a number");
  EXPECT_EQ(error_of({{"format", "sample"}, {"noise", {{"level", 1}, {"every", 1.5}}}}),
            "sample.json: noise.every = 1.5: must be an integer");
  EXPECT_EQ(error_of({{"format", "sample"}, {"seed", -1}}), "sample.json: seed = -1: must be a non-negative integer");
  EXPECT_EQ(error_of({{"format", "sample"}, {"active", 1}}), "sample.json: active = 1: must be true or false");
  EXPECT_EQ(error_of({{"format", "sample"}, {"tags", {"a", 2}}}), "sample.json: tags[1] = 2: must be a string");
  EXPECT_EQ(error_of({{"format", "sample"}, {"edge", {1, 2}}}), "sample.json: edge = [1,2]: must be an array of 3 values");
  EXPECT_EQ(error_of({{"format", "sample"}, {"points", {{{"x", 1}}}}}), "sample.json: points[0].y: missing");
  EXPECT_EQ(error_of({{"format", "other"}}), "sample.json: format = \"other\": must be \"sample\"");
  EXPECT_EQ(error_of({{"name", "x"}}), "sample.json: format: missing");
  EXPECT_EQ(error_of(nlohmann::json::array()), "sample.json: (document) = []: must be a JSON object");
  EXPECT_EQ(error_of({{"format", "sample"}, {"noise", 3}}), "sample.json: noise = 3: must be a JSON object");
}

TEST(JsonFields, UnknownKeysAreReportedBeforeMissingOnes) {
  // a misspelt required key is both unknown and missing: the spelling is the useful part
  EXPECT_EQ(error_of({{"format", "sample"}, {"noise", {{"levle", 1}}}}), "sample.json: noise.levle = 1: unknown key");
  EXPECT_EQ(error_of({{"fromat", "sample"}}), "sample.json: fromat = \"sample\": unknown key");
}

TEST(JsonFields, LongValuesAreShortenedInMessages) {
  const std::string long_text(100000, 'x');
  const std::string message = error_of({{"format", "sample"}, {"radius", long_text}});
  EXPECT_LT(message.size(), 120U) << message;
  EXPECT_NE(message.find("radius = \"xxx"), std::string::npos) << message;
  EXPECT_NE(message.find("...: must be a number"), std::string::npos) << message;
}

}  // namespace
}  // namespace teamtune::base
