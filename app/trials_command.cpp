// teamtune trials: the trials of a run (best first, or by number), or one trial with
// its blocks, weights and matches.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>

#include "base/files.h"
#include "base/text.h"
#include "app/command.h"
#include "app/options.h"
#include "app/tabular.h"
#include "db/reader.h"
#include "analysis/profile.h"

namespace teamtune::app {
namespace {

struct TrialsOptions {
  std::string db_path;
  std::string run;
  std::optional<int> top;
  std::string order = "objective";
  std::optional<std::int64_t> trial_id;
  bool matches = false;
  bool profile = false;
  std::optional<std::int64_t> beside;
  std::string format = "table";
};

constexpr std::size_t kSeconds = 19;  // times to the second in a table

// Whether a trial played more than its own evaluation (training block 0): further
// training blocks or the final race.
bool raced(const db::TrialSummary& trial) { return trial.training_blocks > 1 || trial.final_blocks > 0; }

// The trial lines. A table shows the blocks stored as one `blocks` cell, training+final
// (e.g. 3+1), when some trial raced: a run that never raced lists as it did before races
// existed. CSV and JSON always carry the two counts as numbers, after the columns of
// before, so that CSV read by position keeps working.
Tabular trial_list(const std::vector<db::TrialSummary>& trials, OutputFormat format) {
  const bool table_format = format == OutputFormat::kTable;
  const bool any_raced = std::any_of(trials.begin(), trials.end(), raced);
  Tabular table;
  table.columns = {{"id"},
                   {"number"},
                   {"objective", 4},
                   {"se", 4},
                   {"status"},
                   {"match_count"}};
  if (table_format) table.columns.push_back({"blocks", -1, 0, any_raced});
  table.columns.insert(table.columns.end(), {{"wins"},
                                             {"draws"},
                                             {"losses"},
                                             {"goals_for"},
                                             {"goals_against"},
                                             {"wall_seconds", 1},
                                             {"finished_at", -1, kSeconds},
                                             {"params_hash", -1, 0, false},
                                             {"failure_reason"}});
  if (!table_format) table.columns.insert(table.columns.end(), {{"training_blocks"}, {"final_blocks"}});
  for (const db::TrialSummary& trial : trials) {
    std::vector<nlohmann::ordered_json> row{trial.id, trial.number, cell(trial.objective), cell(trial.standard_error),
                                            std::string(db::to_string(trial.status)), trial.match_count};
    if (table_format) {
      row.emplace_back(std::to_string(trial.training_blocks) + "+" + std::to_string(trial.final_blocks));
    }
    row.insert(row.end(), {trial.wins, trial.draws, trial.losses, trial.goals_for, trial.goals_against,
                           trial.wall_seconds, trial.finished_at, base::hash_hex(trial.params_hash),
                           trial.failure_reason.empty() ? nlohmann::ordered_json(nullptr)
                                                        : nlohmann::ordered_json(trial.failure_reason)});
    if (!table_format) row.insert(row.end(), {trial.training_blocks, trial.final_blocks});
    table.rows.push_back(std::move(row));
  }
  return table;
}

// The blocks of one trial, training first; `terms` (JSON only) is the block's terms object.
// `source` names the trial in messages about damaged stored JSON ("x.db: trial 3").
Tabular block_rows(const std::vector<db::StoredBlock>& blocks, const std::string& source) {
  Tabular table;
  table.columns = {{"kind"},        {"block"},           {"objective", 4},
                   {"se", 4},       {"match_count"},     {"wall_seconds", 1},
                   {"finished_at", -1, kSeconds}, {"terms", -1, 0, false}};
  for (const db::StoredBlock& block : blocks) {
    const std::string where = source + ": " + std::string(db::to_string(block.kind)) + " block " +
                              std::to_string(block.block) + ": trial_blocks.terms_json";
    table.rows.push_back({std::string(db::to_string(block.kind)), block.block, block.objective,
                          cell(block.standard_error), block.match_count, block.wall_seconds, block.finished_at,
                          base::parse_ordered_json_text(block.terms_json, where)});
  }
  return table;
}

// The weights in long form (CSV, JSON): one row per (situation, goal).
Tabular weight_rows(const db::TrialDetail& trial) {
  Tabular table;
  table.columns = {{"situation"}, {"goal"}, {"value", 4}};
  for (const db::TrialParam& param : trial.params) table.rows.push_back({param.situation, param.goal, param.value});
  return table;
}

// The weights as a situation x goal table, goals in their stored (alphabetical) order.
Tabular weight_matrix(const db::TrialDetail& trial) {
  std::vector<std::string> goals;
  std::vector<std::string> situations;
  std::map<std::pair<std::string, std::string>, double> values;
  for (const db::TrialParam& param : trial.params) {
    if (std::find(goals.begin(), goals.end(), param.goal) == goals.end()) goals.push_back(param.goal);
    if (situations.empty() || situations.back() != param.situation) situations.push_back(param.situation);
    values[{param.situation, param.goal}] = param.value;
  }
  std::sort(goals.begin(), goals.end());
  Tabular table;
  table.columns.push_back({"situation"});
  for (const std::string& goal : goals) table.columns.push_back({goal, 4});
  for (const std::string& situation : situations) {
    std::vector<nlohmann::ordered_json> row{situation};
    for (const std::string& goal : goals) {
      const auto found = values.find({situation, goal});
      row.push_back(found == values.end() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(found->second));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

// With `with_stats` the statistics as JSON (else their text); `source` as for block_rows.
Tabular match_rows(const std::vector<db::MatchRow>& matches, bool with_stats, const std::string& source) {
  Tabular table;
  table.columns = {{"position"},      {"seed"},       {"opponent"},          {"side"},
                   {"goals_for"},     {"goals_against"}, {"goal_difference"}, {"state_hash"},
                   {"wall_seconds", 3}, {"stats", -1, 0, false}};
  int position = 0;
  for (const db::MatchRow& match : matches) {
    const std::string where =
        source + ": match of seed " + std::to_string(match.seed) + " against " + match.opponent + ": matches.stats_json";
    nlohmann::ordered_json stats = with_stats ? base::parse_ordered_json_text(match.stats_json, where)
                                              : nlohmann::ordered_json(match.stats_json);
    table.rows.push_back({++position, match.seed, match.opponent, std::string(db::to_string(match.side)),
                          match.goals_for, match.goals_against, match.goals_for - match.goals_against,
                          base::hash_hex(match.state_hash), match.wall_seconds, std::move(stats)});
  }
  return table;
}

// "trial 1 (the default weights) of run 'demo'": the trial a profile is set beside
std::string beside_label(const analysis::ProfileComparison& view) {
  const analysis::BesideTrial& trial = *view.beside_trial;
  return "trial " + std::to_string(trial.id) + (trial.default_weights ? " (the default weights)" : "") + " of run '" +
         base::terminal_text(view.beside_run) + "'";
}

Tabular profile_rows(const analysis::ProfileComparison& view) {
  Tabular table;
  table.columns = {{"situation"}, {"of_decisions", 3}, {"kind"}, {"chosen", 3}, {"kicks"}, {"success", 3}};
  if (view.beside) {
    table.columns.insert(table.columns.end(),
                         {{"beside_of_decisions", 3}, {"beside_chosen", 3}, {"beside_kicks"}, {"beside_success", 3}});
  }
  const analysis::TrialProfile* beside = view.beside ? &*view.beside : nullptr;
  for (const analysis::ProfileRow& row : analysis::profile_rows(view.ours, beside)) {
    std::vector<nlohmann::ordered_json> cells{row.situation, row.situation_share, row.kind, row.choice_share,
                                              row.kicks,     cell(row.success)};
    if (view.beside) {
      cells.insert(cells.end(), {cell(row.beside_situation_share), cell(row.beside_choice_share),
                                 cell(row.beside_kicks), cell(row.beside_success)});
    }
    table.rows.push_back(std::move(cells));
  }
  return table;
}

void print_profile_table(const analysis::ProfileComparison& view, const std::string& error) {
  const analysis::TrialProfile& p = view.ours;
  if (!error.empty()) {
    std::cout << "\nbehaviour profile: not shown: " << error << "\n";
    return;
  }
  if (p.matches_without == p.matches) {
    std::cout << "\nbehaviour profile: none stored (its matches were played before profiles existed, or by a team "
                 "without a decision layer)\n";
    return;
  }
  std::cout << "\nbehaviour profile over " << p.matches - p.matches_without << " matches";
  if (view.beside) {
    std::cout << ", beside " << beside_label(view) << " over " << view.beside->matches - view.beside->matches_without
              << " matches";
  }
  std::cout << ":\n";
  for (const std::string& line : view.contrasts) std::cout << "  " << line << "\n";
  print_tabular(std::cout, profile_rows(view), OutputFormat::kTable);
  std::cout << "(of_decisions: the situation's share of the team's decisions; chosen: the kind's share of the "
               "situation's; success: of the kicks made under it, shots on target, else the ball kept; "
               "docs/ANALYSIS.md)\n";
}

std::string headline(const db::TrialDetail& trial) {
  const db::TrialSummary& s = trial.summary;
  char objective[96] = "no objective";
  if (s.objective) {
    if (s.standard_error) {
      std::snprintf(objective, sizeof objective, "objective %.4f ± %.4f", *s.objective, *s.standard_error);
    } else {
      std::snprintf(objective, sizeof objective, "objective %.4f", *s.objective);
    }
  }
  // stored text as tables show it: escaped, so that it cannot break the line
  std::string line = "trial " + std::to_string(s.id) + ": run '" + base::terminal_text(trial.run_name) + "' number " +
                     std::to_string(s.number) + ", " + objective + ", " + std::string(db::to_string(s.status)) +
                     ", " + std::to_string(s.match_count) + " matches (" + std::to_string(s.wins) + " won, " +
                     std::to_string(s.draws) + " drawn, " + std::to_string(s.losses) + " lost), params_hash " +
                     base::hash_hex(s.params_hash) + ", finished " + s.finished_at.substr(0, kSeconds) + "Z";
  if (!s.failure_reason.empty()) line += ", failed: " + base::terminal_text(s.failure_reason);
  return line;
}

// The headline, the blocks when the trial raced (its training block 0 alone is what the
// headline says already), the weights, and with `matches` its own matches, then each
// further block's under the block's name.
void print_trial_table(const db::TrialDetail& trial, const std::vector<db::StoredBlock>& blocks, bool matches,
                       const analysis::ProfileComparison& profile, const std::string& profile_error,
                       const std::string& source) {
  std::cout << headline(trial) << "\n\n";
  if (raced(trial.summary)) {
    print_tabular(std::cout, block_rows(blocks, source), OutputFormat::kTable);
    std::cout << '\n';
  }
  print_tabular(std::cout, weight_matrix(trial), OutputFormat::kTable);
  print_profile_table(profile, profile_error);
  if (!matches) return;
  std::cout << '\n';
  print_tabular(std::cout, match_rows(trial.matches, false, source), OutputFormat::kTable);
  for (const db::StoredBlock& block : blocks) {
    if (block.kind == db::BlockKind::kTraining && block.block == 0) continue;  // shown just above
    std::cout << '\n' << db::to_string(block.kind) << " block " << block.block << ":\n";
    print_tabular(std::cout, match_rows(block.matches, false, source), OutputFormat::kTable);
  }
}

// Every trial of a run is stored with the same weights (the tuner stores all of them); one
// without some of them (the file changed by hand) is named as reproduce names it, not
// shown with holes. Compared with another trial of its run.
void check_weights_stored(const db::Reader& reader, const db::TrialDetail& trial, const std::string& source) {
  for (const db::TrialSummary& other : reader.trials(trial.summary.run_id, db::TrialOrder::kNumber)) {
    if (other.id == trial.summary.id) continue;
    const auto another = reader.trial(other.id);
    if (!another) return;
    for (const db::TrialParam& weight : another->params) {
      const bool stored = std::any_of(trial.params.begin(), trial.params.end(), [&](const db::TrialParam& param) {
        return param.situation == weight.situation && param.goal == weight.goal;
      });
      if (!stored) throw std::invalid_argument(source + ": weight " + weight.situation + "." + weight.goal + " is not stored");
    }
    return;
  }
}

int show_trial(const db::Reader& reader, const TrialsOptions& options) {
  const auto trial = reader.trial(*options.trial_id);
  if (!trial) {
    throw std::invalid_argument(reader.file().string() + ": no trial with id " + std::to_string(*options.trial_id));
  }
  const OutputFormat format = parse_format(options.format);
  // a trial's own matches are those of its training block 0; the other blocks' matches
  // are shown with --matches in a table or JSON (CSV holds one table: the trial's own)
  const std::vector<db::StoredBlock> blocks = reader.blocks(trial->summary.id, options.matches);
  const std::string source = reader.file().string() + ": trial " + std::to_string(trial->summary.id);
  check_weights_stored(reader, *trial, source);
  // A table shows damaged stored statistics as their text (to look at them), so there
  // a profile that cannot be read is a note in its place; CSV and JSON refuse it.
  analysis::ProfileComparison profile;
  std::string profile_error;
  try {
    profile = analysis::compare_profiles(reader, *trial, options.beside, source);
  } catch (const std::invalid_argument& error) {
    if (format != OutputFormat::kTable || options.beside) throw;
    profile_error = error.what();
  }
  switch (format) {
    case OutputFormat::kTable:
      print_trial_table(*trial, blocks, options.matches, profile, profile_error, source);
      break;
    case OutputFormat::kCsv:
      // CSV holds one table: the matches or the profile when asked for, otherwise the weights
      print_tabular(std::cout,
                    options.matches   ? match_rows(trial->matches, false, source)
                    : options.profile ? profile_rows(profile)
                                      : weight_rows(*trial),
                    OutputFormat::kCsv);
      break;
    case OutputFormat::kJson: {
      nlohmann::ordered_json document = tabular_json(trial_list({trial->summary}, format))[0];
      document["run"] = trial->run_name;
      nlohmann::ordered_json block_list = tabular_json(block_rows(blocks, source));
      if (options.matches) {
        for (std::size_t i = 0; i < blocks.size(); ++i) {
          block_list[i]["matches"] = tabular_json(match_rows(blocks[i].matches, true, source));
        }
      }
      document["blocks"] = std::move(block_list);
      document["weights"] = tabular_json(weight_rows(*trial));
      nlohmann::ordered_json profile_json{{"matches", profile.ours.matches - profile.ours.matches_without},
                                          {"beside_trial", profile.beside_trial ? nlohmann::ordered_json(profile.beside_trial->id)
                                                                                : nlohmann::ordered_json(nullptr)},
                                          {"contrasts", profile.contrasts},
                                          {"rows", tabular_json(profile_rows(profile))}};
      document["profile"] = std::move(profile_json);
      if (options.matches) document["matches"] = tabular_json(match_rows(trial->matches, true, source));
      std::cout << document.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
      break;
    }
  }
  return kExitOk;
}

int run_trials(const TrialsOptions& options) {
  if (options.run.empty() == !options.trial_id.has_value()) {
    throw std::invalid_argument("trials: give either --run R (a list) or --trial ID (one trial)");
  }
  const db::Reader reader(options.db_path);
  if (options.trial_id) return show_trial(reader, options);
  const db::RunSummary run = reader.existing_run(options.run);
  const db::TrialOrder order = options.order == "number" ? db::TrialOrder::kNumber : db::TrialOrder::kObjective;
  const OutputFormat format = parse_format(options.format);
  print_tabular(std::cout, trial_list(reader.trials(run.id, order, options.top), format), format);
  return kExitOk;
}

}  // namespace

Command trials_command() {
  return {"trials", "List the trials of a run, best first, or show one trial's blocks, weights, behaviour profile and matches",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<TrialsOptions>();
            sub.add_option("--db", options->db_path, "The trial database (never created by this command)")
                ->required();
            auto* run = sub.add_option("--run", options->run, "The run, by name or id (see teamtune runs)");
            auto* top = bounded(sub.add_option("--top", options->top, "Only the first K trials of the order"), kRowCount);
            auto* order = sub.add_option("--order", options->order,
                                         "objective: highest first, failed last, ties by number; number: as run")
                              ->check(CLI::IsMember({"objective", "number"}))
                              ->capture_default_str();
            auto* trial = sub.add_option("--trial", options->trial_id, "One trial, by id: its blocks, weights and behaviour profile")
                              ->excludes(run)
                              ->excludes(top)
                              ->excludes(order);
            auto* matches = sub.add_flag("--matches", options->matches, "With --trial: also its matches")->needs(trial);
            sub.add_option("--beside", options->beside,
                           "With --trial: set its behaviour profile beside this trial's (by id; default: the run's "
                           "trial of the default weights, if it has one)")
                ->needs(trial);
            sub.add_flag("--profile", options->profile,
                         "With --trial --format csv: print the behaviour profile instead of the weights")
                ->needs(trial)
                ->excludes(matches);
            add_format_option(sub, options->format);
            return [options] { return run_trials(*options); };
          }};
}

}  // namespace teamtune::app
