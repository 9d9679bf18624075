// The executor (Mainz Rolling Brains team description, RoboCup 2005, §2.1, §3): turns the
// current individual action into this cycle's commands through the skills. It keeps no
// plan: every cycle it re-derives the skill call from the action and the newest world
// model (least commitment).
#pragma once

#include "agent/commands.h"
#include "agent/world_model.h"
#include "evaluator/individual_action.h"

namespace teamtune::agent {

class KickApproach;

// `approach` (may be null) drives kick_to's approach instead of the hand-coded waypoints.
Commands execute(const evaluator::IndividualAction& action, const WorldModel& world, KickApproach* approach = nullptr);

}  // namespace teamtune::agent
