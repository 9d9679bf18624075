// teamtune tune, validate and reproduce as an MPI job: the real binary under the real
// mpirun (Open MPI, loopback, oversubscribed), the real simulator and real SQLite files.
// Any number of ranks stores the trials of one worker; a player or the coordinator killed
// ends the job and the same command resumes to the same trials; SIGINT to the
// coordinator finishes the trial in flight, Ctrl-C on mpirun stops at once.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "db/reader.h"
#include "tests/app/tuning.h"
#include "tests/db/process.h"

namespace teamtune::app {
namespace {

using db::testing::Child;
using db::testing::TempDir;
using testing::teamtune;
using namespace testing::tuning;

// mpirun and its arguments for `ranks` ranks on this machine (root may run it only when
// it says so; the test machines have fewer cores than ranks).
std::vector<std::string> mpirun(int ranks) {
  return {MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(ranks)};
}

// The small run of tuning.h as an MPI job of `ranks` ranks.
std::vector<std::string> mpi_tune(int ranks, const std::filesystem::path& file, const std::string& half_seconds = "5",
                                  const std::vector<std::string>& search = {}) {
  std::vector<std::string> arguments = mpirun(ranks);
  std::vector<std::string> tune = tune_arguments(file, "1", half_seconds, search);
  const auto workers = std::find(tune.begin(), tune.end(), "--workers");
  tune.erase(workers, workers + 2);
  arguments.insert(arguments.end(), tune.begin(), tune.end());
  arguments.insert(arguments.end(), {"--executor", "mpi"});
  return arguments;
}

// Runs a whole command line (program first); exit code, stdout and stderr.
testing::CommandOutput run(const std::vector<std::string>& arguments) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "/teamtune_mpi_" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++);
  std::string command;
  for (const std::string& argument : arguments) command += "'" + argument + "' ";
  const int status = std::system((command + "> " + base + ".out 2> " + base + ".err").c_str());
  testing::CommandOutput output;
  output.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  output.out = testing::read_file(base + ".out");
  output.err = testing::read_file(base + ".err");
  return output;
}

// The lines of `text` that teamtune wrote (mpirun adds its own banners).
std::vector<std::string> teamtune_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("teamtune:", 0) == 0) lines.push_back(line);
  }
  return lines;
}

// The process of rank `rank` among the children of `launcher` (mpirun starts the ranks
// of this machine itself), from /proc; -1 while there is none.
pid_t rank_process(pid_t launcher, int rank) {
  std::ifstream children("/proc/" + std::to_string(launcher) + "/task/" + std::to_string(launcher) + "/children");
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (pid_t pid; children >> pid;) {
    std::ifstream environment("/proc/" + std::to_string(pid) + "/environ");
    for (std::string variable; std::getline(environment, variable, '\0');) {
      if (variable == wanted) return pid;
    }
  }
  return -1;
}

pid_t wait_for_rank(pid_t launcher, int rank) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  pid_t pid = -1;
  while ((pid = rank_process(launcher, rank)) < 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pid;
}

// The small run on one worker process, which every MPI run is compared with.
std::filesystem::path one_worker_run(const TempDir& dir, const std::vector<std::string>& search = {}) {
  const std::filesystem::path reference = dir / "one-worker.db";
  const auto one = teamtune(shell(tune_arguments(reference, "1", "5", search)) + " --quiet");
  EXPECT_EQ(one.exit_code, 0) << one.err;
  return reference;
}

// The small run's options after the database and the run, which the Slurm script takes first.
std::vector<std::string> script_options() {
  std::vector<std::string> options = tune_arguments("unused.db", "1");
  options.erase(options.begin(), options.begin() + 2);  // the binary and "tune"
  for (const char* flag : {"--db", "--run", "--workers"}) {
    const auto at = std::find(options.begin(), options.end(), flag);
    options.erase(at, at + 2);
  }
  return options;
}

class MpiSearch : public ::testing::TestWithParam<std::vector<std::string>> {};

INSTANTIATE_TEST_SUITE_P(Searches, MpiSearch, ::testing::Values(std::vector<std::string>{}, kCmaesWithRace),
                         [](const auto& case_info) { return case_info.param.empty() ? "Nlopt" : "CmaesWithRace"; });

TEST_P(MpiSearch, TwoThreeAndFiveRanksStoreTheTrialsOfOneWorker) {
  const std::vector<std::string>& search = GetParam();
  const TempDir dir;
  const std::filesystem::path reference = one_worker_run(dir, search);
  const std::vector<StoredTrial> expected = stored_trials(reference);
  ASSERT_EQ(expected.size(), static_cast<std::size_t>(kTrials));
  for (const int ranks : {2, 3, 5}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const std::filesystem::path file = dir / ("ranks-" + std::to_string(ranks) + ".db");
    const auto job = run(mpi_tune(ranks, file, "5", search));
    ASSERT_EQ(job.exit_code, 0) << job.out << job.err;
    EXPECT_EQ(stored_trials(file), expected);
    EXPECT_EQ(stored_validations(file), stored_validations(reference));
    EXPECT_EQ(race_outcome(file), race_outcome(reference));
    const db::Reader reader(file);
    const nlohmann::json started = nlohmann::json::parse(reader.events(reader.find_run("small")->id).front().detail_json);
    EXPECT_EQ(started["workers"], ranks - 1);  // every rank but the coordinator plays
  }
}

// docs/cluster/teamtune.sbatch, with mpirun for srun: the trials of one worker.
TEST(MpiRun, TheSlurmScriptStoresTheTrialsOfOneWorker) {
  const TempDir dir;
  const std::filesystem::path reference = one_worker_run(dir);
  const std::filesystem::path file = dir / "slurm.db";
  // the script is given the database and the run, then the other options
  const std::vector<std::string> options = script_options();
  std::string launcher;
  for (const std::string& part : mpirun(3)) launcher += part + " ";
  std::vector<std::string> script{"env", "TEAMTUNE=" TEAMTUNE_BINARY, "TEAMTUNE_LAUNCH=" + launcher, "bash",
                                  SOURCE_DIR "/docs/cluster/teamtune.sbatch", file.string(), "small"};
  script.insert(script.end(), options.begin(), options.end());
  const auto job = run(script);
  ASSERT_EQ(job.exit_code, 0) << job.out << job.err;
  EXPECT_EQ(stored_trials(file), stored_trials(reference));

  // a database in a directory that is not there: one line, exit 2
  script[5] = (dir / "missing" / "x.db").string();
  const auto missing = run(script);
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
}

// The same script submitted with sbatch to a real one-node Slurm cluster, which the test
// starts on loopback (tests/app/slurm/start-cluster.sh) and stops again; srun starts
// the ranks (PMIx).
TEST(MpiRun, TheSlurmScriptRunsAsASlurmJob) {
  if (::geteuid() != 0) GTEST_SKIP() << "a Slurm cluster of its own needs root (slurmd runs the job steps)";
  // the cluster's one node is this host by its short name, which must resolve (to 127.0.0.1 here)
  if (std::system("getent hosts \"$(hostname -s)\" > /dev/null") != 0) {
    GTEST_SKIP() << "this host's short name does not resolve; a one-node Slurm cluster names its node by it";
  }
  const TempDir dir;
  const std::filesystem::path reference = one_worker_run(dir);

  const std::string cluster = (dir / "cluster").string();
  // ports of their own, so that the test never meets another cluster of this machine
  const int port = 20000 + static_cast<int>(::getpid() % 20000) * 2;
  const std::string slurm = SOURCE_DIR "/tests/app/slurm/";
  const auto started = run({"env", "SLURM_TEST_CTLD_PORT=" + std::to_string(port),
                            "SLURM_TEST_SLURMD_PORT=" + std::to_string(port + 1), "bash", slurm + "start-cluster.sh", cluster});
  ASSERT_EQ(started.exit_code, 0) << started.out << started.err;
  struct Stop {
    std::string script, cluster;
    ~Stop() { (void)std::system(("bash '" + script + "' '" + cluster + "' > /dev/null 2>&1").c_str()); }
  } stop{slurm + "stop-cluster.sh", cluster};

  const std::filesystem::path file = dir / "slurm-job.db";
  const std::vector<std::string> options = script_options();
  std::vector<std::string> submit{"env", "SLURM_CONF=" + cluster + "/etc/slurm.conf", "TEAMTUNE=" TEAMTUNE_BINARY,
                                  "sbatch", "--wait", "--ntasks=3", "--output=" + (dir / "job.out").string(),
                                  SOURCE_DIR "/docs/cluster/teamtune.sbatch", file.string(), "small"};
  submit.insert(submit.end(), options.begin(), options.end());
  const auto job = run(submit);
  ASSERT_EQ(job.exit_code, 0) << job.out << job.err << testing::read_file((dir / "job.out").string());
  const std::string output = testing::read_file((dir / "job.out").string());
  EXPECT_NE(output.find("MPI job of 3 ranks"), std::string::npos) << output;
  EXPECT_EQ(stored_trials(file), stored_trials(reference));
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
}

TEST(MpiRun, ReproduceAndValidateRunOnTheRanksToo) {
  const TempDir dir;
  const std::filesystem::path file = dir / "local.db";
  const auto tuned = teamtune(shell(tune_arguments(file, "2", "5")) + " --quiet");
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  std::vector<std::string> reproduce = mpirun(3);
  reproduce.insert(reproduce.end(), {TEAMTUNE_BINARY, "reproduce", "--db", file.string(), "--trial", "3", "--executor", "mpi"});
  const auto reproduced = run(reproduce);
  EXPECT_EQ(reproduced.exit_code, 0) << reproduced.err;
  EXPECT_NE(reproduced.out.find("4 matches reproduced identically"), std::string::npos) << reproduced.out;

  // a validation under MPI stores what the same validation stores locally
  const auto local = teamtune("validate --db " + file.string() + " --trial 3 --matches 6 --label local --workers 2");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  std::vector<std::string> validate = mpirun(4);
  validate.insert(validate.end(), {TEAMTUNE_BINARY, "validate", "--db", file.string(), "--trial", "3", "--matches", "6",
                                   "--label", "mpi", "--executor", "mpi"});
  const auto validated = run(validate);
  ASSERT_EQ(validated.exit_code, 0) << validated.err;
  const auto validations = stored_validations(file);
  const auto by_label = [&](const std::string& label) {
    return *std::find_if(validations.begin(), validations.end(), [&](const auto& v) { return std::get<0>(v) == label; });
  };
  EXPECT_EQ(std::get<1>(by_label("mpi")), std::get<1>(by_label("local")));
  EXPECT_EQ(std::get<2>(by_label("mpi")), std::get<2>(by_label("local")));
  EXPECT_EQ(std::get<2>(by_label("mpi")).size(), 6u);
}

TEST(MpiRun, APlayerOrTheCoordinatorKilledEndsTheJobAndTheSameCommandResumesToTheSameTrials) {
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "5");
  const std::vector<StoredTrial> expected = stored_trials(reference);
  const std::filesystem::path file = dir / "killed.db";
  int stored = 0;
  for (const int victim : {1, 0, 2}) {  // a player, the coordinator, the other player
    SCOPED_TRACE("killing rank " + std::to_string(victim));
    Child job(mpi_tune(3, file, "5"));
    wait_for_trials(file, stored + 1);
    const pid_t pid = wait_for_rank(job.pid(), victim);
    ASSERT_GT(pid, 0);
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const int status = job.wait();
    // Open MPI ends the whole job when a rank dies
    EXPECT_NE(exit_code(status), 0) << job.output();
    const std::vector<StoredTrial> now = stored_trials(file);
    ASSERT_GE(now.size(), static_cast<std::size_t>(stored));
    ASSERT_LE(now.size(), expected.size());
    EXPECT_TRUE(std::equal(now.begin(), now.end(), expected.begin()));
    EXPECT_TRUE(db::Reader(file).check().ok());
    stored = static_cast<int>(now.size());
    if (stored == kTrials) break;
  }
  EXPECT_LT(stored, kTrials) << "every kill came too late to interrupt the run";
  const auto resumed = run(mpi_tune(3, file, "5"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resumed"), std::string::npos) << resumed.out;
  EXPECT_EQ(stored_trials(file), expected);
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
}

TEST(MpiRun, ASilentPlayerHasItsMatchPlayedElsewhereAndTheRunStoresTheTrialsOfOneWorker) {
  const TempDir dir;
  const std::filesystem::path reference = one_worker_run(dir);
  const std::filesystem::path file = dir / "silent.db";
  // ranks 0 and 1 are teamtune, rank 2 takes its first match and never answers
  std::vector<std::string> job = mpi_tune(2, file);
  job.insert(job.end(), {"--match-timeout", "3s", ":", "-np", "1", SILENT_PLAYER});
  const auto ended = run(job);
  // the run ends as it should, and then the job is ended for the rank still silent
  EXPECT_EQ(ended.exit_code, 0) << ended.out << ended.err;
  EXPECT_NE(ended.out.find("finished (MAXEVAL_REACHED)"), std::string::npos) << ended.out;
  EXPECT_EQ(stored_trials(file), stored_trials(reference));
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
  const db::Reader reader(file);
  int silent = 0;
  for (const db::StoredEvent& e : reader.events(reader.find_run("small")->id)) {
    if (e.kind == "worker_failed" && e.detail_json.find("rank 2 did not answer within the match timeout of 3 s") !=
                                         std::string::npos) {
      ++silent;
    }
  }
  EXPECT_EQ(silent, 1);  // its one match; it got no other
}

TEST(MpiRun, SigintToTheCoordinatorFinishesTheTrialInFlightAndTheSameCommandResumes) {
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "15");
  const std::filesystem::path file = dir / "interrupted.db";
  Child job(mpi_tune(3, file, "15"));
  wait_for_trials(file, 2);
  const int before = trial_count(file);
  const pid_t coordinator = wait_for_rank(job.pid(), 0);
  ASSERT_GT(coordinator, 0);
  ::kill(coordinator, SIGINT);
  const int status = job.wait();
  EXPECT_EQ(exit_code(status), 128 + SIGINT) << job.output();
  const std::vector<StoredTrial> trials = stored_trials(file);
  EXPECT_GE(trials.size(), static_cast<std::size_t>(before + 1));
  EXPECT_LE(trials.size(), static_cast<std::size_t>(before + 2));
  const std::vector<StoredTrial> expected = stored_trials(reference);
  EXPECT_TRUE(std::equal(trials.begin(), trials.end(), expected.begin()));
  const nlohmann::json detail = interruption(file);
  EXPECT_EQ(detail["signal"], "SIGINT");
  EXPECT_EQ(detail["in_flight_trial_stored"], true);
  const auto resumed = run(mpi_tune(3, file, "15"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(stored_trials(file), expected);
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
}

TEST(MpiRun, CtrlCOnMpirunStopsAtOnceAndTheSameCommandResumes) {
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "15");
  const std::filesystem::path file = dir / "stopped.db";
  Child job(mpi_tune(3, file, "15"));
  wait_for_trials(file, 2);
  // what the terminal sends mpirun on Ctrl-C: mpirun sends every rank SIGTERM, and kills
  // them a second later
  ::kill(job.pid(), SIGINT);
  const int status = job.wait();
  EXPECT_NE(exit_code(status), 0) << job.output();
  EXPECT_TRUE(db::Reader(file).check().ok());
  const nlohmann::json detail = interruption(file);
  EXPECT_EQ(detail["signal"], "SIGTERM");
  EXPECT_EQ(detail["in_flight_trial_stored"], false);
  const std::vector<StoredTrial> expected = stored_trials(reference);
  const std::vector<StoredTrial> trials = stored_trials(file);
  EXPECT_TRUE(std::equal(trials.begin(), trials.end(), expected.begin()));
  const auto resumed = run(mpi_tune(3, file, "15"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(stored_trials(file), expected);
}

TEST(MpiRun, BadUseOfTheMpiExecutorIsOneLineAndExitTwo) {
  const TempDir dir;
  const std::filesystem::path file = dir / "bad.db";

  // not started by mpirun: the job's command without mpirun
  const std::vector<std::string> job = mpi_tune(2, file);
  const std::vector<std::string> bare(job.begin() + static_cast<std::ptrdiff_t>(mpirun(2).size()), job.end());
  const auto alone = teamtune(shell(bare));
  EXPECT_EQ(alone.exit_code, 2) << alone.err;
  EXPECT_EQ(alone.err_lines(), 1) << alone.err;
  EXPECT_NE(alone.err.find("not started by mpirun or srun"), std::string::npos) << alone.err;

  // one rank: nobody to play
  const auto single = run(mpi_tune(1, file));
  EXPECT_EQ(single.exit_code, 2) << single.err;
  ASSERT_EQ(teamtune_lines(single.err).size(), 1u) << single.err;
  EXPECT_NE(single.err.find("single rank"), std::string::npos) << single.err;

  // every rank meets the bad option, one says so
  std::vector<std::string> workers = mpi_tune(3, file);
  workers.insert(workers.end(), {"--workers", "2"});
  const auto both = run(workers);
  EXPECT_EQ(both.exit_code, 2) << both.err;
  ASSERT_EQ(teamtune_lines(both.err).size(), 1u) << both.err;
  EXPECT_NE(both.err.find("not with --executor mpi"), std::string::npos) << both.err;

  // a rank of another build (MPMD: two ranks of teamtune, one of mpi_other_build)
  std::vector<std::string> mixed = mpi_tune(2, file);
  mixed.insert(mixed.end(), {":", "-np", "1", OTHER_BUILD});
  const auto other = run(mixed);
  EXPECT_EQ(other.exit_code, 2) << other.err;
  ASSERT_EQ(teamtune_lines(other.err).size(), 1u) << other.err;
  EXPECT_NE(other.err.find("rank 2 on "), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("(another build) would not play the matches of rank 0"), std::string::npos) << other.err;

  const auto unknown = teamtune(shell(tune_arguments(file, "1")) + " --executor cluster");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.err;
  EXPECT_EQ(unknown.err_lines(), 1) << unknown.err;
  EXPECT_NE(unknown.err.find("--executor"), std::string::npos) << unknown.err;

  // and nothing was created or changed
  EXPECT_FALSE(std::filesystem::exists(file));
}

}  // namespace
}  // namespace teamtune::app
