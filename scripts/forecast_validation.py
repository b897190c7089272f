#!/usr/bin/env python3
"""The reference study's forecasting experiments (SI "Machine learning model", Figure
NNResults) as a set of `cytoquake forecast` runs, with the leakage controls beside them.

    scripts/forecast_validation.py CYTOQUAKE RUN.h5 [RUN.h5 ...] --out forecast.json [-j 2]
        [--only ID ...] [--pooled-trainings REPEATS,REALISATIONS] [--forecast-args ARGS]

Each run alone gets the study's single-run experiment (`--inputs lambda`, the study's 0.81),
its controls, U alone and the study's best input set; all runs together get every input variant of the study's Figure NNResults D
(0.70 lambda, 0.71 soft, 0.68 stiff, 0.72 lambda+ipr, 0.74 U, 0.79 lambda+ipr+U, 0.74 for the
accumulation target) and the controls of the best one. Every experiment's JSON (`cytoquake
forecast --json`), command line and wall time go into --out, which is rewritten after each
experiment: an interrupted call resumes with the experiments not yet done (an entry whose
command changed is done again). docs/validation.md renders its tables from that file
(scripts/doc_figures.py, figure validation-forecast).
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile
import time

# (id suffix, label, extra arguments, the study's ROC AUC or None)
SINGLE = [
    ("lambda", "λ (one run)", ["--inputs", "lambda"], 0.81),
    ("lambda-fit-train", "λ, standardisation and PCA fitted on the training samples", ["--inputs", "lambda", "--fit",
                                                                                       "train"], None),
    ("lambda-blocked", "λ, time-blocked splits", ["--inputs", "lambda", "--split", "blocked"], None),
    ("lambda-shuffled", "λ, training labels shuffled", ["--inputs", "lambda", "--shuffle-labels"], None),
    ("U", "U (logistic regression, one run)", ["--inputs", "U"], None),
    ("lambda+ipr+U", "λ, r and U (one run)", ["--inputs", "lambda+ipr+U"], None),
    # The study's L2 penalty (0.05 Σw²) makes some trainings fall to a constant output; how
    # the score depends on it, and how much of a weaker penalty's gain survives blocked splits.
    ("lambda-l2=0.01", "λ, L2 penalty 0.01 (the study's: 0.05)", ["--inputs", "lambda", "--l2", "0.01"], None),
    ("lambda-l2=0", "λ, no L2 penalty", ["--inputs", "lambda", "--l2", "0"], None),
    ("lambda-l2=0-blocked", "λ, no L2 penalty, time-blocked splits", ["--inputs", "lambda", "--l2", "0", "--split",
                                                                     "blocked"], None),
]
POOLED = [
    ("lambda", "λ", ["--inputs", "lambda"], 0.70),
    ("soft", "soft λ (0 ≤ λ < λ_T)", ["--inputs", "soft"], 0.71),
    ("stiff", "stiff λ (λ ≥ λ_T)", ["--inputs", "stiff"], 0.68),
    ("lambda+ipr", "λ and r", ["--inputs", "lambda+ipr"], 0.72),
    ("U", "U (logistic regression)", ["--inputs", "U"], 0.74),
    ("lambda+ipr+U", "λ, r and U", ["--inputs", "lambda+ipr+U"], 0.79),
    ("accumulation", "λ, r and U, target ΔU > +100 k_BT", ["--inputs", "lambda+ipr+U", "--target", "accumulation"],
     0.74),
    ("lambda_min", "smallest positive λ (logistic regression)", ["--inputs", "lambda_min"], None),
    ("lambda+ipr+U-fit-train", "λ, r and U, fitted on the training samples", ["--inputs", "lambda+ipr+U", "--fit",
                                                                               "train"], None),
    ("lambda+ipr+U-blocked", "λ, r and U, time-blocked splits", ["--inputs", "lambda+ipr+U", "--split", "blocked"],
     None),
    ("lambda+ipr+U-shuffled", "λ, r and U, training labels shuffled", ["--inputs", "lambda+ipr+U",
                                                                       "--shuffle-labels"], None),
    ("lambda-l2=0", "λ, no L2 penalty", ["--inputs", "lambda", "--l2", "0"], None),
    ("lambda-l2=0-blocked", "λ, no L2 penalty, time-blocked splits", ["--inputs", "lambda", "--l2", "0", "--split",
                                                                     "blocked"], None),
]


def experiments(runs, pooled_trainings):
    """Every experiment: id, label, the runs it reads, its arguments, the study's value."""
    out = []
    for r in runs:
        stem = os.path.splitext(os.path.basename(r))[0]
        for suffix, label, args, study in SINGLE:
            out.append({"id": "%s/%s" % (stem, suffix), "group": "single", "run": stem, "label": label,
                        "files": [r], "args": args, "study_roc_auc": study})
    if len(runs) > 1:
        extra = []
        if pooled_trainings is not None:
            extra = ["--repeats", str(pooled_trainings[0]), "--realisations", str(pooled_trainings[1])]
        for suffix, label, args, study in POOLED:
            out.append({"id": "pooled/%s" % suffix, "group": "pooled", "run": "pooled", "label": label,
                        "files": list(runs), "args": args + extra, "study_roc_auc": study})
    return out


def command(binary, e, forecast_args):
    return [binary, "forecast", *e["files"], *e["args"], *forecast_args, "--json", "--quiet"]


def run_one(cmd):
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.monotonic() - t0


def write_atomic(path, obj):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=d, prefix=".forecast_validation_")
    with os.fdopen(fd, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def parse_pair(text):
    try:
        a, b = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError("expected REPEATS,REALISATIONS (two positive integers), got %r" % text)
    if a < 1 or b < 1:
        raise argparse.ArgumentTypeError("expected two positive integers, got %r" % text)
    return a, b


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cytoquake", help="the cytoquake program")
    ap.add_argument("runs", nargs="+", help="run files with a full spectrum at every cycle of the window")
    ap.add_argument("--out", required=True, help="the JSON file (created, or resumed)")
    ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, help="experiments at a time")
    ap.add_argument("--only", nargs="+", metavar="ID", help="only these experiment ids (e.g. pooled/U)")
    ap.add_argument("--pooled-trainings", type=parse_pair, metavar="R,M",
                    help="repeats and realisations of the pooled experiments (default: forecast's, 5,5)")
    ap.add_argument("--forecast-args", default="", help="more arguments for every forecast call, space-separated")
    ap.add_argument("--list", action="store_true", help="print the experiments' ids and commands, run nothing")
    args = ap.parse_args()
    if args.jobs < 1:
        ap.error("-j must be at least 1")
    for r in args.runs:
        if not os.path.isfile(r):
            print("forecast_validation: %s: no such run file" % r, file=sys.stderr)
            return 1
    names = [os.path.basename(r) for r in args.runs]
    if len(set(names)) != len(names):
        ap.error("run files must have distinct names (the experiment ids are made from them)")
    todo = experiments(args.runs, args.pooled_trainings)
    if args.only:
        known = {e["id"] for e in todo}
        for i in args.only:
            if i not in known:
                ap.error("--only: no experiment %r (known: %s)" % (i, ", ".join(sorted(known))))
        todo = [e for e in todo if e["id"] in args.only]
    extra = args.forecast_args.split()
    if args.list:
        for e in todo:
            print(e["id"], " ".join(command(args.cytoquake, e, extra)))
        return 0

    state = {"version": 1, "experiments": {}}
    if os.path.exists(args.out):
        with open(args.out) as f:
            state = json.load(f)
        if state.get("version") != 1 or not isinstance(state.get("experiments"), dict):
            print("forecast_validation: %s: not a forecast validation file (version 1)" % args.out, file=sys.stderr)
            return 1
    # The command is recorded with the run files' names only, so that the file does not
    # depend on where the runs were.
    def recorded(e):
        return ["cytoquake", "forecast", *[os.path.basename(f) for f in e["files"]], *e["args"], *extra, "--json"]

    pending = [e for e in todo if state["experiments"].get(e["id"], {}).get("command") != recorded(e)]
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run_one, command(args.cytoquake, e, extra)): e for e in pending}
        for fut in concurrent.futures.as_completed(futures):
            e = futures[fut]
            p, seconds = fut.result()
            if p.returncode != 0:
                failed += 1
                print("forecast_validation: %s failed (exit %d): %s" % (e["id"], p.returncode, p.stderr.strip()),
                      file=sys.stderr)
                continue
            entry = {k: e[k] for k in ("group", "run", "label", "study_roc_auc")}
            entry["command"] = recorded(e)
            entry["wall_seconds"] = round(seconds, 1)
            entry["result"] = json.loads(p.stdout)
            state["experiments"][e["id"]] = entry
            write_atomic(args.out, state)
            r = entry["result"]
            print("%-40s ROC AUC %s  PR AUC* %s  (%.0f s)" % (e["id"], r["roc_auc"], r["pr_auc_star"], seconds))
    if not os.path.exists(args.out):
        write_atomic(args.out, state)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
