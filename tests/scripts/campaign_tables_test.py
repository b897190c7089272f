#!/usr/bin/env python3
"""scripts/campaign_tables.py on synthetic campaign reports with known trends: the rows (mean ±
sd from two runs on, the mean alone for one, n/a for none), Spearman's rho with ties and its
n, Pearson's r, where <r_k> peaks, the controls' F_T and dt tables with the 0.2 s windows,
the volumes, and bad input (exit 1 naming the file, 2 for a usage error)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = sys.argv[1]
SCRIPT = os.path.join(ROOT, "scripts", "campaign_tables.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import campaign_tables as ct  # noqa: E402


def setting(group, name, params, mean, sd=None, analysed=1):
    return {"group": group, "setting": name, "parameters": params, "mean": mean, "sd": sd or {}, "analysed": analysed}


def grid_report():
    settings = []
    for a in (1.0, 2.0):
        for j, m in enumerate((0.01, 0.02, 0.04)):
            ipr = 100.0 + 10.0 * a + (20.0 if j == 1 else 0.0)  # largest at the middle [M]
            settings.append(setting("grid", "grid-C%d%d" % (a, j), {ct.LINKER: a, ct.MOTOR: m},
                                    {"eta_neg": 10.0 - 3.0 * j, "eta_pos": 2.0, "k_neg": 0.6, "k_pos": None,
                                     "mean_ipr_stable_late": ipr, "mean_node_connectivity_mean": 0.5 * ipr - 40.0,
                                     "geometric_mean_stable_late": 3.0, "unstable_fraction": 0.003},
                                    {"eta_neg": 1.5, "eta_pos": 0.25}, analysed=2 if a == 1.0 else 1))
    return {"settings": settings}


class CampaignTables(unittest.TestCase):
    def test_rank_correlations(self):
        self.assertAlmostEqual(ct.spearman([1, 2, 3, 4], [10, 20, 30, 40]), 1.0)
        self.assertAlmostEqual(ct.spearman([1, 2, 3, 4], [4, 3, 2, 1]), -1.0)
        self.assertEqual(ct.ranks([5.0, 1.0, 5.0, 3.0]), [3.5, 1.0, 3.5, 2.0])
        # by hand: ranks x 1,2,3,4 against y 1, 2.5, 2.5, 4: r = 4.5 / sqrt(5 * 4.5)
        self.assertAlmostEqual(ct.spearman([1, 2, 3, 4], [1, 7, 7, 9]), 4.5 / (5 * 4.5) ** 0.5)
        self.assertIsNone(ct.spearman([1, 2], [3, 4]))
        self.assertIsNone(ct.spearman([1, 2, 3], [None, 4, 5]))  # pairs without a value are left out
        self.assertIsNone(ct.pearson([1, 2, 3], [2, 2, 2]))  # no variance
        self.assertEqual(ct.trend([1, 2], [3, 4]), "n/a (2 settings)")

    def test_grid(self):
        out = ct.grid(grid_report(), "r.json")
        lines = out.splitlines()
        self.assertEqual(len([l for l in lines if l.startswith("| 1.000") or l.startswith("| 2.000")]), 6)
        self.assertIn("| 1.000 | 0.0100 | 2 | 10.00 ± 1.50 | 2.00 ± 0.25 | 0.60 | n/a |", out)  # two runs: sd
        self.assertIn("| 2.000 | 0.0100 | 1 | 10.00 | 2.00 | 0.60 | n/a |", out)  # one run: the mean
        self.assertIn("[α] = 1.000 µM: η of abs(ΔU-) against [M] ρ = -1.00 (n = 3); <r_k> largest at [M] = 0.0200 "
                      "µM (inside the range)", out)
        self.assertIn("Pearson r = +1.00 (n = 6)", out)
        # columns: [alpha-actinin] 1 and 2 at each [M]; <r_k> = 100 + 10 [alpha] (+20) rises with it
        self.assertIn("[M] = 0.0200 µM: η of abs(ΔU-) against [α] n/a (2 settings); <r_k> (last 500 s) against [α] "
                      "n/a (2 settings)", out)
        self.assertEqual(ct.trend([1], [2]), "n/a (1 setting)")
        # A condition alone at its [alpha-actinin] has no [M] trend line; a column of three has one
        # (eta 7, 7, 1: ranks 2.5, 2.5, 1 against 1, 2, 3, rho = -1.5 / sqrt(2 * 1.5)).
        extra = grid_report()
        extra["settings"].append(setting("grid", "grid-C30", {ct.LINKER: 3.0, ct.MOTOR: 0.02},
                                         {"eta_neg": 1.0, "mean_ipr_stable_late": 200.0}))
        more = ct.grid(extra, "r.json")
        self.assertNotIn("[α] = 3.000 µM", more)
        self.assertIn("[M] = 0.0200 µM: η of abs(ΔU-) against [α] ρ = -0.87 (n = 3); <r_k> (last 500 s) against [α] "
                      "ρ = +1.00 (n = 3)", more)
        self.assertIn("η of abs(ΔU-) over the conditions: 4.00-10.00", out)

    def test_controls(self):
        ft = [setting("ftol", "ftol-%g" % f, {ct.FT: f, ct.DT: 0.05},
                      {"eta_neg": 8.0 + f, "eta_pos": 2.0, "unstable_fraction": 0.001 * f}) for f in (0.5, 1.0, 2.0)]
        # As the bundled plan: dt = 0.05 s at F_T = 1 pN is the F_T group's run, not the dt group's.
        dt = [setting("dt", "dt-%g" % d, {ct.FT: 1.0, ct.DT: d}, {"eta_neg": 9.0 + 20.0 * (0.05 - d), "eta_pos": 3.0})
              for d in (0.025, 0.1)]
        coarse = {"settings": [setting("dt", "dt-0.025", {ct.FT: 1.0, ct.DT: 0.025}, {"eta_neg": 6.0, "eta_pos": 1.5}),
                               setting("ftol", "ftol-1", {ct.FT: 1.0, ct.DT: 0.05}, {"eta_neg": 5.0, "eta_pos": 1.0})]}
        out = ct.controls({"settings": ft + dt}, "r.json", coarse)
        self.assertIn("| 0.500 | ftol | 1 | 8.50 | 2.00 | n/a | n/a | 0.0005 |", out)
        self.assertIn("unstable fraction ρ = +1.00 (n = 3)", out)
        self.assertIn("| 0.0250 | dt | 1 | 9.50 | 3.00 | n/a | n/a | 6.00 | 1.50 |", out)
        self.assertIn("| 0.0500 | ftol | 1 | 9.00 | 2.00 | n/a | n/a | 5.00 | 1.00 |", out)  # the F_T group's run
        self.assertIn("| 0.1000 | dt | 1 | 8.00 | 3.00 | n/a | n/a | n/a | n/a |", out)  # not in the coarse report
        self.assertNotIn("| 0.0500 | dt |", out)
        self.assertIn("against dt: η of abs(ΔU-) ρ = -1.00 (n = 3)", out)
        self.assertIn("over 0.2 s windows η of abs(ΔU-) n/a (2 settings)", out)
        self.assertNotIn("0.2 s windows", ct.controls({"settings": ft + dt}, "r.json"))
        # The F_T table has no setting of the dt group (none is at dt = 0.05 s).
        self.assertEqual(out.split("\n\n")[0].count("| dt |"), 0)

    def test_volumes(self):
        v = [setting("v%d" % b, "v%d" % b, {ct.BOX: float(b), ct.FILAMENTS: n},
                     {"eta_neg": 30.0 / b * 1000.0, "eta_pos": 2.0, "eta_filament_median": 1.1})
             for b, n in ((1000, 50), (1500, 169), (2000, 400))]
        out = ct.volumes({"settings": v}, "r.json")
        self.assertIn("| 1.50 | 3.375 | 169 | 1 | 20.00 | 2.00 | n/a | n/a | 10.00 | 1.10 |", out)
        self.assertIn("against V: η of abs(ΔU-) ρ = -1.00 (n = 3)", out)
        # eta_neg ~ 1 / edge = V^(-1/3) exactly; eta_pos constant: V^+0.00
        self.assertIn("η of abs(ΔU-) ~ V^-0.33 (n = 3); η of ΔU+ ~ V^+0.00 (n = 3)", out)
        self.assertIn("over the sizes: 7.50-15.00 (n = 3)", out)
        self.assertIn("k of abs(ΔU-) n/a (0 settings)", out)
        a, n = ct.loglog_slope([1.0, 8.0], [2.0, None])
        self.assertEqual((a, n), (None, 1))
        self.assertAlmostEqual(ct.loglog_slope([1.0, 2.0, 4.0], [3.0, 12.0, 48.0])[0], 2.0)

    def test_command_line_and_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            good = os.path.join(d, "grid.json")
            with open(good, "w") as f:
                json.dump(grid_report(), f)
            r = subprocess.run([sys.executable, SCRIPT, good, "--kind", "grid", "--group", "grid"], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("Pearson r = +1.00", r.stdout)
            for args, message in (([good, "--kind", "volumes"], "run.box_size"),
                                  ([good, "--kind", "grid", "--group", "other"], "no setting of the groups other"),
                                  ([os.path.join(d, "missing.json"), "--kind", "grid"], "cannot read")):
                r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
                self.assertEqual(r.returncode, 1, args)
                self.assertIn(message, r.stderr)
                self.assertIn(".json", r.stderr)
            r = subprocess.run([sys.executable, SCRIPT, good, "--kind", "grid", "--coarse", good], capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 2)  # a usage error
            self.assertIn("--coarse: only for --kind controls", r.stderr)
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                json.dump({"runs": []}, f)
            r = subprocess.run([sys.executable, SCRIPT, bad, "--kind", "grid"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("bad.json: not a `cytoquake stats --campaign --json` report", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
