#!/usr/bin/env python3
"""Lists the Rust functions longer than a limit (default 120 lines) in the core, the CLI and the FMU crate,
and the core's files longer than a file limit (default 500 lines).

A function is counted from its `fn` line to the line of its closing brace (braces matched, strings and
comments skipped well enough for this code base). A file is counted in lines, its `#[cfg(test)]` module
included. Exit status 1 when any function or core file is longer than its limit, so CI can run it
(scripts/test-all.sh does): `scripts/function_lengths.py [--limit N] [--file-limit N] [--all]`. It closes
with the longest core file and the longest function.
"""
import argparse
import pathlib
import re
import sys

ROOTS = ["src", "cli/src", "fmu/src"]
FN = re.compile(r"^\s*(pub(\([a-z]+\))?\s+)?(const\s+)?(unsafe\s+)?(extern\s+\"C\"\s+)?fn\s+(\w+)")


def strip(line: str) -> str:
    """The line without string literals, char literals and // comments (enough for brace counting)."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//", 1)[0]


def functions(path: pathlib.Path):
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FN.match(lines[i])
        if not m:
            i += 1
            continue
        depth, opened, j = 0, False, i
        while j < len(lines):
            text = strip(lines[j])
            if not opened and ";" in text and "{" not in text and depth == 0:
                break  # a declaration without a body (trait method)
            for ch in text:
                if ch == "{":
                    depth += 1
                    opened = True
                elif ch == "}":
                    depth -= 1
            if opened and depth == 0:
                yield m.group(6), i + 1, j - i + 1
                break
            j += 1
        i += 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--limit", type=int, default=120)
    parser.add_argument("--file-limit", type=int, default=500, help="longest core file (src/)")
    parser.add_argument("--all", action="store_true", help="list every function over 60 lines")
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    long = []
    for sub in ROOTS:
        for path in sorted((root / sub).rglob("*.rs")):
            for name, line, length in functions(path):
                if length > (60 if args.all else args.limit):
                    long.append((length, f"{path.relative_to(root)}:{line}", name))
    longest_fn = max(
        ((length, f"{path.relative_to(root)}:{line}", name)
         for sub in ROOTS for path in sorted((root / sub).rglob("*.rs"))
         for name, line, length in functions(path)),
        default=(0, "-", "-"))
    for length, where, name in sorted(long, reverse=True):
        print(f"{length:5d}  {where}  {name}")
    files = sorted(((len(path.read_text().splitlines()), str(path.relative_to(root)))
                    for path in (root / "src").rglob("*.rs")), reverse=True)
    long_files = [f for f in files if f[0] > args.file_limit]
    for length, where in long_files:
        print(f"{length:5d}  {where}  (file)")
    print(f"longest core file: {files[0][1]} ({files[0][0]} lines); longest function: "
          f"{longest_fn[2]} at {longest_fn[1]} ({longest_fn[0]} lines)")
    status = 0
    over = [f for f in long if f[0] > args.limit]
    if over:
        print(f"{len(over)} function(s) longer than {args.limit} lines", file=sys.stderr)
        status = 1
    if long_files:
        print(f"{len(long_files)} core file(s) longer than {args.file_limit} lines", file=sys.stderr)
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
