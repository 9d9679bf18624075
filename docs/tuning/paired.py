#!/usr/bin/env python3
"""Two validations of one run compared match by match (docs/TUNING.md, "Results").

    python3 docs/tuning/paired.py compare.db RUN LABEL_A LABEL_B [--from N]

Prints the mean goal difference +- standard error of validation A, of validation B, and of
A minus B over the same held-out matches (equal positions are equal seeds, opponents and
sides). `--from N` keeps the matches at positions N, N + 1, ... only (positions count from
1): from 101, a validation of 200 matches gives the 100 held-out matches after those of a
100-match validation.
The file is opened read-only.
"""
import argparse
import math
import sqlite3


def mean_and_standard_error(values):
    mean = sum(values) / len(values)
    variance = sum((v - mean) ** 2 for v in values) / (len(values) - 1)
    return mean, math.sqrt(variance / len(values))


def goal_differences(db, run, label, first):
    row = db.execute("SELECT v.validation_id FROM validations v JOIN runs r USING (run_id) "
                     "WHERE r.name = ? AND v.label = ?", (run, label)).fetchone()
    if row is None:
        raise SystemExit(f"paired.py: run '{run}' has no validation labelled '{label}'")
    rows = db.execute("SELECT position, seed, opponent, side, goals_for - goals_against FROM matches "
                      "WHERE validation_id = ? AND position >= ? ORDER BY position", (row[0], first))
    return {(position, seed, opponent, side): difference for position, seed, opponent, side, difference in rows}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("database")
    parser.add_argument("run")
    parser.add_argument("label_a")
    parser.add_argument("label_b")
    parser.add_argument("--from", dest="first", type=int, default=1)
    arguments = parser.parse_args()
    db = sqlite3.connect(f"file:{arguments.database}?mode=ro", uri=True)
    a = goal_differences(db, arguments.run, arguments.label_a, arguments.first)
    b = goal_differences(db, arguments.run, arguments.label_b, arguments.first)
    common = sorted(a.keys() & b.keys())
    if len(common) < 2:
        raise SystemExit("paired.py: the validations have fewer than 2 matches in common")
    for name, values in ((arguments.label_a, [a[k] for k in common]), (arguments.label_b, [b[k] for k in common]),
                         (f"{arguments.label_a} - {arguments.label_b}", [a[k] - b[k] for k in common])):
        mean, standard_error = mean_and_standard_error(values)
        print(f"{name}: {mean:+.3f} ± {standard_error:.3f} over {len(common)} matches")


if __name__ == "__main__":
    main()
