#include "execution/worker.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <iostream>

#include "base/files.h"
#include "measure/play_match.h"
#include "simcore/match.h"
#include "agent/team.h"

namespace teamtune::execution {

RequestWriter::RequestWriter(const simcore::MatchConfig& config) : config_(config.to_json().dump()) {}

std::string RequestWriter::line(long id, const MatchTask& task) {
  return "{\"id\":" + std::to_string(id) + ",\"seed\":" + std::to_string(task.seed) + ",\"config\":" + config_ +
         ",\"left\":" + team_text(task.left) + ",\"right\":" + team_text(task.right) +
         (task.record ? ",\"record\":true}\n" : "}\n");
}

const std::string& RequestWriter::team_text(const agent::TeamSpec& team) {
  for (const auto& [known, text] : teams_) {
    if (known.name == team.name && known.decision_layer == team.decision_layer && known.weights == team.weights &&
        known.kick_policy == team.kick_policy) {
      return text;
    }
  }
  return teams_.emplace_back(team, agent::team_to_json(team).dump()).second;
}

void prepare_worker_process(pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  // the coordinator may have died before the line above: then we were re-parented
  if (parent > 0 && ::getppid() != parent) ::_exit(0);
  ::signal(SIGINT, SIG_IGN);
}

std::string answer_request(const std::string& request_line) {
  nlohmann::json response;
  try {
    const nlohmann::json request = base::parse_json_text(request_line, "the request");
    response["id"] = request.at("id");
    const simcore::MatchConfig config = simcore::MatchConfig::from_json(request.at("config"), "request config");
    const agent::TeamSpec left = agent::team_from_json(request.at("left"), "request left");
    const agent::TeamSpec right = agent::team_from_json(request.at("right"), "request right");
    const bool record = request.contains("record") && request["record"].get<bool>();
    measure::MatchOutput output =
        measure::play_match(config, request.at("seed").get<std::uint64_t>(), left, right, simcore::RecordOptions{record});
    response["result"] = output.result.to_json();
    if (output.record) response["record"] = std::move(*output.record);
  } catch (const std::exception& e) {
    response["error"] = e.what();
  }
  // a message may quote text that is not UTF-8; dump() would throw on it
  return response.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Answer read_answer(const std::string& response_line, long id) {
  nlohmann::json response;
  try {
    response = base::parse_json_text(response_line, "the response");
  } catch (const std::invalid_argument&) {
    return {std::nullopt, "sent a line that is not JSON"};
  }
  if (!response.contains("id") || response["id"] != id) return {std::nullopt, "answered another request"};
  if (response.contains("error")) {
    const nlohmann::json& error = response["error"];
    return {std::nullopt, "reported: " + (error.is_string() ? error.get<std::string>() : error.dump())};
  }
  try {
    PlayedMatch played = played_match(response.at("result"));
    if (response.contains("record")) played.record = std::move(response["record"]);
    return {std::move(played), ""};
  } catch (const std::exception& e) {
    return {std::nullopt, std::string("sent a bad result (") + e.what() + ")"};
  }
}

int run_worker(std::istream& in, std::ostream& out) {
  out << nlohmann::json{{"ready", true}, {"pid", ::getpid()}}.dump() << std::endl;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out << answer_request(line) << std::endl;
  }
  return 0;
}

}  // namespace teamtune::execution
