// The vision perceptor (docs/SIMULATOR.md, "Perception"): 360 degrees, no occlusion,
// polar, noisy.
#pragma once

#include <Eigen/Core>
#include <array>

#include "agent/percept.h"
#include "simcore/field.h"
#include "simcore/match_config.h"
#include "simcore/physics.h"
#include "simcore/streams.h"

namespace teamtune::simcore {

// World positions of the 8 flags, indexed by agent::Flag, as `side` names them.
using FlagTable = std::array<Eigen::Vector3d, agent::kFlagCount>;
FlagTable flag_table(const pitch::FieldGeometry& geometry, Side side);

// One percept for player `viewer` (index into the match's players) of team `side`.
// `calibration` is the agent's fixed error draw in [-1, 1]^3 (scaled by
// calibration * noise here); `random` is the agent's own vision stream.
void take_vision(const VisionConfig& config, const Physics& physics, const FlagTable& flags, int viewer,
                 Side side, int per_team, const Eigen::Vector3d& calibration, double time, Random& random,
                 agent::Vision& out);

}  // namespace teamtune::simcore
