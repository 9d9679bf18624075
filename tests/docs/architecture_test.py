#!/usr/bin/python3
"""The folder stack of docs/ARCHITECTURE.md holds in the code.

Reads the table of docs/ARCHITECTURE.md (folder, what lives there, may depend on) and the
rules under it of the form "Only `PLACE` includes `<HEADER>`" and fails, naming file:line,
when
  - a folder's source file includes "other/..." of one of our folders that its row does
    not list (its own folder aside; tests/ and bench/ may include anything);
  - a row lists a folder that does not come before it in the table (an arrow up);
  - a folder with sources has no row, or a row names a folder that does not exist;
  - a file outside PLACE (and outside tests/, where the rule says its tests may) includes
    a header that a rule confines to PLACE.
The table is the one home of the stack: CMake's target links follow it, and this test
keeps the includes, which the compiler does not check, in line with it.

usage: architecture_test.py SOURCE_DIR              check the tree
       architecture_test.py --self-test SOURCE_DIR  show that the check can fail: run it on
                                                    a copy with a planted arrow up, a
                                                    confined header used elsewhere and an
                                                    unlisted folder
"""
import os
import re
import shutil
import sys
import tempfile

ROW = re.compile(r"^\| `([\w-]+)/` \| .* \| (.*) \|$")
RULE = re.compile(r"^- Only `([^`]+)`( \(and its tests\))? includes? (`<[^>]+>`(?:,? (?:and |or )?`<[^>]+>`)*)")
HEADER = re.compile(r"`<([^>]+)>`")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCE_ENDINGS = (".cpp", ".h", ".hpp", ".cc", ".in")
FREE = {"tests", "bench"}  # may use every folder
SKIPPED = {".git", "build", "node_modules", "docs", "cmake"}


def read_table(root):
    rows, rules = [], []
    path = os.path.join(root, "docs", "ARCHITECTURE.md")
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            m = ROW.match(line)
            if m:
                folder, uses = m.group(1), m.group(2)
                names = set(re.findall(r"\b([a-z]+)\b", re.sub(r"\(.*?\)", "", uses)))
                rows.append((folder, names, number))
                continue
            m = RULE.match(line)
            if m:
                rules.append((m.group(1), bool(m.group(2)), HEADER.findall(m.group(3)), number))
    return rows, rules


def source_files(root):
    for directory, subdirs, files in os.walk(root):
        rel_dir = os.path.relpath(directory, root)
        subdirs[:] = sorted(d for d in subdirs if d not in SKIPPED and not d.startswith("build")
                            and not (rel_dir == "." and d.startswith(".")))
        for name in sorted(files):
            if name.endswith(SOURCE_ENDINGS):
                yield os.path.relpath(os.path.join(directory, name), root)


def check(root):
    rows, rules = read_table(root)
    problems = []
    if not rows:
        return ["docs/ARCHITECTURE.md: no folder table found"]
    order = {folder: i for i, (folder, _, _) in enumerate(rows)}
    allowed = {}
    for i, (folder, names, number) in enumerate(rows):
        if not os.path.isdir(os.path.join(root, folder)):
            problems.append(f"docs/ARCHITECTURE.md:{number}: `{folder}/` is not a folder of the tree")
        listed = {n for n in names if n in order}
        if folder != "app" and "all" not in names:
            for used in sorted(listed):
                if order[used] >= i:
                    problems.append(f"docs/ARCHITECTURE.md:{number}: `{folder}/` may depend on `{used}/`, "
                                    "which does not come before it (an arrow up)")
        allowed[folder] = set(order) if folder == "app" or folder in FREE else listed
    ours = set(order)
    seen_folders = set()
    for path in source_files(root):
        folder = path.split(os.sep)[0]
        if os.sep not in path:
            continue
        seen_folders.add(folder)
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, header = m.groups()
            if kind == '"' and "/" in header:
                used = header.split("/")[0]
                if used in ours and used != folder and folder in allowed and used not in allowed[folder]:
                    problems.append(f"{path}:{number}: includes {header}, but docs/ARCHITECTURE.md does not let "
                                    f"`{folder}/` depend on `{used}/`")
            if kind == "<":
                for place, tests_too, headers, rule_line in rules:
                    if not any(header == h or (h.endswith("...") and header.startswith(h[:-3])) for h in headers):
                        continue
                    inside = path == place or (place.endswith("/") and path.startswith(place))
                    if tests_too and path.startswith("tests" + os.sep):
                        inside = True
                    if not inside:
                        problems.append(f"{path}:{number}: includes <{header}>, which docs/ARCHITECTURE.md:{rule_line} "
                                        f"confines to {place}")
    for folder in sorted(seen_folders - ours - {"tests", "bench"}):
        problems.append(f"{folder}/: a folder of sources without a row in docs/ARCHITECTURE.md's table")
    return problems


def self_test(root):
    with tempfile.TemporaryDirectory() as scratch:
        copy = os.path.join(scratch, "tree")
        shutil.copytree(root, copy, ignore=shutil.ignore_patterns(".git", "build*", "node_modules"))
        with open(os.path.join(copy, "base", "planted.cpp"), "w") as f:
            f.write('#include "tuner/run_config.h"\n#include <sqlite3.h>\n')
        os.makedirs(os.path.join(copy, "unlisted"))
        with open(os.path.join(copy, "unlisted", "x.cpp"), "w") as f:
            f.write("int x;\n")
        problems = check(copy)
        wanted = ["base/planted.cpp:1: includes tuner/run_config.h", "base/planted.cpp:2: includes <sqlite3.h>",
                  "unlisted/: a folder of sources without a row"]
        missing = [w for w in wanted if not any(p.startswith(w) for p in problems)]
        if missing:
            print("the check did not find: " + "; ".join(missing))
            return 1
        print(f"the check found the {len(wanted)} planted problems")
        return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--self-test":
        return self_test(argv[2])
    if len(argv) != 2:
        print(__doc__)
        return 2
    problems = check(argv[1])
    for problem in problems:
        print(problem)
    if problems:
        return 1
    print("the folder stack of docs/ARCHITECTURE.md holds")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
