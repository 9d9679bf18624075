// The worker side of the pool (`teamtune worker`, internal): reads match requests, one
// JSON object per line, on stdin, plays each (one at a time: docs/DETERMINISM.md) and
// writes one JSON line per result on stdout.
//
//   hello     worker -> {"ready": true, "pid": P}           once, at start
//   request   coordinator -> {"id": N, "seed": S, "config": {...}, "left": TEAM, "right": TEAM}
//             with "record": true when the match record is wanted too (MatchTask::record)
//   response  worker -> {"id": N, "result": MatchResult JSON} or {"id": N, "error": "..."}
//             with "record": the match record (docs/FILE-FORMATS.md) when asked for
//
// TEAM is team_to_json() of run_config.h. The worker never opens the database.
#pragma once

#include <deque>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <sys/types.h>
#include <utility>

#include "execution/match_executor.h"

namespace teamtune::execution {

// Writes the request lines of one batch, each with its newline. A coordinator that feeds
// many ranks writes many requests: the config's JSON text is written once, and each
// team's once (a batch plays a few teams many times).
class RequestWriter {
 public:
  explicit RequestWriter(const simcore::MatchConfig& config);
  std::string line(long id, const MatchTask& task);

 private:
  const std::string& team_text(const agent::TeamSpec& team);
  std::string config_;
  // a deque: a line holds references to two texts while the second may be added
  std::deque<std::pair<agent::TeamSpec, std::string>> teams_;
};

// Makes this process a well-behaved worker of `parent` (0: unknown): it dies with its
// coordinator (PR_SET_PDEATHSIG), and ignores SIGINT, which the terminal sends to the
// whole foreground group — the coordinator decides what Ctrl-C means.
void prepare_worker_process(pid_t parent);

// The response line (without newline) to one request line: the match played, or the error.
std::string answer_request(const std::string& request_line);

// What a response line says about the request numbered `id`: the match played, or why the
// attempt failed (e.g. "reported: <the worker's error>").
struct Answer {
  std::optional<PlayedMatch> played;
  std::string failure;  // when not played
};
Answer read_answer(const std::string& response_line, long id);

// The request loop; returns 0 at the end of input.
int run_worker(std::istream& in, std::ostream& out);

}  // namespace teamtune::execution
