// What a tuning run tells the person who started it: on a terminal one status line,
// rewritten in place (trial n / budget, best so far, last objective, matches/s, ETA);
// otherwise one log line per trial; nothing with --quiet.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace teamtune::process {

enum class ProgressMode { kTerminal, kLines, kQuiet };

struct TrialProgress {
  int number = 0;
  std::optional<int> budget;            // --max-evals
  std::optional<double> objective;      // absent: failed
  std::optional<double> standard_error;
  std::string failure;
  std::optional<double> best;           // best objective so far
  int best_number = 0;
  int matches = 0;
  double wall_seconds = 0;              // of this trial
  double matches_per_second = 0;        // over this session's trials
  std::optional<double> eta_seconds;    // until the budget is used up
};

class Progress {
 public:
  Progress(ProgressMode mode, std::ostream& out) : mode_(mode), out_(out) {}
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  ProgressMode mode() const { return mode_; }
  // One line of news (resumed, validation, the end), in every mode but quiet.
  void message(const std::string& line);
  void trial(const TrialProgress& trial);
  // `count` stored trials were answered from the database.
  void replayed(int count, int stored);
  // Ends the status line (before the program prints anything else).
  void finish();

 private:
  void show_status();
  ProgressMode mode_;
  std::ostream& out_;
  std::string status_;
};

// "0.1875 ± 0.0312", "0.1875", or "failed".
std::string objective_text(const std::optional<double>& objective, const std::optional<double>& standard_error);

}  // namespace teamtune::process
