// report_data(): reads the runs of a trial database into the JSON object the page embeds.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>
#include <unordered_set>

#include "base/files.h"
#include "base/statistics.h"
#include "base/text.h"
#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "reports/importance.h"
#include "reports/report.h"
#include "tuner/objective.h"
#include "analysis/profile.h"
#include "tuner/run_config.h"
#include "tuner/stopping_rules.h"
#include "analysis/screen.h"
#include "analysis/sweep.h"
#include "tuner/terms.h"

namespace teamtune::reports {
namespace {

using json = nlohmann::json;

json optional_number(const auto& value) { return value ? json(*value) : json(nullptr); }

// A JSON column as stored, read as strictly as any input: a damaged value stops the
// report with one line naming the file, the row and the column (exit 2).
json stored_json(const std::string& text, const std::filesystem::path& file, const std::string& where) {
  return base::parse_json_text(text, file.string() + ": " + where);
}

// The stored run config, read by the tuner's own parser (tuner::RunConfig::from_json), so a
// field renamed in tuner/run_config.cpp fails here by name instead of silently emptying a
// column. A config it cannot read (an older or a foreign run) leaves the report to say so.
struct StoredConfig {
  json document;                          // as stored; its text when it is not JSON
  std::optional<tuner::RunConfig> typed;  // empty when it could not be read,
  std::string error;                      // ... and why, in one line
};

StoredConfig read_config(const db::RunDetail& detail, const std::filesystem::path& file) {
  const std::string source = "run " + std::to_string(detail.summary.id) + ": runs.config_json";
  StoredConfig config;
  // the schema's CHECK (json_valid(config_json)) keeps this from failing but in a damaged file
  config.document = stored_json(detail.config_json, file, source);
  try {
    config.typed = tuner::RunConfig::from_json(config.document, source);
  } catch (const std::exception& e) {
    // std::invalid_argument naming the key, or a json::exception the strict reader let
    // through: either way the report goes on with the reason instead of the settings
    config.error = e.what();
  }
  return config;
}

// what bounds the run's length: the stopping rules that are set
json budget_of(const tuner::StoppingRules& stopping) {
  json budget = json::object();
  tuner::visit_stopping_rules(stopping, [&budget](const char* key, const auto& rule, bool /*budget*/) {
    if (rule) budget[key] = *rule;
  });
  return budget;
}

// the summary's settings from the run config
json config_settings(const tuner::RunConfig& config) {
  json opponents = json::array();
  for (const agent::TeamSpec& team : config.opponents) opponents.push_back(team.name);
  json situations = json::array();
  for (const evaluator::TacticalSituation situation : config.situations) {
    situations.push_back(evaluator::situation_name(situation));
  }
  json goals = json::array();
  for (const evaluator::GoalId goal : config.goals) goals.push_back(evaluator::goal_name(goal));
  return {{"budget", budget_of(config.stopping)},
          {"opponents", std::move(opponents)},
          {"lower", config.lower},
          {"upper", config.upper},
          {"tuned_situations", std::move(situations)},
          {"tuned_goals", std::move(goals)},
          {"validation_matches", config.validation_matches}};
}

// catalogue names present in the data first, then the others alphabetically
std::vector<std::string> ordered_names(const std::vector<std::string>& catalogue, const std::set<std::string>& present) {
  std::vector<std::string> names;
  for (const std::string& name : catalogue) {
    if (present.contains(name) && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  for (const std::string& name : present) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

// one match from the tuned team's side, with its statistics (docs/FILE-FORMATS.md, MatchResult)
json match_stats_row(const db::MatchRow& match, const std::filesystem::path& file) {
  const std::string side(db::to_string(match.side));
  json row{{"opponent", match.opponent},
           {"side", side},
           {"seed", match.seed},
           {"goals_for", match.goals_for},
           {"goals_against", match.goals_against},
           {"goal_difference", match.goals_for - match.goals_against}};
  const json stats = stored_json(match.stats_json, file,
                                 "match of seed " + std::to_string(match.seed) + " against " + match.opponent + " (" +
                                     side + "): matches.stats_json");
  const json* team = nullptr;
  if (stats.is_object()) {
    const auto found = stats.find(side);
    if (found != stats.end() && found->is_object()) team = &*found;
  }
  for (const char* key : {"possession", "passes_attempted", "passes_completed", "shots", "kicks", "team_agreement",
                          "oracle_agreement"}) {
    json value = nullptr;
    if (team != nullptr) {
      const auto found = team->find(key);
      if (found != team->end() && found->is_number()) value = *found;
    }
    row[key] = value;
  }
  return row;
}

json match_group(const std::string& name, const std::string& kind, const std::vector<db::MatchRow>& matches,
                 const std::filesystem::path& file) {
  json rows = json::array();
  for (const db::MatchRow& match : matches) rows.push_back(match_stats_row(match, file));
  return {{"name", name}, {"kind", kind}, {"matches", std::move(rows)}};
}

// the 'weights' object of a weights file (docs/FILE-FORMATS.md), or the object itself
std::vector<db::TrialParam> weights_from_json(const json& document) {
  std::vector<db::TrialParam> values;
  if (!document.is_object()) return values;
  const auto inner = document.find("weights");
  const json& table = inner != document.end() && inner->is_object() ? *inner : document;
  for (const auto& [situation, goals] : table.items()) {
    if (!goals.is_object()) continue;
    for (const auto& [goal, value] : goals.items()) {
      if (value.is_number()) values.push_back({situation, goal, value.get<double>()});
    }
  }
  return values;
}

// The weights of every ok trial of a run as one dense table: trial x parameter.
struct WeightTable {
  std::vector<std::pair<std::string, std::string>> names;  // (situation, goal) per column
  std::map<std::pair<std::string, std::string>, std::size_t> column;
  std::map<std::int64_t, std::vector<double>> rows;        // trial id -> values, NaN when absent

  // One stored weight. A trial's weights come one after another, mostly in the columns'
  // order (every trial of a run has the same weights): then the next column is the one
  // after the previous value's, and no map is searched.
  void add(std::int64_t trial_id, std::string_view situation, std::string_view goal, double value) {
    if (row_ == nullptr || trial_id != row_id_) {
      row_ = &rows[trial_id];
      row_id_ = trial_id;
      next_ = 0;
    }
    std::size_t c = next_;
    if (c >= names.size() || names[c].first != situation || names[c].second != goal) {
      auto key = std::make_pair(std::string(situation), std::string(goal));
      auto found = column.find(key);
      if (found == column.end()) {
        found = column.emplace(key, names.size()).first;
        names.push_back(std::move(key));
      }
      c = found->second;
    }
    next_ = c + 1;
    if (row_->size() <= c) row_->resize(c + 1, std::numeric_limits<double>::quiet_NaN());
    (*row_)[c] = value;
  }

 private:
  std::vector<double>* row_ = nullptr;  // the row of the latest value's trial
  std::int64_t row_id_ = 0;
  std::size_t next_ = 0;                // the column after the latest value's
};

// situations x goals, null where a weight is absent
json weight_matrix(const std::vector<std::string>& situations, const std::vector<std::string>& goals,
                   const std::map<std::pair<std::string, std::string>, double>& values) {
  json matrix = json::array();
  for (const std::string& situation : situations) {
    json row = json::array();
    for (const std::string& goal : goals) {
      const auto found = values.find({situation, goal});
      row.push_back(found == values.end() ? json(nullptr) : json(found->second));
    }
    matrix.push_back(std::move(row));
  }
  return matrix;
}

std::map<std::pair<std::string, std::string>, double> trial_values(const WeightTable& table, std::int64_t trial_id) {
  std::map<std::pair<std::string, std::string>, double> values;
  const auto row = table.rows.find(trial_id);
  if (row == table.rows.end()) return values;
  for (std::size_t c = 0; c < row->second.size(); ++c) {
    if (!std::isnan(row->second[c])) values[table.names[c]] = row->second[c];
  }
  return values;
}

std::map<std::pair<std::string, std::string>, double> param_values(const std::vector<db::TrialParam>& params) {
  std::map<std::pair<std::string, std::string>, double> values;
  for (const db::TrialParam& param : params) values[{param.situation, param.goal}] = param.value;
  return values;
}

json trial_row(const db::TrialSummary& trial) {
  return {{"trial_id", trial.id},
          {"number", trial.number},
          {"objective", optional_number(trial.objective)},
          {"standard_error", optional_number(trial.standard_error)},
          {"status", std::string(db::to_string(trial.status))},
          {"matches", trial.match_count},
          {"wins", trial.wins},
          {"draws", trial.draws},
          {"losses", trial.losses},
          {"goals_for", trial.goals_for},
          {"goals_against", trial.goals_against},
          {"wall_seconds", trial.wall_seconds},
          {"finished_at", trial.finished_at},
          {"params_hash", base::hash_hex(trial.params_hash)}};
}

// higher objective first, ties to the earlier trial (the database's best_trial_per_run)
bool better(const db::TrialSummary& a, const db::TrialSummary& b) {
  if (*a.objective != *b.objective) return *a.objective > *b.objective;
  return a.number < b.number;
}

// A run's trials as read once, up to the last trial stored when the report reads the run:
// trials are never changed once stored, so this is one consistent picture even while the
// tuner goes on. Every section is derived from it.
struct RunTrials {
  std::vector<db::TrialSummary> all;            // in number order
  std::vector<const db::TrialSummary*> ok;      // the successful ones (with an objective), in number order
  std::vector<const db::TrialSummary*> ranked;  // `ok`, best first
  WeightTable weights;                          // of the `ok` trials
  const db::TrialSummary* chosen = nullptr;     // the final race's choice, when the run raced

  RunTrials() = default;
  // `ok` and `ranked` point into `all`: a move keeps its buffer, a copy would not
  RunTrials(RunTrials&&) = default;
  RunTrials(const RunTrials&) = delete;
  // the run's best: the final race's choice, else the highest objective
  const db::TrialSummary* best() const { return chosen != nullptr ? chosen : ranked.empty() ? nullptr : ranked.front(); }
};

RunTrials read_trials(const db::Reader& reader, std::int64_t run_id) {
  RunTrials trials;
  trials.all = reader.trials(run_id, db::TrialOrder::kNumber);
  for (const db::TrialSummary& trial : trials.all) {
    if (trial.status == db::TrialStatus::kOk && trial.objective) trials.ok.push_back(&trial);
  }
  trials.ranked = trials.ok;
  std::sort(trials.ranked.begin(), trials.ranked.end(),
            [](const db::TrialSummary* a, const db::TrialSummary* b) { return better(*a, *b); });
  std::unordered_set<std::int64_t> ok;
  for (const db::TrialSummary* trial : trials.ok) ok.insert(trial->id);
  reader.visit_run_weights(run_id, [&](std::int64_t trial_id, std::string_view situation, std::string_view goal, double value) {
    if (ok.count(trial_id) != 0) trials.weights.add(trial_id, situation, goal, value);
  });
  // every trial of a run is stored with the same weights; one without some of them (the
  // file changed by hand) is named as `reproduce` names it, not shown with holes
  for (const db::TrialSummary* trial : trials.ok) {
    const auto row = trials.weights.rows.find(trial->id);
    for (std::size_t c = 0; c < trials.weights.names.size(); ++c) {
      if (row == trials.weights.rows.end() || c >= row->second.size() || std::isnan(row->second[c])) {
        const auto& [situation, goal] = trials.weights.names[c];
        throw std::invalid_argument(reader.file().string() + ": trial " + std::to_string(trial->id) + ": weight " +
                                    situation + "." + goal + " is not stored");
      }
    }
  }
  const std::optional<db::RunSummary> run = reader.find_run(std::to_string(run_id));
  if (run && run->chosen && run->best_trial_id) {
    for (const db::TrialSummary* trial : trials.ok) {
      if (trial->id == *run->best_trial_id) trials.chosen = trial;
    }
  }
  return trials;
}

// The heatmap's rows and columns, which the importance and the top trials share.
struct WeightAxes {
  std::vector<std::string> situations;
  std::vector<std::string> goals;
};

// the weights the best trial is shown beside: the run's 'default' validation's, else the caller's
std::optional<ReferenceWeights> default_weights(const db::Reader& reader,
                                                const std::vector<db::StoredValidation>& validations,
                                                const ReportOptions& options) {
  std::optional<ReferenceWeights> found;
  for (const db::StoredValidation& validation : validations) {
    if (validation.label != "default") continue;
    if (!validation.weights_json.empty()) {
      const std::string where = "validation '" + validation.label + "': validations.weights_json";
      std::vector<db::TrialParam> values = weights_from_json(stored_json(validation.weights_json, reader.file(), where));
      if (!values.empty()) found = ReferenceWeights{std::move(values), "the weights of the run's 'default' validation"};
    } else if (validation.trial_id) {
      const std::string trial = std::to_string(*validation.trial_id);
      found = ReferenceWeights{reader.weights(*validation.trial_id), "the weights of trial " + trial + " (the 'default' validation)"};
    }
  }
  return found ? found : options.default_weights;
}

// every situation and goal the trials or the default have, in catalogue order
WeightAxes weight_axes(const WeightTable& weights, const std::optional<ReferenceWeights>& defaults,
                       const ReportOptions& options) {
  std::set<std::string> situations;
  std::set<std::string> goals;
  for (const auto& [situation, goal] : weights.names) {
    situations.insert(situation);
    goals.insert(goal);
  }
  if (defaults) {
    for (const db::TrialParam& param : defaults->values) {
      situations.insert(param.situation);
      goals.insert(param.goal);
    }
  }
  return {ordered_names(options.situation_order, situations), ordered_names(options.goal_order, goals)};
}

// wall time from the run's start to its end, or to its last trial while it runs
std::optional<double> elapsed_seconds(const db::RunSummary& run, const RunTrials& trials) {
  const std::optional<std::string> end = run.ended_at       ? run.ended_at
                                         : trials.all.empty() ? std::nullopt
                                                              : std::optional<std::string>(trials.all.back().finished_at);
  if (!end) return std::nullopt;
  const auto from = base::utc_epoch_seconds(run.started_at);
  const auto to = base::utc_epoch_seconds(*end);
  if (!from || !to) return std::nullopt;
  return std::max(0.0, *to - *from);
}

// the run's figures, and the settings of its config when that could be read
json summary_section(const db::RunDetail& detail, const RunTrials& trials, const StoredConfig& config) {
  long long matches = 0;
  double trial_seconds = 0;
  for (const db::TrialSummary& trial : trials.all) {
    matches += trial.match_count;
    trial_seconds += trial.wall_seconds;
  }
  const db::TrialSummary* best = trials.best();
  json summary{{"trials", trials.all.size()},
             {"ok_trials", trials.ok.size()},
             {"failed_trials", trials.all.size() - trials.ok.size()},
             {"matches", matches},
             {"matches_per_trial", trials.all.empty() ? json(nullptr) : json(trials.all.front().match_count)},
             {"training_seeds", detail.seeds.size()},
             {"elapsed_seconds", optional_number(elapsed_seconds(detail.summary, trials))},
             {"trial_seconds", trial_seconds},
             {"best", best == nullptr ? json(nullptr) : trial_row(*best)}};
  if (config.typed) summary.update(config_settings(*config.typed));
  return summary;
}

// each trial, the best so far (the database's best_so_far view) and the standard error of
// the trial holding it, as columns
json convergence_section(const db::Reader& reader, std::int64_t run_id, const RunTrials& trials) {
  const int last_number = trials.all.empty() ? 0 : trials.all.back().number;
  std::vector<db::BestSoFarPoint> curve = reader.best_so_far(run_id);
  std::erase_if(curve, [last_number](const db::BestSoFarPoint& point) { return point.number > last_number; });
  json columns{{"number", json::array()},         {"objective", json::array()},   {"standard_error", json::array()},
               {"best_objective", json::array()}, {"best_standard_error", json::array()},
               {"best_number", json::array()},    {"status", json::array()}};
  const db::TrialSummary* leader = nullptr;
  std::size_t point = 0;
  for (const db::TrialSummary& trial : trials.all) {
    if (trial.objective && (leader == nullptr || *trial.objective > *leader->objective)) leader = &trial;
    columns["number"].push_back(trial.number);
    columns["objective"].push_back(optional_number(trial.objective));
    columns["standard_error"].push_back(optional_number(trial.standard_error));
    // the running maximum where the view has no row
    while (point < curve.size() && curve[point].number < trial.number) ++point;
    const bool stored = point < curve.size() && curve[point].number == trial.number;
    columns["best_objective"].push_back(stored             ? optional_number(curve[point].best_objective)
                                        : leader != nullptr ? json(*leader->objective)
                                                            : json(nullptr));
    columns["best_standard_error"].push_back(leader != nullptr ? optional_number(leader->standard_error) : json(nullptr));
    columns["best_number"].push_back(leader != nullptr ? json(leader->number) : json(nullptr));
    columns["status"].push_back(std::string(db::to_string(trial.status)));
  }
  return columns;
}

json heatmap_section(const RunTrials& trials, const WeightAxes& axes, const std::optional<ReferenceWeights>& defaults) {
  json heatmap{{"situations", axes.situations}, {"goals", axes.goals}, {"best", nullptr}, {"default", nullptr}};
  if (const db::TrialSummary* best = trials.best()) {
    heatmap["best"] = {{"trial_id", best->id},
                       {"number", best->number},
                       {"values", weight_matrix(axes.situations, axes.goals, trial_values(trials.weights, best->id))}};
  }
  if (defaults) {
    heatmap["default"] = {{"source", defaults->source},
                          {"values", weight_matrix(axes.situations, axes.goals, param_values(defaults->values))}};
  }
  return heatmap;
}

// Spearman's rho of each weight with the objective over the ok trials, in heatmap order
ImportanceResult importance_of(const RunTrials& trials, const WeightAxes& axes) {
  std::vector<std::pair<std::string, std::string>> names;
  for (const std::string& situation : axes.situations) {
    for (const std::string& goal : axes.goals) {
      if (trials.weights.column.contains({situation, goal})) names.emplace_back(situation, goal);
    }
  }
  std::vector<std::vector<double>> columns(names.size());
  std::vector<double> objectives;
  for (const db::TrialSummary* trial : trials.ok) objectives.push_back(*trial->objective);
  for (std::size_t p = 0; p < names.size(); ++p) {
    const std::size_t c = trials.weights.column.at(names[p]);
    for (const db::TrialSummary* trial : trials.ok) {
      const std::vector<double>& row = trials.weights.rows.at(trial->id);
      columns[p].push_back(c < row.size() ? row[c] : std::numeric_limits<double>::quiet_NaN());
    }
  }
  return parameter_importance(names, columns, objectives);
}

json importance_section(const RunTrials& trials, const WeightAxes& axes) {
  if (trials.ok.empty()) return nullptr;
  const ImportanceResult result = importance_of(trials, axes);
  json parameters = json::array();
  for (const ParameterImportance& parameter : result.parameters) {
    parameters.push_back({{"situation", parameter.situation},
                          {"goal", parameter.goal},
                          {"rho", optional_number(parameter.rho)},
                          {"min", parameter.min},
                          {"max", parameter.max}});
  }
  return {{"method", "spearman"},
          {"trials", result.trials},
          {"threshold", result.threshold},
          {"parameters", std::move(parameters)}};
}

// each validation on held-out seeds beside the validated trial's objective on the training seeds
json validations_section(const RunTrials& trials, const std::vector<db::StoredValidation>& validations) {
  std::map<std::int64_t, const db::TrialSummary*> by_id;
  for (const db::TrialSummary& trial : trials.all) by_id[trial.id] = &trial;
  json rows = json::array();
  for (const db::StoredValidation& validation : validations) {
    json row{{"validation_id", validation.id},
             {"label", validation.label},
             {"trial_id", validation.trial_id ? json(*validation.trial_id) : json(nullptr)},
             {"trial_number", nullptr},
             {"objective", validation.objective},
             {"standard_error", optional_number(validation.standard_error)},
             {"matches", validation.matches.size()},
             {"wall_seconds", validation.wall_seconds},
             {"finished_at", validation.finished_at},
             {"training_objective", nullptr},
             {"training_standard_error", nullptr}};
    const auto trial = validation.trial_id ? by_id.find(*validation.trial_id) : by_id.end();
    if (trial != by_id.end()) {
      row["trial_number"] = trial->second->number;
      row["training_objective"] = optional_number(trial->second->objective);
      row["training_standard_error"] = optional_number(trial->second->standard_error);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// the matches behind the best trial's objective and behind each validation
json match_stats_section(const db::Reader& reader, const RunTrials& trials,
                         const std::vector<db::StoredValidation>& validations) {
  json groups = json::array();
  if (const db::TrialSummary* best = trials.best()) {
    const std::optional<db::TrialDetail> detail = reader.trial(best->id);
    if (detail) {
      groups.push_back(match_group("best trial #" + std::to_string(best->number) + " · training", "training",
                                   detail->matches, reader.file()));
    }
  }
  for (const db::StoredValidation& validation : validations) {
    groups.push_back(match_group(validation.label + " · held-out", "held-out", validation.matches, reader.file()));
  }
  return groups;
}

json top_trials_section(const RunTrials& trials, const WeightAxes& axes, int top) {
  json rows = json::array();
  for (std::size_t k = 0; k < trials.ranked.size() && k < static_cast<std::size_t>(top); ++k) {
    json row = trial_row(*trials.ranked[k]);
    row["rank"] = k + 1;
    row["weights"] = weight_matrix(axes.situations, axes.goals, trial_values(trials.weights, trials.ranked[k]->id));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The objective the run maximises and, for each top trial, the mean of every term over
// its own matches (training block 0): which components moved the trials to the top.
json objective_section(const db::Reader& reader, const RunTrials& trials, const StoredConfig& config, int top) {
  json terms = json::array();
  if (config.typed) {
    for (int t = 0; t < tuner::kTermCount; ++t) {
      const double weight = config.typed->objective.weights[static_cast<std::size_t>(t)];
      if (weight != 0) terms.push_back({{"term", tuner::term_name(static_cast<tuner::Term>(t))}, {"weight", weight}});
    }
  }
  json rows = json::array();
  for (std::size_t k = 0; k < trials.ranked.size() && k < static_cast<std::size_t>(top); ++k) {
    const db::TrialSummary& trial = *trials.ranked[k];
    json means = json::object();
    for (const db::StoredBlock& block : reader.blocks(trial.id)) {
      if (block.kind == db::BlockKind::kTraining && block.block == 0) {
        means = stored_json(block.terms_json, reader.file(),
                            "trial " + std::to_string(trial.number) + ": trial_blocks.terms_json");
      }
    }
    rows.push_back({{"number", trial.number}, {"objective", optional_number(trial.objective)}, {"terms", means}});
  }
  return {{"text", config.typed ? json(config.typed->objective.text()) : json(nullptr)},
          {"terms", terms},
          {"trials", rows}};
}

// The race (docs/TUNING.md, "Racing"): the candidates that played more than their own
// block or were decided on, with their blocks and means and what the race made of them,
// and every decision in order. Null for a run that does not race.
json race_section(const db::Reader& reader, std::int64_t run_id, const RunTrials& trials, const StoredConfig& config) {
  if (!config.typed || !config.typed->race) return nullptr;
  const tuner::RaceRules& rules = *config.typed->race;
  json decisions = json::array();
  std::map<int, json> last;  // trial number -> the last decision about it
  for (const db::StoredEvent& event : reader.events(run_id)) {
    if (event.kind.rfind("race_", 0) != 0) continue;
    json detail =
        stored_json(event.detail_json, reader.file(), "event " + std::to_string(event.id) + ": events.detail_json");
    decisions.push_back({{"kind", event.kind}, {"at", event.at}, {"detail", detail}});
    if (detail.is_object() && detail.contains("trial") && detail["trial"].is_number_integer()) {
      last[detail["trial"].get<int>()] = {{"kind", event.kind}, {"detail", detail}};
    }
    // the incumbent a challenger replaced learns it too
    if (event.kind == "race_incumbent" && detail.is_object() && detail.contains("replaces") &&
        detail["replaces"].is_number_integer()) {
      last[detail["replaces"].get<int>()] = {{"kind", "race_replaced"}, {"detail", detail}};
    }
  }
  json candidates = json::array();
  int dropped = 0;
  for (const db::TrialSummary& trial : trials.all) {
    const auto decided = last.find(trial.number);
    if (decided != last.end() && decided->second["kind"] == "race_dropped") ++dropped;
    if (trial.training_blocks <= 1 && trial.final_blocks == 0 && decided == last.end()) continue;
    double training_sum = 0, final_sum = 0;
    int training_matches = 0, final_matches = 0;
    for (const db::StoredBlock& block : reader.blocks(trial.id)) {
      const bool final = block.kind == db::BlockKind::kFinal;
      (final ? final_sum : training_sum) += block.objective * block.match_count;
      (final ? final_matches : training_matches) += block.match_count;
    }
    candidates.push_back({{"number", trial.number},
                          {"trial_id", trial.id},
                          {"objective", optional_number(trial.objective)},
                          {"training_blocks", trial.training_blocks},
                          {"training_mean", training_matches > 0 ? json(training_sum / training_matches) : json(nullptr)},
                          {"final_blocks", trial.final_blocks},
                          {"final_mean", final_matches > 0 ? json(final_sum / final_matches) : json(nullptr)},
                          {"decision", decided != last.end() ? decided->second : json(nullptr)}});
  }
  return {{"rules",
           {{"level", rules.level},
            {"max_blocks", rules.max_blocks},
            {"final_candidates", rules.final_candidates},
            {"final_blocks", rules.final_blocks}}},
          {"dropped", dropped},
          {"candidates", candidates},
          {"decisions", decisions}};
}

json events_section(const db::Reader& reader, std::int64_t run_id) {
  json events = json::array();
  for (const db::StoredEvent& event : reader.events(run_id)) {
    events.push_back({{"kind", event.kind}, {"at", event.at}, {"detail", event.detail_json}});
  }
  return events;
}

// The best trial's behaviour profile over its own matches, beside the run's trial of the
// default weights when it has one (docs/ANALYSIS.md, "Behaviour profiles"). Null without
// a best trial or when its matches carry no profile.
json profile_section(const db::Reader& reader, const RunTrials& trials) {
  const db::TrialSummary* best = trials.best();
  if (best == nullptr) return nullptr;
  const std::optional<db::TrialDetail> detail = reader.trial(best->id);
  if (!detail) return nullptr;
  const std::string file = reader.file().string();
  const analysis::TrialProfile ours = analysis::profile_of(detail->matches, file + ": trial " + std::to_string(best->id));
  if (ours.matches == ours.matches_without) return nullptr;
  std::optional<analysis::TrialProfile> beside;
  json beside_number = nullptr;
  if (const auto other = analysis::beside_trial(reader, *best, std::nullopt)) {
    if (const auto found = reader.trial(other->id)) {
      beside = analysis::profile_of(found->matches, file + ": trial " + std::to_string(other->id));
      beside_number = found->summary.number;
    }
  }
  json rows = json::array();
  for (const analysis::ProfileRow& row : analysis::profile_rows(ours, beside ? &*beside : nullptr)) {
    rows.push_back({{"situation", row.situation},
                    {"kind", row.kind},
                    {"of_decisions", row.situation_share},
                    {"chosen", row.choice_share},
                    {"kicks", row.kicks},
                    {"success", optional_number(row.success)},
                    {"beside_of_decisions", optional_number(row.beside_situation_share)},
                    {"beside_chosen", optional_number(row.beside_choice_share)},
                    {"beside_kicks", optional_number(row.beside_kicks)},
                    {"beside_success", optional_number(row.beside_success)}});
  }
  return {{"trial_id", best->id},
          {"number", best->number},
          {"matches", ours.matches - ours.matches_without},
          {"beside_number", beside_number},
          {"beside_matches", beside ? json(beside->matches - beside->matches_without) : json(nullptr)},
          {"contrasts", beside ? json(analysis::profile_contrasts(ours, *beside)) : json::array()},
          {"rows", rows}};
}

json band_json(const base::Band& band) {
  return {{"mean", band.mean}, {"low", optional_number(band.low)}, {"high", optional_number(band.high)}};
}

// A sweep's points with their means and paired differences (analysis/sweep.h). Null for any
// other run.
json sweep_section(const db::Reader& reader, std::int64_t run_id, const StoredConfig& config) {
  if (!config.typed || !config.typed->is_sweep()) return nullptr;
  const tuner::RunConfig& run = *config.typed;
  json axes = json::array();
  for (const tuner::SweepAxis& axis : run.sweep) {
    axes.push_back({{"weight", tuner::weight_name(axis.situation, axis.goal)},
                    {"values", axis.values},
                    {"start", run.start.get(axis.situation, axis.goal)}});
  }
  const analysis::SweepResponse response = analysis::stored_sweep(reader, run_id, run);
  json points = json::array();
  for (const analysis::SweepPoint& p : response.points) {
    json values = json::object();
    json differences = json::object();
    for (std::size_t m = 0; m < p.measures.size(); ++m) {
      values[response.measures[m]] = band_json(p.measures[m]);
      if (p.differences[m]) differences[response.measures[m]] = band_json(*p.differences[m]);
    }
    points.push_back({{"number", p.number},
                      {"trial_id", p.trial_id},
                      {"x", p.x},
                      {"status", std::string(db::to_string(p.status))},
                      {"matches", p.matches},
                      {"measures", values},
                      {"differences", differences}});
  }
  return {{"axes", axes},
          {"points", points},
          {"reference", optional_number(response.reference)},
          {"measures", response.measures},
          {"objective", run.objective.text()},
          {"matches", run.matches},
          {"planned", run.sweep_points().size()}};
}

// A screen's effects per weight, highest mu* first (docs/ANALYSIS.md, "Screening"). Null
// for any other run.
json screen_section(const db::Reader& reader, std::int64_t run_id, const RunTrials& trials, const StoredConfig& config) {
  if (!config.typed || !config.typed->is_screen()) return nullptr;
  const tuner::RunConfig& run = *config.typed;
  json rows = json::array();
  for (const analysis::ScreenRow& row : analysis::stored_screen(reader, run_id, run)) {
    rows.push_back({{"rank", row.rank},
                    {"situation", row.situation},
                    {"goal", row.goal},
                    {"mu_star", row.effects.mu_star},
                    {"mu_star_se", row.effects.mu_star_se},
                    {"mu", row.effects.mu},
                    {"sigma", row.effects.sigma},
                    {"effects", row.effects.effects}});
  }
  return {{"trajectories", run.screen->trajectories},
          {"levels", run.screen->levels},
          {"weights", rows.size()},
          {"planned", run.stopping.max_evals.value_or(0)},
          {"played", trials.all.size()},
          {"matches", run.matches},
          {"objective", run.objective.text()},
          {"rows", rows}};
}

json run_data(const db::Reader& reader, std::int64_t run_id, const ReportOptions& options) {
  const std::optional<db::RunDetail> detail = reader.run_detail(run_id);
  if (!detail) throw std::invalid_argument(reader.file().string() + ": run " + std::to_string(run_id) + " vanished");
  const db::RunSummary& run = detail->summary;
  const RunTrials trials = read_trials(reader, run_id);
  const std::vector<db::StoredValidation> validations = reader.validations(run_id);
  const std::optional<ReferenceWeights> defaults = default_weights(reader, validations, options);
  const WeightAxes axes = weight_axes(trials.weights, defaults, options);
  const StoredConfig config = read_config(*detail, reader.file());
  json data{{"id", run.id},
          {"name", run.name},
          {"algorithm", run.algorithm},
          {"seed", run.seed},
          {"status", std::string(db::to_string(run.status))},
          {"git_commit", run.git_commit},
          {"started_at", run.started_at},
          {"ended_at", run.ended_at ? json(*run.ended_at) : json(nullptr)},
          {"last_trial_at", trials.all.empty() ? json(nullptr) : json(trials.all.back().finished_at)},
          {"config", config.document},
          {"summary", summary_section(*detail, trials, config)},
          {"convergence", convergence_section(reader, run_id, trials)},
          {"heatmap", heatmap_section(trials, axes, defaults)},
          {"importance", importance_section(trials, axes)},
          {"validations", validations_section(trials, validations)},
          {"match_stats", match_stats_section(reader, trials, validations)},
          {"top_trials", top_trials_section(trials, axes, options.top_trials)},
          {"objective", objective_section(reader, trials, config, options.top_trials)},
          {"race", race_section(reader, run_id, trials, config)},
          {"profile", profile_section(reader, trials)},
          {"sweep", sweep_section(reader, run_id, config)},
          {"screen", screen_section(reader, run_id, trials, config)},
          {"events", events_section(reader, run_id)}};
  // only a config that could not be read has one: the page says so and shows the stored text
  if (!config.typed) data["config_error"] = config.error;
  return data;
}

}  // namespace

json report_data(const db::Reader& reader, const ReportOptions& options) {
  if (options.top_trials < 1) {
    throw std::invalid_argument("--top " + std::to_string(options.top_trials) + ": must be at least 1");
  }
  std::vector<std::int64_t> run_ids;
  if (options.runs.empty()) {
    for (const db::RunSummary& run : reader.runs()) run_ids.push_back(run.id);
  } else {
    for (const std::string& name : options.runs) {
      const std::int64_t id = reader.existing_run(name).id;
      if (std::find(run_ids.begin(), run_ids.end(), id) == run_ids.end()) run_ids.push_back(id);
    }
  }
  json runs = json::array();
  for (const std::int64_t id : run_ids) runs.push_back(run_data(reader, id, options));
  return {{"format", "teamtune-report"},
          {"version", 1},
          {"database", reader.file().string()},
          {"generated_at", options.generated_at},
          {"many_trials", kManyTrials},
          {"runs", std::move(runs)}};
}

}  // namespace teamtune::reports
