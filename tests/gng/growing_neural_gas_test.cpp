// Fritzke's Growing Neural Gas rules (learning/growing_neural_gas.h), one by one on
// hand-made networks, then on a small 2-D distribution.
#include "gng/growing_neural_gas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "base/random.h"

namespace teamtune::gng {
namespace {

using Edge = GrowingNeuralGas::Edge;

GrowingNeuralGasConfig plain_config() {
  GrowingNeuralGasConfig config;
  config.dimension = 2;
  config.outputs = 1;
  config.winner_rate = 0.2;
  config.neighbour_rate = 0.01;
  config.insertion_interval = 1000;
  config.max_edge_age = 50;
  config.insertion_error_factor = 0.5;
  config.error_decay = 0.9;
  config.max_nodes = 100;
  return config;
}

// nodes at the given 2-D points, outputs 0, 1, 2, ...
GrowingNeuralGas network_of(const GrowingNeuralGasConfig& config, const std::vector<std::pair<double, double>>& points,
                            std::vector<Edge> edges, std::vector<double> errors = {}, std::int64_t signals = 0) {
  std::vector<double> positions;
  std::vector<double> outputs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    positions.push_back(points[i].first);
    positions.push_back(points[i].second);
    outputs.push_back(static_cast<double>(i));
  }
  if (errors.empty()) errors.assign(points.size(), 0.0);
  return GrowingNeuralGas(config, positions, errors, outputs, std::move(edges), signals);
}

int age_of(const GrowingNeuralGas& gng, int a, int b) {
  for (const Edge& edge : gng.edges()) {
    if ((edge.a == a && edge.b == b) || (edge.a == b && edge.b == a)) return edge.age;
  }
  return -1;
}

TEST(GrowingNeuralGasTest, WinnerMovesByWinnerRateAndItsNeighboursByNeighbourRate) {
  const GrowingNeuralGasConfig config = plain_config();
  // A-B connected, C not connected to A
  GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}, {0, 3}}, {{0, 1, 0}, {1, 2, 0}});
  const std::vector<double> signal{0.1, 0.2};
  const int winner = gng.adapt(signal);
  EXPECT_EQ(winner, 0);
  EXPECT_DOUBLE_EQ(gng.position(0)[0], 0.2 * 0.1);
  EXPECT_DOUBLE_EQ(gng.position(0)[1], 0.2 * 0.2);
  EXPECT_DOUBLE_EQ(gng.position(1)[0], 1 + 0.01 * (0.1 - 1));
  EXPECT_DOUBLE_EQ(gng.position(1)[1], 0.01 * 0.2);
  EXPECT_DOUBLE_EQ(gng.position(2)[0], 0.0);  // not a neighbour of the winner
  EXPECT_DOUBLE_EQ(gng.position(2)[1], 3.0);
}

TEST(GrowingNeuralGasTest, WinnerAccumulatesItsSquaredDistanceThenEveryErrorDecays) {
  const GrowingNeuralGasConfig config = plain_config();
  GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}}, {{0, 1, 0}}, {0.5, 2.0});
  gng.adapt(std::vector<double>{0.3, 0.4});
  EXPECT_DOUBLE_EQ(gng.error(0), (0.5 + 0.25) * 0.9);  // |w - x|^2 = 0.09 + 0.16
  EXPECT_DOUBLE_EQ(gng.error(1), 2.0 * 0.9);
}

TEST(GrowingNeuralGasTest, WinnersEdgesAgeAndTheEdgeToTheSecondNearestIsRefreshedOrCreated) {
  const GrowingNeuralGasConfig config = plain_config();
  // A(0,0) B(1,0) C(0,1) D(5,5): A-B age 3, A-C age 7, B-C age 2, C-D age 4
  GrowingNeuralGas gng =
      network_of(config, {{0, 0}, {1, 0}, {0, 1}, {5, 5}}, {{0, 1, 3}, {0, 2, 7}, {1, 2, 2}, {2, 3, 4}});
  gng.adapt(std::vector<double>{0.1, -0.05});  // nearest A, second nearest B
  EXPECT_EQ(age_of(gng, 0, 1), 0);             // s1-s2 refreshed
  EXPECT_EQ(age_of(gng, 0, 2), 8);             // the winner's other edge aged
  EXPECT_EQ(age_of(gng, 1, 2), 2);             // not the winner's
  EXPECT_EQ(age_of(gng, 2, 3), 4);

  // two nearest nodes without an edge between them: the edge is created with age 0
  GrowingNeuralGas other = network_of(config, {{0, 0}, {1, 0}, {3, 0}}, {{0, 1, 0}, {0, 2, 0}});
  EXPECT_FALSE(other.connected(1, 2));
  other.adapt(std::vector<double>{2.1, 0});  // nearest (3,0), second (1,0)
  EXPECT_TRUE(other.connected(1, 2));
  EXPECT_EQ(age_of(other, 1, 2), 0);
  EXPECT_EQ(age_of(other, 0, 2), 1);
}

TEST(GrowingNeuralGasTest, EdgesOlderThanMaxAgeAreRemovedAndThenNodesLeftWithoutEdges) {
  GrowingNeuralGasConfig config = plain_config();
  config.max_edge_age = 5;
  // A(0,0) B(1,0) C(0,4) D(9,9): A-B, A-C (age 5, about to exceed), B-D (age 5, not the winner's)
  GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}, {0, 4}, {9, 9}}, {{0, 1, 1}, {0, 2, 5}, {1, 3, 5}});
  ASSERT_EQ(gng.size(), 4);
  const int winner = gng.adapt(std::vector<double>{0.2, 0.0});
  EXPECT_EQ(winner, 0);
  // A-C reached age 6 > 5: removed, and C with it; B-D did not age
  ASSERT_EQ(gng.size(), 3);
  EXPECT_DOUBLE_EQ(gng.outputs(2)[0], 3.0);  // D moved down to index 2, keeping its outputs
  EXPECT_TRUE(gng.connected(0, 1));
  EXPECT_TRUE(gng.connected(1, 2));
  EXPECT_EQ(age_of(gng, 1, 2), 5);
  EXPECT_EQ(gng.edges().size(), 2U);
}

TEST(GrowingNeuralGasTest, InsertsBetweenTheLargestErrorNodeAndItsLargestErrorNeighbourEveryLambdaSignals) {
  GrowingNeuralGasConfig config = plain_config();
  config.insertion_interval = 4;
  config.winner_rate = 0;  // keep positions exact for the check
  config.neighbour_rate = 0;
  // a chain A - B - C - D with errors 1, 5, 3, 4: q = B, its neighbours A (1) and C (3): f = C
  GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}, {2, 0}, {3, 0}}, {{0, 1, 0}, {1, 2, 0}, {2, 3, 0}},
                                    {1, 5, 3, 4}, 3);
  // the 4th signal, exactly on D: no error added, D-C refreshed
  gng.adapt(std::vector<double>{3, 0});
  ASSERT_EQ(gng.size(), 5);
  EXPECT_DOUBLE_EQ(gng.position(4)[0], 1.5);
  EXPECT_DOUBLE_EQ(gng.position(4)[1], 0.0);
  EXPECT_DOUBLE_EQ(gng.outputs(4)[0], 0.5 * (1 + 2));  // mean of q's and f's outputs
  EXPECT_FALSE(gng.connected(1, 2));
  EXPECT_TRUE(gng.connected(1, 4));
  EXPECT_TRUE(gng.connected(2, 4));
  // errors: q and f halved, r = new error(q); then all x d
  EXPECT_DOUBLE_EQ(gng.error(1), 5 * 0.5 * 0.9);
  EXPECT_DOUBLE_EQ(gng.error(2), 3 * 0.5 * 0.9);
  EXPECT_DOUBLE_EQ(gng.error(4), 5 * 0.5 * 0.9);
  EXPECT_DOUBLE_EQ(gng.error(0), 1 * 0.9);
  // no insertion on the next three signals, one on the 8th
  for (int i = 0; i < 3; ++i) gng.adapt(std::vector<double>{3, 0});
  EXPECT_EQ(gng.size(), 5);
  gng.adapt(std::vector<double>{3, 0});
  EXPECT_EQ(gng.size(), 6);
}

TEST(GrowingNeuralGasTest, LearnsTheTopologyOfTwoSquaresWithinTheNodeBound) {
  GrowingNeuralGasConfig config;  // Fritzke's published parameters, bounded
  config.dimension = 2;
  config.winner_rate = 0.2;
  config.neighbour_rate = 0.006;
  config.insertion_interval = 100;
  config.max_edge_age = 50;
  config.insertion_error_factor = 0.5;
  config.error_decay = 0.995;
  config.max_nodes = 40;
  base::Random random(20050713);
  const std::vector<double> first{random.uniform(), random.uniform()};
  const std::vector<double> second{random.uniform(), random.uniform()};
  GrowingNeuralGas gng(config, first, second, std::vector<double>{});
  int largest = 0;
  // uniform on two unit squares 2 m apart: [0,1]x[0,1] and [3,4]x[0,1]
  for (int i = 0; i < 40000; ++i) {
    const double x = random.uniform() + (random.bernoulli(0.5) ? 3.0 : 0.0);
    gng.adapt(std::vector<double>{x, random.uniform()});
    largest = std::max(largest, gng.size());
  }
  EXPECT_EQ(largest, config.max_nodes);
  EXPECT_EQ(gng.size(), config.max_nodes);
  int left = 0;
  for (int i = 0; i < gng.size(); ++i) {
    const double x = gng.position(i)[0];
    const double y = gng.position(i)[1];
    const bool inside = y > -0.05 && y < 1.05 && ((x > -0.05 && x < 1.05) || (x > 2.95 && x < 4.05));
    EXPECT_TRUE(inside) << "node " << i << " at (" << x << ", " << y << ")";
    left += x < 2 ? 1 : 0;
    EXPECT_FALSE(gng.neighbours(i).empty()) << "node " << i << " is isolated";
  }
  // about half the nodes per square, and no edge across the gap
  EXPECT_GT(left, 12);
  EXPECT_LT(left, 28);
  for (const Edge& edge : gng.edges()) {
    EXPECT_EQ(gng.position(edge.a)[0] < 2, gng.position(edge.b)[0] < 2) << edge.a << "-" << edge.b;
    EXPECT_LE(edge.age, config.max_edge_age);
  }
}

TEST(GrowingNeuralGasTest, ActivationsAreANormalisedRadialBasisOfEdgeLengthWidth) {
  GrowingNeuralGasConfig config = plain_config();
  config.width_factor = 0.5;
  // A(0,0) B(1,0) C(3,0): edges A-B (length 1), B-C (length 2)
  const GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}, {3, 0}}, {{0, 1, 0}, {1, 2, 0}});
  EXPECT_DOUBLE_EQ(gng.width(0), 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(gng.width(1), 0.5 * 1.5);
  EXPECT_DOUBLE_EQ(gng.width(2), 0.5 * 2.0);
  std::vector<double> phi;
  const std::vector<double> x{1.0, 0.5};
  gng.activations(x, phi);
  ASSERT_EQ(phi.size(), 3U);
  double sum = 0;
  for (double p : phi) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  const auto gaussian = [](double d2, double s) { return std::exp(-d2 / (2 * s * s)); };
  const double g0 = gaussian(1.25, 0.5);
  const double g1 = gaussian(0.25, 0.75);
  const double g2 = gaussian(4.25, 1.0);
  EXPECT_NEAR(phi[0], g0 / (g0 + g1 + g2), 1e-12);
  EXPECT_NEAR(phi[1], g1 / (g0 + g1 + g2), 1e-12);
  // far away every Gaussian underflows; the activations still sum to 1, the widest wins
  gng.activations(std::vector<double>{-1000, 0}, phi);
  EXPECT_NEAR(phi[2], 1.0, 1e-12);
  EXPECT_NEAR(phi[0] + phi[1] + phi[2], 1.0, 1e-12);
}

TEST(GrowingNeuralGasTest, SameSignalsGiveTheSameNetwork) {
  GrowingNeuralGasConfig config = plain_config();
  config.insertion_interval = 50;
  config.max_nodes = 20;
  auto grow = [&config] {
    base::Random random(3);
    GrowingNeuralGas gng(config, std::vector<double>{0, 0}, std::vector<double>{1, 1}, std::vector<double>{0});
    for (int i = 0; i < 5000; ++i) gng.adapt(std::vector<double>{random.uniform(), random.normal()});
    return gng;
  };
  const GrowingNeuralGas a = grow();
  const GrowingNeuralGas b = grow();
  EXPECT_EQ(a.positions(), b.positions());
  EXPECT_EQ(a.errors(), b.errors());
  ASSERT_EQ(a.edges().size(), b.edges().size());
  for (std::size_t e = 0; e < a.edges().size(); ++e) {
    EXPECT_EQ(a.edges()[e].a, b.edges()[e].a);
    EXPECT_EQ(a.edges()[e].b, b.edges()[e].b);
    EXPECT_EQ(a.edges()[e].age, b.edges()[e].age);
  }
}

TEST(GrowingNeuralGasTest, RejectsInconsistentRestoredNetworks) {
  const GrowingNeuralGasConfig config = plain_config();
  EXPECT_THROW(network_of(config, {{0, 0}, {1, 0}}, {{0, 2, 0}}), std::invalid_argument);
  EXPECT_THROW(network_of(config, {{0, 0}, {1, 0}}, {{1, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(network_of(config, {{0, 0}}, {}), std::invalid_argument);
  EXPECT_THROW(GrowingNeuralGas(config, std::vector<double>{0, 0, 1}, std::vector<double>{0, 0},
                                std::vector<double>{0, 0}, {}, 0),
               std::invalid_argument);
}

// A NaN signal found no nearest node (-1), which adapt used as an index: heap corruption
// in `learn approach --noise 1e200`. A non-finite signal is refused, and so is one so far
// away that every squared distance overflows; the network is left as it was.
TEST(GrowingNeuralGasTest, RefusesANonFiniteSignalOrOneBeyondEveryDistance) {
  const GrowingNeuralGasConfig config = plain_config();
  GrowingNeuralGas gng = network_of(config, {{0, 0}, {1, 0}, {0, 3}}, {{0, 1, 0}});
  for (const std::vector<double>& signal : std::vector<std::vector<double>>{
           {std::nan(""), 0}, {0, std::numeric_limits<double>::infinity()}, {1e200, 0}, {-1e300, 1e300}}) {
    EXPECT_THROW(gng.adapt(signal), std::invalid_argument) << signal[0] << ", " << signal[1];
  }
  EXPECT_EQ(gng.size(), 3);
  EXPECT_EQ(gng.signals(), 0);
  EXPECT_DOUBLE_EQ(gng.position(0)[0], 0.0);
  EXPECT_EQ(age_of(gng, 0, 1), 0);
  try {
    gng.adapt(std::vector<double>{0, std::nan("")});
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "growing neural gas: signal coordinate 2 = nan: must be a finite number");
  }
  std::vector<double> phi;
  EXPECT_THROW(gng.activations(std::vector<double>{std::nan(""), 0}, phi), std::invalid_argument);
  EXPECT_EQ(gng.adapt(std::vector<double>{0.1, 0}), 0);  // and it still learns
}

}  // namespace
}  // namespace teamtune::gng
