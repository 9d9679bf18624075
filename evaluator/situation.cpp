#include "evaluator/situation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "evaluator/kinematics.h"

namespace teamtune::evaluator {
namespace {

constexpr std::array<const char*, kSituationCount> kNames{
    "own_restart",    "their_restart",    "ours_defence",  "ours_midfield", "ours_attack",  "loose_defence",
    "loose_midfield", "loose_attack",     "theirs_defence", "theirs_midfield", "theirs_attack"};

// ball positions sampled ahead for the reach race
constexpr int kSamples = 24;
constexpr double kSampleStep = 0.2;  // s

// ball_rolled at the sample times, the same every decision.
// The step is read through a volatile so that exp runs at run time as it did inline:
// a constant folded by the compiler might differ from the library's exp in the last bit.
const std::array<double, kSamples>& path_offsets() {
  static const std::array<double, kSamples> offsets = [] {
    volatile double step = kSampleStep;
    std::array<double, kSamples> out{};
    for (int k = 0; k < kSamples; ++k) out[k] = ball_rolled(k * step);
    return out;
  }();
  return offsets;
}

}  // namespace

const char* situation_name(TacticalSituation situation) { return kNames[static_cast<int>(situation)]; }

std::optional<TacticalSituation> situation_from_name(std::string_view name) {
  for (int i = 0; i < kSituationCount; ++i) {
    if (name == kNames[i]) return static_cast<TacticalSituation>(i);
  }
  return std::nullopt;
}

BallAnalysis analyse_ball(const WorldSituation& world) {
  const model::Rolling rolling = model::player_rolling(world.field.player_radius);
  const double reach = model::ball_reach(world.field.player_radius, world.field.ball_radius);
  const std::array<double, kSamples>& along = path_offsets();
  std::array<Eigen::Vector2d, kSamples> path;
  for (int k = 0; k < kSamples; ++k) path[k] = world.ball + world.ball_velocity * along[k];
  // the earliest time at which the player can be at the ball: the first root of
  // need(t) - t, found between path samples and interpolated linearly so that it moves
  // continuously with the player's and the ball's positions. need is computed only
  // where reach_time_floor does not already show need > t (then t is no root); the
  // interpolation's previous sample is computed when a root needs it.
  auto first_time = [&](const PlayerInfo& p, Eigen::Vector2d* where) {
    double late_beyond = 0;  // reach_distance at the previous sample
    for (int k = 0; k < kSamples; ++k) {
      const double t = k * kSampleStep;
      const double beyond = reach_distance(p.position, path[k], reach);
      if (reach_time_floor(beyond, rolling) > t) {
        late_beyond = beyond;
        continue;
      }
      const double need = reach_time_beyond(beyond, rolling);
      if (need <= t) {
        if (where != nullptr) *where = path[k];
        if (k == 0) return 0.0;
        const double late = reach_time_beyond(late_beyond, rolling) - (k - 1) * kSampleStep;  // need - t there
        return t - kSampleStep + kSampleStep * late / (late - (need - t));
      }
      late_beyond = beyond;
    }
    if (where != nullptr) *where = path.back();
    return reach_time_beyond(late_beyond, rolling);
  };
  // A lower bound of first_time without any exp: every path sample lies on the segment
  // from the first to the last (up to rounding), the root is at most one sample step
  // before a sample where need <= t, and need >= distance beyond reach / v. The slack
  // covers rounding many times over.
  const Eigen::Vector2d from = path.front();
  const Eigen::Vector2d span = path.back() - from;
  const double span2 = span.squaredNorm();
  const double speed = rolling.terminal_speed();
  auto earliest = [&](const PlayerInfo& p) {
    const double u = span2 > 0 ? std::clamp((p.position - from).dot(span) / span2, 0.0, 1.0) : 0.0;
    const double distance = (p.position - (from + span * u)).norm();
    const double bound = (distance - reach) / speed - kSampleStep - 1e-6;
    // a position that is not a number has no bound (first_time's max gives it 0)
    return std::isnan(bound) ? -std::numeric_limits<double>::infinity() : bound;
  };
  // The players of a team in the order of their bounds, so that the times to beat drop
  // early and the rest stop at the first bound that cannot beat them. The first by (time,
  // uniform number) is what taking them in uniform-number order with strict comparisons
  // gives, whatever the order.
  struct Candidate {
    double bound;
    int unum;
  };
  auto by_bound = [&](const std::array<PlayerInfo, kMaxPlayers>& team, int first_unum) {
    std::array<Candidate, kMaxPlayers> out{};
    int n = 0;
    for (int unum = first_unum; unum <= world.players_per_team; ++unum) {
      const PlayerInfo& p = team[unum - 1];
      if (!p.known) continue;
      const Candidate c{earliest(p), unum};
      int i = n++;
      for (; i > 0 && (out[i - 1].bound > c.bound || (out[i - 1].bound == c.bound && out[i - 1].unum > c.unum)); --i) {
        out[i] = out[i - 1];
      }
      out[i] = c;
    }
    return std::pair{out, n};
  };
  BallAnalysis a;
  // Every player of ours that may be within kFirstTie of the fastest, with its time.
  struct Arrival {
    double time;
    int unum;
    Eigen::Vector2d where;
  };
  std::array<Arrival, kMaxPlayers> arrivals{};
  int arrived = 0;
  double our_fastest = 1e9;
  const auto [ours, our_count] = by_bound(world.ours, 2);
  for (int i = 0; i < our_count; ++i) {
    const auto [bound, unum] = ours[i];
    if (bound > our_fastest + kFirstTie) break;
    Arrival& r = arrivals[arrived++];
    r.unum = unum;
    r.time = first_time(world.ours[unum - 1], &r.where);
    our_fastest = std::min(our_fastest, r.time);
  }
  // Of ours about as fast as the fastest, the lowest uniform number is first: teammates
  // then name the same player although their estimates of the times differ by a few
  // hundredths (at their kick-off several of ours wait on the centre circle).
  for (int i = 0; i < arrived; ++i) {
    const Arrival& r = arrivals[i];
    if (r.time <= our_fastest + kFirstTie && (a.our_first == 0 || r.unum < a.our_first)) {
      a.our_first = r.unum;
      a.our_time = r.time;
      a.meeting_point = r.where;
    }
  }
  const auto [theirs, their_count] = by_bound(world.theirs, 1);
  for (int i = 0; i < their_count; ++i) {
    const auto [bound, unum] = theirs[i];
    if (bound > a.their_time) break;
    const double t = first_time(world.theirs[unum - 1], nullptr);
    if (t < a.their_time || (t == a.their_time && unum < a.their_first)) {
      a.their_first = unum;
      a.their_time = t;
    }
  }
  if (our_fastest + kOursMargin < a.their_time) {
    a.possession = Possession::kOurs;
  } else if (a.their_time + kTheirsMargin < our_fastest) {
    a.possession = Possession::kTheirs;
  } else {
    a.possession = Possession::kLoose;
  }
  return a;
}

TacticalSituation classify(const WorldSituation& world, const BallAnalysis& ball) {
  if (world.restart == Restart::kOurs) return TacticalSituation::kOwnRestart;
  if (world.restart == Restart::kTheirs) return TacticalSituation::kTheirRestart;
  const double third = world.field.length / 6;
  const int zone = world.ball.x() < -third ? 0 : (world.ball.x() > third ? 2 : 1);
  const int row = ball.possession == Possession::kOurs ? 0 : (ball.possession == Possession::kLoose ? 1 : 2);
  return static_cast<TacticalSituation>(static_cast<int>(TacticalSituation::kOursDefence) + 3 * row + zone);
}

}  // namespace teamtune::evaluator
