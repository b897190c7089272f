#!/usr/bin/env python3
"""Two sets of runs of one condition, before and after a change of the simulator, compared
quantity by quantity (the check that a faster simulator keeps the physics, issue 19).

    scripts/physics_comparison.py BEFORE.json AFTER.json [--json] [--alpha 0.05]

BEFORE.json and AFTER.json are `cytoquake stats RUN.h5 ... --json` reports (one entry per run
under "runs"). For every quantity below: each set's mean and sd over its runs, and the
two-sided p-value of a permutation test of the difference of the means (every split of
the pooled runs into two sets of the original sizes: 252 for 5 against 5; 200,000 random
splits, seeded, where there are more than a million), which assumes nothing about the
distributions. A quantity a run lacks (null, e.g. the Hessian measures of a
run without /stability records) leaves that run out of that test; with fewer than two runs on
a side the test is n/a. With 5 against 5 the smallest possible p-value is 2/252 = 0.008.
"""
import argparse
import itertools
import json
import math
import random
import sys

# (key in the stats report, label)
QUANTITIES = [
    ("eta_neg", "η of abs(ΔU-)"),
    ("eta_pos", "η of ΔU+"),
    ("k_neg", "Weibull k of abs(ΔU-) (LSQ)"),
    ("k_pos", "Weibull k of ΔU+ (LSQ)"),
    ("k_neg_mle", "Weibull k of abs(ΔU-) (MLE)"),
    ("k_pos_mle", "Weibull k of ΔU+ (MLE)"),
    ("n_release_gt_threshold", "cycles with ΔU < -100 k_BT"),
    ("n_accum_gt_threshold", "cycles with ΔU > +100 k_BT"),
    ("filament_length_mean_nm", "filament length, mean (nm)"),
    ("filament_length_sd_nm", "filament length, sd over filaments (nm)"),
    ("bound_linkers", "bound alpha-actinin"),
    ("Rg_nm", "radius of gyration (nm)"),
    ("unstable_fraction", "unstable modes (fraction of 3N)"),
    ("mean_ipr_stable_mean", "mean IPR of the stable modes"),
]


def values(report, key):
    out = []
    for r in report["runs"]:
        v = r.get(key)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            out.append(float(v))
    return out


def mean_sd(v):
    if not v:
        return None, None
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, None
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


# Up to this many splits the test enumerates them all (10 against 10: 184,756); beyond, it
# draws MONTE_CARLO_SPLITS of them at random (seeded, so the p-value repeats).
MAX_EXACT_SPLITS = 1_000_000
MONTE_CARLO_SPLITS = 200_000


def permutation_p(a, b, max_exact=MAX_EXACT_SPLITS, samples=MONTE_CARLO_SPLITS, seed=1):
    """Two-sided permutation p-value of mean(a) - mean(b): the share of the splits of a + b
    into sets of len(a) and len(b) whose difference is at least as large in magnitude (the
    observed split included). Exact while there are at most max_exact splits; otherwise from
    `samples` random splits, (hits + 1) / (samples + 1) with the observed split counted once
    (a valid p-value; its Monte Carlo error is sqrt(p (1 - p) / samples))."""
    if len(a) < 2 or len(b) < 2:
        return None
    pooled = a + b
    total = sum(pooled)
    na, nb = len(a), len(b)
    observed = abs(sum(a) / na - sum(b) / nb)
    # a tolerance for the rounding of equal differences summed in other orders
    tol = 1e-12 * max(1.0, max(abs(x) for x in pooled))

    def extreme(sa):
        return abs(sa / na - (total - sa) / nb) >= observed - tol

    if math.comb(len(pooled), na) <= max_exact:
        hits = count = 0
        for idx in itertools.combinations(range(len(pooled)), na):
            hits += extreme(sum(pooled[i] for i in idx))
            count += 1
        return hits / count
    rng = random.Random(seed)
    hits = sum(extreme(sum(rng.sample(pooled, na))) for _ in range(samples))
    return (hits + 1) / (samples + 1)


def compare(before, after):
    rows = []
    for key, label in QUANTITIES:
        a, b = values(before, key), values(after, key)
        ma, sa = mean_sd(a)
        mb, sb = mean_sd(b)
        rows.append({"key": key, "label": label, "before": {"n": len(a), "mean": ma, "sd": sa},
                     "after": {"n": len(b), "mean": mb, "sd": sb}, "p_value": permutation_p(a, b)})
    return rows


def fmt(x, digits=3):
    if x is None:
        return "n/a"
    if abs(x) >= 1000:
        return "{:,.0f}".format(x)
    return "%.*g" % (digits, x)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--json", action="store_true", help="print the comparison as JSON")
    ap.add_argument("--alpha", type=float, default=0.05, help="level at which a difference is flagged")
    args = ap.parse_args()
    if not 0.0 < args.alpha < 1.0:
        ap.error("--alpha must be in (0, 1)")
    reports = []
    for path in (args.before, args.after):
        try:
            with open(path) as f:
                r = json.load(f)
        except (OSError, ValueError) as e:
            print("physics_comparison: %s: %s" % (path, e), file=sys.stderr)
            return 1
        if not isinstance(r, dict) or not isinstance(r.get("runs"), list) or not r["runs"]:
            print("physics_comparison: %s: not a `cytoquake stats --json` report with runs" % path, file=sys.stderr)
            return 1
        reports.append(r)
    rows = compare(*reports)
    if args.json:
        json.dump({"alpha": args.alpha, "quantities": rows}, sys.stdout, indent=1)
        print()
        return 0
    exact = all(math.comb(r["before"]["n"] + r["after"]["n"], r["before"]["n"]) <= MAX_EXACT_SPLITS for r in rows)
    method = "exact permutation" if exact else "permutation; %s random splits beyond %s" % (
        "{:,}".format(MONTE_CARLO_SPLITS), "{:,}".format(MAX_EXACT_SPLITS))
    print("| quantity | before (n: mean ± sd) | after (n: mean ± sd) | p (%s) |" % method)
    print("| --- | --- | --- | --- |")
    for r in rows:
        cell = lambda s: "%d: %s ± %s" % (s["n"], fmt(s["mean"]), fmt(s["sd"]))
        p = r["p_value"]
        flag = " **differs**" if p is not None and p < args.alpha else ""
        print("| %s | %s | %s | %s%s |" % (r["label"], cell(r["before"]), cell(r["after"]), fmt(p, 2), flag))
    return 0


if __name__ == "__main__":
    sys.exit(main())
