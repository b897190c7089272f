#!/usr/bin/env python3
"""Stored reference outputs: the numbers that must not move by accident.

Runs the real programs on the bundled inputs and compares every number, bit for bit, with the
reference files in tests/reference/data (what each case runs: CASES below and README.md).
With --regenerate it writes those files instead; that is done only in a commit that changes
the numbers on purpose and says why.

    check_references.py CYTOQUAKE REFERENCE_DRIVER DATA_DIR [--regenerate] [--only NAME ...]

Exit status 0 when every case matches, 1 when one differs (each difference is printed with
its path, the stored and the new value), 2 for a usage error.
"""
import argparse
import hashlib
import json
import math
import os
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REFS = os.path.join(HERE, "data")
# Arrays longer than this are stored as a digest of their bytes with a few values beside it
# (bit-for-bit all the same; the values say where a difference is large).
FULL_ARRAY_LIMIT = 2000
# Wall-clock columns and attributes: not reproducible, never compared; and the input's path
# (`modes --json` prints it), which depends on where the checkout is.
NOT_COMPARED = {"wall_seconds", "chemistry_seconds", "minimization_seconds", "bookkeeping_seconds",
                "stability_seconds", "hessian_seconds", "eigen_seconds", "seconds", "input"}
NETWORKS = ["single_filament", "two_filaments_linker", "network50"]
CHECKPOINTS = ["C33_seed1_checkpoint", "C33_seed3_checkpoint", "C33_seed3_t1208_checkpoint",
               "C33_seed11_t2000_checkpoint"]
CHECKPOINT_CYCLES = 20
# The simulation case: the bundled default condition for 200 cycles (dt = 0.05 s) with the
# streaming stability analysis, as `make demo` runs it.
SIMULATE_DURATION = "10"


def environment():
    env = dict(os.environ)
    # One BLAS thread: LAPACK's results may depend on how a reduction is split between threads.
    env["OPENBLAS_NUM_THREADS"] = "1"
    env["OMP_NUM_THREADS"] = "1"
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def run_json(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, env=environment())
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stderr))
    return json.loads(p.stdout)


def drop_wall_clock(obj):
    if isinstance(obj, dict):
        return {k: drop_wall_clock(v) for k, v in obj.items() if k not in NOT_COMPARED}
    if isinstance(obj, list):
        return [drop_wall_clock(v) for v in obj]
    return obj


def array_record(values):
    """A dataset as stored: in full when short, else its digest and a few values."""
    a = np.asarray(values)
    if a.dtype.kind == "f":
        a = a.astype("<f8")
    elif a.dtype.kind in "iu":
        a = a.astype("<i8")
    else:
        return a.tobytes().decode("utf-8", "replace")
    if a.size <= FULL_ARRAY_LIMIT:
        return a.tolist()
    return {"n": int(a.size), "sha256": hashlib.sha256(a.tobytes()).hexdigest(),
            "first": a[:4].tolist(), "last": a[-4:].tolist(),
            "sum": math.fsum(a.tolist()) if a.dtype.kind == "f" else int(a.sum())}


def trajectory_tables(path):
    out = {}
    with h5py.File(path, "r") as f:
        for table in ("cycles", "snapshots", "stability"):
            if table not in f:
                continue
            out[table] = {name: array_record(f[table][name][()])
                          for name in sorted(f[table]) if name not in NOT_COMPARED}
    return out


def case_energy(args, net):
    return run_json([args.cytoquake, "energy", os.path.join(args.data, "networks", net + ".json"), "--json"])


def case_modes(args, net):
    return drop_wall_clock(run_json([args.cytoquake, "modes", os.path.join(args.data, "networks", net + ".json"),
                                     "--json"]))


def case_terms(args, net):
    return run_json([args.driver, "terms", os.path.join(args.data, "networks", net + ".json")])


def case_cycles(args, checkpoint):
    bench = os.path.join(args.data, "benchmarks")
    return run_json([args.driver, "cycles", os.path.join(bench, "C33_seed1_config.toml"),
                     os.path.join(bench, checkpoint + ".json"), str(CHECKPOINT_CYCLES)])


def case_simulate(args, condition):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run.h5")
        cmd = [args.cytoquake, "simulate", os.path.join(args.data, "conditions", condition + ".toml"), "--out", out,
               "--duration", SIMULATE_DURATION, "--snapshot-every", "20", "--stability", "every=20", "--quiet"]
        p = subprocess.run(cmd, capture_output=True, text=True, env=environment())
        if p.returncode != 0:
            raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stderr))
        return trajectory_tables(out)


CASES = {}
for _n in NETWORKS:
    CASES["energy_" + _n] = (case_energy, _n)
    CASES["terms_" + _n] = (case_terms, _n)
    CASES["modes_" + _n] = (case_modes, _n)
for _c in CHECKPOINTS:
    CASES["cycles_" + _c] = (case_cycles, _c)
CASES["simulate_C33_200_cycles"] = (case_simulate, "C33")


def same_bits(a, b):
    if isinstance(a, float) or isinstance(b, float):
        if not (isinstance(a, (int, float)) and isinstance(b, (int, float))):
            return False
        return struct.pack("<d", float(a)) == struct.pack("<d", float(b)) and type(a) is type(b)
    return a == b


def differences(stored, new, path="", out=None, limit=20):
    out = [] if out is None else out
    if len(out) >= limit:
        return out
    if isinstance(stored, dict) and isinstance(new, dict):
        for k in sorted(set(stored) | set(new)):
            if k not in new:
                out.append("%s/%s: missing in the new output" % (path, k))
            elif k not in stored:
                out.append("%s/%s: not in the reference" % (path, k))
            else:
                differences(stored[k], new[k], path + "/" + k, out, limit)
    elif isinstance(stored, list) and isinstance(new, list):
        if len(stored) != len(new):
            out.append("%s: %d values in the reference, %d now" % (path, len(stored), len(new)))
        for i, (s, n) in enumerate(zip(stored, new)):
            differences(s, n, "%s[%d]" % (path, i), out, limit)
    elif not same_bits(stored, new):
        out.append("%s: reference %r, now %r" % (path, stored, new))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cytoquake")
    ap.add_argument("driver")
    ap.add_argument("data")
    ap.add_argument("--regenerate", action="store_true", help="write the reference files from these programs")
    ap.add_argument("--only", nargs="+", choices=sorted(CASES), help="these cases alone")
    args = ap.parse_args()
    names = args.only or list(CASES)
    failed = []
    for name in names:
        fn, arg = CASES[name]
        new = fn(args, arg)
        path = os.path.join(REFS, name + ".json")
        if args.regenerate:
            os.makedirs(REFS, exist_ok=True)
            with open(path, "w") as f:
                json.dump(new, f, sort_keys=True, separators=(",", ":"))
                f.write("\n")
            print("wrote %s" % os.path.relpath(path))
            continue
        if not os.path.exists(path):
            print("%s: no reference file %s (regenerate: tests/reference/README.md)" % (name, path))
            failed.append(name)
            continue
        with open(path) as f:
            stored = json.load(f)
        diff = differences(stored, json.loads(json.dumps(new)))
        if diff:
            failed.append(name)
            print("%s: DIFFERS from %s" % (name, os.path.relpath(path)))
            for d in diff:
                print("  " + d)
        else:
            print("%s: identical" % name)
    if failed:
        print("%d of %d cases differ: %s" % (len(failed), len(names), ", ".join(failed)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
