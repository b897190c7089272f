#!/usr/bin/env python3
"""`cytoquake forecast` end to end on real short runs with a full spectrum at every cycle:
the sample count (the window's records whose horizon lies in the file), the labels against
/cycles, the JSON keys, the output file (one evaluation per split x training, curves,
scores, the result attribute equal to the JSON), bit-for-bit repeats, pooling, `--inputs U`
on a run without /stability, and every bad input (exit 2 for usage, 1 for input, no file
left behind)."""
import json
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
C22 = os.path.join(DATA, "conditions", "C22.toml")
KT = 4.1
# Early in a run releases are small: a low threshold gives both classes; small networks and
# few epochs keep the test short (the protocol is the same at the study's sizes).
QUICK = ["--qss-start", "0", "--threshold", "2", "--hidden", "8,8", "--epochs", "30", "--repeats", "2",
         "--realisations", "2", "--pca", "5", "--quiet"]
KEYS = ["samples", "events", "base_rate", "explained_variance", "roc_auc", "roc_auc_sd", "pr_auc_star",
        "pr_auc_star_sd", "inputs", "target", "model"]


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True)


def forecast_json(*args):
    p = run("forecast", *args, "--json")
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


class Forecast(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="cq_forecast_")
        cls.stab = os.path.join(cls.d, "stab.h5")
        p = run("simulate", C33, "--out", cls.stab, "--duration", "4", "--stability", "every=1,from=1,store=minimal",
                "--full", "--quiet")
        assert p.returncode == 0, p.stderr
        cls.plain = os.path.join(cls.d, "plain.h5")
        p = run("simulate", C33, "--out", cls.plain, "--duration", "6", "--seed", "2", "--quiet")
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d, ignore_errors=True)

    def expected_labels(self, path, threshold, window, start, until=None, accumulation=False, spectral=True):
        """The samples (the analysed cycles, or every cycle for U alone) and their labels by
        the study's definition, from the file with h5py."""
        with h5py.File(path, "r") as f:
            t = f["cycles/t"][:]
            du = f["cycles/dU"][:] / KT
            cycles = f["stability/cycle"][:] if spectral else np.arange(len(t))
        rows = len(t)
        crossing = (du >= threshold) if accumulation else (du <= -threshold)
        samples, labels = [], []
        for c in cycles:
            if c + window + 2 > rows or t[c] < start or (until is not None and t[c] >= until):
                continue
            samples.append(int(c))
            labels.append(int(any(crossing[c + 1:c + window + 2])))
        return samples, labels

    def test_samples_labels_and_keys(self):
        out = os.path.join(self.d, "f.h5")
        j = forecast_json(self.stab, *QUICK, "--out", out, "--force")
        for k in KEYS:
            self.assertIn(k, j)
        samples, labels = self.expected_labels(self.stab, 2.0, 3, 0.0)
        self.assertEqual(j["samples"], len(samples))
        self.assertEqual(j["events"], sum(labels))
        self.assertGreater(j["events"], 0)
        self.assertLess(j["events"], j["samples"])
        self.assertAlmostEqual(j["base_rate"], sum(labels) / len(labels), places=12)
        self.assertEqual(j["inputs"], "lambda")
        self.assertEqual(j["target"], "release")
        self.assertEqual(j["model"], "network 8x8")
        self.assertEqual(j["model_inputs"], 5 + 1)  # components and bias
        self.assertEqual(len(j["explained_variance"]), 1)
        self.assertTrue(0.0 < j["explained_variance"][0] <= 1.0 + 1e-12)
        self.assertTrue(0.0 <= j["roc_auc"] <= 1.0)
        with h5py.File(out, "r") as f:
            self.assertEqual(json.loads(f.attrs["result"]), {k: v for k, v in j.items() if k != "provenance"})
            self.assertEqual(list(f["runs/sample_cycle"][:]), samples)
            self.assertEqual(list(f["runs/label"][:]), labels)
            ev = f["evaluations"]
            self.assertEqual(len(ev["roc_auc"]), 4)
            self.assertEqual(list(ev["roc_auc"][:]), [e["roc_auc"] for e in j["evaluations"]])
            n = len(samples)
            for k in range(4):
                a, b = ev["test_sample_start"][k], ev["test_sample_start"][k] + ev["test_sample_count"][k]
                test = ev["test_sample"][a:b]
                self.assertEqual(len(test), ev["test_samples"][k])
                self.assertEqual(ev["train_samples"][k] + ev["test_samples"][k], n)
                self.assertEqual(ev["test_events"][k], sum(labels[i] for i in test))
                a, b = ev["roc_fpr_start"][k], ev["roc_fpr_start"][k] + ev["roc_fpr_count"][k]
                fpr = ev["roc_fpr"][a:b]
                tpr = ev["roc_tpr"][a:b]
                self.assertEqual(fpr[0], 0.0)
                self.assertEqual(fpr[-1], 1.0)
                self.assertAlmostEqual(np.trapz(tpr, fpr), ev["roc_auc"][k], places=12)

    def test_repeats_bit_for_bit_and_moves_with_the_seed(self):
        a = forecast_json(self.stab, *QUICK, "--inputs", "lambda+ipr+U")
        b = forecast_json(self.stab, *QUICK, "--inputs", "lambda+ipr+U")
        c = forecast_json(self.stab, *QUICK, "--inputs", "lambda+ipr+U", "--seed", "7")
        self.assertEqual(a["evaluations"], b["evaluations"])
        self.assertNotEqual(a["evaluations"], c["evaluations"])
        self.assertEqual(a["inputs"], "lambda+ipr+U")
        self.assertEqual(a["model_inputs"], 5 + 2)  # components, U, bias
        self.assertEqual(a["provenance"]["l2"], 0.05)  # the study's penalty
        d = forecast_json(self.stab, *QUICK, "--inputs", "lambda+ipr+U", "--l2", "0")
        self.assertEqual(d["provenance"]["l2"], 0.0)
        # The penalty reaches the fit: a strong one shrinks the weights and reorders the test
        # scores (a weak one, such as the study's 0.05 on these 57 samples, may leave the
        # ranking, and with it both rank measures, as they are).
        e = forecast_json(self.stab, *QUICK, "--inputs", "lambda+ipr+U", "--l2", "10")
        self.assertEqual(e["provenance"]["l2"], 10.0)
        self.assertNotEqual(d["evaluations"], e["evaluations"])

    def test_variants(self):
        for args, inputs, model in [(("--inputs", "soft"), "soft", "network 8x8"),
                                    (("--inputs", "stiff+U"), "stiff+U", "network 8x8"),
                                    (("--inputs", "lambda_min"), "lambda_min", "logistic"),
                                    (("--inputs", "lambda", "--split", "blocked", "--fit", "train",
                                      "--shuffle-labels", "--target", "accumulation"), "lambda", "network 8x8")]:
            with self.subTest(args=args):
                quick = [a for a in QUICK]
                if model == "logistic":
                    for flag in ("--hidden", "--epochs"):
                        i = quick.index(flag)
                        del quick[i:i + 2]
                j = forecast_json(self.stab, *quick, *args)
                self.assertEqual(j["inputs"], inputs)
                self.assertEqual(j["model"], model)
                if "accumulation" in args:
                    samples, labels = self.expected_labels(self.stab, 2.0, 3, 0.0, accumulation=True)
                    self.assertEqual(j["events"], sum(labels))
                    self.assertEqual(j["provenance"]["split"], "blocked")

    def test_energy_alone_needs_no_stability_records(self):
        j = forecast_json(self.plain, "--qss-start", "1", "--until", "5", "--threshold", "2", "--inputs", "U",
                          "--quiet")
        samples, labels = self.expected_labels(self.plain, 2.0, 3, 1.0, 5.0, spectral=False)
        self.assertEqual(j["samples"], len(samples))
        self.assertEqual(j["events"], sum(labels))
        self.assertEqual(j["model"], "logistic")
        self.assertEqual(j["model_inputs"], 1)
        self.assertEqual(j["explained_variance"], [None])

    def test_pooled_runs(self):
        other = os.path.join(self.d, "copy")
        os.makedirs(other, exist_ok=True)
        # A trajectory keeps its file name (its segments are named by it): copied into another folder.
        shutil.copy(self.stab, other)
        shutil.copytree(self.stab + ".seg", os.path.join(other, "stab.h5.seg"), dirs_exist_ok=True)
        one = forecast_json(self.stab, *QUICK)
        two = forecast_json(self.stab, os.path.join(other, "stab.h5"), *QUICK)
        self.assertEqual(two["samples"], 2 * one["samples"])
        self.assertEqual(two["events"], 2 * one["events"])
        self.assertEqual(len(two["runs"]), 2)
        self.assertEqual(two["provenance"]["batch"], 10000)  # the study's sizes for several runs
        self.assertEqual(two["provenance"]["epochs"], 30)

    def test_validation_script(self):
        """scripts/forecast_validation.py: its entries are forecast's own JSON for the same
        command, a second call does nothing, a changed command is done again, bad input exits
        non-zero."""
        script = os.path.join(DATA, "..", "scripts", "forecast_validation.py")
        out = os.path.join(self.d, "validation.json")
        quick = " ".join(a for a in QUICK if a != "--quiet")

        def call(*args):
            return subprocess.run([sys.executable, script, BIN, self.stab, "--out", out, "-j", "2",
                                   "--forecast-args=" + quick, *args], capture_output=True, text=True)

        p = call("--only", "stab/lambda", "stab/lambda-shuffled")
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            v = json.load(f)
        self.assertEqual(sorted(v["experiments"]), ["stab/lambda", "stab/lambda-shuffled"])
        direct = forecast_json(self.stab, "--inputs", "lambda", *QUICK)
        e = v["experiments"]["stab/lambda"]
        self.assertEqual(e["result"]["roc_auc"], direct["roc_auc"])
        self.assertEqual(e["result"]["pr_auc_star"], direct["pr_auc_star"])
        self.assertEqual(e["study_roc_auc"], 0.81)
        self.assertEqual(e["command"][:4], ["cytoquake", "forecast", "stab.h5", "--inputs"])
        self.assertTrue(v["experiments"]["stab/lambda-shuffled"]["result"]["provenance"]["shuffle_labels"])
        before = os.path.getmtime(out)
        p = call("--only", "stab/lambda")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout, "")  # nothing left to do
        self.assertEqual(os.path.getmtime(out), before)
        p = subprocess.run([sys.executable, script, BIN, self.stab, "--out", out, "--only", "stab/lambda",
                            "--forecast-args=" + quick.replace("--epochs 30", "--epochs 31")],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            self.assertIn("31", json.load(f)["experiments"]["stab/lambda"]["command"])
        self.assertEqual(call("--only", "nothing").returncode, 2)
        p = subprocess.run([sys.executable, script, BIN, os.path.join(self.d, "missing.h5"), "--out", out],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("missing.h5", p.stderr)

    def test_bad_input(self):
        c22 = os.path.join(self.d, "c22.h5")
        p = run("simulate", C22, "--out", c22, "--duration", "2", "--stability", "every=1", "--full", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        partial = os.path.join(self.d, "partial.h5")
        p = run("simulate", C33, "--out", partial, "--duration", "1", "--stability", "every=1", "--nev", "10", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        report = os.path.join(self.d, "report.h5")
        self.assertEqual(run("stats", self.plain, "--qss-start", "0", "--out", report).returncode, 0)
        existing = os.path.join(self.d, "existing.h5")
        open(existing, "w").close()
        out = os.path.join(self.d, "never.h5")
        for args, code, fragment in [
                ((self.stab, "--inputs", "eigen"), 2, "unknown input 'eigen'"),
                ((self.stab, "--inputs", "ipr"), 2, "'ipr' goes with 'lambda'"),
                ((self.stab, "--until", "0.5", "--qss-start", "1"), 2, "must be after --qss-start"),
                ((self.stab, "--inputs", "U", "--hidden", "8"), 2, "--hidden applies to the network"),
                ((self.stab, "--inputs", "U", "--l2", "0.1"), 2, "--l2 applies to the network"),
                ((self.stab, "--l2", "-0.1"), 2, "--l2: must be >= 0 (got -0.1)"),
                ((self.stab, "--hidden", "8,x"), 2, "--hidden '8,x'"),
                ((self.stab, "--target", "up"), 2, "--target"),
                ((self.stab, "--qss-start", "1000"), 1, "no /stability record in the window [1000, end) s"),
                ((self.stab, "--qss-start", "0", "--threshold", "1e6", "--out", out), 1, "0 events of"),
                ((self.plain, "--qss-start", "0"), 1, "has no /stability records"),
                ((partial, "--qss-start", "0"), 1, "the spectral inputs need full spectra"),
                ((self.stab, c22, "--qss-start", "0", "--threshold", "2"), 1, "its parameters differ from those of"),
                ((report,), 1, "not a run file"),
                ((os.path.join(self.d, "missing.h5"),), 1, "missing.h5"),
                ((self.stab, "--qss-start", "0", "--threshold", "2", "--out", existing), 1, "--force")]:
            with self.subTest(args=args):
                p = run("forecast", *args, "--quiet")
                self.assertEqual(p.returncode, code, p.stderr)
                self.assertIn(fragment, p.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertFalse(os.path.exists(out + ".seg"))
        self.assertEqual(os.path.getsize(existing), 0)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
