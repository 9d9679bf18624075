// Tactical situations s^T (Mainz Rolling Brains team description, RoboCup 2005, §2.2) and
// the analysis they rest on: who reaches the ball first. The decision tree is documented
// in docs/DECISION.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

enum class TacticalSituation : std::uint8_t {
  kOwnRestart,
  kTheirRestart,
  kOursDefence,
  kOursMidfield,
  kOursAttack,
  kLooseDefence,
  kLooseMidfield,
  kLooseAttack,
  kTheirsDefence,
  kTheirsMidfield,
  kTheirsAttack,
};
inline constexpr int kSituationCount = 11;

const char* situation_name(TacticalSituation situation);
std::optional<TacticalSituation> situation_from_name(std::string_view name);

enum class Possession : std::uint8_t { kOurs, kLoose, kTheirs };

// Who gets to the ball first, by the reach-time model (evaluator/kinematics.h).
struct BallAnalysis {
  int our_first = 0;            // uniform number of our field player (not the goalie) first at the ball:
                                // the lowest of those within kFirstTie of the fastest
  double our_time = 1e9;        // s from now, its time
  int their_first = 0;          // their player first at the ball (goalie included)
  double their_time = 1e9;
  Eigen::Vector2d meeting_point = Eigen::Vector2d::Zero();  // where our first player meets the ball
  Possession possession = Possession::kLoose;
};

// The margins (s) by which a team must be first to the ball for it to count as its own.
// Theirs needs the wider one: loose and theirs have different candidates (our first
// player's ball actions, pressing), so teammates who see the race a little differently
// near that boundary would split; the loose band keeps the boundary where the race is
// clearly lost.
inline constexpr double kOursMargin = 0.3;
inline constexpr double kTheirsMargin = 1.0;
// Of our players within this (s) of the fastest to the ball, the lowest uniform number is first.
inline constexpr double kFirstTie = 0.2;

BallAnalysis analyse_ball(const WorldSituation& world);

// The decision tree: a restart first (ours or theirs); otherwise possession (ours, loose,
// theirs) crossed with the ball's third of the field (defence, midfield, attack).
TacticalSituation classify(const WorldSituation& world, const BallAnalysis& ball);

}  // namespace teamtune::evaluator
