#include "process/progress.h"

#include <cstdio>
#include <ostream>

#include "process/duration.h"

namespace teamtune::process {

std::string objective_text(const std::optional<double>& objective, const std::optional<double>& standard_error) {
  if (!objective) return "failed";
  char text[64];
  if (standard_error) {
    std::snprintf(text, sizeof text, "%.4f ± %.4f", *objective, *standard_error);
  } else {
    std::snprintf(text, sizeof text, "%.4f", *objective);
  }
  return text;
}

Progress::~Progress() { finish(); }

void Progress::show_status() {
  if (mode_ == ProgressMode::kTerminal && !status_.empty()) out_ << "\r\033[K" << status_ << std::flush;
}

void Progress::message(const std::string& line) {
  if (mode_ == ProgressMode::kQuiet) return;
  if (mode_ == ProgressMode::kTerminal && !status_.empty()) out_ << "\r\033[K";
  out_ << line << '\n';
  show_status();
  out_.flush();
}

void Progress::trial(const TrialProgress& trial) {
  if (mode_ == ProgressMode::kQuiet) return;
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.2f matches/s", trial.matches_per_second);
  std::string number = "trial " + std::to_string(trial.number);
  if (trial.budget) number.append("/").append(std::to_string(*trial.budget));
  const std::string best =
      trial.best ? "best " + objective_text(trial.best, std::nullopt) + " (trial " + std::to_string(trial.best_number) + ")"
                 : "best -";
  const std::string eta = trial.eta_seconds ? "ETA " + format_duration(*trial.eta_seconds) : "ETA -";
  if (mode_ == ProgressMode::kTerminal) {
    status_ = number + "  " + best + "  last " + objective_text(trial.objective, trial.standard_error) + "  " + rate +
              "  " + eta;
    show_status();
    return;
  }
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.1f s", trial.wall_seconds);
  // a failed trial stores none of its matches (which ones finished depends on timing)
  const std::string line =
      trial.objective
          ? number + ": objective " + objective_text(trial.objective, trial.standard_error) + " (" +
                std::to_string(trial.matches) + " matches, " + seconds + ")"
          : number + ": failed after " + seconds + ", no match stored [" + trial.failure + "]";
  out_ << line << "; " << best << "; " << rate << "; " << eta << '\n' << std::flush;
}

void Progress::replayed(int count, int stored) {
  if (mode_ == ProgressMode::kTerminal) {
    status_ = "replaying stored trials " + std::to_string(count) + "/" + std::to_string(stored);
    show_status();
  } else if (mode_ == ProgressMode::kLines && count == stored) {
    out_ << "replayed " << stored << " stored trials\n" << std::flush;
  }
}

void Progress::finish() {
  if (mode_ == ProgressMode::kTerminal && !status_.empty()) {
    out_ << '\n' << std::flush;
    status_.clear();
  }
}

}  // namespace teamtune::process
