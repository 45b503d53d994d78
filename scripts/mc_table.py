#!/usr/bin/env python3
"""Per-controller table of a sweep whose first grid axis is `controller` (e.g.
scenarios/sweeps/realistic-mc.toml): bounded runs, median and 95th percentile of the RMS depth
error after the transient, runs above 0.5 m (and how many of them have a trim: `no_trim` =
false, the vehicle can sustain what the reference asks), and the RMS heading error on
heading-hold runs.

    python3 scripts/mc_table.py out/sweep-realistic-mc/runs.csv
"""
import csv
import math
import re
import sys


def quantile(xs, q):
    """Linear interpolation between order statistics (numpy's default)."""
    if not xs:
        return float("nan")
    xs = sorted(xs)
    pos = q * (len(xs) - 1)
    lo = math.floor(pos)
    hi = min(lo + 1, len(xs) - 1)
    if math.isinf(xs[hi]):
        return math.inf
    return xs[lo] + (xs[hi] - xs[lo]) * (pos - lo)


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    by = {}
    for r in rows:
        kind = re.search(r'kind = "([^"]+)"', r["controller"]).group(1)
        form = re.search(r'reference_filter = "([^"]+)"', r["controller"])
        if form:
            kind += ":" + form.group(1)
        by.setdefault(kind, []).append(r)
    print("| controller | bounded | median RMS depth error [m] | 95th percentile [m] | "
          "runs > 0.5 m | of them with a trim | max [m] | heading RMS on holds, median / max [deg] |")
    print("|---|---|---|---|---|---|---|---|")
    for kind, rs in by.items():
        done = [r for r in rs if r["outcome"] == "completed"]
        # A run that did not complete counts as above 0.5 m and at the top of the quantiles.
        rms = [float(r["rms_depth_error"]) if r["outcome"] == "completed" and r["rms_depth_error"] else math.inf
               for r in rs]
        holds = [math.degrees(float(r["rms_heading_error"])) for r in done
                 if "constant" in r.get("reference.heading", "") and r["rms_heading_error"]]
        over = sum(1 for v in rms if v > 0.5)
        # `no_trim` is absent from sweeps written before the column existed.
        trimmed = sum(1 for v, r in zip(rms, rs) if v > 0.5 and r.get("no_trim", "") != "true")
        finite = [v for v in rms if math.isfinite(v)]
        print(f"| {kind} | {len(done)}/{len(rs)} | {quantile(rms, 0.5):.4f} | "
              f"{quantile(rms, 0.95):.4f} | {over} | {trimmed} | {max(finite) if finite else float('nan'):.3f} | "
              f"{quantile(holds, 0.5):.2f} / {max(holds) if holds else float('nan'):.2f} |")


if __name__ == "__main__":
    main(sys.argv[1])
