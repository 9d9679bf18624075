// The cluster MatchExecutor: the ranks of an MPI job (Open MPI, started by mpirun or by
// Slurm's srun) instead of local worker processes (docs/CLUSTER.md). Every rank runs the
// same teamtune command with --executor mpi; rank 0 is the coordinator and the only one
// that opens the trial database, every other rank is a player: it plays one match at a
// time (docs/DETERMINISM.md), as a worker process does, and answers with the worker
// protocol's lines (worker.h), carried by MPI messages instead of a socket.
//
// Only mpi_executor.cpp includes <mpi.h>.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "execution/match_executor.h"
#include "execution/worker.h"

namespace teamtune::execution {

// The rank a launcher (mpirun, srun) gave this process, read from its environment without
// starting MPI; none when the process was not started by one.
std::optional<int> launcher_rank();

// This process's part of the MPI job, from MPI_Init to MPI_Finalize. One per process.
class MpiWorld {
 public:
  // Starts MPI. `option` names what asked for it in errors (e.g. "--executor mpi").
  // Every rank tells the others its host and `fingerprint`: ranks that would not play the
  // same matches bit for bit (another build, another ODE) must not play in one run.
  // @throws std::invalid_argument on every rank when the process was not started by
  //   mpirun or srun, when the job has a single rank (nobody to play the matches), or when
  //   a rank's fingerprint differs from rank 0's.
  static std::unique_ptr<MpiWorld> join(const std::string& option, const std::string& fingerprint = build_fingerprint());

  // This build's git commit and the state hash of a short match it plays: equal on two
  // machines when they play the same matches (docs/CLUSTER.md, "How it works").
  static std::string build_fingerprint();
  // On rank 0: tells every player to stop and waits for them in MPI_Finalize. When a
  // player is still busy with a match the coordinator abandoned (a second signal) or
  // gave up on (silent beyond the match timeout), ends the job with MPI_Abort instead:
  // with the exit code of finish(), 0 if it was not called, 1 while an exception leaves.
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool coordinator() const { return rank_ == 0; }

  // A player (rank > 0): plays the matches rank 0 sends until it says stop; returns the
  // exit code. SIGINT and SIGTERM are ignored: the coordinator decides when to stop, and
  // the launcher kills what is left when the job ends. `answer` turns a request line into
  // its response line (the dispatch benchmark answers without playing).
  int serve(const std::function<std::string(const std::string&)>& answer = answer_request);

  // On rank 0: the exit code the job ends with if it has to be aborted.
  void finish(int exit_code) { exit_code_ = exit_code; }

 private:
  friend class MpiExecutor;
  MpiWorld(int rank, int size);

  // Messages sent without waiting for their receiver (MPI_Isend), each kept until sent.
  class Outbox;

  int rank_ = 0;
  int size_ = 1;
  int exit_code_ = 0;
  bool serving_ = true;  // whether the players wait for rank 0's stop
  // by player slot (rank - 1), on rank 0: the request it plays, 0 when idle
  std::vector<long> in_flight_;
  std::unique_ptr<Outbox> outbox_;
};

struct MpiExecutorOptions {
  double match_timeout_seconds = 300;  // s a player may take for one match
  // As in WorkerPoolOptions: readable when a signal arrived; `abort_now` says whether to
  // abandon the matches in flight and throw Aborted. -1: never.
  int cancel_fd = -1;
  std::function<bool()> abort_now;
};

// Rank 0's side. Matches go to idle players, each as soon as it answers (players pull
// work: a slow match holds one rank only); outcomes come back in task order. A player
// that reports an error has the match retried once (on the next idle player); a player
// silent beyond the match timeout cannot be replaced from here (its process is on
// another machine), so it gets no further match until it answers, and its match is
// retried elsewhere. A player that dies makes the launcher end the whole job (Open MPI's
// default); the run then resumes by replay (docs/CLUSTER.md, "When a rank dies").
class MpiExecutor final : public MatchExecutor {
 public:
  MpiExecutor(MpiWorld& world, MpiExecutorOptions options);

  std::vector<MatchOutcome> play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) override;
  int parallelism() const override { return world_.size() - 1; }

 private:
  class Batch;

  MpiWorld& world_;
  MpiExecutorOptions options_;
  long next_id_ = 1;
  std::vector<bool> silent_;  // by slot: past its match timeout, gets no match until it answers
};

}  // namespace teamtune::execution
