"""The convergence of every run, computed here from the raw trials table with Python's
sqlite3 (not from teamtune's reader or the best_so_far view): each trial's number and
objective (None for a failed trial), and the best so far, the running maximum of the
objective in trial order, a failed trial carrying the previous best. Prints
{run name: {"number": [...], "objective": [...], "best": [...]}} as JSON; floats print
exactly (repr)."""
import json
import sqlite3
import sys

con = sqlite3.connect(f"file:{sys.argv[1]}?mode=ro", uri=True)
curves = {}
for run_id, name in con.execute("SELECT run_id, name FROM runs ORDER BY run_id"):
    best = None
    curve = {"number": [], "objective": [], "best": []}
    for number, objective in con.execute(
        "SELECT number, objective FROM trials WHERE run_id = ? ORDER BY number", (run_id,)
    ):
        if objective is not None and (best is None or objective > best):
            best = objective
        curve["number"].append(number)
        curve["objective"].append(objective)
        curve["best"].append(best)
    curves[name] = curve
print(json.dumps(curves))
