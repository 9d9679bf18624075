#!/usr/bin/env python3
"""The predictive validity of objectives (docs/TUNING.md, "Which objective").

    python3 docs/tuning/validity.py vectors DIR [--count 30] [--seed 1] [--sigma 0.7]
    python3 docs/tuning/validity.py table STUDY.db

`vectors` writes DIR/w01.json ... : the default weights and COUNT - 1 weight vectors spread
around them (every non-zero weight times exp(sigma z), z standard normal; each zero weight,
with probability 1/4, a uniform draw up to a quarter of its row's largest weight), from a
seeded generator, so the same command writes the same files.

`table` reads a study database in which every vector was validated against one opponent
per run (docs/tuning/validity.sh): each validation's first K matches (K = 16, 32) are its
training matches, the 200 after them its held-out matches. For each objective, opponent
and K it prints Spearman's rho between the vectors' K-match training objective and their
200-match held-out goal difference, as a Markdown table. The file is opened read-only.
"""
import json
import os
import math
import random
import sqlite3
import sys

TERMS = ("goals", "xg", "shots_on_target", "territory", "possession")
# the objectives compared: name -> weights of the per-match terms (tie_break: possession / (4K))
OBJECTIVES = {
    "goals": {"goals": 1},
    "goals + tie-break (legacy)": {"goals": 1, "tie_break": 1},
    "xg": {"xg": 1},
    "shots_on_target": {"shots_on_target": 1},
    "territory": {"territory": 1},
    "possession": {"possession": 1},
    "xg + goals/2": {"xg": 1, "goals": 0.5},
    "xg + territory": {"xg": 1, "territory": 1},
    "goals + xg + territory": {"goals": 1, "xg": 1, "territory": 1},
}
HELD_OUT = 200


def vectors(directory, count, seed, sigma):
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "..", "evaluator", "data", "default_weights.json")) as f:
        default = json.load(f)
    rng = random.Random(seed)
    os.makedirs(directory, exist_ok=True)
    for index in range(count):
        weights = json.loads(json.dumps(default))
        if index > 0:
            for situation, row in weights["weights"].items():
                top = max(row.values())
                for goal, value in row.items():
                    if value > 0:
                        row[goal] = value * math.exp(sigma * rng.gauss(0, 1))
                    elif rng.random() < 0.25:
                        row[goal] = rng.uniform(0, 0.25 * top)
        with open(os.path.join(directory, f"w{index + 1:02d}.json"), "w") as f:
            json.dump(weights, f, indent=1, sort_keys=True)
            f.write("\n")


MODEL_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "measure", "data",
                          "shot_quality.json")


def load_model():
    """The compiled-in shot-quality model's coefficients (measure/shot_quality.h)."""
    with open(MODEL_FILE) as f:
        return json.load(f)["coefficients"]


def shot_probability(model, shot):
    """measure::shot_features and ShotQualityModel::probability, on a stored attempt."""
    x = (1.0, math.log(max(shot["distance"], 0.1)), shot["angle"], min(shot["goalie_gap"], 10.0),
         float(shot["blockers"]), 1.0 if shot["on_target"] else 0.0, shot["elevation"] / 50.0)
    z = sum(b * v for b, v in zip(model, x))
    return 1.0 / (1.0 + math.exp(-z))


def expected_goals(model, stats, team):
    return sum(shot_probability(model, shot) for shot in stats.get("attempts", []) if shot["team"] == team)


def match_terms(side, goals_for, goals_against, stats, k, model):
    ours, theirs = ("left", "right") if side == "left" else ("right", "left")
    s = json.loads(stats)
    terms = {
        "goals": goals_for - goals_against,
        # from the stored attempts with today's model, whatever model the playing build had
        "xg": expected_goals(model, s, ours) - expected_goals(model, s, theirs),
        "shots_on_target": s[ours]["shots_on_target"] - s[theirs]["shots_on_target"],
        "territory": s[ours]["attacking_third"] - s[theirs]["attacking_third"],
        "possession": s[ours]["possession"] - s[theirs]["possession"],
    }
    terms["tie_break"] = terms["possession"] / (4 * k)
    return terms


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    result = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for position in range(i, j + 1):
            result[order[position]] = (i + j) / 2 + 1  # ties share their mean rank
        i = j + 1
    return result


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    ma, mb = sum(ra) / len(ra), sum(rb) / len(rb)
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    sa = math.sqrt(sum((x - ma) ** 2 for x in ra))
    sb = math.sqrt(sum((y - mb) ** 2 for y in rb))
    return cov / (sa * sb) if sa > 0 and sb > 0 else float("nan")


def table(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    model = load_model()
    runs = db.execute("SELECT run_id, name FROM runs ORDER BY run_id").fetchall()
    columns = []
    rho = {}
    ceilings = []
    for run_id, name in runs:
        validations = db.execute(
            "SELECT validation_id FROM validations WHERE run_id = ? ORDER BY validation_id", (run_id,)).fetchall()
        per_vector = []
        for (validation_id,) in validations:
            rows = db.execute(
                "SELECT side, goals_for, goals_against, stats_json FROM matches WHERE validation_id = ? "
                "ORDER BY position", (validation_id,)).fetchall()
            per_vector.append(rows)
        if len(per_vector) < 3:
            continue
        held_out = [sum(r[1] - r[2] for r in rows[32:32 + HELD_OUT]) / HELD_OUT for rows in per_vector]
        for k in (16, 32):
            column = f"{name} ({len(per_vector)}), K = {k}"
            columns.append(column)
            for objective, weights in OBJECTIVES.items():
                training = []
                for rows in per_vector:
                    values = []
                    for side, gf, ga, stats in rows[:k]:
                        terms = match_terms(side, gf, ga, stats, k, model)
                        values.append(sum(w * terms[t] for t, w in weights.items()))
                    training.append(sum(values) / k)
                rho[(objective, column)] = spearman(training, held_out)
        # how much there is to predict: the spread of the held-out values across vectors
        # against the noise of one vector's held-out mean
        per_match_sd = [math.sqrt(sum((r[1] - r[2] - h) ** 2 for r in rows[32:32 + HELD_OUT]) / (HELD_OUT - 1))
                        for rows, h in zip(per_vector, held_out)]
        noise = sum(per_match_sd) / len(per_match_sd) / math.sqrt(HELD_OUT)
        mean = sum(held_out) / len(held_out)
        spread = math.sqrt(sum((h - mean) ** 2 for h in held_out) / (len(held_out) - 1))
        goalless = sum(1 for rows in per_vector for r in rows if r[1] == 0 and r[2] == 0)
        matches = sum(len(rows) for rows in per_vector)
        ceilings.append((name, len(per_vector), mean, spread, noise, math.sqrt(max(0.0, spread ** 2 - noise ** 2)),
                         goalless / matches))
    print(f"Spearman's rho of the K-match training objective with the {HELD_OUT}-match held-out goal difference "
          "(weight vectors in brackets):\n")
    print("| objective | " + " | ".join(columns) + " |")
    print("|---|" + "---|" * len(columns))
    for objective in OBJECTIVES:
        print(f"| {objective} | " + " | ".join(f"{rho[(objective, c)]:+.2f}" for c in columns) + " |")
    print(f"\nThe held-out goal difference per match ({HELD_OUT} matches per vector): its mean over the vectors, "
          "its spread across them (SD), the standard error of one vector's mean, the spread left once that "
          "noise is taken out, and the share of matches that ended 0:0:\n")
    print("| opponent | vectors | mean | spread | SE of one vector | true spread | 0:0 |")
    print("|---|---|---|---|---|---|---|")
    for name, count, mean, spread, noise, true, goalless in ceilings:
        print(f"| {name} | {count} | {mean:+.3f} | {spread:.3f} | {noise:.3f} | {true:.3f} | {100 * goalless:.0f} % |")


def main(argv):
    if len(argv) >= 3 and argv[1] == "vectors":
        options = {"--count": "30", "--seed": "1", "--sigma": "0.7"}
        rest = argv[3:]
        for i in range(0, len(rest), 2):
            if rest[i] not in options or i + 1 >= len(rest):
                sys.exit(f"validity.py vectors: unknown or incomplete option {rest[i]}")
            options[rest[i]] = rest[i + 1]
        vectors(argv[2], int(options["--count"]), int(options["--seed"]), float(options["--sigma"]))
    elif len(argv) == 3 and argv[1] == "table":
        table(argv[2])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
