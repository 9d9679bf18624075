// render_report(): the page around report_data()'s object. The text (summary, tables,
// weights) is written here, escaped; the charts are drawn in the browser by web/report.js
// with Vega-Lite from the same object, embedded as a JSON data island.
#include "reports/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "base/files.h"
#include "base/text.h"
#include "reports/assets.h"
#include "reports/html.h"

namespace teamtune::reports {
namespace {

using json = nlohmann::json;

std::string fixed(const json& value, int decimals) {
  return value.is_number() ? base::fixed_text(value.get<double>(), decimals) : std::string("–");
}

// "0.437 ± 0.112", the error left out when absent
std::string with_error(const json& value, const json& error, int decimals = 3) {
  if (!value.is_number()) return "–";
  std::string text = fixed(value, decimals);
  if (error.is_number()) text += " <span class=\"se\">± " + fixed(error, decimals) + "</span>";
  return text;
}

std::string duration(const json& seconds) {
  if (!seconds.is_number()) return "–";
  const double s = seconds.get<double>();
  if (s < 60) return fixed(s, 1) + " s";
  const long long total = std::llround(s);
  const long long hours = total / 3600;
  const long long minutes = (total % 3600) / 60;
  if (hours == 0) return std::to_string(minutes) + " min " + std::to_string(total % 60) + " s";
  if (hours < 48) return std::to_string(hours) + " h " + std::to_string(minutes) + " min";
  return std::to_string(hours / 24) + " d " + std::to_string(hours % 24) + " h";
}

std::string text(const json& value) {
  if (value.is_string()) return escape_html(value.get<std::string>());
  if (value.is_null()) return "–";
  return escape_html(value.dump(-1, ' ', false, json::error_handler_t::replace));
}

std::string count(const json& value) { return value.is_number() ? value.dump() : "–"; }

// object[key], null when absent: a run whose config could not be read has no settings
// from it in its summary (report_data.cpp)
const json& member(const json& object, const char* key) {
  static const json kAbsent;
  const auto found = object.find(key);
  return found == object.end() ? kAbsent : *found;
}

// every byte but the unreserved ones as %XX, for a data: URL
std::string percent_encode(const std::string& bytes) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if ((u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || (u >= '0' && u <= '9') || u == '-' || u == '_' ||
        u == '.' || u == '~') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

std::string run_anchor(const json& run) { return "run-" + run["id"].dump(); }

std::string chart(const std::string& kind, std::size_t run_index, const std::string& id, const std::string& label) {
  return "<div class=\"chart\" id=\"" + id + "\" data-chart=\"" + kind + "\" data-run=\"" + std::to_string(run_index) +
         "\" role=\"img\" aria-label=\"" + escape_html(label) + "\"></div>\n";
}

std::string empty_note(const std::string& message) { return "<p class=\"empty\">" + message + "</p>\n"; }

// a label and a value in the facts list; `value` is HTML
std::string fact(const std::string& label, const std::string& value) {
  return "<dt>" + label + "</dt><dd>" + value + "</dd>";
}

std::string budget_text(const json& budget) {
  if (!budget.is_object() || budget.empty()) return "–";
  std::string parts;
  for (const auto& [key, value] : budget.items()) {
    if (!parts.empty()) parts += ", ";
    if (key == "max_evals") {
      parts += text(value) + " evaluations";
    } else if (key == "max_matches") {
      parts += text(value) + " matches";
    } else if (key == "max_time_seconds") {
      parts += duration(value) + " of trials";
    } else {
      parts += "<code>" + escape_html(key) + "</code> " + text(value);
    }
  }
  return parts;
}

// a list of names as "a, b, c"; anything else as JSON
std::string names_text(const json& value) {
  if (!value.is_array()) return text(value);
  std::string names;
  for (const json& name : value) names += (names.empty() ? "" : ", ") + text(name);
  return names.empty() ? "–" : names;
}

std::string bounds_text(const json& summary) {
  const json& lower = member(summary, "lower");
  const json& upper = member(summary, "upper");
  if (!lower.is_number() || !upper.is_number()) return "–";
  return "[" + text(lower) + ", " + text(upper) + "] for every tuned weight, its row scaled by a power of two (docs/TUNING.md)";
}

// whether the run tunes every weight the heatmap shows (or does not say which it tunes)
bool tunes_all(const json& summary, const json& heatmap) {
  const json& situations = member(summary, "tuned_situations");
  const json& goals = member(summary, "tuned_goals");
  if (!situations.is_array() || !goals.is_array()) return true;
  const auto covers = [](const json& tuned, const json& shown) {
    for (const json& name : shown) {
      if (std::find(tuned.begin(), tuned.end(), name) == tuned.end()) return false;
    }
    return true;
  };
  return covers(situations, heatmap["situations"]) && covers(goals, heatmap["goals"]);
}

// the weights the run tunes, named when they are not all of them
std::string tuned_text(const json& summary, const json& heatmap) {
  const json& situations = member(summary, "tuned_situations");
  const json& goals = member(summary, "tuned_goals");
  if (!situations.is_array() || !goals.is_array()) return "–";
  const std::string size = std::to_string(situations.size()) + (situations.size() == 1 ? " situation × " : " situations × ") +
                           std::to_string(goals.size()) + (goals.size() == 1 ? " goal function" : " goal functions");
  if (tunes_all(summary, heatmap)) return "all " + size;
  return size + " <span class=\"se\">(" + names_text(situations) + " × " + names_text(goals) + ")</span>";
}

// the validation of a label, if the run has one
const json* validation(const json& run, const std::string& label) {
  for (const json& row : run["validations"]) {
    if (row["label"] == label) return &row;
  }
  return nullptr;
}

std::string summary_section(const json& run) {
  const json& s = run["summary"];
  const json& best = s["best"];
  const json& budget = member(s, "budget");
  std::string html = "<div class=\"block\" id=\"" + run_anchor(run) + "-summary\">\n<h3>Run summary</h3>\n<div class=\"cards\">\n";
  html += "<div class=\"card card-best\"><div class=\"label\">best objective</div><div class=\"value\">" +
          (best.is_null() ? std::string("–") : with_error(best["objective"], best["standard_error"])) +
          "</div><div class=\"sub\">" +
          (best.is_null() ? std::string(s["trials"].get<int>() == 0 ? "no trial yet" : "no trial succeeded")
                          : "trial #" + best["number"].dump() + " (id " + best["trial_id"].dump() + ") · " +
                                best["wins"].dump() + " won, " + best["draws"].dump() + " drawn, " +
                                best["losses"].dump() + " lost") +
          "</div></div>\n";
  std::string trials = count(s["trials"]);
  if (budget.is_object() && budget.contains("max_evals") && budget["max_evals"].is_number()) {
    trials += " <span class=\"of\">/ " + budget["max_evals"].dump() + "</span>";
  }
  html += "<div class=\"card\"><div class=\"label\">trials</div><div class=\"value\">" + trials +
          "</div><div class=\"sub\">" + count(s["failed_trials"]) + " failed · " + count(s["matches_per_trial"]) +
          " matches per trial</div></div>\n";
  html += "<div class=\"card\"><div class=\"label\">wall time</div><div class=\"value\">" +
          duration(s["elapsed_seconds"]) + "</div><div class=\"sub\">" + duration(s["trial_seconds"]) +
          " in trials · " + count(s["matches"]) + " matches</div></div>\n";
  html += "<div class=\"card\"><div class=\"label\">algorithm</div><div class=\"value\">" + text(run["algorithm"]) +
          "</div><div class=\"sub\">run seed " + text(run["seed"]) + "</div></div>\n";
  html += "<div class=\"card\"><div class=\"label\">status</div><div class=\"value\"><span class=\"status status-" +
          escape_html(run["status"].get<std::string>()) + "\">" + text(run["status"]) +
          "</span></div><div class=\"sub\">" +
          (run["ended_at"].is_null() ? "last trial " + text(run["last_trial_at"]) : "ended " + text(run["ended_at"])) +
          "</div></div>\n</div>\n";

  html += "<dl class=\"facts\">";
  html += fact("started", text(run["started_at"]));
  html += fact("ended", run["ended_at"].is_null() ? "– (last trial " + text(run["last_trial_at"]) + ")" : text(run["ended_at"]));
  const bool config_read = !run.contains("config_error");
  if (config_read) {
    html += fact("budget", budget_text(budget));
    html += fact("opponents", names_text(s["opponents"]));
  }
  html += fact("training seeds", count(s["training_seeds"]));
  if (config_read) {
    html += fact("tuned weights", tuned_text(s, run["heatmap"]));
    html += fact("bounds", bounds_text(s));
    html += fact("held-out matches", count(s["validation_matches"]));
  }
  html += fact("git commit", run["git_commit"].get<std::string>().empty() ? "–" : "<code>" + text(run["git_commit"]) + "</code>");
  html += "</dl>\n";
  // a config this teamtune cannot read: its settings are not guessed at, the reason and the
  // stored text are shown instead
  if (!config_read) {
    html += "<p class=\"warning config-error\">The run config could not be read, so its budget, opponents, tuned "
            "weights, bounds and held-out matches are not shown: " +
            text(run["config_error"]) + "</p>\n";
  }
  const json& config = run["config"];
  html += std::string(config_read ? "<details>" : "<details open>") + "<summary>run config (JSON" +
          (config_read ? "" : ", as stored") + ")</summary><pre class=\"config\">" +
          escape_html(config.is_string() ? config.get<std::string>()
                                         : config.dump(2, ' ', false, json::error_handler_t::replace)) +
          "</pre></details>\n";
  const json& events = run["events"];
  html += "<details><summary>events (" + std::to_string(events.size()) + ")</summary>";
  if (!events.empty()) {
    html += "<table class=\"small\"><thead><tr><th>at</th><th>event</th><th>detail</th></tr></thead><tbody>";
    for (const json& event : events) {
      html += "<tr><td>" + text(event["at"]) + "</td><td>" + text(event["kind"]) + "</td><td><code>" +
              text(event["detail"]) + "</code></td></tr>";
    }
    html += "</tbody></table>";
  }
  html += "</details>\n</div>\n";
  return html;
}

std::string weight_table(const json& heatmap, const json& values) {
  const json& situations = heatmap["situations"];
  const json& goals = heatmap["goals"];
  double largest = 0;
  for (const json& row : values) {
    for (const json& value : row) {
      if (value.is_number()) largest = std::max(largest, std::abs(value.get<double>()));
    }
  }
  std::string html = "<div class=\"scroll\"><table class=\"weights\"><thead><tr><th>situation \\ goal</th>";
  for (const json& goal : goals) html += "<th>" + text(goal) + "</th>";
  html += "</tr></thead><tbody>";
  for (std::size_t s = 0; s < situations.size(); ++s) {
    html += "<tr><th>" + text(situations[s]) + "</th>";
    for (std::size_t g = 0; g < goals.size(); ++g) {
      const json& value = values[s][g];
      if (!value.is_number()) {
        html += "<td class=\"absent\">–</td>";
        continue;
      }
      const double share = largest > 0 ? std::abs(value.get<double>()) / largest : 0;
      html += "<td style=\"--w:" + fixed(share, 3) + "\">" + fixed(value, 3) + "</td>";
    }
    html += "</tr>";
  }
  return html + "</tbody></table></div>";
}

// a weights file `teamtune match --left FILE.json` plays (docs/FILE-FORMATS.md)
std::string weights_file(const json& heatmap, const json& values) {
  json weights = json::object();
  for (std::size_t s = 0; s < heatmap["situations"].size(); ++s) {
    json row = json::object();
    for (std::size_t g = 0; g < heatmap["goals"].size(); ++g) {
      if (values[s][g].is_number()) row[heatmap["goals"][g].get<std::string>()] = values[s][g];
    }
    weights[heatmap["situations"][s].get<std::string>()] = std::move(row);
  }
  const json document{{"format", "teamtune-weights"}, {"version", 1}, {"weights", std::move(weights)}};
  return document.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string top_trials_section(const json& run) {
  const std::string anchor = run_anchor(run);
  const json& top = run["top_trials"];
  std::string html = "<div class=\"block\" id=\"" + anchor + "-top\">\n<h3>Top trials</h3>\n";
  if (top.empty()) return html + empty_note("No successful trial yet.") + "</div>\n";
  html += "<p class=\"note\">The " + std::to_string(top.size()) +
          " best trials by objective (ties to the earlier trial). <em>weights</em> opens a trial's weights below; "
          "<em>.json</em> saves them as a weights file that <code>teamtune match --left FILE.json</code> plays.</p>\n";
  html += "<div class=\"scroll\"><table class=\"trials\"><thead><tr><th>rank</th><th>trial</th><th>id</th>"
          "<th>objective ± SE</th><th>won</th><th>drawn</th><th>lost</th><th>goals</th><th>wall</th>"
          "<th>finished</th><th>weights</th></tr></thead><tbody>\n";
  for (const json& trial : top) {
    const std::string id = trial["trial_id"].dump();
    const std::string file = percent_encode(weights_file(run["heatmap"], trial["weights"]));
    html += "<tr><td>" + trial["rank"].dump() + "</td><td>#" + trial["number"].dump() + "</td><td>" + id +
            "</td><td class=\"num\">" + with_error(trial["objective"], trial["standard_error"]) + "</td><td>" +
            trial["wins"].dump() + "</td><td>" + trial["draws"].dump() + "</td><td>" + trial["losses"].dump() +
            "</td><td>" + trial["goals_for"].dump() + ":" + trial["goals_against"].dump() + "</td><td>" +
            duration(trial["wall_seconds"]) + "</td><td>" + text(trial["finished_at"]) +
            "</td><td><a class=\"weights-link\" href=\"#" + anchor + "-trial-" + id + "\">weights</a> · "
            "<a class=\"download\" download=\"trial-" + id + "-weights.json\" href=\"data:application/json;charset=utf-8," +
            file + "\">.json</a></td></tr>\n";
  }
  html += "</tbody></table></div>\n";
  for (const json& trial : top) {
    const std::string id = trial["trial_id"].dump();
    html += "<details class=\"trial-weights\" id=\"" + anchor + "-trial-" + id + "\"><summary>trial #" +
            trial["number"].dump() + " (id " + id + "), objective " +
            with_error(trial["objective"], trial["standard_error"]) + ", params hash <code>" +
            text(trial["params_hash"]) + "</code></summary>" + weight_table(run["heatmap"], trial["weights"]) +
            "<p class=\"note\">From the shell: <code>teamtune trials --db FILE --trial " + id + "</code></p></details>\n";
  }
  return html + "</div>\n";
}

// The objective's terms and the top trials' mean of each over their own matches.
std::string objective_section(const json& run) {
  const json& objective = run["objective"];
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-objective\">\n<h3>Objective and its components</h3>\n";
  if (objective["text"].is_null()) return html + empty_note("The run's objective is not known: its config could not be read.") + "</div>\n";
  html += "<p class=\"note\">The run maximises <code>" + text(objective["text"]) +
          "</code>: the mean over a trial's matches of the weighted terms (docs/TUNING.md, \"Objective\"). Below, each "
          "top trial's mean of every term over its own matches, from the tuned team's side.</p>\n";
  if (objective["trials"].empty()) return html + empty_note("No successful trial yet.") + "</div>\n";
  std::vector<std::string> names;
  for (const auto& [name, value] : objective["trials"][0]["terms"].items()) names.push_back(name);
  html += "<div class=\"scroll\"><table class=\"terms\"><thead><tr><th>trial</th><th>objective</th>";
  for (const std::string& name : names) html += "<th>" + name + "</th>";
  html += "</tr></thead><tbody>\n";
  for (const json& trial : objective["trials"]) {
    html += "<tr><td>#" + trial["number"].dump() + "</td><td class=\"num\">" + fixed(trial["objective"], 4) + "</td>";
    for (const std::string& name : names) {
      html += "<td class=\"num\">" + (trial["terms"].contains(name) ? fixed(trial["terms"][name], 4) : std::string("–")) + "</td>";
    }
    html += "</tr>\n";
  }
  return html + "</tbody></table></div>\n</div>\n";
}

// A sweep's response (docs/ANALYSIS.md, "Sweeps"): what it varies and its chart.
std::string sweep_section(const json& run, std::size_t index) {
  const json& sweep = run["sweep"];
  if (sweep.is_null()) return "";
  const std::string anchor = run_anchor(run);
  std::string axes;
  for (const json& axis : sweep["axes"]) {
    axes += (axes.empty() ? "" : " × ") + ("<code>" + text(axis["weight"]) + "</code> over " +
                                          std::to_string(axis["values"].size()) + " values from " +
                                          fixed(axis["values"].front(), 3) + " to " + fixed(axis["values"].back(), 3) +
                                          " (start " + fixed(axis["start"], 3) + ")");
  }
  std::string reference;
  for (const json& point : sweep["points"]) {
    if (point["number"] == sweep["reference"]) {
      reference = " (trial #" + point["number"].dump() + ", at " + fixed(point["x"][0], 3) + ", the played point nearest the start)";
    }
  }
  std::string html = "<div class=\"block\" id=\"" + anchor + "-sweep\">\n<h3>Sweep</h3>\n";
  html += "<p class=\"note\">" + axes + ", every other weight as in the start; " + std::to_string(sweep["points"].size()) +
          " of " + sweep["planned"].dump() + " points played, each on the same " + sweep["matches"].dump() +
          " matches. " +
          (sweep["axes"].size() == 1
               ? std::string("Per measure (the objective <code>") + text(sweep["objective"]) +
                     "</code> and its terms, from the tuned team's side): each point's mean difference per match to "
                     "the reference point" + reference + ", match by match on the same matches, with its 95 % "
                     "interval (1.96 standard errors of the paired differences); the dashed line marks the start "
                     "weight. Hover a point for its own mean."
               : std::string("The mean per match of the objective <code>") + text(sweep["objective"]) +
                     "</code> and of the goal difference at each grid point (hover for the 95 % interval).") +
          " docs/ANALYSIS.md, \"Sweeps\".</p>\n";
  if (sweep["points"].empty()) return html + empty_note("No point played yet.") + "</div>\n";
  return html + chart("sweep", index, anchor + "-chart-sweep", "sweep response") + "</div>\n";
}

// A screen's ranking (docs/ANALYSIS.md, "Screening"): the mu*-sigma plot and the table.
std::string screen_section(const json& run, std::size_t index) {
  const json& screen = run["screen"];
  if (screen.is_null()) return "";
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-screen\">\n<h3>Screening</h3>\n";
  html += "<p class=\"note\">Morris' elementary effects of " + screen["weights"].dump() + " weights: " +
          screen["trajectories"].dump() + " trajectories on a grid of " + screen["levels"].dump() + " levels, " +
          screen["played"].dump() + " of " + screen["planned"].dump() + " points played, each on the same " +
          screen["matches"].dump() + " matches, scored by <code>" + text(screen["objective"]) +
          "</code>. An effect is the change of the objective when one weight moves by the grid step, per unit of its "
          "range; <em>μ*</em>, the mean of its absolute values, ranks the weights, <em>σ</em>, their spread, tells "
          "interaction or a curved response (docs/ANALYSIS.md, \"Screening\").</p>\n";
  if (screen["rows"].empty()) return html + empty_note("No effect yet.") + "</div>\n";
  html += chart("screen", index, anchor + "-chart-screen", "mu* against sigma");
  html += "<div class=\"scroll\"><table class=\"screen\"><thead><tr><th>rank</th><th>situation</th><th>goal</th>"
          "<th>μ*</th><th>± SE</th><th>μ</th><th>σ</th><th>effects</th></tr></thead><tbody>\n";
  int shown = 0;
  for (const json& row : screen["rows"]) {
    if (++shown > 20) break;
    html += "<tr><td>" + row["rank"].dump() + "</td><td>" + text(row["situation"]) + "</td><td>" + text(row["goal"]) +
            "</td><td class=\"num\">" + fixed(row["mu_star"], 4) + "</td><td class=\"num\">" + fixed(row["mu_star_se"], 4) +
            "</td><td class=\"num\">" + fixed(row["mu"], 4) + "</td><td class=\"num\">" + fixed(row["sigma"], 4) +
            "</td><td class=\"num\">" + row["effects"].dump() + "</td></tr>\n";
  }
  return html + "</tbody></table></div>\n<p class=\"note\">The first 20 of " + screen["weights"].dump() +
         "; all of them: <code>teamtune screen --db FILE --run " + text(run["name"]) +
         " --results --format csv</code>.</p>\n</div>\n";
}

// The best trial's behaviour profile beside the default weights' (the run's trial of them).
std::string profile_section(const json& run) {
  const json& profile = run["profile"];
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-profile\">\n<h3>Behaviour: best trial beside the default</h3>\n";
  if (profile.is_null()) {
    return html + empty_note("No behaviour profile: no best trial yet, or its matches were stored before profiles existed.") +
           "</div>\n";
  }
  const bool beside = !profile["beside_number"].is_null();
  html += "<p class=\"note\">What the tuned team's field players chose in each tactical situation over best trial #" +
          profile["number"].dump() + "'s " + profile["matches"].dump() + " matches" +
          (beside ? ", beside trial #" + profile["beside_number"].dump() + " (the default weights, the same seeds)"
                  : std::string(" (no trial of this run plays the default weights)")) +
          ". <em>of decisions</em>: the situation's share of all decisions; <em>chosen</em>: the kind's share of the "
          "situation's decisions; <em>success</em>: of the kicks made under it, shots on target, else the ball kept by "
          "the team (docs/ANALYSIS.md, \"Behaviour profiles\").</p>\n";
  if (!profile["contrasts"].empty()) {
    html += "<ul class=\"contrasts\">";
    for (const json& line : profile["contrasts"]) html += "<li>" + text(line) + "</li>";
    html += "</ul>\n";
  }
  html += "<div class=\"scroll\"><table class=\"profile\"><thead><tr><th>situation</th><th>kind</th>"
          "<th>of decisions</th><th>chosen</th><th>kicks</th><th>success</th>";
  if (beside) html += "<th>default: of decisions</th><th>chosen</th><th>kicks</th><th>success</th>";
  html += "</tr></thead><tbody>\n";
  const auto share = [](const json& value) { return value.is_number() ? fixed(value.get<double>() * 100, 1) + " %" : std::string("–"); };
  for (const json& row : profile["rows"]) {
    html += "<tr><td>" + text(row["situation"]) + "</td><td>" + text(row["kind"]) + "</td><td class=\"num\">" +
            share(row["of_decisions"]) + "</td><td class=\"num\">" + share(row["chosen"]) + "</td><td class=\"num\">" +
            count(row["kicks"]) + "</td><td class=\"num\">" + share(row["success"]) + "</td>";
    if (beside) {
      html += "<td class=\"num\">" + share(row["beside_of_decisions"]) + "</td><td class=\"num\">" +
              share(row["beside_chosen"]) + "</td><td class=\"num\">" + count(row["beside_kicks"]) +
              "</td><td class=\"num\">" + share(row["beside_success"]) + "</td>";
    }
    html += "</tr>\n";
  }
  return html + "</tbody></table></div>\n<p class=\"note\">From the shell: <code>teamtune trials --db FILE --trial " +
         profile["trial_id"].dump() + "</code> (CSV: <code>--format csv --profile</code>).</p>\n</div>\n";
}

// What the race made of a candidate, in words.
std::string race_fate(const json& candidate) {
  const json& decision = candidate["decision"];
  if (decision.is_null()) {
    return candidate["final_blocks"].get<int>() > 0 ? "in the final race to the end, behind the winner"
                                                    : "played the incumbent's blocks; not better on their mean";
  }
  const std::string kind = decision["kind"];
  const json& d = decision["detail"];
  const auto comparison = [&](const char* other) {
    return " #" + d[other].dump() + " by " + fixed(d["mean_difference"], 3) + " ± " + fixed(d["standard_error"], 3) +
           " per match over " + d["matches"].dump() + " paired matches (upper bound " + fixed(d["upper_bound"], 3) +
           " < 0 at level " + fixed(d["level"], 2) + ")";
  };
  if (kind == "race_dropped") return "dropped: worse than the incumbent" + comparison("incumbent");
  if (kind == "race_final_dropped") return "out of the final race: worse than the leader" + comparison("leader");
  if (kind == "race_final_winner") {
    return "<strong>chosen</strong>: the final race's winner, mean " + fixed(d["final_mean"], 3) + " over " +
           d["final_matches"].dump() + " fresh matches";
  }
  if (kind == "race_replaced") {
    return "incumbent until #" + d["trial"].dump() + " beat it by " + fixed(d["mean_difference"], 3) + " over " +
           d["matches"].dump() + " paired matches";
  }
  if (kind == "race_incumbent") {
    return d["replaces"].is_null() ? std::string("the first incumbent")
                                   : "became the incumbent, better than #" + d["replaces"].dump() + " by " +
                                         fixed(d["mean_difference"], 3) + " over " + d["matches"].dump() + " paired matches";
  }
  return kind;
}

std::string race_section(const json& run) {
  const json& race = run["race"];
  if (race.is_null()) return "";
  const std::string anchor = run_anchor(run);
  const json& rules = race["rules"];
  std::string html = "<div class=\"block\" id=\"" + anchor + "-race\">\n<h3>The race</h3>\n";
  html += "<p class=\"note\">Challengers meet the incumbent on the seed blocks both have played (a paired one-sided t "
          "test at level " + fixed(rules["level"], 2) + "); the incumbent plays up to " + rules["max_blocks"].dump() +
          " training blocks; up to " + rules["final_candidates"].dump() + " candidates race on up to " +
          rules["final_blocks"].dump() + " fresh blocks at the end, and the winner is the run's best (docs/TUNING.md, "
          "\"Racing\"). " + race["dropped"].dump() + " trials were dropped after their own block or a few more.</p>\n";
  if (race["candidates"].empty()) return html + empty_note("No trial has raced yet.") + "</div>\n";
  html += "<div class=\"scroll\"><table class=\"race\"><thead><tr><th>trial</th><th>own objective</th>"
          "<th>training blocks</th><th>training mean</th><th>final blocks</th><th>final mean</th><th>the race</th>"
          "</tr></thead><tbody>\n";
  for (const json& c : race["candidates"]) {
    html += "<tr><td>#" + c["number"].dump() + "</td><td class=\"num\">" + fixed(c["objective"], 3) + "</td><td>" +
            c["training_blocks"].dump() + "</td><td class=\"num\">" + fixed(c["training_mean"], 3) + "</td><td>" +
            c["final_blocks"].dump() + "</td><td class=\"num\">" + fixed(c["final_mean"], 3) + "</td><td>" +
            race_fate(c) + "</td></tr>\n";
  }
  return html + "</tbody></table></div>\n</div>\n";
}

std::string validation_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-validation\">\n<h3>Training vs held-out validation</h3>\n";
  const json& rows = run["validations"];
  if (rows.empty()) {
    return html +
           empty_note("No validation stored for this run. The tuner validates the best and the default weights on "
                      "held-out seeds at the end of a run; <code>teamtune validate</code> does it on demand.") +
           "</div>\n";
  }
  html += "<p class=\"note\">Each set of weights on the run's training seeds (its trial's objective) and on "
          "held-out seeds the tuner never saw, mean goal difference ± standard error. A best trial whose "
          "held-out value falls far below its training value was partly lucky on the training seeds.</p>\n";
  html += chart("validation", index, anchor + "-chart-validation", "training and held-out objectives");
  html += "<div class=\"scroll\"><table><thead><tr><th>validation</th><th>trial</th><th>training ± SE</th>"
          "<th>held-out ± SE</th><th>matches</th><th>wall</th><th>finished</th></tr></thead><tbody>";
  for (const json& row : rows) {
    html += "<tr><td>" + text(row["label"]) + "</td><td>" +
            (row["trial_number"].is_null() ? std::string(row["trial_id"].is_null() ? "weights file" : "id " + row["trial_id"].dump())
                                           : "#" + row["trial_number"].dump()) +
            "</td><td class=\"num\">" + with_error(row["training_objective"], row["training_standard_error"]) +
            "</td><td class=\"num\">" + with_error(row["objective"], row["standard_error"]) + "</td><td>" +
            row["matches"].dump() + "</td><td>" + duration(row["wall_seconds"]) + "</td><td>" +
            text(row["finished_at"]) + "</td></tr>";
  }
  return html + "</tbody></table></div>\n</div>\n";
}

// the run's own links to its sections, those it has
std::string run_nav(const json& run) {
  const std::string anchor = run_anchor(run);
  return "<nav class=\"local\"><a href=\"#" + anchor + "-summary\">summary</a><a href=\"#" + anchor +
         "-convergence\">convergence</a><a href=\"#" + anchor + "-weights\">weights</a><a href=\"#" + anchor +
         "-importance\">importance</a><a href=\"#" + anchor + "-validation\">held-out</a><a href=\"#" + anchor +
         "-matches\">match statistics</a><a href=\"#" + anchor + "-top\">top trials</a><a href=\"#" + anchor +
         "-objective\">objective</a>" + (run["race"].is_null() ? std::string() : "<a href=\"#" + anchor + "-race\">race</a>") +
         "<a href=\"#" + anchor + "-profile\">behaviour</a>" +
         (run["sweep"].is_null() ? std::string() : "<a href=\"#" + anchor + "-sweep\">sweep</a>") +
         (run["screen"].is_null() ? std::string() : "<a href=\"#" + anchor + "-screen\">screening</a>") + "</nav>\n";
}

std::string convergence_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  const json& summary = run["summary"];
  std::string html = "<div class=\"block\" id=\"" + anchor + "-convergence\">\n<h3>Convergence</h3>\n";
  if (summary["trials"].get<int>() == 0) {
    html += empty_note("No trial stored yet.");
  } else {
    const bool many = summary["trials"].get<int>() > kManyTrials;
    const json& objective = run["objective"]["text"];
    html += "<p class=\"note\">Every trial's objective (" +
            (objective.is_string() ? "<code>" + text(objective) + "</code>, " : std::string()) +
            "the mean of its terms over the trial's matches) with its standard "
            "error over the trial's matches, and the best so far with the standard error of the trial holding it; "
            "dots on the best-so-far line mark the trials that took the lead. Failed trials have no objective and are "
            "marked by crosses at the bottom." +
            std::string(many ? " With more than " + std::to_string(kManyTrials) +
                                   " trials the per-trial error bars are left out: hover a trial for its standard error."
                             : "") +
            "</p>\n";
    html += chart("convergence", index, anchor + "-chart-convergence", "objective per trial and best so far");
  }
  return html + "</div>\n";
}

std::string weights_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  const json& heatmap = run["heatmap"];
  std::string html = "<div class=\"block\" id=\"" + anchor + "-weights\">\n<h3>Weights: best trial beside the default</h3>\n";
  if (heatmap["best"].is_null() && heatmap["default"].is_null()) {
    html += empty_note("No weights to show.");
  } else {
    std::string note = "w(situation, goal) of equation (1), one row per tactical situation, one column per goal function; "
                       "both maps share one colour scale. ";
    note += heatmap["default"].is_null() ? std::string("No default weights are known for this run.")
                                         : "Default: " + text(heatmap["default"]["source"]) + ".";
    if (!heatmap["best"].is_null() && !heatmap["default"].is_null()) {
      note += " Below, the change best − default.";
    }
    if (!tunes_all(run["summary"], heatmap)) note += " Outlined cells: the weights this run tunes; the others stay fixed.";
    if (run.contains("config_error")) note += " Which weights the run tunes is not known: its config could not be read.";
    html += "<p class=\"note\">" + note + "</p>\n";
    html += chart("heatmap", index, anchor + "-chart-heatmap", "weight heatmaps");
  }
  return html + "</div>\n";
}

std::string importance_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-importance\">\n<h3>Parameter importance</h3>\n";
  const json& importance = run["importance"];
  bool any_correlation = false;
  if (!importance.is_null()) {
    for (const json& parameter : importance["parameters"]) any_correlation = any_correlation || parameter["rho"].is_number();
  }
  if (importance.is_null() || importance["trials"].get<int>() < 3) {
    html += empty_note("Needs at least 3 successful trials.");
  } else if (!any_correlation) {
    html += empty_note("No weight and the objective both varied over the run's " + importance["trials"].dump() +
                       " successful trials, so no weight can be associated with the objective.");
  } else {
    html += "<p class=\"note\">Spearman's rank correlation ρ of each weight with the objective over the run's " +
            importance["trials"].dump() + " successful trials (docs/REPORTS.md). Bars beyond the dashed lines (|ρ| > " +
            fixed(importance["threshold"], 2) +
            ") are unlikely under no association (about 5 %). A local search samples along its path, so ρ says which "
            "weights moved with the objective there, not what would happen everywhere; grey cells were not varied.</p>\n";
    html += chart("importance", index, anchor + "-chart-importance", "parameter importance");
  }
  return html + "</div>\n";
}

std::string match_stats_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  std::string html = "<div class=\"block\" id=\"" + anchor + "-matches\">\n<h3>Match statistics</h3>\n";
  bool any_matches = false;
  for (const json& group : run["match_stats"]) any_matches = any_matches || !group["matches"].empty();
  if (!any_matches) {
    html += empty_note("No matches stored.");
  } else {
    html += "<p class=\"note\">The tuned team's side of the best trial's training matches and of each validation's "
            "held-out matches: goal difference, possession (share of play-on time), completed passes, shots, team "
            "agreement (share of instants at which all field players held the same team action) and oracle "
            "agreement (share of decisions equal to the one on the noise-free state).</p>\n";
    html += chart("match-stats", index, anchor + "-chart-matches", "match statistic distributions");
  }
  return html + "</div>\n";
}

std::string run_section(const json& run, std::size_t index) {
  const std::string anchor = run_anchor(run);
  std::string html = "<section class=\"run\" id=\"" + anchor + "\">\n<h2><span class=\"kicker\">run " +
                     run["id"].dump() + "</span> <span class=\"run-name\">" + text(run["name"]) + "</span></h2>\n";
  html += run_nav(run);
  html += summary_section(run);
  html += sweep_section(run, index);
  html += screen_section(run, index);
  html += convergence_section(run, index);
  html += weights_section(run, index);
  html += importance_section(run, index);
  html += validation_section(run, index);
  html += match_stats_section(run, index);
  html += top_trials_section(run);
  html += objective_section(run);
  html += race_section(run);
  html += profile_section(run);
  return html + "</section>\n";
}

std::string compare_section(const json& runs) {
  std::string html = "<section class=\"compare\" id=\"compare\">\n<h2>Runs side by side</h2>\n";
  html += "<p class=\"note\">The best objective so far of each run against its trial number, and each run's best "
          "values. Runs on different seeds or opponents are not comparable value for value.</p>\n";
  html += chart("overlay", 0, "chart-overlay", "best so far of every run");
  html += "<div class=\"scroll\"><table><thead><tr><th>run</th><th>algorithm</th><th>status</th><th>trials</th>"
          "<th>best ± SE</th><th>best trial</th><th>held-out best ± SE</th><th>held-out default ± SE</th>"
          "<th>wall time</th></tr></thead><tbody>";
  for (const json& run : runs) {
    const json& best = run["summary"]["best"];
    const json* held_best = validation(run, "best");
    const json* held_default = validation(run, "default");
    html += "<tr><td><a href=\"#" + run_anchor(run) + "\">" + text(run["name"]) + "</a></td><td>" +
            text(run["algorithm"]) + "</td><td><span class=\"status status-" +
            escape_html(run["status"].get<std::string>()) + "\">" + text(run["status"]) + "</span></td><td>" +
            count(run["summary"]["trials"]) + "</td><td class=\"num\">" +
            (best.is_null() ? "–" : with_error(best["objective"], best["standard_error"])) + "</td><td>" +
            (best.is_null() ? "–" : "#" + best["number"].dump()) + "</td><td class=\"num\">" +
            (held_best ? with_error((*held_best)["objective"], (*held_best)["standard_error"]) : "–") +
            "</td><td class=\"num\">" +
            (held_default ? with_error((*held_default)["objective"], (*held_default)["standard_error"]) : "–") +
            "</td><td>" + duration(run["summary"]["elapsed_seconds"]) + "</td></tr>";
  }
  return html + "</tbody></table></div>\n</section>\n";
}

}  // namespace

std::string render_report(const json& data, const ServedPage* served) {
  const json& runs = data["runs"];
  std::string names;
  for (const json& run : runs) names += (names.empty() ? "" : ", ") + run["name"].get<std::string>();
  std::string html;
  html.reserve(2 << 20);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // nothing may leave the page: no fetches (a served page's to its own server only), no
  // images, fonts or frames from anywhere
  html += std::string("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; ") +
          (served != nullptr ? "connect-src 'self'; " : "") +
          "script-src 'unsafe-inline' 'unsafe-eval'; style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>teamtune report" + (names.empty() ? std::string() : " · " + escape_html(names)) + "</title>\n";
  html += "<style>\n" + std::string(assets::report_css()) + "</style>\n</head>\n<body>\n";
  html += "<header class=\"page\">\n<h1>teamtune report</h1>\n<p class=\"meta\">database <code>" +
          text(data["database"]) + "</code> · " + std::to_string(runs.size()) + (runs.size() == 1 ? " run" : " runs");
  if (!data["generated_at"].get<std::string>().empty()) html += " · written " + text(data["generated_at"]);
  html += "</p>\n<nav class=\"runs\">";
  if (runs.size() > 1) html += "<a href=\"#compare\">runs side by side</a>";
  for (const json& run : runs) {
    html += "<a href=\"#" + run_anchor(run) + "\">" + text(run["name"]) + "</a>";
  }
  html += "</nav>\n</header>\n<main>\n";
  if (served != nullptr) html += served->status_html;
  if (runs.empty()) html += empty_note("The database has no tuning run yet.");
  if (runs.size() > 1) html += compare_section(runs);
  for (std::size_t i = 0; i < runs.size(); ++i) html += run_section(runs[i], i);
  html += "</main>\n<footer>teamtune · charts by Vega " + std::string(assets::vega_version()) + ", Vega-Lite " +
          std::string(assets::vega_lite_version()) + ", vega-embed " + std::string(assets::vega_embed_version()) +
          " (BSD-3-Clause), inlined · " +
          (served != nullptr ? "served by teamtune serve · this page asks that server alone for updates"
                             : "this page makes no network requests") +
          "</footer>\n";
  html += "<noscript><p class=\"empty\">The charts need JavaScript; the tables above are complete without it.</p></noscript>\n";
  html += "<script type=\"application/json\" id=\"report-data\">" + script_json(data) + "</script>\n";
  html += "<script>" + inline_script(assets::vega_js()) + "</script>\n";
  html += "<script>" + inline_script(assets::vega_lite_js()) + "</script>\n";
  html += "<script>" + inline_script(assets::vega_embed_js()) + "</script>\n";
  html += "<script>" + inline_script(assets::report_js()) + "</script>\n";
  if (served != nullptr && !served->script.empty()) html += "<script>" + inline_script(served->script) + "</script>\n";
  html += "</body>\n</html>\n";
  return html;
}

WrittenReport write_report(const db::Reader& reader, const ReportOptions& options, const std::filesystem::path& file) {
  const json data = report_data(reader, options);
  const std::string html = render_report(data);
  base::write_file_atomically(file, html);
  WrittenReport written;
  written.runs = static_cast<int>(data["runs"].size());
  for (const json& run : data["runs"]) written.trials += run["summary"]["trials"].get<int>();
  written.bytes = html.size();
  return written;
}

}  // namespace teamtune::reports
