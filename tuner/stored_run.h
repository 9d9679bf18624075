// A stored run as the tuner reads it back: its config, its trials' weights, and the
// settings in which a stored config differs from a given one (what resume and --extend
// compare).
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/records.h"
#include "evaluator/weights.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

// The run's stored config, read by RunConfig::from_json.
// @throws std::invalid_argument naming the file and run: no such run, or a config it cannot read.
RunConfig stored_run_config(const db::Reader& reader, std::int64_t run_id);

// The weights a trial stored, with the settings (expected utility) of the run's start.
evaluator::Weights weights_of(const std::vector<db::TrialParam>& params, const RunConfig& config,
                              const std::string& source);
std::vector<db::TrialParam> trial_params(const evaluator::Weights& weights);

// The settings in which two stored configs differ, as "key: stored X, given Y" parts
// (at most `limit`, then "and N more"); empty when equal.
std::vector<std::string> config_differences(const nlohmann::json& stored, const nlohmann::json& given,
                                            std::size_t limit = 6);

}  // namespace teamtune::tuner
