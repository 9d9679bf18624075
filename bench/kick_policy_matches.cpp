// A kick policy file played in matches (docs/LEARNING.md, "The learned kick in matches"):
// the default team whose kick_to approaches by POLICY against the default team, on the
// held-out seeds a validation of a one-opponent run plays (1000001, 1000002, ...), each
// seed on both sides, full matches of the default match config. For the policies that are
// not compiled in (mrb-learned plays one; `teamtune validate --weights mrb-learned` plays
// it in a run).
//
//   kick_policy_matches POLICY [--seeds N] [--first-seed S]
//
// Prints one line per seed (the policy team's goal difference on the left and on the
// right) and the mean goal difference with its 95 % interval; progress on stderr.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/kick_policy.h"
#include "agent/team.h"
#include "simcore/match.h"

namespace {

using namespace teamtune;

struct Options {
  std::string policy;
  int seeds = 100;
  std::uint64_t first_seed = 1000001;
};

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + ": needs a value");
      return argv[++i];
    };
    if (arg == "--seeds") {
      options.seeds = std::stoi(value());
      if (options.seeds < 2) throw std::invalid_argument("--seeds: must be >= 2");
    } else if (arg == "--first-seed") {
      options.first_seed = std::stoull(value());
    } else if (options.policy.empty() && arg.rfind("--", 0) != 0) {
      options.policy = arg;
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "' (kick_policy_matches POLICY [--seeds N] [--first-seed S])");
    }
  }
  if (options.policy.empty()) throw std::invalid_argument("kick_policy_matches POLICY [--seeds N] [--first-seed S]");
  return options;
}

int run(const Options& options) {
  agent::TeamSpec learned = agent::parse_team_spec("mrb");
  learned.name = "policy";
  learned.kick_policy = std::make_shared<const agent::KickPolicy>(agent::read_kick_policy_file(options.policy));
  const agent::TeamSpec hand_coded = agent::parse_team_spec("mrb");
  const simcore::MatchConfig config;
  std::vector<int> differences;
  for (int s = 0; s < options.seeds; ++s) {
    const std::uint64_t seed = options.first_seed + static_cast<std::uint64_t>(s);
    const simcore::MatchResult left = simcore::Match(config, seed, learned, hand_coded).run();
    const simcore::MatchResult right = simcore::Match(config, seed, hand_coded, learned).run();
    differences.push_back(left.goal_difference(simcore::Side::kLeft));
    differences.push_back(right.goal_difference(simcore::Side::kRight));
    std::printf("seed %llu: %+d left, %+d right\n", static_cast<unsigned long long>(seed), differences[differences.size() - 2],
                differences.back());
    if ((s + 1) % 10 == 0) std::cerr << "kick_policy_matches: " << s + 1 << "/" << options.seeds << " seeds\n";
  }
  const double n = static_cast<double>(differences.size());
  double mean = 0;
  for (const int d : differences) mean += d / n;
  double variance = 0;
  for (const int d : differences) variance += (d - mean) * (d - mean) / (n - 1);
  const double half = 1.96 * std::sqrt(variance / n);
  std::printf("%s against mrb: %+.3f goals per match, 95 %% interval [%+.3f, %+.3f], over %zu matches\n",
              options.policy.c_str(), mean, mean - half, mean + half, differences.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "kick_policy_matches: " << e.what() << '\n';
    return 2;
  }
}
