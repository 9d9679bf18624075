// CMA-ES (pagmo) a generation per batch: the probe asks for the points the real pass
// evaluates, the same seed and values give the same points (in this process and in a
// fresh one), a replay from recorded values repeats a run, a bowl's top is found, and
// the batches, budget, stops and exceptions are those search.h promises.
#include <dirent.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/db/temp_dir.h"
#include "tuner/search.h"

namespace teamtune::tuner {
namespace {

using db::testing::TempDir;
using Points = std::vector<std::vector<double>>;

// The top of the bowl, inside the box [0, 1]^n.
const std::vector<double> kTop{0.3, 0.7, 0.55, 0.42, 0.61, 0.25};

double bowl(const std::vector<double>& x) {
  double loss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) loss += (x[i] - kTop[i]) * (x[i] - kTop[i]);
  return -loss;
}

std::vector<double> bowl_values(const Points& points) {
  std::vector<double> values;
  for (const std::vector<double>& x : points) values.push_back(bowl(x));
  return values;
}

SearchSpec bowl_spec(std::size_t n, std::optional<int> max_evals) {
  SearchSpec spec;
  spec.algorithm = kCmaesAlgorithm;
  spec.seed = 7;
  spec.lower.assign(n, 0.0);
  spec.upper.assign(n, 1.0);
  spec.start.assign(n, 0.1);
  spec.initial_step = 0.2;
  spec.stopping.max_evals = max_evals;
  return spec;
}

// A run's batches as f saw them.
struct Batch {
  int first_number = 0;
  Points points;
  std::vector<double> values;
};

std::vector<Batch> run_bowl(const SearchSpec& spec, SearchEnd* end = nullptr) {
  std::vector<Batch> batches;
  const SearchEnd e = run_population_search(spec, [&](int first_number, const Points& points) {
    batches.push_back({first_number, points, bowl_values(points)});
    return std::optional(batches.back().values);
  });
  if (end != nullptr) *end = e;
  return batches;
}

// Every point's bits, one line a batch: equal texts are equal points, bit for bit.
std::string points_text(const std::vector<Batch>& batches) {
  std::ostringstream text;
  for (const Batch& batch : batches) {
    text << batch.first_number << ':';
    for (const std::vector<double>& x : batch.points) {
      for (const double v : x) text << ' ' << std::hex << std::bit_cast<std::uint64_t>(v) << std::dec;
      text << ';';
    }
    text << '\n';
  }
  return text.str();
}

bool same_bits(const Points& a, const Points& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (std::size_t j = 0; j < a[i].size(); ++j) {
      if (std::bit_cast<std::uint64_t>(a[i][j]) != std::bit_cast<std::uint64_t>(b[i][j])) return false;
    }
  }
  return true;
}

int thread_count() {
  int count = 0;
  DIR* tasks = ::opendir("/proc/self/task");
  if (tasks == nullptr) return -1;
  while (const dirent* entry = ::readdir(tasks)) count += entry->d_name[0] != '.' ? 1 : 0;
  ::closedir(tasks);
  return count;
}

TEST(Cmaes, TheProbeAsksForThePointsTheRealPassEvaluates) {
  CmaesGenerations generations(bowl_spec(6, std::nullopt));
  EXPECT_EQ(generations.lambda(), 4 + 5);  // 4 + floor(3 ln 6)
  for (int g = 0; g <= 60; ++g) {
    const Points points = generations.ask();
    ASSERT_EQ(points.size(), g == 0 ? 1u : 9u);
    // asked again before the values: the same points, not another probe
    ASSERT_TRUE(same_bits(generations.ask(), points));
    generations.tell(bowl_values(points));
    // the points pagmo's real pass evaluated, recorded by the problem it evaluated them with
    ASSERT_TRUE(same_bits(generations.told_points(), points)) << "generation " << g;
  }
  EXPECT_THROW(generations.tell({1.0}), std::logic_error);  // no ask
  (void)generations.ask();
  EXPECT_THROW(generations.tell({1.0, 2.0}), std::logic_error);  // not one value a point
}

TEST(Cmaes, FindsTheTopOfABowlIn6DimensionsWithin1000Evaluations) {
  SearchEnd end;
  const std::vector<Batch> batches = run_bowl(bowl_spec(6, 1000), &end);
  EXPECT_EQ(end.evaluations, 1000);
  EXPECT_EQ(end.reason, "MAXEVAL_REACHED");
  double best = -HUGE_VAL;
  std::vector<double> best_x;
  for (const Batch& batch : batches) {
    for (std::size_t i = 0; i < batch.points.size(); ++i) {
      if (batch.values[i] > best) {
        best = batch.values[i];
        best_x = batch.points[i];
      }
    }
  }
  for (std::size_t i = 0; i < best_x.size(); ++i) EXPECT_NEAR(best_x[i], kTop[i], 1e-4) << i;
  EXPECT_GT(best, -1e-8);
}

TEST(Cmaes, BatchesAreTheStartThenOneGenerationEach) {
  SearchSpec spec = bowl_spec(3, 1 + 3 * 7);
  spec.population = 7;
  spec.start = {-1.0, 0.5, 2.0};  // clamped into the box
  const std::vector<Batch> batches = run_bowl(spec);
  ASSERT_EQ(batches.size(), 4u);
  EXPECT_EQ(batches[0].first_number, 1);
  EXPECT_EQ(batches[0].points, (Points{{0.0, 0.5, 1.0}}));
  for (std::size_t b = 1; b < batches.size(); ++b) {
    EXPECT_EQ(batches[b].first_number, 2 + static_cast<int>(b - 1) * 7);
    EXPECT_EQ(batches[b].points.size(), 7u);
  }
  // pagmo needs 5 points a generation: the default for 1 coordinate (4) is raised to it
  EXPECT_EQ(CmaesGenerations(bowl_spec(1, std::nullopt)).lambda(), 5);
  EXPECT_EQ(CmaesGenerations(bowl_spec(2, std::nullopt)).lambda(), 6);
}

TEST(Cmaes, TheRecombinationPointIsTheWeightedMeanOfTheBestHalf) {
  // 4 points: mu = 2, weights ln(2.5) - ln(1) = 0.9163 and ln(2.5) - ln(2) = 0.2231
  const Points points{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<double> values{-3, 5, 1, 0};  // best: point 1, then point 2
  const std::vector<double> mean = recombination_point(points, values);
  const double w1 = std::log(2.5) / (std::log(2.5) + std::log(1.25));
  EXPECT_NEAR(mean[0], w1, 1e-12);
  EXPECT_NEAR(mean[1], 1 - w1, 1e-12);
}

TEST(Cmaes, WithRecombinationPointsEachBatchAfterTheSecondStartsWithThePreviousGenerationsMean) {
  SearchSpec spec = bowl_spec(3, 1 + 7 + 3 * 8);
  spec.population = 7;
  spec.recombination_points = true;
  const std::vector<Batch> batches = run_bowl(spec);
  ASSERT_EQ(batches.size(), 5u);
  EXPECT_EQ(batches[0].points.size(), 1u);  // the start
  EXPECT_EQ(batches[1].first_number, 2);
  EXPECT_EQ(batches[1].points.size(), 7u);  // generation 1
  for (std::size_t b = 2; b < batches.size(); ++b) {
    EXPECT_EQ(batches[b].first_number, 9 + static_cast<int>(b - 2) * 8);
    ASSERT_EQ(batches[b].points.size(), 8u);
    const Batch& previous = batches[b - 1];
    const std::size_t own = b == 2 ? 0 : 1;  // the previous batch's generation, without its mean
    const Points generation(previous.points.begin() + static_cast<std::ptrdiff_t>(own), previous.points.end());
    const std::vector<double> values(previous.values.begin() + static_cast<std::ptrdiff_t>(own), previous.values.end());
    EXPECT_EQ(batches[b].points.front(), recombination_point(generation, values));
  }
  // CMA-ES is told only its own points: the generations are those of a run without means
  SearchSpec plain = spec;
  plain.recombination_points = false;
  plain.stopping.max_evals = 1 + 4 * 7;
  const std::vector<Batch> without = run_bowl(plain);
  for (std::size_t b = 2; b < batches.size(); ++b) {
    EXPECT_EQ(Points(batches[b].points.begin() + 1, batches[b].points.end()), without[b].points);
  }
}

TEST(Cmaes, TheSameSeedAndValuesGiveTheSamePoints) {
  const std::string first = points_text(run_bowl(bowl_spec(4, 200)));
  EXPECT_EQ(points_text(run_bowl(bowl_spec(4, 200))), first);
  SearchSpec other = bowl_spec(4, 200);
  other.seed = 8;
  const std::vector<Batch> others = run_bowl(other);
  EXPECT_NE(points_text(others), first);
  // the start is not drawn: only the generations differ
  EXPECT_EQ(others[0].points, run_bowl(bowl_spec(4, 200))[0].points);
  // seeds above 2^32 reach pagmo's 32 bits too
  other.seed = 7 + (std::uint64_t{1} << 40);
  EXPECT_NE(points_text(run_bowl(other)), first);
  EXPECT_EQ(cmaes_seed(7), 7u);
  EXPECT_EQ(cmaes_seed(7 + (std::uint64_t{1} << 40)), 7u ^ 256u);
}

TEST(Cmaes, AReplayFromRecordedValuesAsksForTheSamePoints) {
  const std::vector<Batch> recorded = run_bowl(bowl_spec(5, 300));
  std::size_t next = 0;
  const SearchEnd end = run_population_search(bowl_spec(5, 300), [&](int first_number, const Points& points) {
    // as the tuner's resume: the stored trial of the same number, its point bit-identical
    EXPECT_LT(next, recorded.size());
    if (next >= recorded.size()) return std::optional<std::vector<double>>();
    const Batch& stored = recorded[next++];
    EXPECT_EQ(first_number, stored.first_number);
    EXPECT_TRUE(same_bits(points, stored.points)) << "batch from " << first_number;
    return std::optional(stored.values);
  });
  EXPECT_EQ(next, recorded.size());
  EXPECT_EQ(end.evaluations, 300);
}

// Run in a fresh process (another address layout, another pagmo random device) by the
// test itself, which compares the points it wrote with its own.
TEST(Cmaes, AFreshProcessAsksForTheSamePoints) {
  const std::string points = points_text(run_bowl(bowl_spec(4, 120)));
  if (const char* out = std::getenv("TEAMTUNE_CMAES_POINTS")) {
    std::ofstream(out) << points;
    return;
  }
  const TempDir dir;
  const std::filesystem::path file = dir / "points.txt";
  const std::string command = "TEAMTUNE_CMAES_POINTS='" + file.string() + "' '" +
                              std::filesystem::read_symlink("/proc/self/exe").string() +
                              "' --gtest_filter=Cmaes.AFreshProcessAsksForTheSamePoints >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  EXPECT_EQ(db::testing::file_bytes(file), points);
}

TEST(Cmaes, MaxEvalsIsExactAndCutsTheLastGenerationToItsFirstPoints) {
  SearchSpec spec = bowl_spec(3, 20);
  spec.population = 6;
  SearchEnd end;
  const std::vector<Batch> cut = run_bowl(spec, &end);
  EXPECT_EQ(end.evaluations, 20);
  EXPECT_EQ(end.reason, "MAXEVAL_REACHED");
  EXPECT_FALSE(end.stopped);
  std::vector<std::size_t> sizes;
  for (const Batch& batch : cut) sizes.push_back(batch.points.size());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 6, 6, 6, 1}));
  // a longer run asks for the same points first
  spec.stopping.max_evals = 40;
  const std::vector<Batch> longer = run_bowl(spec);
  for (std::size_t b = 0; b + 1 < cut.size(); ++b) EXPECT_TRUE(same_bits(cut[b].points, longer[b].points)) << b;
  EXPECT_TRUE(same_bits(cut.back().points, Points{longer[cut.size() - 1].points.front()}));
  // one evaluation: the start alone
  spec.stopping.max_evals = 1;
  EXPECT_EQ(run_bowl(spec, &end).size(), 1u);
  EXPECT_EQ(end.evaluations, 1);
}

TEST(Cmaes, TheFunctionEndsTheSearchBeforeABatch) {
  SearchSpec spec = bowl_spec(3, std::nullopt);  // no budget: f alone ends it
  spec.population = 6;
  std::vector<int> firsts;
  const SearchEnd end = run_population_search(spec, [&](int first_number, const Points& points) {
    firsts.push_back(first_number);
    if (first_number > 1 + 6 * 3) return std::optional<std::vector<double>>();
    return std::optional(bowl_values(points));
  });
  EXPECT_EQ(firsts, (std::vector<int>{1, 2, 8, 14, 20}));
  EXPECT_EQ(end.evaluations, 19);
  EXPECT_TRUE(end.stopped);
  EXPECT_EQ(end.reason, "FORCED_STOP");
  // before the start
  const SearchEnd at_once = run_population_search(spec, [](int, const Points&) { return std::optional<std::vector<double>>(); });
  EXPECT_EQ(at_once.evaluations, 0);
  EXPECT_TRUE(at_once.stopped);
}

TEST(Cmaes, StopsAfterTheBatchThatReachesStopval) {
  SearchSpec spec = bowl_spec(3, 2000);
  spec.stopping.stopval = -1e-3;
  SearchEnd end;
  const std::vector<Batch> batches = run_bowl(spec, &end);
  EXPECT_EQ(end.reason, "STOPVAL_REACHED");
  EXPECT_LT(end.evaluations, 2000);
  int reached = 0;
  for (std::size_t b = 0; b < batches.size(); ++b) {
    for (const double v : batches[b].values) reached += v >= -1e-3 ? 1 : 0;
    if (b + 1 < batches.size()) {
      EXPECT_EQ(reached, 0) << b;
    }
  }
  EXPECT_GT(reached, 0);
}

struct Marked : std::runtime_error {
  explicit Marked(int n) : std::runtime_error("marked"), number(n) {}
  int number;
};

TEST(Cmaes, ExceptionsOfTheFunctionPassUnchanged) {
  for (const int at : {1, 2, 2 + 9}) {
    int calls = 0;
    try {
      run_population_search(bowl_spec(6, 100), [&](int first_number, const Points& points) {
        ++calls;
        if (first_number == at) throw Marked(first_number);
        return std::optional(bowl_values(points));
      });
      FAIL() << "no exception";
    } catch (const Marked& e) {
      EXPECT_EQ(e.number, at);
    }
    EXPECT_EQ(calls, at == 1 ? 1 : at == 2 ? 2 : 3);
  }
}

TEST(Cmaes, PointsAreClippedIntoTheBox) {
  SearchSpec spec = bowl_spec(3, 400);
  spec.lower = {0.0, 0.2, -1.0};
  spec.upper = {0.5, 0.3, 4.0};
  spec.start = {0.45, 0.29, 3.9};
  spec.initial_step = 1.0;
  bool on_a_bound = false;
  for (const Batch& batch : run_bowl(spec)) {
    for (const std::vector<double>& x : batch.points) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_GE(x[i], spec.lower[i]);
        EXPECT_LE(x[i], spec.upper[i]);
        on_a_bound = on_a_bound || x[i] == spec.lower[i] || x[i] == spec.upper[i];
      }
    }
  }
  EXPECT_TRUE(on_a_bound);
}

TEST(Cmaes, TheInitialStepIsInTheUnitsOfX) {
  // a box of width 10 and a step of 0.1: the first generation's spread is 0.1, not 1
  SearchSpec spec = bowl_spec(5, 1 + 60);
  spec.lower.assign(5, -5.0);
  spec.upper.assign(5, 5.0);
  spec.start.assign(5, 0.5);
  spec.population = 60;
  spec.initial_step = 0.1;
  const std::vector<Batch> batches = run_bowl(spec);
  ASSERT_EQ(batches.size(), 2u);
  double sum = 0;
  double squares = 0;
  int count = 0;
  for (const std::vector<double>& x : batches[1].points) {
    for (const double v : x) {
      sum += v - 0.5;
      squares += (v - 0.5) * (v - 0.5);
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 0.0, 0.02);  // around the start
  EXPECT_NEAR(std::sqrt(squares / count), 0.1, 0.01);
}

TEST(Cmaes, RunsOnTheCallingThreadAndStartsNoThreads) {
  const int before = thread_count();
  ASSERT_GT(before, 0);
  const std::thread::id caller = std::this_thread::get_id();
  bool elsewhere = false;
  run_population_search(bowl_spec(6, 300), [&](int, const Points& points) {
    elsewhere = elsewhere || std::this_thread::get_id() != caller;
    EXPECT_EQ(thread_count(), before);
    return std::optional(bowl_values(points));
  });
  EXPECT_FALSE(elsewhere);
  EXPECT_EQ(thread_count(), before);
}

TEST(Cmaes, RefusesWhatPagmoCannotRun) {
  SearchSpec spec = bowl_spec(3, 10);
  spec.population = 4;
  EXPECT_THROW(CmaesGenerations{spec}, std::invalid_argument);
  spec = bowl_spec(3, 10);
  spec.upper[1] = 0.0;  // lower == upper
  EXPECT_THROW(CmaesGenerations{spec}, std::invalid_argument);
  spec = bowl_spec(3, 10);
  spec.upper[2] = HUGE_VAL;
  EXPECT_THROW(CmaesGenerations{spec}, std::invalid_argument);
  spec = bowl_spec(3, 10);
  spec.stopping.xtol_abs = 1e-5;
  const auto never = [](int, const Points&) -> std::optional<std::vector<double>> {
    ADD_FAILURE() << "evaluated";
    return std::nullopt;
  };
  EXPECT_THROW(run_population_search(spec, never), std::invalid_argument);
  spec = bowl_spec(3, 10);
  spec.algorithm = "LN_COBYLA";
  EXPECT_THROW(run_population_search(spec, never), std::invalid_argument);
  spec.algorithm = kCmaesAlgorithm;
  EXPECT_THROW(run_search(spec, [](int, std::span<const double>) { return std::optional(0.0); }), std::invalid_argument);
  // the wrong number of values is the caller's mistake
  EXPECT_THROW(run_population_search(spec, [](int, const Points&) { return std::optional(std::vector<double>{}); }),
               std::logic_error);
}

}  // namespace
}  // namespace teamtune::tuner
