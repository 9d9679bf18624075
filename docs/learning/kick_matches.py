#!/usr/bin/env python3
"""The table of docs/LEARNING.md, "The learned kick in matches", from the database
docs/learning/kick_matches.sh fills.

    python3 docs/learning/kick_matches.py DIR/kick-matches.db

Per run (opponent): each validation's mean goal difference with its 95 % interval, the
share of 0:0 draws, and the team's kicks, shot attempts and expected goals per match, and the opponent's kicks (the
match statistics, docs/FILE-FORMATS.md); against simple and chaser, mrb-learned minus mrb
over the same matches (equal positions are equal seeds and sides). The file is opened
read-only.
"""
import json
import math
import sqlite3
import sys


def goal_differences(db, run, label):
    rows = db.execute("SELECT m.position, m.goals_for - m.goals_against FROM matches m "
                      "JOIN validations v USING (validation_id) JOIN runs r ON r.run_id = v.run_id "
                      "WHERE r.name = ? AND v.label = ? ORDER BY m.position", (run, label)).fetchall()
    return dict(rows)


def interval(values):
    n = len(values)
    mean = sum(values) / n
    se = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1) / n) if n > 1 else float("nan")
    return f"{mean:+.3f} [{mean - 1.96 * se:+.3f}, {mean + 1.96 * se:+.3f}]"


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    db = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
    print("| opponent | team | matches | goal difference [95 % interval] | 0:0 | kicks | shot attempts | expected goals | opponent's kicks |")
    print("|---|---|---|---|---|---|---|---|---|")
    for opponent in ("mrb", "simple", "chaser"):
        run = f"vs-{opponent}"
        by_label = {label: goal_differences(db, run, label) for label in ("mrb", "mrb-learned")}
        for label, matches in by_label.items():
            if not matches:
                continue
            rows = db.execute("SELECT m.goals_for, m.goals_against, m.side, m.stats_json FROM matches m "
                              "JOIN validations v USING (validation_id) JOIN runs r ON r.run_id = v.run_id "
                              "WHERE r.name = ? AND v.label = ?", (run, label)).fetchall()
            goalless = sum(1 for g, a, _, _ in rows if g == 0 and a == 0)
            ours = [json.loads(stats)[side] for _, _, side, stats in rows]
            theirs = [json.loads(stats)["right" if side == "left" else "left"] for _, _, side, stats in rows]

            def per_match(key, teams=ours):
                return sum(team[key] for team in teams) / len(teams)
            print(f"| {opponent} | {label} | {len(matches)} | {interval(list(matches.values()))} | "
                  f"{100 * goalless / len(matches):.0f} % | {per_match('kicks'):.1f} | {per_match('shot_attempts'):.2f} | "
                  f"{per_match('expected_goals'):.2f} | {per_match('kicks', theirs):.1f} |")
        a, b = by_label["mrb-learned"], by_label["mrb"]
        common = sorted(a.keys() & b.keys())
        if len(common) > 1:
            print(f"| {opponent} | mrb-learned − mrb | {len(common)} | {interval([a[k] - b[k] for k in common])} | | | | | |")

if __name__ == "__main__":
    main()
