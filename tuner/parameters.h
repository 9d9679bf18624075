// The search space: the weights of the selected situations x goal functions as a point
// x in a box, without the per-situation scale redundancy (docs/TUNING.md,
// "Parameterisation").
//
// Equation (1) chooses argmax_a p(a) * sum_i w_{i,s} g_i(s^R): multiplying every weight
// of one situation s by c > 0 multiplies every utility in s by c and changes no choice.
// The tuner uses this twice (docs/TUNING.md, "Parameterisation"):
// - Every selected situation's whole row (tuned and fixed weights alike) is first scaled
//   by a power of two so that its largest weight lies in (upper/2, upper]. That is exact
//   in floating point, so the scaled start plays bit for bit the same matches as the
//   given one, and it lies inside the bounds even when a default weight is above upper.
//   The coordinates are in the scaled units; the weights of a point are scaled back (also
//   exact), so a trial's weights keep the start's fixed weights as they are.
// - When all weights of s that the tuner may not change are 0 (in particular when all of
//   s's goals are selected), s's row has one dimension that only sets its scale. The
//   tuner removes it: the largest selected weight (the situation's *anchor*; ties to the
//   goal first in the catalogue) is held fixed at its scaled value, and the other
//   selected weights of s are coordinates of x with bounds [lower, upper]; they can reach
//   upper / anchor (between 1 and 2) times the anchor.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "evaluator/weights.h"

namespace teamtune::tuner {

// One coordinate of x: the weight w_{goal, situation}.
struct Coordinate {
  evaluator::TacticalSituation situation{};
  evaluator::GoalId goal{};
};

// A situation whose row was scaled by 2^exponent (exponent != 0).
struct RowScale {
  evaluator::TacticalSituation situation{};
  int exponent = 0;
};

// The fixed weight of a scale-free situation.
struct Anchor {
  evaluator::TacticalSituation situation{};
  evaluator::GoalId goal{};
  double value = 0;   // its weight after scaling (not a coordinate)
  int exponent = 0;   // the row was multiplied by 2^exponent
};

// Names on the command line; an unknown name throws std::invalid_argument naming `what`,
// the name and the valid names. An empty list means all, in catalogue order; the result
// is in catalogue order without repeats.
std::vector<evaluator::TacticalSituation> parse_situations(const std::vector<std::string>& names, const std::string& what);
std::vector<evaluator::GoalId> parse_goals(const std::vector<std::string>& names, const std::string& what);

class ParameterSpace {
 public:
  // @throws std::invalid_argument when lower < 0 (weights are >= 0), lower >= upper, a
  // bound is not finite, or nothing is left to tune.
  ParameterSpace(const evaluator::Weights& start, std::vector<evaluator::TacticalSituation> situations,
                 std::vector<evaluator::GoalId> goals, double lower, double upper);

  int dimension() const { return static_cast<int>(coordinates_.size()); }
  const std::vector<Coordinate>& coordinates() const { return coordinates_; }
  const std::vector<Anchor>& anchors() const { return anchors_; }
  const std::vector<RowScale>& scaled_rows() const { return scaled_; }
  double lower() const { return lower_; }
  double upper() const { return upper_; }
  // The start weights with the selected rows scaled: the units of the coordinates. It
  // plays the same matches as the start.
  const evaluator::Weights& base() const { return base_; }
  // The start point, each coordinate clamped into [lower, upper].
  const std::vector<double>& start_point() const { return start_; }
  // The coordinates whose start weight lay outside the bounds and was clamped.
  const std::vector<Coordinate>& clamped() const { return clamped_; }

  // The weights of point x (dimension() values): base() with the coordinates set from x,
  // -0.0 written as 0.0 (the database cannot tell them apart), each scaled row scaled
  // back by its power of two. weights(start_point()) is the start itself unless a start
  // weight was clamped.
  evaluator::Weights weights(std::span<const double> x) const;
  // The point whose weights these are (the inverse of weights(), exact for its results).
  std::vector<double> point(const evaluator::Weights& weights) const;

 private:
  evaluator::Weights base_;
  double lower_ = 0;
  double upper_ = 1;
  std::vector<Coordinate> coordinates_;
  std::vector<Anchor> anchors_;
  std::vector<RowScale> scaled_;
  std::vector<double> start_;
  std::vector<Coordinate> clamped_;
};

}  // namespace teamtune::tuner
