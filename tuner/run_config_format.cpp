// The run config's format (docs/FILE-FORMATS.md, "Run config"): its members listed once
// for the binder of base/json_fields.h, section by section, and RunConfig::to_json and
// from_json over that list.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "base/field_error.h"
#include "base/json_fields.h"
#include "measure/shot_quality.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

using nlohmann::json;

namespace {

// Names of catalogue entries (situations, goals) as a JSON array of strings.
template <class Fields, class Items, class Name, class Parse>
void bind_names(Fields& f, std::string_view key, Items& items, Name name, Parse parse) {
  std::vector<std::string> names;
  if constexpr (!Fields::kReading) {
    for (const auto item : items) names.emplace_back(name(item));
  }
  f.field(key, names, base::kRequired);
  if constexpr (Fields::kReading) items = parse(names, f.source() + ": " + f.path(key));
}

// "format" and "version"; returns the version, which decides the members below.
template <class Fields>
int bind_format(Fields& f) {
  f.constant("format", std::string(kRunConfigFormat), "must be \"" + std::string(kRunConfigFormat) + "\"");
  int version = kRunConfigVersion;
  f.field("version", version, base::kRequired);
  if constexpr (Fields::kReading) {
    if (version < 1 || version > kRunConfigVersion) {
      f.fail("version", "this teamtune reads run config versions 1 to " + std::to_string(kRunConfigVersion));
    }
  }
  return version;
}

template <class Fields, class Config>
void bind_search(Fields& f, Config& c, int version) {
  f.field("algorithm", c.algorithm, base::kRequired);
  // stored as null when the algorithm needs none
  std::optional<std::string> local_algorithm;
  if (!c.local_algorithm.empty()) local_algorithm = c.local_algorithm;
  f.field("local_algorithm", local_algorithm, base::kRequired);
  if constexpr (Fields::kReading) c.local_algorithm = local_algorithm.value_or("");
  f.field("seed", c.seed, base::kRequired);
  if (version >= 2) f.field("population", c.population, base::kRequired);
}

template <class Fields, class Config>
void bind_parameters(Fields& f, Config& c) {
  bind_names(f, "situations", c.situations, evaluator::situation_name, parse_situations);
  bind_names(f, "goals", c.goals, evaluator::goal_name, parse_goals);
  f.field("lower", c.lower, base::kRequired);
  f.field("upper", c.upper, base::kRequired);
  f.field("initial_step", c.initial_step, base::kRequired);
  f.section("start", [&] { evaluator::bind_fields(f, c.start); }, base::kRequired);
}

// Version 2: the weights of the terms the objective uses ({"xg": 1, "goals": 0.5}), and
// the shot-quality model's identity when it weighs expected goals. Version 1 had one
// objective, named by its definition.
template <class Fields, class Config>
void bind_objective_terms(Fields& f, Config& c, int version) {
  if (version == 1) {
    f.constant("definition", std::string(kLegacyObjectiveDefinition),
               "another objective than this teamtune's (" + std::string(kLegacyObjectiveDefinition) + ")");
    if constexpr (Fields::kReading) c.objective = Objective::legacy();
    return;
  }
  // a term the stored run does not name has weight 0, not the default objective's
  if constexpr (Fields::kReading) c.objective.weights.fill(0);
  f.section(
      "terms",
      [&] {
        for (int t = 0; t < kTermCount; ++t) {
          if constexpr (!Fields::kReading) {
            if (c.objective.weights[static_cast<std::size_t>(t)] == 0) continue;
          }
          f.field(term_name(static_cast<Term>(t)), c.objective.weights[static_cast<std::size_t>(t)]);
        }
      },
      base::kRequired, "unknown term (expected one of: " + term_names() + ")");
  std::optional<std::string> model;
  if (c.objective.uses(Term::kExpectedGoals)) model = measure::ShotQualityModel::standard().identity();
  if constexpr (Fields::kReading) {
    std::optional<std::string> stored;
    f.field("shot_quality", stored, base::kRequired);
    if (stored != model) {
      f.fail("shot_quality", model ? "the run weighs expected goals by another shot-quality model than this teamtune's (" +
                                         *model + ")"
                                   : "names a shot-quality model, but the objective weighs no expected goals");
    }
  } else {
    f.field("shot_quality", model);
  }
}

template <class Fields, class Config>
void bind_objective(Fields& f, Config& c, int version) {
  bind_objective_terms(f, c, version);
  f.field("matches", c.matches, base::kRequired);
  f.items("opponents", c.opponents, [&](auto& team) { agent::bind_fields(f, team); }, base::kRequired);
  f.field("first_seed", c.first_seed, base::kRequired);
  // derived from the three above; RunConfig::from_json checks it
  if constexpr (Fields::kReading) {
    f.raw("seeds", base::kRequired);
  } else {
    f.put("seeds", c.training_seeds());
  }
}

template <class Fields, class Race>
void bind_race_rules(Fields& f, Race& race) {
  f.field("level", race.level, base::kRequired);
  f.field("max_blocks", race.max_blocks, base::kRequired);
  f.field("final_candidates", race.final_candidates, base::kRequired);
  f.field("final_blocks", race.final_blocks, base::kRequired);
  f.field("first_seed", race.first_seed, base::kRequired);
}

// Version 2: the race's rules, or null for a run that does not race.
template <class Fields, class Config>
void bind_race(Fields& f, Config& c) {
  if constexpr (Fields::kReading) {
    if (f.has("race")) {
      c.race.emplace();
      f.section("race", [&] { bind_race_rules(f, *c.race); });
    } else {
      f.raw("race", base::kRequired);
    }
  } else if (c.race) {
    f.section("race", [&] { bind_race_rules(f, *c.race); });
  } else {
    f.put("race", nullptr);
  }
}

// {"weight": "ours_attack.shot_chance", "values": [0, 0.5, ...]}
template <class Fields, class Axis>
void bind_sweep_axis(Fields& f, Axis& axis) {
  std::string name;
  if constexpr (!Fields::kReading) name = weight_name(axis.situation, axis.goal);
  f.field("weight", name, base::kRequired);
  if constexpr (Fields::kReading) {
    try {
      std::tie(axis.situation, axis.goal) = parse_weight_name(name, f.path("weight"));
    } catch (const std::invalid_argument& e) {
      f.fail("weight", e.what());
    }
  }
  f.field("values", axis.values, base::kRequired);
}

// A sweep's axes and a screen's design are members of their own runs' configs only: a
// search's config has neither, not even as null, so that it reads and compares alike
// whatever kinds of runs there are.
template <class Fields, class Config>
void bind_design(Fields& f, Config& c) {
  if constexpr (Fields::kReading) {
    if (f.has("sweep")) f.items("sweep", c.sweep, [&](auto& axis) { bind_sweep_axis(f, axis); });
    if (f.has("screen")) {
      c.screen.emplace();
      f.section("screen", [&] {
        f.field("trajectories", c.screen->trajectories, base::kRequired);
        f.field("levels", c.screen->levels, base::kRequired);
      });
    }
  } else {
    if (!c.sweep.empty()) f.items("sweep", c.sweep, [&](const auto& axis) { bind_sweep_axis(f, axis); });
    if (c.screen) {
      f.section("screen", [&] {
        f.field("trajectories", c.screen->trajectories);
        f.field("levels", c.screen->levels);
      });
    }
  }
}

template <class Fields, class Config>
void bind_stopping(Fields& f, Config& c, int version) {
  visit_stopping_rules(c.stopping, [&](const char* key, auto& rule, bool /*budget*/) {
    // version 1 had no match budget
    if (version < 2 && std::string_view(key) == "max_matches") return;
    f.field(key, rule);
  });
}

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  const int version = bind_format(f);
  bind_search(f, c, version);
  f.section("parameters", [&] { bind_parameters(f, c); }, base::kRequired);
  f.section("objective", [&] { bind_objective(f, c, version); }, base::kRequired);
  f.section(
      "validation",
      [&] {
        f.field("matches", c.validation_matches, base::kRequired);
        f.field("first_seed", c.validation_first_seed, base::kRequired);
      },
      base::kRequired);
  f.section("match_config", [&] { simcore::bind_fields(f, c.match_config); }, base::kRequired);
  if (version >= 2) bind_race(f, c);
  bind_design(f, c);
  f.section("stopping", [&] { bind_stopping(f, c, version); }, base::kRequired);
}

}  // namespace

json RunConfig::to_json() const {
  base::JsonWriter writer;
  bind(writer, *this);
  return std::move(writer).document();
}

RunConfig RunConfig::from_json(const json& document, const std::string& source) {
  RunConfig config;
  base::JsonReader reader(document, source);
  bind(reader, config);
  reader.finish();
  config.match_config.check(source, "match_config.");
  if (document["objective"]["seeds"] != json(config.training_seeds())) {
    throw base::field_error(source, "objective.seeds", base::shown_json(document["objective"]["seeds"]),
                            "do not follow from first_seed, matches and opponents");
  }
  return config;
}

}  // namespace teamtune::tuner
