// Effect prediction (Mainz Rolling Brains team description, RoboCup 2005, §2.4): the
// resulting situation s^R of a team action and the probability p that it succeeds. With
// the footnote's extension a failure outcome is predicted too, so that utility can be an
// expectation over both.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "evaluator/situation.h"
#include "evaluator/team_action.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

enum class Control : std::uint8_t { kOurs, kLoose, kTheirs, kGoal };

// Where the ball ends up and who has it then: all of a resulting situation that the goals
// looking only at the ball need.
struct BallOutcome {
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();  // m, where the ball ends up
  Control control = Control::kLoose;               // who has it then
};

struct ResultingSituation : BallOutcome {
  double duration = 0;  // s until then
  int holder = 0;       // our uniform number when ours
  std::array<Eigen::Vector2d, kMaxPlayers> ours{};    // where our players are then
  std::array<Eigen::Vector2d, kMaxPlayers> theirs{};  // and theirs
  std::array<bool, kMaxPlayers> ours_known{};
  std::array<bool, kMaxPlayers> theirs_known{};
  // how the players settle (filled in by settle(), which only the goal functions need)
  bool settled = false;
  TacticalSituation settle_as = TacticalSituation::kLooseMidfield;  // the formation the others take
  int with_ball = 0;  // our player who is at the ball then (0: none)
};

// Fills in where the players are at the end: ours (but the one with the ball) towards
// their formation spots, theirs towards the ball, each at most at terminal speed.
void settle(ResultingSituation& result, const WorldSituation& world);

inline constexpr int kPathSamples = 6;

// The ball's path for the race against their interceptors (path_safety): sample points
// and the ball's times there.
struct PathRace {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector2d, kPathSamples> points{};
  std::array<double, kPathSamples> times{};
};

// A kick's path, before its samples are worked out: kicked from `from` at `departure`
// (s from now) towards `to`, coming to rest `rest` metres away.
struct KickPath {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double departure = 0;
  double rest = 0;
};
PathRace kick_race(const KickPath& kick);

struct Prediction {
  double success = 0;         // p(a^T, s^W) in [0, 1]; while `pending`, an upper bound of it
  ResultingSituation result;  // s^R if it succeeds
  ResultingSituation failure; // s^R if it fails (intercepted, missed, lost)
  // A race left for later (predict with defer_race): p = before * path_safety(race) * after,
  // computed by resolve(). `success` is before * after meanwhile, which is >= p.
  bool pending = false;
  double before = 1;
  double after = 1;
  bool kicked = false;  // the race is that of `kick` (else `race`)
  KickPath kick;
  PathRace race;
};

// p and the resulting ball, control and holder; the players' end positions are left to
// settle(), which is only worth doing for a candidate that may win. With `defer_race`
// the costly race against their interceptors is left to resolve(), which is only worth
// doing for a candidate whose bound may win.
Prediction predict(const TeamAction& action, TacticalSituation situation, const WorldSituation& world,
                   const BallAnalysis& ball, bool defer_race = false);
// The same into `out`, which must be default-constructed: decide() predicts every
// candidate in place, since a Prediction (two resulting situations) is costly to move.
void predict_into(Prediction& out, const TeamAction& action, TacticalSituation situation, const WorldSituation& world,
                  const BallAnalysis& ball, bool defer_race = false);

// A candidate as far as decide()'s first bound needs it, without the costly parts of a
// prediction (the kick's preparation, the ball's travel time, the receiver's race, the
// race against their interceptors): the ball outcomes of success and failure, the same
// as predict() gives, and an upper bound of p.
struct Outline {
  BallOutcome success;
  BallOutcome failure;
  double success_max = 0;  // >= predict(...).success
};
// `kick_first` is kick_first_max(situation, ball), the same for every candidate.
Outline outline(const TeamAction& action, const WorldSituation& world, const BallAnalysis& ball, double kick_first);
// An upper bound of the probability that our holder kicks the ball before they reach it,
// whatever the kick (the quickest preparation).
double kick_first_max(TacticalSituation situation, const BallAnalysis& ball);

// Computes the exact p of a prediction whose race was deferred (nothing when none was).
void resolve(Prediction& prediction, const WorldSituation& world);

// The probability that no opponent reaches the ball on its path.
double path_safety(const WorldSituation& world, const PathRace& race);

}  // namespace teamtune::evaluator
