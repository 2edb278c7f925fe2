#!/usr/bin/env python3
"""The docs, tested: every shell block of README.md and of each folder's README runs and prints
what it shows (tests/docs/README.md says how blocks are written and marked).

  run_docs.py --build BUILD [--source SRC] [--only FILE[:LINE]] [--static] [--list]

--static checks only what needs no run (version strings, fenced blocks labelled, the synopsis'
flags, blocks that must match a file); --list prints every block and what happens to it.
Exit 0: all good; 1: a block failed or a doc is stale (each named with file:line); 2: bad usage.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import docblocks  # noqa: E402
import docrun  # noqa: E402


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build", help="the built tree (its cli/storm runs the blocks)")
    p.add_argument("--source", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    p.add_argument("--only", action="append", default=[], help="FILE or FILE:LINE (repeatable)")
    p.add_argument("--static", action="store_true", help="no block is run")
    p.add_argument("--list", action="store_true", help="list the blocks and what is done with each")
    return p.parse_args()


def selected(block, only):
    if not only:
        return True
    for o in only:
        f, _, line = o.partition(":")
        if block.file == f and (not line or str(block.line) == line):
            return True
    return False


def main():
    args = parse_args()
    src = os.path.realpath(args.source)
    build = os.path.realpath(args.build)
    storm = os.path.join(build, "cli", "storm")
    if not args.static and not os.access(storm, os.X_OK):
        print(f"run_docs: no storm binary at {storm} (build first: bash scripts/setup.sh)", file=sys.stderr)
        return 2
    blocks, errors = docblocks.collect(src)
    version = docblocks.project_version(src)
    errors += docblocks.check_versions(src, version)
    if args.list:
        for b in blocks:
            print(f"{b.file}:{b.line:<5} {b.kind:<9} {b.reason or ''}")
        return 0
    if os.access(storm, os.X_OK):
        errors += docblocks.check_inline(src, storm)
    for b in blocks:
        if b.kind == "synopsis" and os.access(storm, os.X_OK):
            errors += docblocks.check_synopsis(b, storm)
        elif b.kind == "same-as":
            errors += docblocks.check_same_as(b, src)
    ran, timings = 0, []
    if not args.static:
        runner = docrun.Runner(src, build)
        try:
            for b in blocks:
                if b.kind in ("console", "script") and selected(b, args.only):
                    start = time.monotonic()
                    err = runner.run(b)
                    timings.append((b, time.monotonic() - start, err))
                    ran += 1
                    if err:
                        errors.append(err)
        finally:
            runner.close()
    summary(blocks, timings, ran, args.static)
    sys.stdout.flush()
    for e in errors:
        print(e, file=sys.stderr)
    if errors:
        print(f"run_docs: {len(errors)} failure(s)", file=sys.stderr)
        return 1
    return 0


def summary(blocks, timings, ran, static):
    for b, seconds, err in timings:
        print(f"{'FAIL' if err else 'ok  '} {b.file}:{b.line} ({b.kind}, {seconds:.1f} s)")
    marked = [b for b in blocks if b.kind == "skip"]
    checked = [b for b in blocks if b.kind in ("synopsis", "same-as")]
    other = [b for b in blocks if b.kind == "text"]
    print(f"run_docs: {ran} shell blocks run{' (static checks only)' if static else ''}, "
          f"{len(checked)} checked against the code, {len(marked)} marked not run, "
          f"{len(other)} not commands (formats, examples of files)")
    for b in marked:
        print(f"  not run: {b.file}:{b.line}: {b.reason}")


if __name__ == "__main__":
    sys.exit(main())
