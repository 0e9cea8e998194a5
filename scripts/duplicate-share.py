#!/usr/bin/env python3
"""Share of near-duplicate lines in src/ (issue 19: below 1 %).

Reads the output of the `duplicates` tool of the development machine (pairs of places that
share runs of six or more identical or same-shape lines, `Dn a.cpp:10-24 ~ b.cpp:40-54 ...`)
on stdin and prints the lines covered by either side of any pair, as a share of all lines of
the .cpp and .hpp files git tracks under the folder given (default: src).

    cd src && duplicates --most 200 --seconds 120 | python3 ../scripts/duplicate-share.py .

Both sides of a pair count, and a line in several pairs counts once.
"""
import re
import subprocess
import sys

folder = sys.argv[1] if len(sys.argv) > 1 else "src"
covered = set()
for line in sys.stdin:
    m = re.match(r"D\d+ (\S+):(\d+)-(\d+) ~ (\S+):(\d+)-(\d+)", line)
    if not m:
        continue
    for path, first, last in ((m[1], m[2], m[3]), (m[4], m[5], m[6])):
        covered.update((path, i) for i in range(int(first), int(last) + 1))
files = subprocess.check_output(["git", "ls-files", "*.cpp", "*.hpp"], cwd=folder, text=True).split()
total = 0
for f in files:
    with open(f"{folder}/{f}", encoding="utf-8") as text:
        total += sum(1 for _ in text)
print(f"near-duplicate lines (both sides of every pair): {len(covered)} of {total} = "
      f"{100.0 * len(covered) / total:.2f} %")
