#!/usr/bin/env python3
"""Paired comparison of two sweeps of the same scenario and seed (before and after a change
that alters results, docs/validation.md).

    tools/compare_sweeps.py BEFORE_DIR AFTER_DIR

Run i of both sweeps has the same parameters and noise seed (the sweep's seed tree), so the
runs are compared in pairs: for each outcome (mission success, collision, near miss) the
runs that changed one way and the other, with McNemar's exact test; for the closest
separation to people and the face coverage (from each run's report.json) the mean paired
difference with a 95 % interval. Exits 2 when the folders are not sweeps of the same runs.
"""
import json
import math
import os
import statistics
import sys


def rows(folder):
    path = os.path.join(folder, "runs.jsonl")
    try:
        with open(path) as f:
            out = {}
            for line in f:
                if line.strip():
                    r = json.loads(line)
                    out[r["index"]] = r
            return out
    except (OSError, ValueError, KeyError) as e:
        print(f"compare_sweeps: cannot read {path}: {e}", file=sys.stderr)
        sys.exit(2)


def coverage(folder, index):
    try:
        with open(os.path.join(folder, "runs", str(index), "report.json")) as f:
            return json.load(f)["metrics"]["face_coverage"]
    except (OSError, ValueError, KeyError):
        return None


def mcnemar_p(b, c):
    """Two-sided exact McNemar test: b and c discordant pairs, binomial(b + c, 1/2)."""
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def paired(name, before, after):
    d = [a - b for b, a in zip(before, after)]
    if len(d) < 2:
        return f"| {name} | {len(d)} pairs: too few |"
    m, s = statistics.mean(d), statistics.stdev(d)
    h = 1.96 * s / math.sqrt(len(d))
    return (f"| {name} | {statistics.median(before):.3f} | {statistics.median(after):.3f} | "
            f"{m:+.3f} ({m - h:+.3f} to {m + h:+.3f}) | {sum(x > 0 for x in d)} up, {sum(x < 0 for x in d)} down |")


def main():
    if len(sys.argv) != 3:
        print("usage: tools/compare_sweeps.py BEFORE_DIR AFTER_DIR", file=sys.stderr)
        sys.exit(2)
    bdir, adir = sys.argv[1], sys.argv[2]
    B, A = rows(bdir), rows(adir)
    both = sorted(set(B) & set(A))
    if not both:
        print("compare_sweeps: the two sweeps have no run index in common", file=sys.stderr)
        sys.exit(2)
    bad = [i for i in both if B[i]["seed"] != A[i]["seed"] or B[i].get("parameters") != A[i].get("parameters")]
    if bad:
        print(f"compare_sweeps: runs {bad[:5]} have other seeds or parameters: not the same sweep", file=sys.stderr)
        sys.exit(2)
    n = len(both)
    same = sum(B[i]["state_hash"] == A[i]["state_hash"] for i in both)
    print(f"{n} paired runs ({len(B)} before, {len(A)} after); {same} end in the same state\n")
    print("| outcome | before | after | only before | only after | McNemar p |")
    print("| --- | --- | --- | --- | --- | --- |")
    for key, label in (("success", "mission success"), ("collision", "collision"), ("near_miss", "near miss")):
        kb = sum(bool(B[i][key]) for i in both)
        ka = sum(bool(A[i][key]) for i in both)
        ob = sum(bool(B[i][key]) and not A[i][key] for i in both)
        oa = sum(bool(A[i][key]) and not B[i][key] for i in both)
        print(f"| {label} | {kb} / {n} | {ka} / {n} | {ob} | {oa} | {mcnemar_p(ob, oa):.2f} |")
    print("\n| measure | median before | median after | mean paired change (95 % CI) | runs |")
    print("| --- | --- | --- | --- | --- |")
    sb = [B[i]["min_separation_m"] for i in both if B[i].get("min_separation_m") is not None
          and A[i].get("min_separation_m") is not None]
    sa = [A[i]["min_separation_m"] for i in both if B[i].get("min_separation_m") is not None
          and A[i].get("min_separation_m") is not None]
    print(paired("closest separation to people, m", sb, sa))
    cov = [(coverage(bdir, i), coverage(adir, i)) for i in both]
    cov = [(b, a) for b, a in cov if b is not None and a is not None]
    print(paired("face coverage", [b for b, _ in cov], [a for _, a in cov]))
    wb = [B[i].get("wall_s", 0.0) for i in both]
    wa = [A[i].get("wall_s", 0.0) for i in both]
    if all(wb) and all(wa):
        print(f"\nwall per run (median): {statistics.median(wb):.2f} s before, {statistics.median(wa):.2f} s after")


if __name__ == "__main__":
    main()
