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


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
