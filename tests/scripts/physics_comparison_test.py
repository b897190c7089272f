#!/usr/bin/env python3
"""scripts/physics_comparison.py: the exact permutation test (identical sets give p = 1,
sets apart give the smallest possible p, 2/252 for 5 against 5, and a shifted run moves it),
random splits beyond a million (they agree with the exact p, repeat, and bound p below),
runs without a value are left out of that quantity, the committed C33 report against itself,
and bad input (exit 1 naming the file)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = sys.argv[1]
SCRIPT = os.path.join(ROOT, "scripts", "physics_comparison.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import physics_comparison as pc  # noqa: E402


def report(runs):
    return {"runs": runs}


class PhysicsComparison(unittest.TestCase):
    def test_permutation_p(self):
        self.assertEqual(pc.permutation_p([1, 2, 3, 4, 5], [1, 2, 3, 4, 5]), 1.0)
        self.assertAlmostEqual(pc.permutation_p([1, 2, 3, 4, 5], [11, 12, 13, 14, 15]), 2 / 252)
        # one run of the second set inside the first: no longer the most extreme split
        p = pc.permutation_p([1, 2, 3, 4, 5], [3.5, 12, 13, 14, 15])
        self.assertGreater(p, 2 / 252)
        self.assertLess(p, 0.1)
        # by hand for 2 against 2: splits {a,b}: |mean diff| of (1,2|3,4)=2, (1,3|2,4)=1, (1,4|2,3)=0,
        # and their mirrors: 2 of 6 at least 2
        self.assertAlmostEqual(pc.permutation_p([1, 2], [3, 4]), 2 / 6)
        self.assertIsNone(pc.permutation_p([1], [2, 3]))

    def test_random_splits_beyond_the_exact_limit(self):
        # 10 against 10 both ways: the random splits' p within 4 of their standard errors of
        # the exact one, and the same number again (seeded)
        a = [1.0, 2.5, 3.1, 4.0, 5.2, 6.3, 7.0, 8.8, 9.1, 10.4]
        b = [x + 2.0 for x in a]
        exact = pc.permutation_p(a, b)
        drawn = pc.permutation_p(a, b, max_exact=0, samples=20000)
        self.assertLess(abs(drawn - exact), 4.0 * (exact * (1 - exact) / 20000) ** 0.5 + 1e-4)
        self.assertEqual(drawn, pc.permutation_p(a, b, max_exact=0, samples=20000))
        # 15 against 15 (155 million splits) draws: sets apart give the smallest value, 1 / (N + 1)
        far = pc.permutation_p(list(range(15)), [x + 100.0 for x in range(15)], samples=1000)
        self.assertAlmostEqual(far, 1 / 1001)
        self.assertEqual(pc.permutation_p(list(range(15)), list(range(15)), samples=1000), 1.0)

    def test_missing_values_and_table(self):
        before = report([{"eta_neg": v, "unstable_fraction": None} for v in (5.0, 5.5, 6.0, 6.5, 7.0)])
        after = report([{"eta_neg": v, "unstable_fraction": 0.01} for v in (5.2, 5.9, 6.1, 6.6, 7.2)])
        rows = {r["key"]: r for r in pc.compare(before, after)}
        self.assertEqual(rows["eta_neg"]["before"]["n"], 5)
        self.assertGreater(rows["eta_neg"]["p_value"], 0.5)
        self.assertEqual(rows["unstable_fraction"]["before"]["n"], 0)
        self.assertIsNone(rows["unstable_fraction"]["p_value"])
        self.assertIsNone(rows["Rg_nm"]["before"]["mean"])
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for name, r in (("b.json", before), ("a.json", after)):
                paths.append(os.path.join(d, name))
                with open(paths[-1], "w") as f:
                    json.dump(r, f)
            p = subprocess.run([sys.executable, SCRIPT, *paths], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("| η of abs(ΔU-) | 5: 6 ± 0.791 |", p.stdout)
            self.assertNotIn("differs", p.stdout)
            p = subprocess.run([sys.executable, SCRIPT, paths[0], os.path.join(d, "missing.json")],
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 1)
            self.assertIn("missing.json", p.stderr)
            with open(os.path.join(d, "empty.json"), "w") as f:
                json.dump({"runs": []}, f)
            p = subprocess.run([sys.executable, SCRIPT, paths[0], os.path.join(d, "empty.json")],
                               capture_output=True, text=True)
            self.assertEqual(p.returncode, 1)
            self.assertIn("empty.json", p.stderr)

    def test_committed_report_against_itself(self):
        path = os.path.join(ROOT, "docs", "validation", "C33_stats.json")
        p = subprocess.run([sys.executable, SCRIPT, path, path, "--json"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = json.loads(p.stdout)["quantities"]
        tested = [r for r in rows if r["p_value"] is not None]
        self.assertGreater(len(tested), 8)
        for r in tested:
            self.assertEqual(r["p_value"], 1.0, r["key"])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
