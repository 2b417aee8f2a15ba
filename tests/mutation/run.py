#!/usr/bin/env python3
"""Mutation check: does the test suite catch small, deliberate bugs?

Each mutation in mutations.txt names a source file, an exact search string (which must occur
exactly once in that file), its replacement, the build targets it affects and the CTest tests
(a -R regular expression) that should catch it. The script copies the tree (tracked and
untracked, not ignored files) to a scratch directory, never touching the working tree, builds
the targets there, checks that the selected tests pass unmutated, then applies each mutation in
turn to the scratch copy, rebuilds, runs the tests (each bounded by its CTest TIMEOUT) and
restores the file. It prints one row per mutation:

    caught by <test>   a selected test failed (or timed out) with the mutation in place
    caught by build    the mutated source does not compile
    SURVIVED           every selected test passed: a gap, or an equivalent mutant
    DOES NOT APPLY     the search string no longer occurs exactly once (the code moved on:
                       update the entry)

Exit status: 0 when every mutation applied and was caught, 1 otherwise, 2 on a setup error
(bad list, the unmutated tests failing, a build failing before any mutation).

Usage: tests/mutation/run.py [--only ID,ID] [--list FILE] [--scratch DIR] [-j N]
Python 3 standard library only.
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
FIELDS = ("file", "find", "replace", "build", "tests", "note")


def die(msg):
    print(f"mutation: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_list(path):
    """Blocks of `[id]` followed by `key: value` lines; `#` starts a comment line."""
    muts, cur = [], None
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.rstrip("\n")
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        m = re.fullmatch(r"\[([A-Za-z0-9_.-]+)\]", line.strip())
        if m:
            cur = {"id": m.group(1), "line": n}
            muts.append(cur)
            continue
        m = re.fullmatch(r"([a-z]+): ?(.*)", line)
        if not m or cur is None or m.group(1) not in FIELDS:
            die(f"{path}:{n}: expected `[id]` or one of {', '.join(FIELDS)} as `key: value`")
        if m.group(1) in cur:
            die(f"{path}:{n}: {m.group(1)} given twice in [{cur['id']}]")
        cur[m.group(1)] = m.group(2)
    ids = set()
    for mu in muts:
        missing = [f for f in FIELDS if f not in mu]
        if missing:
            die(f"{path}:{mu['line']}: [{mu['id']}] lacks {', '.join(missing)}")
        if mu["id"] in ids:
            die(f"{path}:{mu['line']}: [{mu['id']}] appears twice")
        ids.add(mu["id"])
        if mu["find"] == mu["replace"]:
            die(f"{path}:{mu['line']}: [{mu['id']}] replaces its search string by itself")
    return muts


def run(cmd, cwd, log, timeout=None):
    with open(log, "a") as f:
        f.write(f"\n$ {' '.join(cmd)}\n")
        f.flush()
        try:
            p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True, timeout=timeout)
        except subprocess.TimeoutExpired as e:
            out = e.stdout if isinstance(e.stdout, str) else (e.stdout or b"").decode()
            f.write(out + f"\n(timed out after {timeout} s)\n")
            return 124, out
        f.write(p.stdout)
        return p.returncode, p.stdout


def copy_tree(root, dest):
    """Copies the tracked and untracked (not ignored) files of root into dest, keeping dest's
    build directory so that later runs build incrementally."""
    listing = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=root,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    if listing.returncode == 0:
        files = [f for f in listing.stdout.decode().split("\0") if f and (root / f).is_file()]
    else:  # not a git checkout: every file but the ignored top-level output folders
        skip = re.compile(r"^(\.git|build[^/]*|results[^/]*|out[^/]*)(/|$)")
        files = [str(p.relative_to(root)) for p in root.rglob("*")
                 if p.is_file() and not skip.match(str(p.relative_to(root)))]
    if dest.exists():
        for child in dest.iterdir():
            if child.name == "build":
                continue
            shutil.rmtree(child) if child.is_dir() and not child.is_symlink() else child.unlink()
    dest.mkdir(parents=True, exist_ok=True)
    for f in files:
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(root / f, target)  # keeps mtimes: unchanged sources are not rebuilt


TEST_LINE = re.compile(r"Test\s+#\d+: (.+?) \.+\s*(?:\*\*\*)?(Passed|Failed|Timeout|Not Run|"
                       r"Exception|Skipped|\*\*\*Skipped)")


def run_tests(build_dir, regex, jobs, log):
    """Returns (failed test names, error text or None)."""
    rc, out = run(["ctest", "--test-dir", str(build_dir), "-R", regex, "-j", str(jobs)],
                  build_dir, log, timeout=3600)
    results = TEST_LINE.findall(out)
    if "No tests were found" in out or not results:
        return [], f"no test matches {regex!r}"
    not_run = [n.strip() for n, s in results if s == "Not Run"]
    if not_run:
        return [], f"not built: {not_run[0]}"
    failed = [n.split("  #")[0].strip() for n, s in results if s in ("Failed", "Timeout",
                                                                       "Exception")]
    timed_out = {n.split("  #")[0].strip() for n, s in results if s == "Timeout"}
    # Sorted, so that the table does not depend on the order in which parallel tests finish.
    return sorted(f + (" (timeout)" if f in timed_out else "") for f in failed), None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", type=Path, default=HERE / "mutations.txt")
    ap.add_argument("--only", default="", help="comma-separated mutation ids (default: all)")
    ap.add_argument("--scratch", type=Path, default=None,
                    help="scratch directory (default: build/mutation in the tree)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()

    root = HERE.parent.parent  # tests/mutation/ -> the repository root
    muts = parse_list(args.list)
    if args.only:
        wanted = [w for w in args.only.split(",") if w]
        unknown = [w for w in wanted if w not in {m["id"] for m in muts}]
        if unknown:
            die(f"--only: no mutation named {', '.join(unknown)} in {args.list}")
        muts = [m for m in muts if m["id"] in wanted]
    scratch = (args.scratch or root / "build" / "mutation").resolve()
    if root.resolve() in scratch.parents and "build" not in scratch.relative_to(root).parts[:1]:
        die(f"--scratch {scratch} is inside the working tree outside build/")
    tree, log = scratch / "tree", scratch / "mutation.log"
    scratch.mkdir(parents=True, exist_ok=True)
    log.write_text("")
    start = time.time()

    # Which mutations apply to the source as it is now.
    rows, todo = [], []
    for m in muts:
        src = root / m["file"]
        count = src.read_text().count(m["find"]) if src.is_file() else 0
        if count != 1:
            why = "file missing" if not src.is_file() else f"search string found {count} times"
            rows.append((m, f"DOES NOT APPLY ({why})"))
        else:
            todo.append(m)

    if todo:
        print(f"mutation: copying the tree to {tree}", flush=True)
        copy_tree(root, tree)
        build_dir = tree / "build" / "release"
        rc, _ = run(["cmake", "--preset", "release"], tree, log)
        if rc != 0:
            die(f"configure failed (see {log})")
        targets = sorted({t for m in todo for t in m["build"].split()})
        print(f"mutation: building {len(targets)} target(s) unmutated", flush=True)
        rc, _ = run(["cmake", "--build", str(build_dir), "-j", str(args.jobs), "--target"] +
                    targets, tree, log)
        if rc != 0:
            die(f"the unmutated build failed (see {log})")
        # One ctest call per selection (CTest's regular expressions take few groups).
        for regex in sorted({m["tests"] for m in todo}):
            failed, err = run_tests(build_dir, regex, args.jobs, log)
            if err or failed:
                die(f"unmutated tests {regex!r}: {err or 'failed: ' + ', '.join(failed)} "
                    f"(see {log})")
        print("mutation: the unmutated tests pass", flush=True)

    for m in todo:
        src = tree / m["file"]
        original = src.read_text()
        src.write_text(original.replace(m["find"], m["replace"], 1))
        t0 = time.time()
        try:
            rc, _ = run(["cmake", "--build", str(build_dir), "-j", str(args.jobs), "--target"] +
                        m["build"].split(), tree, log, timeout=3600)
            if rc != 0:
                result = "caught by build (does not compile)"
            else:
                failed, err = run_tests(build_dir, m["tests"], args.jobs, log)
                if err:
                    result = f"ERROR ({err})"
                elif failed:
                    more = f" and {len(failed) - 1} more" if len(failed) > 1 else ""
                    result = f"caught by {failed[0]}{more}"
                else:
                    result = "SURVIVED"
        finally:
            src.write_text(original)  # a new mtime: the next build restores the object
        rows.append((m, result))
        print(f"  {m['id']:34s} {result}  ({time.time() - t0:.0f} s)", flush=True)

    order = {m["id"]: i for i, m in enumerate(muts)}
    rows.sort(key=lambda r: order[r[0]["id"]])
    width = max([len(m["id"]) for m, _ in rows] + [8])
    print(f"\n{'mutation':{width}s}  result")
    for m, result in rows:
        print(f"{m['id']:{width}s}  {result}")
    bad = [r for _, r in rows if not r.startswith("caught")]
    print(f"\n{len(rows) - len(bad)} of {len(rows)} caught, {len(bad)} not "
          f"({time.time() - start:.0f} s; log: {log})")
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main())
