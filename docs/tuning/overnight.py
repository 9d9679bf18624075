#!/usr/bin/env python3
"""The table of the overnight experiment (docs/TUNING.md, "The overnight experiment").

    python3 docs/tuning/overnight.py DIR/overnight.db

For each tuning run (docs/tuning/overnight.sh): trials, matches played, the best trial and
its stored objective, and for each opponent the held-out mean goal difference of the
best weights and its paired difference from the default weights over the same matches
(same seeds and sides) with a 95 % interval (normal approximation, 1.96 standard errors).
The file is opened read-only.
"""
import math
import sqlite3
import sys

RUNS = ("cobyla", "cmaes", "cmaes-race")
OPPONENTS = ("mrb", "simple", "chaser")


def mean_and_standard_error(values):
    mean = sum(values) / len(values)
    variance = sum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(variance / len(values))


def held_out(db, opponent, label):
    """{(position, seed, side): goal difference} of the validation LABEL of run vs-OPPONENT."""
    rows = db.execute("SELECT m.position, m.seed, m.side, m.goals_for - m.goals_against FROM matches m "
                      "JOIN validations v USING (validation_id) JOIN runs r ON r.run_id = v.run_id "
                      "WHERE r.name = ? AND v.label = ?", ("vs-" + opponent, label)).fetchall()
    return {(position, seed, side): difference for position, seed, side, difference in rows}


def cell(best, default):
    common = sorted(best.keys() & default.keys())
    if len(common) < 2:
        return "(not validated)"
    tuned, _ = mean_and_standard_error([best[k] for k in common])
    difference, se = mean_and_standard_error([best[k] - default[k] for k in common])
    return (f"{tuned:+.3f}; {difference:+.3f} [{difference - 1.96 * se:+.3f}, {difference + 1.96 * se:+.3f}] "
            f"({len(common)})")


def main(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    defaults = {opponent: held_out(db, opponent, "default") for opponent in OPPONENTS}
    print("Held-out mean goal difference of the best weights; best - default over the same matches, "
          "95 % interval (matches):\n")
    print("| run | trials | matches | best trial (objective ± SE) | "
          + " | ".join(f"vs {opponent}" for opponent in OPPONENTS) + " |")
    print("|---|---|---|---|" + "---|" * len(OPPONENTS))
    def plain(differences):
        if len(differences) < 2:
            return "(not validated)"
        mean, se = mean_and_standard_error(list(differences.values()))
        return f"{mean:+.3f} ± {se:.3f} ({len(differences)})"
    row = " | ".join(plain(defaults[opponent]) for opponent in OPPONENTS)
    print(f"| default | | | | {row} |")
    for name in RUNS:
        run = db.execute("SELECT run_id FROM runs WHERE name = ?", (name,)).fetchone()
        if run is None:
            print(f"| `{name}` | (not run) |")
            continue
        trials, matches = db.execute(
            "SELECT (SELECT count(*) FROM trials WHERE run_id = ?), "
            "(SELECT count(*) FROM matches m JOIN trials t USING (trial_id) WHERE t.run_id = ?)",
            (run[0], run[0])).fetchone()
        best = db.execute("SELECT number, objective, standard_error, chosen FROM best_trial_per_run "
                          "WHERE run_id = ?", (run[0],)).fetchone()
        if best is None:
            print(f"| `{name}` | {trials} | {matches} | (no successful trial) |")
            continue
        chosen = ", race's choice" if best[3] else ""
        cells = " | ".join(cell(held_out(db, opponent, name), defaults[opponent]) for opponent in OPPONENTS)
        print(f"| `{name}` | {trials} | {matches} | {best[0]}{chosen}: {best[1]:.3f} ± {best[2]:.3f} | {cells} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: overnight.py OVERNIGHT_DATABASE")
    main(sys.argv[1])
