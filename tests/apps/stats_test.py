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
import numpy as np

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
        # With the streaming stability analysis (lambda_P, n_soft / n_stiff) every 10 cycles.
        cls.stab_file = os.path.join(cls.d, "stab.h5")
        p = run("simulate", C33, "--out", cls.stab_file, "--duration", "12", "--snapshot-every", "10",
                "--stability", "every=10", "--quiet")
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

    def test_categories_structure_and_observables(self):
        p = run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "20", "--subsample", "0", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        with h5py.File(self.run_file, "r") as f:
            c = f["cycles"]
            t = c["t"][:]
            sel = t >= 5.0
            du = c["dU"][:][sel] / 4.1
            cat = np.select([du < -100, du < 0, du <= 100], [0, 1, 2], 3)
            for name in ("displacement_nm", "n_motor_walking", "n_linker_unbinding", "dH"):
                with self.subTest(name=name):
                    r = j["correlates"][name]
                    self.assertEqual(r["categories"], ["release", "small_release", "small_gain", "gain"])
                    x = c[name][:][sel].astype(float)
                    ok = ~np.isnan(x)
                    self.assertEqual(r["cycles"], [int(((cat == k) & ok).sum()) for k in range(4)])
                    self.assertEqual(r["n"], r["cycles"])  # --subsample 0
                    for k in range(4):
                        v = x[(cat == k) & ok]
                        if len(v):
                            self.assertAlmostEqual(r["median"][k], float(np.median(v)), places=9)
                            self.assertAlmostEqual(r["mean"][k], float(np.mean(v)), places=9)
                    self.assertIsNone(r["p_value"][1][1])
                    for a in range(4):
                        for b in range(4):
                            if a != b and r["p_value"][a][b] is not None:
                                self.assertEqual(r["p_value"][a][b], r["p_value"][b][a])
                                self.assertTrue(0.0 <= r["p_value"][a][b] <= 1.0)
            self.assertAlmostEqual(j["displacement_mean_nm"], float(np.mean(c["displacement_nm"][:][sel])), places=9)
            self.assertAlmostEqual(j["tension_entropy_mean"], float(np.mean(c["tension_entropy"][:][sel])), places=9)
            # Structure: the snapshots of the window (t >= 5 s: cycles 200 and 400).
            st = f["snapshots/t"][:]
            keep = np.nonzero(st >= 5.0)[0]
            self.assertEqual(j["snapshots_analysed"], len(keep))
            rg = []
            for i in keep:
                a, n = int(f["snapshots/bead_positions_start"][i]), int(f["snapshots/bead_positions_count"][i])
                x = f["snapshots/bead_positions"][a:a + n].reshape(-1, 3)
                rg.append(np.sqrt(np.mean(np.sum((x - x.mean(axis=0)) ** 2, axis=1))))
            self.assertAlmostEqual(j["Rg_nm"], float(np.mean(rg)), places=6)
            # Filament lengths: monomers x 2.7 nm, pooled over the filaments of those snapshots.
            lengths = []
            for i in keep:
                s0, n0 = int(f["snapshots/cylinder_monomers_start"][i]), int(f["snapshots/cylinder_monomers_count"][i])
                s1, n1 = int(f["snapshots/filament_beads_start"][i]), int(f["snapshots/filament_beads_count"][i])
                mono = f["snapshots/cylinder_monomers"][s0:s0 + n0]
                ends = np.cumsum(f["snapshots/filament_beads"][s1:s1 + n1] - 1)
                lengths.extend(np.diff(np.concatenate([[0], np.cumsum(mono)[ends - 1]])) * 2.7)
            self.assertAlmostEqual(j["filament_length_mean_nm"], float(np.mean(lengths)), places=6)
            self.assertAlmostEqual(j["filament_length_sd_nm"], float(np.std(lengths)), places=6)
            releases = int((du < -100).sum())
            self.assertEqual(j["n_release_gt_threshold"], releases)
            self.assertAlmostEqual(j["max_release_kT"], float(-du.min()), places=9)
            self.assertEqual(len(j["eta_filament"]), int(c["filaments"][-1]))
        # No /stability: lambda_p and the Hessian measures are n/a, and the report says so.
        self.assertNotIn("lambda_p", j["correlates"])
        self.assertTrue(any("/stability" in n for n in j["notes"]))
        # The default subsample draws the middle categories down to 300 at most.
        d = json.loads(run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "20", "--json").stdout)
        self.assertLessEqual(d["correlates"]["dH"]["n"][1], 300)
        self.assertEqual(d["correlates"]["dH"]["n"][0], j["correlates"]["dH"]["n"][0])

    def test_stability_correlates_and_curves(self):
        rep = os.path.join(self.d, "stab_report.h5")
        p = run("stats", self.stab_file, "--qss-start", "2", "--bootstrap", "20", "--json", "--out", rep, "--force")
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        with h5py.File(self.stab_file, "r") as f, h5py.File(rep, "r") as g:
            st = f["stability"]
            keep = st["t"][:] >= 2.0
            self.assertEqual(j["stability_records"], int(keep.sum()))
            self.assertAlmostEqual(j["unstable_fraction"], float(np.mean(st["n_unstable"][:][keep] / st["dofs"][:][keep])), places=12)
            self.assertAlmostEqual(j["mean_ipr_stable_mean"], float(np.mean(st["mean_ipr_stable"][:][keep])), places=9)
            # A record of cycle c pairs with the increment of row c + 1.
            cyc = st["cycle"][:][keep]
            du = f["cycles/dU"][:][cyc + 1] / 4.1
            lp = st["lambda_p"][:][keep]
            cat = np.select([du < -100, du < 0, du <= 100], [0, 1, 2], 3)
            self.assertEqual(j["correlates"]["lambda_p"]["cycles"], [int(((cat == k) & ~np.isnan(lp)).sum()) for k in range(4)])
            runs = g["runs"]
            def arr(name):
                a, n = int(runs[name + "_start"][0]), int(runs[name + "_count"][0])
                return runs[name][a:a + n]
            np.testing.assert_array_equal(arr("stab_t"), st["t"][:][keep])
            np.testing.assert_array_equal(arr("stab_mean_ipr"), st["mean_ipr_stable"][:][keep])
            np.testing.assert_array_equal(arr("stab_graph_components"), f["cycles/graph_components"][:][cyc])
            small = lp[(cat == 1) & ~np.isnan(lp)]
            np.testing.assert_array_equal(arr("corr_lambda_p_small_release"), small)
            self.assertEqual(len(arr("corr_lambda_p_p")), 16)
            last = np.nonzero(keep)[0][-1]
            a, n = int(st["eigenvalues_start"][last]), int(st["eigenvalues_count"][last])
            np.testing.assert_array_equal(arr("qss_eigenvalues"), st["eigenvalues"][a:a + n])
            kde = arr("kde_density")
            nx, ny = len(arr("kde_du_kT")), len(arr("kde_log10_lambda_p"))
            self.assertEqual(len(kde), nx * ny)
            dx = arr("kde_du_kT")[1] - arr("kde_du_kT")[0]
            dy = arr("kde_log10_lambda_p")[1] - arr("kde_log10_lambda_p")[0]
            self.assertAlmostEqual(float(kde.sum() * dx * dy), 1.0, delta=0.05)
            np.testing.assert_array_equal(arr("u_kT"), f["cycles/U"][:][f["cycles/t"][:] >= 2.0] / 4.1)
            self.assertEqual(int(g.attrs["report_version"]), 3)

    def test_partial_spectra_give_counts_but_no_spectral_means(self):
        """Records of a partial spectrum (--nev) count the whole spectrum's modes (by inertia),
        so the unstable fraction is the full-spectrum run's; the means defined over the whole
        spectrum (mean IPR, geometric mean, spacing ratio, lambda_P) are n/a, with a note."""
        part = os.path.join(self.d, "partial.h5")
        p = run("simulate", C33, "--out", part, "--duration", "12", "--snapshot-every", "10",
                "--stability", "every=10", "--nev", "2", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        reports = []
        for f in (self.stab_file, part):
            q = run("stats", f, "--qss-start", "2", "--bootstrap", "20", "--json")
            self.assertEqual(q.returncode, 0, q.stderr)
            reports.append(json.loads(q.stdout))
        full, partial = reports
        self.assertEqual(partial["stability_records"], full["stability_records"])
        self.assertEqual(partial["unstable_fraction"], full["unstable_fraction"])
        self.assertEqual(partial["soft_fraction"], full["soft_fraction"])
        for k in ("mean_ipr_stable_mean", "geometric_mean_stable_mean", "lambda_p_median", "mean_ipr_stable_late"):
            self.assertIsNotNone(full[k], k)
            self.assertIsNone(partial[k], k)
        self.assertIsNone(partial["mean_spacing_ratio_mean"])
        self.assertEqual(sum(partial["correlates"]["lambda_p"]["cycles"]), 0)
        self.assertTrue(any("hold a partial spectrum" in n for n in partial["notes"]), partial["notes"])
        self.assertFalse(any("partial spectrum" in n for n in full.get("notes", [])))

    def test_records_from_modes(self):
        """--stability R.h5: the Hessian measures from `modes RUN.h5 --snapshot all --out R.h5`
        equal those of the run's own streamed records (the offline records are the streamed
        ones); records of another run, a file without records and a count that does not match
        the runs are refused."""
        rec = os.path.join(self.d, "records.h5")
        p = run("modes", self.stab_file, "--snapshot", "all", "--out", rec)
        self.assertEqual(p.returncode, 0, p.stderr)
        own = run("stats", self.stab_file, "--qss-start", "2", "--bootstrap", "20", "--json")
        other = run("stats", self.stab_file, "--qss-start", "2", "--bootstrap", "20", "--json", "--stability", rec)
        self.assertEqual(own.returncode, 0, own.stderr)
        self.assertEqual(other.returncode, 0, other.stderr)
        a, b = json.loads(own.stdout), json.loads(other.stdout)
        self.assertGreater(b["stability_records"], 0)
        # Every snapshot (every 10 cycles) against the streamed records (every 10 cycles).
        self.assertEqual(b["stability_records"], a["stability_records"])
        for k in ("unstable_fraction", "soft_fraction", "mean_ipr_stable_mean", "geometric_mean_stable_mean"):
            self.assertEqual(a[k], b[k], k)
        self.assertEqual(b["provenance"]["stability_inputs"], [rec])
        # The records of another seed's run (same dt, so the same cycle times) are refused, as
        # are those of a shorter run.
        seed2 = os.path.join(self.d, "seed2.h5")
        p = run("simulate", C33, "--out", seed2, "--duration", "12", "--seed", "2", "--snapshot-every", "200", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run("stats", seed2, "--qss-start", "2", "--json", "--stability", rec)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("records.h5: /stability record", p.stderr)
        self.assertIn("is not of " + seed2 + " (its cycle", p.stderr)
        self.assertIn("beads", p.stderr)
        short = os.path.join(self.d, "short.h5")
        p = run("simulate", C33, "--out", short, "--duration", "3", "--snapshot-every", "200", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        p = run("stats", short, "--qss-start", "2", "--json", "--stability", rec)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("(it has 60 cycles)", p.stderr)
        p = run("stats", self.run_file, "--qss-start", "2", "--stability", self.run_file)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("has no /stability records", p.stderr)
        p = run("stats", self.run_file, self.stab_file, "--qss-start", "2", "--stability", rec)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("one records file per run, in the runs' order (2 runs, 1 files)", p.stderr)

    def test_figures_from_the_report(self):
        # scripts/figures.py draws every panel of a report with /stability; a report without
        # it gets the panels it can and says which it skipped.
        script = os.path.join(os.path.dirname(os.path.abspath(DATA)), "scripts", "figures.py")
        rep = os.path.join(self.d, "fig_report.h5")
        self.assertEqual(run("stats", self.stab_file, "--qss-start", "2", "--bootstrap", "20", "--out", rep,
                             "--force").returncode, 0)
        out = os.path.join(self.d, "figs")
        p = subprocess.run(["/usr/bin/python3", script, rep, "--out", out, "--pdf"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        panels = ["energy_trajectory", "ccdf", "weibull_plot", "psd_semivariogram", "categories", "rank_size",
                  "eta_filament", "hessian_trends", "du_lambda_p_density", "dos_ipr", "level_spacings"]
        for name in panels:
            for ext in ("png", "pdf"):
                path = os.path.join(out, f"{name}.{ext}")
                self.assertTrue(os.path.getsize(path) > 1000, path)
        plain = os.path.join(self.d, "plain_report.h5")
        self.assertEqual(run("stats", self.run_file, "--qss-start", "5", "--bootstrap", "20", "--out", plain,
                             "--force").returncode, 0)
        p = subprocess.run(["/usr/bin/python3", script, plain, rep, "--out", os.path.join(self.d, "figs2")],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("not drawn: hessian_trends", p.stdout)
        p = subprocess.run(["/usr/bin/python3", script, self.run_file, "--out", out], capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("not a cytoquake stats report", p.stderr)

    def test_the_committed_validation_report_still_draws(self):
        # docs/figures/ was drawn from docs/validation/C33_report.h5: this program still reads it.
        root = os.path.dirname(os.path.abspath(DATA))
        out = os.path.join(self.d, "validation_figs")
        p = subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", "figures.py"),
                            os.path.join(root, "docs", "validation", "C33_report.h5"), "--out", out, "--run", "4"],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("not drawn", p.stdout)
        figures = os.path.join(root, "docs", "figures")  # its subfolders hold other reports' panels (campaigns/)
        self.assertEqual(sorted(os.listdir(out)),
                         sorted(f for f in os.listdir(figures) if os.path.isfile(os.path.join(figures, f))))

    def test_older_runs_say_what_is_missing(self):
        # A run of format 7 (no per-cycle observables), continued to 10 s in its own format.
        import tarfile
        legacy = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io", "data", "run_files")
        with tempfile.TemporaryDirectory() as d:
            with tarfile.open(os.path.join(legacy, "run_v7.tar.xz")) as t:
                t.extractall(d)
            path = os.path.join(d, "run_v7.h5")
            self.assertEqual(run("simulate", "--resume", path, "--duration", "10").returncode, 0)
            p = run("stats", path, "--qss-start", "0", "--bootstrap", "20", "--json")
            self.assertEqual(p.returncode, 0, p.stderr)
            j = json.loads(p.stdout)
            self.assertIsNone(j["displacement_mean_nm"])
            self.assertNotIn("displacement_nm", j["correlates"])
            self.assertIn("n_motor_walking", j["correlates"])  # counted in every version
            self.assertTrue(any("observe" in n for n in j["notes"]))

    def test_several_runs_keep_going_past_a_bad_one(self):
        missing = os.path.join(self.d, "missing.h5")
        p = run("stats", self.run_file, missing, self.run_file, "--qss-start", "5", "--bootstrap", "50", "--json")
        self.assertEqual(p.returncode, 1)
        j = json.loads(p.stdout)
        self.assertEqual([r["file"] for r in j["runs"]], [self.run_file, missing, self.run_file])
        self.assertIn("no such trajectory", j["runs"][1]["error"])
        self.assertEqual(j["mean"]["eta_neg"], j["runs"][0]["eta_neg"])  # two equal runs
        self.assertEqual(j["sd"]["eta_neg"], 0.0)
        # The pooled sample of two copies of one run: the same eta and fits, twice the counts.
        self.assertEqual(j["pooled"]["n_release"], 2 * j["runs"][0]["n_release"])
        self.assertAlmostEqual(j["pooled"]["eta_neg"], j["runs"][0]["eta_neg"], places=9)
        self.assertAlmostEqual(j["pooled"]["k_neg_mle"], j["runs"][0]["k_neg_mle"], places=6)
        self.assertEqual(j["pooled"]["n_release_gt_threshold"], 2 * j["runs"][0]["n_release_gt_threshold"])

    def test_bad_input(self):
        for args, code, fragment in [
                (("stats", os.path.join(self.d, "nope.h5")), 1, "nope.h5: no such trajectory"),
                (("stats", self.run_file), 1, "no cycle ends in the window [1000, inf) s (the run ends at t = 30 s"),
                (("stats", self.run_file, "--qss-start", "10", "--until", "11"), 1, "fewer than 50"),
                (("stats", self.run_file, "--qss-start", "10", "--until", "5"), 2, "must be after --qss-start"),
                (("stats", C33), 1, C33),
                (("stats", os.path.join(os.path.dirname(os.path.abspath(DATA)), "docs", "validation", "C33_report.h5")),
                 1, "not a run file")]:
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
        # Every statistic of U and dU is the run's; the run-file measures (structure,
        # observables, correlates) need a run file.
        for k in b:
            if k not in ("file", "provenance", "notes"):
                self.assertEqual(a[k], b[k], k)
        self.assertIn("Rg_nm", a)
        self.assertNotIn("Rg_nm", b)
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
                (("stats", self.run_file, "--series", self.series), 2, "one of the three"),
                (("stats", self.run_file, "--column", "2"), 2, "--column applies to --series only")]:
            with self.subTest(args=args):
                p = run(*args)
                self.assertEqual(p.returncode, code, p.stderr)
                self.assertIn(fragment, p.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
