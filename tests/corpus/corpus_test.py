#!/usr/bin/env python3
"""The bad-input corpus (docs/RELIABILITY.md): every case of cases.json run against the
real binary, each with its expected exit status and the words its message must contain.

    corpus_test.py [--without-reports] TEAMTUNE CORPUS_DIR

Exit 3 is kept for real bugs, so a case that exits with anything but 0, 1 or 2 fails
whatever it expects. An exit 2 must be one line on stderr beginning "teamtune: ", at
most 600 bytes (values in messages are shortened). Files a case names under
"unchanged" must be byte for byte as before, and those under "absent" must not exist
after it. The inputs too large or too odd to keep in the repository (100 000 levels of
nesting, a 1 MB value, a FIFO, damaged databases) are made here, in a fresh directory,
before the cases run; {F} in a case is files/, {W} that directory, {xFF} the byte 0xFF.
"""
import hashlib
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

MAX_MESSAGE_BYTES = 600


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def make_inputs(teamtune, work):
    """The generated inputs of the corpus."""
    with open(os.path.join(work, "deep.json"), "w") as f:
        f.write("[" * 100000 + "]" * 100000)
    with open(os.path.join(work, "long_value.json"), "w") as f:
        json.dump({"ball": {"zzz": "x" * 1_000_000}}, f)
    os.mkdir(os.path.join(work, "dir.json"))
    os.mkfifo(os.path.join(work, "fifo"))
    good = os.path.join(work, "good.db")
    subprocess.run([teamtune, "tune", "--db", good, "--run", "a", "--max-evals", "3", "--matches", "2",
                    "--half-seconds", "5", "--opponents", "chaser", "--validation-matches", "2", "--workers", "1",
                    "--quiet"], check=True)
    db = sqlite3.connect(good, isolation_level=None)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    root = db.execute("SELECT rootpage FROM sqlite_schema WHERE name = 'matches'").fetchone()[0]
    page_size = db.execute("PRAGMA page_size").fetchone()[0]
    db.close()
    # a damaged page: the root of the matches table, which every read of a trial's matches passes
    damaged = os.path.join(work, "damaged.db")
    shutil.copy(good, damaged)
    with open(damaged, "r+b") as f:
        f.seek((root - 1) * page_size + 8)
        block = bytearray(f.read(392))
        f.seek((root - 1) * page_size + 8)
        f.write(bytes(b ^ 0x5A for b in block))
    # stored JSON that does not parse, put in past the schema's CHECKs
    altered(good, os.path.join(work, "stats.db"), "PRAGMA ignore_check_constraints = ON",
            "UPDATE matches SET stats_json = '{\"left\": {,' WHERE trial_id = 1")
    altered(good, os.path.join(work, "zero.db"), "PRAGMA user_version = 0")
    altered(good, os.path.join(work, "names.db"), "UPDATE runs SET name = 'evil' || char(10, 27) || '[31mred' || "
            "char(9) || 'x' || char(13) WHERE name = 'a'")


def altered(original, copy, *statements):
    """A copy of the database `original` changed by `statements`, all in the file itself."""
    shutil.copy(original, copy)
    db = sqlite3.connect(copy, isolation_level=None)
    for statement in statements:
        db.execute(statement)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    db.close()


def check(case, teamtune, files, work):
    """The problems of one case, as lines (none when it holds)."""
    expand = lambda text: text.replace("{F}", files).replace("{W}", work)
    # {xFF} stands for the byte 0xFF, which JSON text cannot hold: an argument that is not UTF-8
    arguments = [expand(a).encode().replace(b"{xFF}", b"\xff") for a in case["args"]]
    watched = [expand(p) for p in case.get("unchanged", [])]
    before = {path: sha256(path) for path in watched}
    try:
        run = subprocess.run([teamtune.encode()] + arguments, capture_output=True, timeout=case.get("timeout", 60))
    except subprocess.TimeoutExpired:
        return ["did not end within %s s" % case.get("timeout", 60)]
    err = run.stderr.decode("utf-8", "replace")
    out = run.stdout.decode("utf-8", "replace")
    problems = []
    if run.returncode not in (0, 1, 2):
        problems.append("exit %d (only 0, 1 and 2 are for inputs; 3 and signals are bugs)" % run.returncode)
    if run.returncode != case["exit"]:
        problems.append("exit %d, expected %d" % (run.returncode, case["exit"]))
    if "internal error" in err:
        problems.append("an internal error")
    stream = out if case.get("stream") == "out" else err
    for word in case.get("words", []):
        if expand(word) not in stream:
            problems.append("the %s lacks %r" % ("output" if case.get("stream") == "out" else "message", expand(word)))
    if run.returncode == 2:
        if err.count("\n") != 1 or not err.startswith("teamtune: "):
            problems.append("exit 2 must say one line beginning 'teamtune: '")
        if len(run.stderr) > MAX_MESSAGE_BYTES:
            problems.append("a message of %d bytes (at most %d)" % (len(run.stderr), MAX_MESSAGE_BYTES))
    if case.get("plain_output") and any(c < 0x20 and c != 0x0A for c in run.stdout):
        problems.append("control characters reached the output")
    for path in watched:
        if sha256(path) != before[path]:
            problems.append("changed " + path)
    for path in case.get("absent", []):
        if os.path.exists(expand(path)):
            problems.append("created " + expand(path))
    if problems:
        problems.append("stderr: " + err.strip()[:MAX_MESSAGE_BYTES])
    return problems


def main():
    arguments = sys.argv[1:]
    without_reports = "--without-reports" in arguments
    arguments = [a for a in arguments if a != "--without-reports"]
    teamtune, corpus = os.path.abspath(arguments[0]), os.path.abspath(arguments[1])
    with open(os.path.join(corpus, "cases.json")) as f:
        cases = json.load(f)
    if without_reports:  # the report and replay commands say only that they are not built
        cases = [c for c in cases if c["args"][0] not in ("report", "replay")]
    files = os.path.join(corpus, "files")
    failed = 0
    with tempfile.TemporaryDirectory(prefix="teamtune-corpus-") as work:
        make_inputs(teamtune, work)
        for case in cases:
            problems = check(case, teamtune, files, work)
            if problems:
                failed += 1
                print("FAIL %s: %s" % (case["name"], "; ".join(problems)))
            else:
                print("ok   %s" % case["name"])
    print("%d of %d cases hold" % (len(cases) - failed, len(cases)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
