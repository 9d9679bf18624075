#include "execution/mpi_executor.h"

#include <mpi.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <stdexcept>
#include <thread>

#include "agent/team.h"
#include "base/field_error.h"
#include "base/text.h"
#include "measure/play_match.h"
#include "execution/dispatch.h"
#include "process/git_commit.h"

namespace teamtune::execution {
namespace {

using Clock = std::chrono::steady_clock;

// message tags; a message's payload is one line of the worker protocol (worker.h)
constexpr int kTaskTag = 1;    // rank 0 -> player: a request line
constexpr int kStopTag = 2;    // rank 0 -> player: no payload, the job is over
constexpr int kAnswerTag = 3;  // player -> rank 0: a response line

// a rank's host name and build fingerprint, as the ranks exchange them at the start
constexpr int kIdentityBytes = 512;

// The pause between two looks for a message when none came: short right after one came
// (the next usually follows at once), growing to 2 ms while nothing comes, so that an
// idle rank costs next to no CPU — Open MPI's blocking receive would spin instead, and
// on a node whose cores all play matches that would slow them down.
class Backoff {
 public:
  void reset() { pause_ = kShortest; }
  std::chrono::microseconds next() {
    const std::chrono::microseconds now = pause_;
    pause_ = std::min(pause_ * 2, kLongest);
    return now;
  }

 private:
  static constexpr std::chrono::microseconds kShortest{20};
  static constexpr std::chrono::microseconds kLongest{2000};
  std::chrono::microseconds pause_ = kShortest;
};

std::string receive_payload(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string payload(static_cast<std::size_t>(count), '\0');
  MPI_Recv(payload.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return payload;
}

void send_payload(const std::string& payload, int rank, int tag) {
  MPI_Send(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD);
}

}  // namespace

// A request or an answer is larger than Open MPI's eager limit on one node (4 KB): a
// blocking send would wait, spinning, until the receiver looks for it — up to a poll
// interval per message, on the coordinator for every task. So the sender posts the
// message and goes on; one message per destination is outstanding at most (the next
// request to a rank follows its answer to the last one).
class MpiWorld::Outbox {
 public:
  explicit Outbox(int destinations) : payloads_(static_cast<std::size_t>(destinations)),
                                      requests_(static_cast<std::size_t>(destinations), MPI_REQUEST_NULL) {}

  // Sends `payload` to `rank`, slot `index` of the outbox, after the slot's previous message.
  void post(std::size_t index, int rank, int tag, std::string payload) {
    MPI_Wait(&requests_[index], MPI_STATUS_IGNORE);
    payloads_[index] = std::move(payload);
    MPI_Isend(payloads_[index].data(), static_cast<int>(payloads_[index].size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD,
              &requests_[index]);
  }

  void flush() { MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE); }

 private:
  std::vector<std::string> payloads_;
  std::vector<MPI_Request> requests_;
};

std::optional<int> launcher_rank() {
  // Open MPI's mpirun; srun and other PMIx or PMI launchers
  for (const char* variable : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* value = std::getenv(variable)) {
      char* end = nullptr;
      const long rank = std::strtol(value, &end, 10);
      if (end != value && *end == '\0' && rank >= 0) return static_cast<int>(rank);
    }
  }
  return std::nullopt;
}

MpiWorld::MpiWorld(int rank, int size)
    : rank_(rank),
      size_(size),
      in_flight_(static_cast<std::size_t>(size - 1), 0),
      outbox_(std::make_unique<Outbox>(rank == 0 ? size - 1 : 1)) {}

std::string MpiWorld::build_fingerprint() {
  simcore::MatchConfig config;
  config.referee.half_seconds = 2;
  const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
  const simcore::MatchResult result = measure::play_match(config, 1, mrb, agent::parse_team_spec("simple")).result;
  const std::string commit = process::git_commit();
  return (commit.empty() ? std::string("no commit") : commit.substr(0, 12)) + ", match hash " +
         base::hash_hex(result.hash);
}

std::unique_ptr<MpiWorld> MpiWorld::join(const std::string& option, const std::string& fingerprint) {
  if (!launcher_rank()) {
    throw std::invalid_argument(option + ": this process was not started by mpirun or srun (e.g. mpirun -np 3 teamtune "
                                "tune ... " + option + ": rank 0 coordinates, the other ranks play)");
  }
  MPI_Init(nullptr, nullptr);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::unique_ptr<MpiWorld> world(new MpiWorld(rank, size));
  world->serving_ = false;
  if (size < 2) {
    throw std::invalid_argument(option + ": the MPI job has a single rank, so nobody plays the matches: start at least "
                                "2 (rank 0 coordinates, the others play), e.g. mpirun -np 3");
  }
  // every rank learns every rank's host and fingerprint, so all take the same decision
  char host[MPI_MAX_PROCESSOR_NAME] = {};
  int host_length = 0;
  MPI_Get_processor_name(host, &host_length);
  std::string mine = std::string(host, static_cast<std::size_t>(host_length)) + '\0' + fingerprint;
  mine.resize(kIdentityBytes, '\0');
  std::vector<char> all(static_cast<std::size_t>(size) * kIdentityBytes);
  MPI_Allgather(mine.data(), kIdentityBytes, MPI_CHAR, all.data(), kIdentityBytes, MPI_CHAR, MPI_COMM_WORLD);
  const auto identity = [&all](int of) {
    const char* begin = all.data() + static_cast<std::size_t>(of) * kIdentityBytes;
    const std::string name(begin);
    return std::pair<std::string, std::string>(name, std::string(begin + name.size() + 1));
  };
  const auto [first_host, first_fingerprint] = identity(0);
  for (int other = 1; other < size; ++other) {
    const auto [other_host, other_fingerprint] = identity(other);
    if (other_fingerprint != first_fingerprint) {
      throw std::invalid_argument(option + ": rank " + std::to_string(other) + " on " + other_host + " (" +
                                  other_fingerprint + ") would not play the matches of rank 0 on " + first_host + " (" +
                                  first_fingerprint + "): every rank must run the same teamtune build");
    }
  }
  world->serving_ = true;
  return world;
}

MpiWorld::~MpiWorld() {
  if (rank_ == 0) {
    // a player still in an abandoned match would not read its stop before the match ends
    if (std::any_of(in_flight_.begin(), in_flight_.end(), [](long id) { return id != 0; })) {
      MPI_Abort(MPI_COMM_WORLD, std::uncaught_exceptions() > 0 ? 1 : exit_code_);
    }
    if (serving_) {
      for (int player = 1; player < size_; ++player) send_payload("", player, kStopTag);
    }
  }
  outbox_->flush();
  MPI_Finalize();
}

int MpiWorld::serve(const std::function<std::string(const std::string&)>& answer) {
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  Backoff backoff;
  for (;;) {
    int arrived = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &status);
    if (arrived == 0) {
      std::this_thread::sleep_for(backoff.next());
      continue;
    }
    backoff.reset();
    const std::string payload = receive_payload(status);
    if (status.MPI_TAG == kStopTag) return 0;
    outbox_->post(0, 0, kAnswerTag, answer(payload));
  }
}

// One call of play(): the dispatch of its tasks over the players and the requests in
// flight. Which task goes where, and what a failure means for the batch, is the
// Dispatch's, as for the worker pool.
class MpiExecutor::Batch {
 public:
  Batch(MpiExecutor& executor, const simcore::MatchConfig& config, std::span<const MatchTask> tasks)
      : executor_(executor),
        world_(executor.world_),
        request_writer_(config),
        tasks_(tasks),
        timeout_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(executor.options_.match_timeout_seconds))),
        dispatch_(tasks, executor.silent_.size()),
        deadlines_(executor.silent_.size()) {}

  std::vector<MatchOutcome> run();

 private:
  std::string player_name(std::size_t slot) const { return "rank " + std::to_string(slot + 1); }
  void assign_idle();
  bool receive();
  void check_deadlines();
  void pause(std::chrono::microseconds how_long);
  void fail(std::size_t slot, const std::string& reason);

  MpiExecutor& executor_;
  MpiWorld& world_;
  RequestWriter request_writer_;
  std::span<const MatchTask> tasks_;
  const Clock::duration timeout_;
  Dispatch dispatch_;
  std::vector<Clock::time_point> deadlines_;  // by slot, while it plays
  std::deque<std::size_t> retries_;           // failed once, to play again on the next idle player
};

std::vector<MatchOutcome> MpiExecutor::Batch::run() {
  Backoff backoff;
  for (;;) {
    assign_idle();
    if (!dispatch_.any_busy()) {
      if (retries_.empty()) break;
      throw base::Failure("every player rank is silent beyond its match timeout of " +
                               base::exact_text(executor_.options_.match_timeout_seconds) + " s: no rank is left to play");
    }
    if (receive()) {
      backoff.reset();
      continue;
    }
    check_deadlines();
    pause(backoff.next());
  }
  return dispatch_.take_outcomes();
}

void MpiExecutor::Batch::assign_idle() {
  for (std::size_t slot = 0; slot < executor_.silent_.size(); ++slot) {
    if (dispatch_.busy(slot) || executor_.silent_[slot]) continue;
    std::optional<std::size_t> task;
    if (!retries_.empty()) {
      task = retries_.front();
      retries_.pop_front();
    } else {
      task = dispatch_.next_task();
    }
    if (!task) return;
    const long id = executor_.next_id_++;
    dispatch_.assign(slot, *task);
    deadlines_[slot] = Clock::now() + timeout_;
    world_.in_flight_[slot] = id;
    world_.outbox_->post(slot, static_cast<int>(slot) + 1, kTaskTag, request_writer_.line(id, tasks_[*task]));
  }
}

// Takes one answer, if one has come; true if one had.
bool MpiExecutor::Batch::receive() {
  int arrived = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, kAnswerTag, MPI_COMM_WORLD, &arrived, &status);
  if (arrived == 0) return false;
  const std::string line = receive_payload(status);
  const std::size_t slot = static_cast<std::size_t>(status.MPI_SOURCE - 1);
  const long id = world_.in_flight_[slot];
  world_.in_flight_[slot] = 0;
  if (executor_.silent_[slot]) {
    // the late answer to a match that was retried elsewhere: the rank may play again
    executor_.silent_[slot] = false;
    return true;
  }
  if (!dispatch_.busy(slot)) return true;
  Answer answer = read_answer(line, id);
  if (answer.played) {
    dispatch_.record(slot, std::move(*answer.played));
  } else {
    fail(slot, answer.failure);
  }
  return true;
}

void MpiExecutor::Batch::fail(std::size_t slot, const std::string& reason) {
  if (const std::optional<std::size_t> retry = dispatch_.fail(slot, player_name(slot) + " " + reason)) {
    retries_.push_back(*retry);
  }
}

void MpiExecutor::Batch::check_deadlines() {
  const auto now = Clock::now();
  for (std::size_t slot = 0; slot < executor_.silent_.size(); ++slot) {
    if (!dispatch_.busy(slot) || now < deadlines_[slot]) continue;
    executor_.silent_[slot] = true;
    fail(slot, "did not answer within the match timeout of " + base::exact_text(executor_.options_.match_timeout_seconds) +
                   " s (it gets no further match until it does)");
  }
}

// Sleeps until a signal arrives or `how_long` has passed.
// @throws Aborted when a signal came and abort_now says so.
void MpiExecutor::Batch::pause(std::chrono::microseconds how_long) {
  const int cancel_fd = executor_.options_.cancel_fd;
  if (cancel_fd < 0) {
    std::this_thread::sleep_for(how_long);
    return;
  }
  pollfd entry{cancel_fd, POLLIN, 0};
  const timespec timeout{0, static_cast<long>(how_long.count()) * 1000};
  const int n = ::ppoll(&entry, 1, &timeout, nullptr);
  if (n < 0 && errno != EINTR) throw std::runtime_error(std::string("ppoll: ") + std::strerror(errno));
  if (n > 0 && (entry.revents & POLLIN) != 0) {
    char drained[64];
    [[maybe_unused]] const ssize_t ignored = ::read(cancel_fd, drained, sizeof drained);
    if (executor_.options_.abort_now && executor_.options_.abort_now()) throw Aborted();
  }
}

MpiExecutor::MpiExecutor(MpiWorld& world, MpiExecutorOptions options)
    : world_(world), options_(std::move(options)), silent_(static_cast<std::size_t>(world.size() - 1), false) {
  if (!world.coordinator()) throw std::logic_error("MpiExecutor: only rank 0 coordinates");
}

std::vector<MatchOutcome> MpiExecutor::play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) {
  Batch batch(*this, config, tasks);
  return batch.run();
}

}  // namespace teamtune::execution
