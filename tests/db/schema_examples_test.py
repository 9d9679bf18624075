#!/usr/bin/python3
"""Runs the ready queries of docs/SCHEMA.md, exactly as printed there, against a database
the tests produced: every ```sql block through the sqlite3 shell, every ```python block
with Debian's python3-pandas. Also checks that the page documents every table, view and
column the schema has.

usage: schema_examples_test.py docs/SCHEMA.md FIXTURE.db
"""
import re
import sqlite3
import subprocess
import sys

import pandas as pd


def blocks(markdown, language):
    return re.findall(r"^```" + language + r"\n(.*?)^```", markdown, flags=re.S | re.M)


def section(markdown, name):
    """The text under the heading "### `name`" up to the next heading."""
    match = re.search(r"^### `" + re.escape(name) + r"`\n(.*?)(?=^#)", markdown, flags=re.S | re.M)
    return match.group(1) if match else None


def main():
    doc_path, database = sys.argv[1], sys.argv[2]
    markdown = open(doc_path, encoding="utf-8").read()
    failures = []

    # every table, view and column is documented in its own section
    con = sqlite3.connect(f"file:{database}?mode=ro", uri=True)
    objects = con.execute(
        "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') AND name NOT LIKE 'sqlite_%'").fetchall()
    for (name,) in objects:
        text = section(markdown, name)
        if text is None:
            failures.append(f"{doc_path}: no section for `{name}`")
            continue
        for column in (row[1] for row in con.execute(f"PRAGMA table_info({name})")):
            if f"`{column}`" not in text:
                failures.append(f"{doc_path}: `{name}.{column}` is not documented")
    con.close()

    sql_blocks = blocks(markdown, "sql")
    python_blocks = blocks(markdown, "python")
    if len(sql_blocks) < 5 or len(python_blocks) < 5:
        failures.append(f"{doc_path}: expected the ready queries, found {len(sql_blocks)} sql and "
                        f"{len(python_blocks)} python blocks")

    for number, sql in enumerate(sql_blocks, 1):
        run = subprocess.run(["sqlite3", "-bail", "-readonly", "-box", database], input=sql,
                             capture_output=True, text=True)
        if run.returncode != 0 or run.stderr:
            failures.append(f"sql block {number}: exit {run.returncode}: {run.stderr.strip()}\n{sql}")
        elif not run.stdout.strip():
            failures.append(f"sql block {number}: no rows\n{sql}")
        else:
            print(f"--- sql block {number}\n{run.stdout}")

    for number, code in enumerate(python_blocks, 1):
        # the blocks open teamtune.db; run them on the fixture instead
        namespace = {}
        try:
            exec(compile(code.replace("teamtune.db", database), f"python block {number}", "exec"), namespace)
        except Exception as error:  # report every block, not just the first that fails
            failures.append(f"python block {number}: {type(error).__name__}: {error}\n{code}")
            continue
        frames = {key: value for key, value in namespace.items() if isinstance(value, pd.DataFrame)}
        if not frames:
            failures.append(f"python block {number}: made no DataFrame")
        for key, frame in frames.items():
            if frame.empty:
                failures.append(f"python block {number}: `{key}` is empty")

    for failure in failures:
        print("FAILED:", failure, file=sys.stderr)
    print(f"{len(sql_blocks)} sql and {len(python_blocks)} python blocks of {doc_path}: "
          f"{'ok' if not failures else f'{len(failures)} failures'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
