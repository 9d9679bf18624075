#!/usr/bin/python3
"""Every document the repository cites must be in the repository.

Scans the git-tracked files of a source tree (every file under it when it is not a git
checkout) and fails, naming file:line, when a file
  - cites docs/<Name>.md and there is no such file, or cites a section of it
    (docs/<Name>.md, "Section" or docs/<Name>.md#anchor) that has no heading;
  - cites a document kept outside the repository: the founders' private design notes,
    server notes and style guide, the 2005 team description by its private nickname, or
    files beside the checkout (OUT_OF_TREE below has the patterns). Those are cited by
    their public titles or by our own docs instead.
This file is scanned like any other: its patterns and planted examples are written so
that they match nothing in it.
SQL's REFERENCES is not a citation and is not matched.

usage: citations_test.py SOURCE_DIR              check the tree
       citations_test.py --self-test SOURCE_DIR  show that the check can fail: run it on
                                                 a copy of the docs with planted citations
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

OUT_OF_TREE = [
    (re.compile(r"(?<!docs/)\bDESIGN(?: §|\.md\b)"), "the founders' design notes are not in the repository"),
    (re.compile(r"(?<!docs/)\bREFERENCE(?: §|\.md\b)"), "the server notes are not in the repository; cite the public source or docs/SIMULATOR.md"),
    (re.compile(r"\bSTYLE(?:\.md\b|:)"), "the style guide is not in the repository; say the rule in words"),
    (re.compile(r"\bseed(?:'s)? (?:§|fig\.|figure|footnote)", re.I),
     "cite the Mainz Rolling Brains team description (RoboCup 2005) by its title"),
    (re.compile(r"\.\./shared/|/work/(?:shared)\b"), "files outside the repository"),
]

# docs/<Name>.md, optionally with #anchor or , "Section"; not tests/docs/... or ../docs/...
DOC_CITATION = re.compile(r'(?<![\w./-])docs/([\w-]+\.md)(?:#([\w-]+)|,\s*"([^"]+)"|,\s*$)?')
COMMENT_LEAD = re.compile(r"^\s*(?://+|#+|\*|--)?\s*")

SKIPPED_DIRS = {".git", "build", "node_modules"}


def tracked_files(root):
    """Paths relative to root: git's tracked files, or every file when root is no checkout."""
    try:
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"],
                             capture_output=True, text=True)
        if top.returncode == 0 and os.path.realpath(top.stdout.strip()) == os.path.realpath(root):
            listed = subprocess.run(["git", "-C", root, "ls-files", "-z"],
                                    capture_output=True, text=True, check=True)
            return sorted(p for p in listed.stdout.split("\0") if p)
    except (OSError, subprocess.CalledProcessError):
        pass
    found = []
    for directory, subdirs, files in os.walk(root):
        subdirs[:] = sorted(d for d in subdirs if d not in SKIPPED_DIRS and not d.startswith("build"))
        found += [os.path.relpath(os.path.join(directory, f), root) for f in files]
    return sorted(found)


def text_of(path):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (UnicodeDecodeError, OSError):
        return None  # binary (pictures) or unreadable: nothing to cite from
    return None if "\0" in text else text


def headings(markdown):
    """Heading texts without the #s and backticks, and their GitHub anchors."""
    titles = [re.sub(r"`", "", m.group(1)).strip()
              for m in re.finditer(r"^#{1,6}\s+(.*)$", markdown, flags=re.M)]
    anchors = {re.sub(r"[^\w\- ]", "", t.lower()).replace(" ", "-") for t in titles}
    return titles, anchors


def check(root):
    """Findings as "file:line: message", in file and line order."""
    findings = []
    doc_headings = {}
    for rel in tracked_files(root):
        text = text_of(os.path.join(root, rel))
        if text is None:
            continue
        lines = text.split("\n")
        for number, line in enumerate(lines, start=1):
            for pattern, why in OUT_OF_TREE:
                match = pattern.search(line)
                if match:
                    findings.append(f"{rel}:{number}: cites {match.group(0)!r}: {why}")
            for match in DOC_CITATION.finditer(line):
                name, anchor, section = match.group(1), match.group(2), match.group(3)
                doc = os.path.join(root, "docs", name)
                if not os.path.isfile(doc):
                    findings.append(f"{rel}:{number}: cites docs/{name}, which does not exist")
                    continue
                if section is None and match.group(0).rstrip().endswith(",") and number < len(lines):
                    # the section name wrapped onto the next line of the comment or paragraph
                    wrapped = re.match(r'"([^"]+)"', COMMENT_LEAD.sub("", lines[number], count=1))
                    section = wrapped.group(1) if wrapped else None
                if anchor is None and section is None:
                    continue
                if doc not in doc_headings:
                    doc_headings[doc] = headings(text_of(doc) or "")
                titles, anchors = doc_headings[doc]
                if anchor is not None and anchor not in anchors:
                    findings.append(f"{rel}:{number}: cites docs/{name}#{anchor}: no such heading")
                if section is not None and not any(t.startswith(section) for t in titles):
                    findings.append(f'{rel}:{number}: cites docs/{name}, "{section}": no such heading')
    return findings


def run_checker(root):
    result = subprocess.run([sys.executable, os.path.abspath(__file__), root],
                            capture_output=True, text=True)
    return result.returncode, result.stdout + result.stderr


def self_test(source):
    """The checker passes a clean copy of the docs and fails each planted citation by name."""
    failures = []
    with tempfile.TemporaryDirectory() as copy:
        # not a git checkout, so the checker walks the copy
        shutil.copytree(os.path.join(source, "docs"), os.path.join(copy, "docs"),
                        ignore=shutil.ignore_patterns("*.png"))
        shutil.copy(os.path.join(source, "README.md"), copy)
        with open(os.path.join(copy, "schema.cpp"), "w", encoding="utf-8") as f:
            f.write("  run_id INTEGER NOT NULL REFERENCES runs(run_id),\n")  # SQL, not a citation
        code, output = run_checker(copy)
        if code != 0:
            failures.append(f"a clean copy of docs/ and README.md fails (exit {code}):\n{output}")

        # put together from parts, so that this file cites nothing itself
        missing, design, reference, up, seed = "NOT-THERE", "DESIGN", "REFERENCE", "../", "seed"
        planted = {
            "planted_doc.h": (f"// See docs/TUNING.md, \"Objective\".\n// The rules are in docs/{missing}.md.\n", 2,
                              f"docs/{missing}.md"),
            "planted_section.h": ("// See docs/TUNING.md, \"No such section\".\n", 1, "No such section"),
            "planted_design.md": (f"Fine.\n\nOne match at a time ({design} §3).\n", 3, f"{design} §"),
            "planted_shared.md": (f"From {up}shared/{reference}.md.\n", 1, f"{up}shared/"),
            "planted_seed.h": (f"// Kick condition ({seed} Fig. 2a).\n", 1, f"{seed} Fig."),
        }
        for name, (content, _, _) in planted.items():
            with open(os.path.join(copy, name), "w", encoding="utf-8") as f:
                f.write(content)
        code, output = run_checker(copy)
        if code != 1:
            failures.append(f"planted citations: exit {code}, expected 1:\n{output}")
        for name, (_, line, what) in planted.items():
            if not any(l.startswith(f"{name}:{line}:") and what in l for l in output.splitlines()):
                failures.append(f"planted citation {what!r} in {name}:{line} not named:\n{output}")
        if "schema.cpp" in output:
            failures.append(f"SQL REFERENCES taken for a citation:\n{output}")
    return failures


def main():
    args = sys.argv[1:]
    if len(args) == 2 and args[0] == "--self-test":
        failures = self_test(args[1])
        for failure in failures:
            print(failure)
        print("self-test:", "FAILED" if failures else "the checker fails every planted citation")
        return 1 if failures else 0
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    findings = check(args[0])
    for finding in findings:
        print(finding)
    if findings:
        print(f"{len(findings)} citation(s) of documents that are not in the repository")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
