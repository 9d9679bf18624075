// A tuner worker that misbehaves on chosen seeds, for the pool's failure tests:
//   execution_fault_worker [--crash SEED] [--hang SEED] [--error SEED] [--once DIR] --parent PID
// --crash dies by SIGKILL, --hang stops answering, --error answers with an error. With --once DIR
// each fault happens only the first time (a marker file in DIR remembers it), so the
// retry on a fresh worker succeeds.
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "execution/worker.h"

int main(int argc, char** argv) {
  long crash = -1;
  long hang = -1;
  long error = -1;
  std::string once;
  pid_t parent = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--crash") crash = std::atol(argv[i + 1]);
    if (flag == "--hang") hang = std::atol(argv[i + 1]);
    if (flag == "--error") error = std::atol(argv[i + 1]);
    if (flag == "--once") once = argv[i + 1];
    if (flag == "--parent") parent = static_cast<pid_t>(std::atol(argv[i + 1]));
  }
  teamtune::execution::prepare_worker_process(parent);
  // a fault fires unless --once says it already did
  auto fires = [&](const char* name) {
    if (once.empty()) return true;
    const std::filesystem::path marker = std::filesystem::path(once) / name;
    if (std::filesystem::exists(marker)) return false;
    std::ofstream{marker} << "fired\n";
    return true;
  };
  std::cout << nlohmann::json{{"ready", true}, {"pid", ::getpid()}}.dump() << std::endl;
  std::string line;
  while (std::getline(std::cin, line)) {
    const nlohmann::json request = nlohmann::json::parse(line);
    const long seed = request["seed"].get<long>();
    if (seed == crash && fires("crash")) ::raise(SIGKILL);
    if (seed == hang && fires("hang")) {
      for (;;) ::pause();
    }
    if (seed == error && fires("error")) {
      std::cout << nlohmann::json{{"id", request["id"]}, {"error", "injected error"}}.dump() << std::endl;
      continue;
    }
    std::cout << teamtune::execution::answer_request(line) << std::endl;
  }
  return 0;
}
