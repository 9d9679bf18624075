#include "evaluator/situation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

namespace {

// The ball's predicted path, sampled for the race to the ball, and each player's time to it.
class BallPath {
 public:
  explicit BallPath(const WorldSituation& world)
      : rolling_(model::player_rolling(world.field.player_radius)),
        reach_(model::ball_reach(world.field.player_radius, world.field.ball_radius)) {
    const std::array<double, kSamples>& along = path_offsets();
    for (int k = 0; k < kSamples; ++k) path_[k] = world.ball + world.ball_velocity * along[k];
    from_ = path_.front();
    span_ = path_.back() - from_;
    span2_ = span_.squaredNorm();
    speed_ = rolling_.terminal_speed();
  }

  // The earliest time (s from now) at which the player can be at the ball: the first root
  // of need(t) - t, found between path samples and interpolated linearly so that it moves
  // continuously with the player's and the ball's positions. need is computed only where
  // reach_time_floor does not already show need > t (then t is no root); the
  // interpolation's previous sample is computed when a root needs it. `where`, unless
  // null, is set to the sample where the player meets the ball.
  double first_time(const PlayerInfo& p, Eigen::Vector2d* where) const {
    double late_beyond = 0;  // reach_distance at the previous sample
    for (int k = 0; k < kSamples; ++k) {
      const double t = k * kSampleStep;
      const double beyond = reach_distance(p.position, path_[k], reach_);
      if (reach_time_floor(beyond, rolling_) > t) {
        late_beyond = beyond;
        continue;
      }
      const double need = reach_time_beyond(beyond, rolling_);
      if (need <= t) {
        if (where != nullptr) *where = path_[k];
        if (k == 0) return 0.0;
        const double late = reach_time_beyond(late_beyond, rolling_) - (k - 1) * kSampleStep;  // need - t there
        return t - kSampleStep + kSampleStep * late / (late - (need - t));
      }
      late_beyond = beyond;
    }
    if (where != nullptr) *where = path_.back();
    return reach_time_beyond(late_beyond, rolling_);
  }

  // A lower bound of first_time without any exp: every path sample lies on the segment
  // from the first to the last (up to rounding), the root is at most one sample step
  // before a sample where need <= t, and need >= distance beyond reach / v. The slack
  // covers rounding many times over.
  double earliest(const PlayerInfo& p) const {
    const double u = span2_ > 0 ? std::clamp((p.position - from_).dot(span_) / span2_, 0.0, 1.0) : 0.0;
    const double distance = (p.position - (from_ + span_ * u)).norm();
    const double bound = (distance - reach_) / speed_ - kSampleStep - 1e-6;
    // a position that is not a number has no bound (first_time's max gives it 0)
    return std::isnan(bound) ? -std::numeric_limits<double>::infinity() : bound;
  }

 private:
  model::Rolling rolling_;
  double reach_;  // m between centres at which a player is at the ball
  std::array<Eigen::Vector2d, kSamples> path_;  // m, the ball at the sample times
  Eigen::Vector2d from_;  // the first sample
  Eigen::Vector2d span_;  // from the first sample to the last
  double span2_;
  double speed_;  // m/s, terminal
};

// The steps of analyse_ball below are defined inline, as the lambdas they replace were,
// so that GCC inlines them into it.

// The known players of a team in the order of their bounds (BallPath::earliest), ties by
// uniform number, so that the times to beat drop early and the rest stop at the first
// bound that cannot beat them. The first by (time, uniform number) is what taking them in
// uniform-number order with strict comparisons gives, whatever the order.
struct Ranking {
  struct Entry {
    double bound;  // s
    int unum;
  };
  std::array<Entry, kMaxPlayers> order{};
  int count = 0;
};

inline Ranking by_bound(const BallPath& path, const std::array<PlayerInfo, kMaxPlayers>& team, int first_unum,
                        int players_per_team) {
  Ranking out;
  for (int unum = first_unum; unum <= players_per_team; ++unum) {
    const PlayerInfo& p = team[unum - 1];
    if (!p.known) continue;
    const Ranking::Entry c{path.earliest(p), unum};
    int i = out.count++;
    for (; i > 0 && (out.order[i - 1].bound > c.bound ||
                     (out.order[i - 1].bound == c.bound && out.order[i - 1].unum > c.unum));
         --i) {
      out.order[i] = out.order[i - 1];
    }
    out.order[i] = c;
  }
  return out;
}

// Every field player of ours that may be within kFirstTie of the fastest, with its time.
struct OurArrivals {
  struct Arrival {
    double time;  // s
    int unum;
    Eigen::Vector2d where;  // m, where it meets the ball
  };
  std::array<Arrival, kMaxPlayers> arrivals{};
  int count = 0;
  double fastest = 1e9;  // s, the time of the fastest
};

inline OurArrivals our_arrivals(const BallPath& path, const WorldSituation& world) {
  OurArrivals out;
  const Ranking ours = by_bound(path, world.ours, 2, world.players_per_team);
  for (int i = 0; i < ours.count; ++i) {
    const auto [bound, unum] = ours.order[i];
    if (bound > out.fastest + kFirstTie) break;
    OurArrivals::Arrival& r = out.arrivals[out.count++];
    r.unum = unum;
    r.time = path.first_time(world.ours[unum - 1], &r.where);
    out.fastest = std::min(out.fastest, r.time);
  }
  return out;
}

// Of ours about as fast as the fastest, the lowest uniform number is first: teammates
// then name the same player although their estimates of the times differ by a few
// hundredths (at their kick-off several of ours wait on the centre circle). Sets our_first,
// our_time and meeting_point.
inline void find_our_first(const OurArrivals& ours, BallAnalysis& a) {
  for (int i = 0; i < ours.count; ++i) {
    const OurArrivals::Arrival& r = ours.arrivals[i];
    if (r.time <= ours.fastest + kFirstTie && (a.our_first == 0 || r.unum < a.our_first)) {
      a.our_first = r.unum;
      a.our_time = r.time;
      a.meeting_point = r.where;
    }
  }
}

// Their player first at the ball (the goalie included), by time, then uniform number.
// Sets their_first and their_time.
inline void find_their_first(const BallPath& path, const WorldSituation& world, BallAnalysis& a) {
  const Ranking theirs = by_bound(path, world.theirs, 1, world.players_per_team);
  for (int i = 0; i < theirs.count; ++i) {
    const auto [bound, unum] = theirs.order[i];
    if (bound > a.their_time) break;
    const double t = path.first_time(world.theirs[unum - 1], nullptr);
    if (t < a.their_time || (t == a.their_time && unum < a.their_first)) {
      a.their_first = unum;
      a.their_time = t;
    }
  }
}

// Ours or theirs only by the margins of situation.h, else loose.
inline Possession possession_of(double our_fastest, double their_time) {
  if (our_fastest + kOursMargin < their_time) return Possession::kOurs;
  if (their_time + kTheirsMargin < our_fastest) return Possession::kTheirs;
  return Possession::kLoose;
}

}  // namespace

BallAnalysis analyse_ball(const WorldSituation& world) {
  const BallPath path(world);
  const OurArrivals ours = our_arrivals(path, world);
  BallAnalysis a;
  find_our_first(ours, a);
  find_their_first(path, world, a);
  a.possession = possession_of(ours.fastest, a.their_time);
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
