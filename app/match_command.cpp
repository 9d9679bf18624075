// teamtune match: one match between two teams, a one-line result or JSON.
#include <iostream>
#include <nlohmann/json.hpp>

#include "agent/team.h"
#include "app/command.h"
#include "app/options.h"
#include "base/files.h"
#include "measure/play_match.h"
#include "reports/support.h"
#if TEAMTUNE_REPORTS
#include "reports/replay.h"
#endif

namespace teamtune::app {
namespace {

struct MatchOptions {
  std::uint64_t seed = 1;
  std::string left = "chaser";
  std::string right = "chaser";
  MatchConfigOptions config;
  std::string record_path;
  std::string replay_path;
  bool json = false;
};

agent::TeamSpec parse_team_option(const std::string& flag, const std::string& value) {
  try {
    return agent::parse_team_spec(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(flag + ": " + e.what());
  }
}

int run_match(const MatchOptions& options) {
  // refused before the match is played: the record is simcore's and would be written, the
  // viewer is reports/'s and cannot
  if (!TEAMTUNE_REPORTS && !options.replay_path.empty()) throw reports::no_report_support("match --replay");
  const simcore::MatchConfig config = options.config.load();
  const agent::TeamSpec left = parse_team_option("--left", options.left);
  const agent::TeamSpec right = parse_team_option("--right", options.right);
  // a team is a file only as a weights file (agent::parse_team_spec)
  const auto team_file = [](const std::string& team) { return team.ends_with(".json") ? team : std::string(); };
  const std::vector<base::InputFile> inputs{{options.config.config_path, "given as --config"},
                                            {team_file(options.left), "given as --left"},
                                            {team_file(options.right), "given as --right"}};
  base::check_command_files({{options.record_path, "--record"}, {options.replay_path, "--replay"}}, inputs);
  if (!options.record_path.empty()) base::check_writable(options.record_path, "match record");
  if (!options.replay_path.empty()) base::check_writable(options.replay_path, "replay viewer");
  simcore::RecordOptions record;
  record.record = !options.record_path.empty() || !options.replay_path.empty();
  const measure::MatchOutput played = measure::play_match(config, options.seed, left, right, record);
  const simcore::MatchResult& result = played.result;
  if (played.record) {
    if (!options.record_path.empty()) base::write_file_atomically(options.record_path, played.record->dump() + '\n');
#if TEAMTUNE_REPORTS
    if (!options.replay_path.empty()) reports::write_replay(*played.record, "teamtune match", options.replay_path);
#endif
  }
  if (options.json) {
    std::cout << result.to_json().dump(2) << '\n';
  } else {
    std::cout << result.summary() << '\n';
  }
  return kExitOk;
}

}  // namespace

Command match_command() {
  return {"match", "Play one match and print its result",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<MatchOptions>();
            sub.add_option("--seed", options->seed, "Match seed (the same seed gives the same match)")
                ->check(kSeed)
                ->capture_default_str();
            sub.add_option("--left", options->left, "Left team: idle | chaser | simple | mrb | mrb-learned (mrb with the learned kick) | a weights file (*.json) played by the mrb agent")->capture_default_str();
            sub.add_option("--right", options->right, "Right team, as --left")->capture_default_str();
            options->config.add_to(sub);
            sub.add_option("--record", options->record_path, "Write the match record (JSON) to this file");
            sub.add_option("--replay", options->replay_path,
                           TEAMTUNE_REPORTS ? "Write the replay viewer (self-contained HTML) to this file"
                                            : "Write the replay viewer [not in this build: TEAMTUNE_REPORTS=OFF]");
            sub.add_flag("--json", options->json, "Print the MatchResult as JSON");
            return [options] { return run_match(*options); };
          }};
}

}  // namespace teamtune::app
