#!/usr/bin/env python3
"""The moving-platform table (detector/README.md, "Moving platforms") from `storm suite` output.

    python3 reports/platform_table.py OUT [BEFORE_OUT]

OUT (and BEFORE_OUT, the same suite run with other detector settings) are `storm suite
scenarios/suites/platform.yaml --out` folders. Prints, per detector and job, precision and recall
at 0.5 m (the paper's scoring), the mean over the seeds with each seed's value, and storm's and
storm-ng's mean ms per scan (contended: jobs ran two at a time), as a Markdown table.
"""
import glob
import json
import os
import sys

ORDER = ["rest", "hover", "slow", "fast", "spin", "slow_est", "fast_est"]


def load(folder):
    """{(job, detector): {seed: (precision, recall, ms)}}"""
    files = sorted(glob.glob(os.path.join(folder, "jobs", "*", "results.json")))
    if not files:
        sys.exit(f"platform_table: no jobs/*/results.json under {folder} (a storm suite --out folder)")
    out = {}
    for f in files:
        with open(f) as fh:
            r = json.load(fh)
        job = r["source"]["name"].removeprefix("platform_")
        seed = r["source"]["seed"]
        run = os.path.join(os.path.dirname(f), "run.json")
        ms = {}
        if os.path.exists(run):
            with open(run) as fh:
                ms = {d["name"]: d["ms_per_scan"]["total"] for d in json.load(fh)["detectors"]}
        for d in r["detectors"]:
            m = d["metrics"]["0.50"]
            out.setdefault((job, d["name"]), {})[seed] = (m["precision"], m["recall"], ms.get(d["name"]))
    return out


def cell(v):
    if not v:
        return "-"
    p = sum(x[0] for x in v.values()) / len(v)
    r = sum(x[1] for x in v.values()) / len(v)
    return f"{p:.2f} ({r:.2f})"


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    after = load(sys.argv[1])
    before = load(sys.argv[2]) if len(sys.argv) == 3 else None
    dets = sorted({d for _, d in after})
    jobs = [j for j in ORDER if any((j, d) in after for d in dets)]
    seeds = sorted({s for v in after.values() for s in v})
    print(f"P@0.5 (R@0.5), paper's scoring, mean over seeds {', '.join(map(str, seeds))}"
          + ("; before -> after" if before else ""))
    print()
    print("| detector | " + " | ".join(jobs) + " |")
    print("|---" * (len(jobs) + 1) + "|")
    for d in dets:
        cells = []
        for j in jobs:
            a = cell(after.get((j, d)))
            cells.append(f"{cell(before.get((j, d)))} -> {a}" if before else a)
        print(f"| {d} | " + " | ".join(cells) + " |")
    print()
    for d in dets:
        times = [f"{j} {sum(x[2] for x in after[(j, d)].values()) / len(after[(j, d)]):.1f}"
                 for j in jobs if (j, d) in after and all(x[2] is not None for x in after[(j, d)].values())]
        if times:
            print(f"{d} ms per scan: " + ", ".join(times))


if __name__ == "__main__":
    main()
