#!/usr/bin/env python3
"""`cytoquake stats` end to end on a real short run: the report's keys and values, one JSON
object per run or per set of runs, and the bad-input cases (a missing file, a window the run
does not reach, a window too short to fit, --until before --qss-start)."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py

BIN = sys.argv[1]
DATA = sys.argv[2]
C33 = os.path.join(DATA, "conditions", "C33.toml")
KEYS = ["cycles", "eta_neg", "eta_pos", "k_neg", "k_pos", "lambda_neg_kT", "lambda_pos_kT", "k_neg_mle", "k_pos_mle",
        "k_neg_mle_ci", "k_pos_mle_ci", "sigma_neg_kT", "sigma_pos_kT", "n_release_gt_threshold",
        "n_accum_gt_threshold", "beta", "H_a"]


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True)


class Stats(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="cq_stats_")
        cls.run_file = os.path.join(cls.d, "run.h5")
        p = run("simulate", C33, "--out", cls.run_file, "--duration", "30", "--snapshot-every", "200", "--quiet")
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d, ignore_errors=True)

    def test_one_run(self):
        p = run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "200", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        for k in KEYS:
            self.assertIn(k, j)
        self.assertEqual(j["cycles"], 501)  # t = 5.00 ... 30.00 s in steps of 0.05 s
        self.assertEqual(j["n_release"] + j["n_gain"], j["cycles"])
        for k in ("eta_neg", "eta_pos", "k_neg", "k_pos_mle", "sigma_neg_kT", "beta", "H_a"):
            self.assertTrue(math.isfinite(j[k]), k)
        lo, hi = j["k_neg_mle_ci"]
        self.assertLess(lo, j["k_neg_mle"])
        self.assertGreater(hi, j["k_neg_mle"])
        self.assertEqual(j["provenance"]["inputs"], [self.run_file])
        self.assertEqual(j["provenance"]["window_s"], [5.0, None])
        # The same seed gives the same intervals; the text report names the file.
        again = json.loads(run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "200", "--json").stdout)
        self.assertEqual(again["k_neg_mle_ci"], j["k_neg_mle_ci"])
        text = run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "200")
        self.assertIn(self.run_file + ": 501 increments", text.stdout)
        self.assertIn("Hausdorff H_a", text.stdout)

    def test_report_file(self):
        rep = os.path.join(self.d, "report.h5")
        p = run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "100", "--json", "--out", rep)
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        with h5py.File(rep, "r") as f:
            self.assertEqual(int(f.attrs["num_runs"]), 1)
            self.assertEqual(json.loads(f.attrs["provenance"])["inputs"], [self.run_file])
            for k in ("cycles", "eta_neg", "k_neg", "k_pos_mle", "beta", "H_a", "n_release_gt_threshold"):
                self.assertEqual(f["/runs/" + k][0], j[k], k)
            self.assertEqual(f["/runs/k_neg_mle_lo"][0], j["k_neg_mle_ci"][0])
            n = int(f["/runs/ccdf_neg_x_count"][0])
            self.assertEqual(n, j["n_release"])
            p_ccdf = f["/runs/ccdf_neg_p"][:n]
            self.assertEqual(p_ccdf[0], 1.0)
            self.assertTrue((p_ccdf[1:] < p_ccdf[:-1]).all())
            self.assertGreater(int(f["/runs/psd_density_count"][0]), 10)
            self.assertEqual(f["/runs/semivariogram_lag"][0], 1)
            unit = f["/runs/psd_density"].attrs["unit"]
            self.assertEqual(unit.decode() if isinstance(unit, bytes) else unit, "kT^2/Hz")
        # Never overwritten without --force.
        p = run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "10", "--out", rep)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--force", p.stderr)
        # Several inputs: one record per analysed input, `input` indexing provenance's inputs.
        missing = os.path.join(self.d, "missing.h5")
        p = run("stats", self.run_file, missing, self.run_file, "--qss-start", "5", "--bootstrap", "10", "--out", rep,
                "--force")
        self.assertEqual(p.returncode, 1)
        with h5py.File(rep, "r") as f:
            self.assertEqual(list(f["/runs/input"][:]), [0, 2])

    def test_several_runs_keep_going_past_a_bad_one(self):
        missing = os.path.join(self.d, "missing.h5")
        p = run("stats", self.run_file, missing, self.run_file, "--qss-start", "5", "--bootstrap", "50", "--json")
        self.assertEqual(p.returncode, 1)
        j = json.loads(p.stdout)
        self.assertEqual([r["file"] for r in j["runs"]], [self.run_file, missing, self.run_file])
        self.assertIn("no such trajectory", j["runs"][1]["error"])
        self.assertEqual(j["mean"]["eta_neg"], j["runs"][0]["eta_neg"])  # two equal runs
        self.assertEqual(j["sd"]["eta_neg"], 0.0)

    def test_bad_input(self):
        for args, code, fragment in [
                (("stats", os.path.join(self.d, "nope.h5")), 1, "nope.h5: no such trajectory"),
                (("stats", self.run_file), 1, "no cycle ends in the window [1000, inf) s (the run ends at t = 30 s"),
                (("stats", self.run_file, "--qss-start", "10", "--until", "11"), 1, "fewer than 50"),
                (("stats", self.run_file, "--qss-start", "10", "--until", "5"), 2, "must be after --qss-start"),
                (("stats", C33), 1, C33)]:
            with self.subTest(args=args):
                p = run(*args)
                self.assertEqual(p.returncode, code, p.stderr)
                self.assertIn(fragment, p.stderr)


class Series(unittest.TestCase):
    """--series: a plain text series of U gives the same statistics as the run it came from."""

    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="cq_series_")
        cls.run_file = os.path.join(cls.d, "run.h5")
        p = run("simulate", C33, "--out", cls.run_file, "--duration", "30", "--snapshot-every", "200", "--seed", "2",
                "--quiet")
        assert p.returncode == 0, p.stderr
        with h5py.File(cls.run_file, "r") as f:
            t, U = f["/cycles/t"][:], f["/cycles/U"][:]
        cls.series = os.path.join(cls.d, "U.txt")
        with open(cls.series, "w") as fh:
            fh.write("# t (s)  U (pN nm), from %s\n" % cls.run_file)
            for a, b in zip(t, U):
                fh.write("%r %r\n" % (float(a), float(b)))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d, ignore_errors=True)

    def test_series_equals_run(self):
        a = json.loads(run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "100", "--json").stdout)
        p = run("stats", "--series", self.series, "--column", "2", "--time-column", "1", "--qss-start", "5",
                "--bootstrap", "100", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        b = json.loads(p.stdout)
        for k in a:
            if k not in ("file", "provenance"):
                self.assertEqual(a[k], b[k], k)
        self.assertEqual(b["provenance"]["series"], {"column": 2, "time_column": 1, "dt_s": 0.05, "units": "pN_nm"})
        # Without a time column, data line k (from 0) is at t = k dt: line 99 (the run's t = 5.00 s)
        # is at 4.95 s, so the window [5 s, end) holds one sample fewer.
        c = json.loads(run("stats", "--series", self.series, "--column", "2", "--qss-start", "5",
                           "--bootstrap", "100", "--json").stdout)
        self.assertEqual(c["cycles"], a["cycles"] - 1)

    def test_series_errors(self):
        bad = os.path.join(self.d, "bad.txt")
        with open(bad, "w") as fh:
            fh.write("# U\n1.0\n2.0\nthree\n")
        for args, code, fragment in [
                (("stats", "--series", bad), 1, bad + ":4: column 1 is 'three', not a finite number"),
                (("stats", "--series", self.series, "--column", "3"), 1, ":2: has 2 columns, column 3 is asked for"),
                (("stats", "--series", self.series, "--units", "eV"), 2, "--units"),
                (("stats", self.run_file, "--series", self.series), 2, "one of the two"),
                (("stats", self.run_file, "--column", "2"), 2, "--column applies to --series only")]:
            with self.subTest(args=args):
                p = run(*args)
                self.assertEqual(p.returncode, code, p.stderr)
                self.assertIn(fragment, p.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
