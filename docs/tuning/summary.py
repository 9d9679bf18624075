#!/usr/bin/env python3
"""One Markdown table row per tuning run of a trial database (docs/TUNING.md, "Results").

    python3 docs/tuning/summary.py compare.db

Columns: run name, trials, trial 1 (the start) and the best trial on the training seeds
(objective +- standard error), the held-out validations of the best trial and of the
default weights (mean goal difference +- standard error), and their paired difference
over the same held-out matches (same seeds and sides) +- its standard error. The file is
opened read-only.
"""
import math
import sqlite3
import sys


def mean_and_standard_error(values):
    mean = sum(values) / len(values)
    variance = sum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(variance / len(values))


def goal_differences(db, validation_id):
    rows = db.execute(
        "SELECT goals_for - goals_against FROM matches WHERE validation_id = ? ORDER BY position", (validation_id,))
    return [row[0] for row in rows]


def main(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    for run_id, name in db.execute("SELECT run_id, name FROM runs ORDER BY run_id").fetchall():
        validations = {label: (vid, objective, se) for vid, label, objective, se in db.execute(
            "SELECT validation_id, label, objective, standard_error FROM validations WHERE run_id = ?", (run_id,))}
        trials = db.execute("SELECT count(*) FROM trials WHERE run_id = ?", (run_id,)).fetchone()[0]
        if "best" not in validations or "default" not in validations:
            print(f"| `{name}` | {trials} | (not validated) |")
            continue
        start = db.execute("SELECT objective, standard_error FROM trials WHERE run_id = ? AND number = 1",
                           (run_id,)).fetchone()
        best = db.execute("SELECT number, objective, standard_error FROM best_trial_per_run WHERE run_id = ?",
                          (run_id,)).fetchone()
        tuned = goal_differences(db, validations["best"][0])
        default = goal_differences(db, validations["default"][0])
        difference, difference_se = mean_and_standard_error([a - b for a, b in zip(tuned, default)])
        print(f"| `{name}` | {trials} | {start[0]:.3f} ± {start[1]:.3f} | {best[1]:.3f} ± {best[2]:.3f} "
              f"(trial {best[0]}) | {validations['best'][1]:.2f} ± {validations['best'][2]:.2f} | "
              f"{validations['default'][1]:.2f} ± {validations['default'][2]:.2f} | "
              f"{difference:+.2f} ± {difference_se:.2f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: summary.py TRIAL_DATABASE")
    main(sys.argv[1])
