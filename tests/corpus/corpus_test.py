#!/usr/bin/env python3
"""The bad-input corpus (docs/RELIABILITY.md): every case of cases.json run against the
real binary, each with its expected exit status and the words its message must contain.

    corpus_test.py [--without-reports] TEAMTUNE CORPUS_DIR

Exit 3 is kept for real bugs, so a case that exits with anything but 0, 1 or 2 fails
whatever it expects. An exit 2 must be one line on stderr beginning "teamtune: ", at
most 600 bytes (values in messages are shortened). Files a case names under
"unchanged" must be byte for byte as before, those under "absent" must not exist after
it, and those under "kinds" must still be what they were (a character device, a FIFO,
a symbolic link). The inputs too large or too odd to keep in the repository (100 000
levels of nesting, a 1 MB value, FIFOs, links, damaged databases) are made here, in a
fresh directory, before the cases run; {F} in a case is files/, {W} that directory,
{xFF} the byte 0xFF. As root the runner also makes device nodes and a 400 KB tmpfs (a
full disk); a case that needs them ("needs": "root") is skipped, with the reason, where
they cannot be made. A case with "serve" starts `teamtune serve` on a free loopback port
and sends it requests, some from clients that trickle their request a byte every 100 ms.
"""
import hashlib
import http.client
import json
import os
import shutil
import socket
import sqlite3
import stat
import subprocess
import sys
import tempfile
import threading
import time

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
    # a trial without its weights (the file still passes integrity_check)
    altered(good, os.path.join(work, "noparams.db"), "DELETE FROM trial_params WHERE trial_id = 2")
    # outputs and inputs that are links and FIFOs
    os.symlink("good.db", os.path.join(work, "link.db"))
    os.symlink("missing.db", os.path.join(work, "dangling.db"))
    os.symlink("loop.db", os.path.join(work, "loop.db"))
    with open(os.path.join(work, "record_target.json"), "w") as f:
        f.write("{}")
    os.symlink("record_target.json", os.path.join(work, "record_link.json"))
    os.mkfifo(os.path.join(work, "out_fifo"))
    shutil.copy(os.path.join(os.path.dirname(os.path.abspath(__file__)), "files", "policy", "valid.json"),
                os.path.join(work, "approach.json"))
    os.link(os.path.join(work, "approach.json"), os.path.join(work, "approach_hard.json"))
    shutil.copy(good, os.path.join(work, "learn.db"))  # the cases that would write into the database
    with open(os.path.join(work, "learn_config.json"), "w") as f:
        f.write('{"task": {}}')
    return make_root_inputs(work)


def make_root_inputs(work):
    """Device nodes and a small file system, as root; the reason when they cannot be made."""
    if os.geteuid() != 0:
        return "not root: device nodes and a tmpfs need root"
    try:
        os.mknod(os.path.join(work, "null"), 0o666 | stat.S_IFCHR, os.makedev(1, 3))
        os.mknod(os.path.join(work, "full"), 0o666 | stat.S_IFCHR, os.makedev(1, 7))
        os.mknod(os.path.join(work, "disk"), 0o600 | stat.S_IFBLK, os.makedev(7, 0))
        os.mkdir(os.path.join(work, "small"))
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", os.path.join(work, "small")], check=True,
                       capture_output=True)
    except (OSError, subprocess.CalledProcessError) as e:
        return "cannot make device nodes or mount a tmpfs here (%s)" % e
    return None


def unmount_root_inputs(work):
    small = os.path.join(work, "small")
    if os.path.ismount(small):
        subprocess.run(["umount", "-l", small], check=False)


def altered(original, copy, *statements):
    """A copy of the database `original` changed by `statements`, all in the file itself."""
    shutil.copy(original, copy)
    db = sqlite3.connect(copy, isolation_level=None)
    for statement in statements:
        db.execute(statement)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    db.close()


KINDS = {"char": stat.S_ISCHR, "block": stat.S_ISBLK, "fifo": stat.S_ISFIFO, "link": stat.S_ISLNK}


def read_fifo(path, into):
    with open(path, "rb") as f:
        into.append(f.read())


def check(case, teamtune, files, work):
    """The problems of one case, as lines (none when it holds)."""
    expand = lambda text: text.replace("{F}", files).replace("{W}", work)
    if "serve" in case:
        return check_serve(case["serve"], teamtune, expand)
    # {xFF} stands for the byte 0xFF, which JSON text cannot hold: an argument that is not UTF-8
    arguments = [expand(a).encode().replace(b"{xFF}", b"\xff") for a in case["args"]]
    watched = [expand(p) for p in case.get("unchanged", [])]
    before = {path: sha256(path) for path in watched}
    fifo_read = []
    reader = None
    if "fifo_reader" in case:
        reader = threading.Thread(target=read_fifo, args=(expand(case["fifo_reader"]), fifo_read), daemon=True)
        reader.start()
    try:
        run = subprocess.run([teamtune.encode()] + arguments, capture_output=True, timeout=case.get("timeout", 60))
    except subprocess.TimeoutExpired:
        return ["did not end within %s s" % case.get("timeout", 60)]
    if reader is not None:
        reader.join(10)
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
        if os.path.lexists(expand(path)):
            problems.append("created " + expand(path))
    for path, kind in case.get("kinds", {}).items():
        if not os.path.lexists(expand(path)) or not KINDS[kind](os.lstat(expand(path)).st_mode):
            problems.append("%s is no longer a %s" % (expand(path), kind))
    if reader is not None and (not fifo_read or not fifo_read[0]):
        problems.append("nothing came through the FIFO")
    if problems:
        problems.append("stderr: " + err.strip()[:MAX_MESSAGE_BYTES])
    return problems


def trickle(port, seconds, kept):
    """A client that sends a request a byte every 100 ms; appends how long the server kept it."""
    start = time.monotonic()
    sock = socket.create_connection(("127.0.0.1", port))
    sock.setblocking(False)
    request = b"GET /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 1000 + b"\r\n\r\n"
    try:
        for i in range(len(request)):
            if time.monotonic() - start > seconds:
                break
            try:
                if sock.recv(4096) is not None:
                    break  # an answer (400) or the end: the server let go
            except BlockingIOError:
                pass
            sock.send(request[i:i + 1])
            time.sleep(0.1)
    except OSError:
        pass
    kept.append(time.monotonic() - start)
    sock.close()


def check_serve(serve, teamtune, expand):
    """A `teamtune serve` case: its requests answered as expected while clients trickle."""
    server = subprocess.Popen([teamtune, "serve", "--db", expand(serve["db"]), "--port", "0"], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE)
    problems = []
    try:
        line = server.stdout.readline().decode()
        if "http://127.0.0.1:" not in line:
            return ["serve did not start: " + line + server.stderr.read().decode()[:300]]
        port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
        kept = []
        tricklers = [threading.Thread(target=trickle, args=(port, 15, kept)) for _ in range(serve.get("trickle", 0))]
        for t in tricklers:
            t.start()
        time.sleep(0.5 if tricklers else 0)
        for request in serve["requests"]:
            connection = http.client.HTTPConnection("127.0.0.1", port, timeout=request.get("within", 10))
            try:
                connection.request("GET", request["path"], headers=request.get("headers", {}))
                response = connection.getresponse()
                # no more than the case allows, and a little: an answer of 800 MB is read no further
                limit = request.get("max_bytes", 1 << 24)
                body = response.read(limit + 1).decode("utf-8", "replace")
                if response.status != request["status"]:
                    problems.append("%s: status %d, expected %d" % (request["path"], response.status, request["status"]))
                for word in request.get("words", []):
                    if word not in body:
                        problems.append("%s: the body lacks %r" % (request["path"], word))
                if len(body) > limit:
                    problems.append("%s: more than %d bytes answered" % (request["path"], limit))
            except (OSError, http.client.HTTPException) as e:
                problems.append("%s: not answered within %s s (%s)" % (request["path"], request.get("within", 10), e))
            finally:
                connection.close()
            time.sleep(request.get("pause", 0))
        for t in tricklers:
            t.join()
        held = [k for k in kept if k >= 14]
        if held:
            problems.append("%d trickling clients kept their connection for 15 s" % len(held))
    finally:
        server.terminate()
        server.wait(10)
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
    skipped = 0
    with tempfile.TemporaryDirectory(prefix="teamtune-corpus-") as work:
        try:
            without_root = make_inputs(teamtune, work)
            for case in cases:
                if case.get("needs") == "root" and without_root:
                    skipped += 1
                    print("skip %s: %s" % (case["name"], without_root))
                    continue
                try:
                    problems = check(case, teamtune, files, work)
                except Exception as e:  # the runner's own trouble with what came back
                    problems = ["the runner failed on it: %r" % e]
                if problems:
                    failed += 1
                    print("FAIL %s: %s" % (case["name"], "; ".join(problems)))
                else:
                    print("ok   %s" % case["name"])
        finally:
            unmount_root_inputs(work)
    print("%d of %d cases hold%s" % (len(cases) - failed - skipped, len(cases),
                                     ", %d skipped" % skipped if skipped else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
