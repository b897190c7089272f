#!/usr/bin/env python3
"""End-to-end tests of the cytoquake command line: outputs, JSON reports, exit codes,
error messages, and that failed commands leave no output behind."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

BIN = sys.argv[1]
DATA = sys.argv[2]
NET = os.path.join(DATA, "networks")


def run(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=600)


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="cq_cli_")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def write(self, name, text):
        p = self.path(name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_energy_json_has_the_documented_keys(self):
        r = run("energy", os.path.join(NET, "two_filaments_linker.json"), "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.strip().splitlines()
        self.assertEqual(len(lines), 1)
        j = json.loads(lines[0])
        self.assertEqual(set(j), {"total_pN_nm", "terms", "max_force_pN"})
        self.assertEqual(set(j["terms"]),
                         {"stretching", "bending", "linker", "motor", "excluded_volume", "boundary"})
        # The linker is stretched from 33 to 36 nm: 1/2 * 8 * 9 = 36 pN nm.
        self.assertAlmostEqual(j["terms"]["linker"], 36.0, places=9)
        self.assertAlmostEqual(j["total_pN_nm"], sum(j["terms"].values()), places=9)

    def test_params_is_a_condition_file_of_every_default(self):
        import tomllib
        r = run("params")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = tomllib.loads(r.stdout)
        self.assertEqual(sorted(doc), ["chemistry", "mechanics", "minimizer", "observables", "run"])
        self.assertEqual(doc["mechanics"]["filament_bending_eps"], 1344.0)
        self.assertIs(doc["minimizer"]["preconditioner_cross_links"], False)
        self.assertIn("# pN/nm, [0, 100000]", r.stdout)
        self.assertIn("cylinder_monomers = 20  # integer in [1, 1000]", r.stdout)
        # The program reads it back: the same energy as with no parameter file.
        cfg = self.write("all.toml", r.stdout)
        net = os.path.join(NET, "two_filaments_linker.json")
        a = json.loads(run("energy", net, "--json").stdout)
        b = json.loads(run("energy", net, "--json", "--config", cfg).stdout)
        self.assertEqual(a, b)

    def test_usage_errors_exit_with_2(self):
        net = os.path.join(NET, "single_filament.json")
        for args, fragment in [((), "subcommand"),
                               (("energy",), "network is required"),
                               (("energy", net, "--bogus"), "--bogus"),
                               (("modes", net, "--full", "--nev", "3"), "choose one of"),
                               (("modes", net, "--interval", "1"), "--interval"),
                               (("modes", net, "--which", "middle", "--nev", "2"), "--which"),
                               (("modes", net, "--snapshot", "0"), "--snapshot applies to HDF5"),
                               (("modes", net, "--hessian", "dense"), "dense"),
                               (("export", net, "--out", self.path("o.vtk"), "--animate", "3"), "--animate needs --mode"),
                               (("simulate", os.path.join(DATA, "conditions", "C33.toml")), "--out"),
                               (("simulate", "--stability", "every=0", "--out", self.path("r.h5"),
                                 os.path.join(DATA, "conditions", "C33.toml")), "every=N"),
                               *[(("simulate", "--stability", spec, "--out", self.path("r.h5"),
                                   os.path.join(DATA, "conditions", "C33.toml")), why)
                                 for spec, why in (("every=5,from=x", "'from=x' is not a number"),
                                                   ("from=1", "every=N is missing"),
                                                   ("every=5,from=2,until=1", "until must be after from"),
                                                   ("every=5,store=some", "'store=some' is not full or minimal"),
                                                   ("every=5,colour=1", "'colour=1' is not every, from, until"),
                                                   ("every=5,until=-1", "'until=-1' is not a time >= 0 s"))],
                               # numeric ranges say what the value must be
                               (("modes", net, "--nev", "0"), "--nev: must be > 0 (got 0)"),
                               (("modes", net, "--step", "-1e-3"), "--step: must be > 0 (got -1e-3)"),
                               (("stats", "r.h5", "--qss-start", "-5"), "--qss-start: must be >= 0 (got -5)"),
                               (("modes", net, "--nev", "x"), "--nev"),
                               # no option is silently ignored
                               (("modes", net, "--which", "largest"), "needs --nev"),
                               (("simulate", "--full", "--out", self.path("r.h5"),
                                 os.path.join(DATA, "conditions", "C33.toml")), "--stability every=N"),
                               (("simulate", "--lambda-t", "30", "--out", self.path("r.h5"),
                                 os.path.join(DATA, "conditions", "C33.toml")), "--stability every=N")]:
            with self.subTest(args=args):
                r = run(*args)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(fragment, r.stderr)
        self.assertEqual(os.listdir(self.tmp), [])  # nothing written
        self.assertEqual(run("--version").returncode, 0)
        self.assertEqual(run("modes", "--help").returncode, 0)

    def test_unused_petsc_options_are_reported(self):
        net = os.path.join(NET, "two_filaments_linker.json")
        r = run("modes", net, "--json", "--", "-eps_tpye", "lapack")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("PETSc option -eps_tpye was given but no solver used it", r.stderr)
        r = run("modes", net, "--json", "--", "-eps_type", "lapack")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("warning", r.stderr)

    def test_energy_text(self):
        r = run("energy", os.path.join(NET, "network50.json"))
        self.assertEqual(r.returncode, 0, r.stderr)
        for word in ("total", "bending", "excluded_volume", "max bead force", "550 beads"):
            self.assertIn(word, r.stdout)

    def test_minimize_converges_and_writes_a_valid_network(self):
        out = self.path("min.json")
        r = run("minimize", os.path.join(NET, "network50.json"), "--out", out, "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual(j["stop_reason"], "force_tolerance")
        self.assertLessEqual(j["max_force_pN"], 1.0)
        self.assertLess(j["energy_after_pN_nm"], j["energy_before_pN_nm"])
        # The written network re-evaluates to the reported energy exactly.
        e = json.loads(run("energy", out, "--json").stdout)
        self.assertEqual(e["total_pN_nm"], j["energy_after_pN_nm"])
        self.assertEqual(e["max_force_pN"], j["max_force_pN"])

    def test_minimize_iteration_cap_reports_max_iterations(self):
        out = self.path("capped.json")
        r = run("minimize", os.path.join(NET, "network50.json"), "--out", out, "--max-iterations", "3", "--json")
        self.assertEqual(r.returncode, 3, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual(j["stop_reason"], "max_iterations")
        self.assertEqual(j["iterations"], 3)
        self.assertGreater(j["max_force_pN"], 1.0)
        self.assertTrue(os.path.exists(out))

    def test_minimize_refuses_to_overwrite(self):
        out = self.write("exists.json", "precious")
        r = run("minimize", os.path.join(NET, "single_filament.json"), "--out", out)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--force", r.stderr)
        with open(out) as f:
            self.assertEqual(f.read(), "precious")

    def test_bad_network_fails_without_output(self):
        bad = self.write("bad.json", json.dumps({
            "box_nm": [1000, 1000, 1000],
            "filaments": [{"beads_nm": [[10, 10, 10], [64, 10, 10]]}],
            "linkers": [{"a": {"filament": 0, "cylinder": 0, "position": 0.5},
                         "b": {"filament": 4, "cylinder": 0, "position": 0.5}, "rest_length_nm": 35}]}))
        out = self.path("never.json")
        r = run("minimize", bad, "--out", out)
        self.assertEqual(r.returncode, 1)
        self.assertIn("bad.json", r.stderr)
        self.assertIn("linkers[0].b.filament = 4", r.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual(os.listdir(self.tmp), ["bad.json"])

    def test_bad_config_names_key_line_and_range(self):
        cfg = self.write("p.toml", "[mechanics]\n\nlinker_stretching_k = -8.0\n")
        r = run("energy", os.path.join(NET, "single_filament.json"), "--config", cfg)
        self.assertEqual(r.returncode, 1)
        self.assertIn("p.toml:3", r.stderr)
        self.assertIn("mechanics.linker_stretching_k", r.stderr)
        self.assertIn("[0, 10000] pN/nm", r.stderr)

    def test_config_changes_the_energy(self):
        cfg = self.write("p.toml", "[mechanics]\nlinker_stretching_k = 16.0\n")
        j = json.loads(run("energy", os.path.join(NET, "two_filaments_linker.json"), "--json",
                           "--config", cfg).stdout)
        self.assertAlmostEqual(j["terms"]["linker"], 72.0, places=9)

    def test_missing_file(self):
        r = run("energy", self.path("nope.json"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("nope.json", r.stderr)

    def test_modes_json(self):
        mtx = self.path("h.mtx")
        r = run("modes", os.path.join(NET, "two_filaments_linker.json"), "--json", "--export-hessian", mtx)
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        for key in ("dofs", "eigenvalues", "ipr", "n_unstable", "n_soft", "n_stiff", "noise_floor", "asymmetry",
                    "components", "hessian_seconds", "eigen_seconds"):
            self.assertIn(key, j)
        self.assertEqual(j["dofs"], 24)
        ev = j["eigenvalues"]
        self.assertEqual(len(ev), 24)
        self.assertEqual(ev, sorted(ev))
        self.assertEqual(j["n_unstable"] + j["n_soft"] + j["n_stiff"], 24)
        self.assertEqual(j["components"], 1)
        self.assertTrue(all(1.0 - 1e-9 <= r <= 24 + 1e-9 for r in j["ipr"]))
        # The exported matrix: symmetric coordinate file whose trace equals the sum of eigenvalues.
        with open(mtx) as f:
            lines = [l for l in f.read().splitlines() if not l.startswith("%")]
        self.assertTrue(open(mtx).readline().startswith("%%MatrixMarket matrix coordinate real symmetric"))
        n, m, nnz = map(int, lines[0].split())
        self.assertEqual((n, m), (24, 24))
        entries = [l.split() for l in lines[1:]]
        self.assertEqual(len(entries), nnz)
        self.assertTrue(all(int(a) >= int(b) for a, b, _ in entries))
        trace = sum(float(v) for a, b, v in entries if a == b)
        self.assertAlmostEqual(trace, sum(ev), delta=1e-9 * max(abs(x) for x in ev) * 24)

    def test_undefined_values_are_null_in_json_and_na_in_text(self):
        # A single filament has no soft delocalised mode: no level statistics, never 0.
        net = os.path.join(NET, "single_filament.json")
        j = json.loads(run("modes", net, "--json").stdout)
        for prefix in ("", "largest_", "study_"):
            for key in ("ks_poisson", "ks_wigner", "mean_spacing_ratio"):
                self.assertIsNone(j[prefix + key], prefix + key)
        for key in ("spacing_histogram", "study_spacing_histogram"):
            self.assertTrue(j[key] and all(h is None for h in j[key]), key)
        text = run("modes", net).stdout
        self.assertIn("mean ratio n/a", text)
        self.assertIn("KS distance to Poisson n/a, to Wigner-Dyson n/a", text)
        # The two lowest modes of the (unminimised) bundled network are unstable: no stable mode
        # among the computed pairs to average over.
        j = json.loads(run("modes", os.path.join(NET, "network50.json"), "--nev", "2", "--json").stdout)
        self.assertTrue(all(ev < -j["noise_floor"] for ev in j["eigenvalues"]), j["eigenvalues"])
        self.assertIsNone(j["mean_ipr_stable"])
        self.assertIsNone(j["geometric_mean_stable"])

    def test_counts_of_a_partial_spectrum_are_those_of_the_whole_spectrum(self):
        # The 10 lowest modes of the bundled network are all unstable; the counts are still
        # the whole spectrum's (by inertia), the computed pairs' counts have their own names.
        net = os.path.join(NET, "network50.json")
        full = json.loads(run("modes", net, "--json").stdout)
        part = json.loads(run("modes", net, "--nev", "10", "--json").stdout)
        self.assertEqual(len(part["eigenvalues"]), 10)
        for key in ("n_unstable", "n_soft", "n_stiff"):
            self.assertEqual(part[key], full[key], key)
            self.assertEqual(full[key + "_computed"], full[key], key)
        self.assertEqual(full["n_unstable"] + full["n_soft"] + full["n_stiff"], full["dofs"])
        tau = part["noise_floor"]
        self.assertEqual(part["n_unstable_computed"], sum(1 for e in part["eigenvalues"] if e < -tau))
        self.assertEqual(part["n_unstable_computed"] + part["n_soft_computed"] + part["n_stiff_computed"], 10)
        self.assertGreater(part["n_unstable"], part["n_unstable_computed"])
        text = run("modes", net, "--nev", "10").stdout
        self.assertIn(f"unstable {full['n_unstable']}, soft {full['n_soft']}, stiff {full['n_stiff']} "
                      f"(whole spectrum, by inertia; among the 10 computed pairs", text)

    def test_modes_naive_and_petsc_options(self):
        net = os.path.join(NET, "single_filament.json")
        a = json.loads(run("modes", net, "--json").stdout)
        b = json.loads(run("modes", net, "--json", "--hessian", "naive", "--", "-ds_method", "1").stdout)
        self.assertEqual(b["hessian_method"], "naive")
        for x, y in zip(a["eigenvalues"], b["eigenvalues"]):
            self.assertAlmostEqual(x, y, delta=1e-8)
        r = run("modes", net, "--", "-eps_type", "nonexistent_solver")
        self.assertNotEqual(r.returncode, 0)

    def test_modes_bad_input(self):
        empty = self.write("empty.json", json.dumps({"box_nm": [100, 100, 100], "filaments": []}))
        r = run("modes", empty)
        self.assertEqual(r.returncode, 1)
        self.assertIn("no beads", r.stderr)
        r = run("modes", os.path.join(NET, "single_filament.json"), "--hessian", "dense")
        self.assertNotEqual(r.returncode, 0)

    def test_crosscheck(self):
        r = run("crosscheck", os.path.join(NET, "network50.json"), "--nev", "8", "--solvers", "slicing,lapack",
                "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual([x["name"] for x in j["runs"]], ["slicing", "lapack"])
        self.assertEqual(len(j["pairs"]), 1)
        self.assertEqual(j["pairs"][0]["compared"], 8)
        self.assertLess(j["pairs"][0]["max_rel_diff"], 1e-9)
        r = run("crosscheck", os.path.join(NET, "network50.json"), "--solvers", "lapack")
        self.assertEqual(r.returncode, 2)
        self.assertIn("at least two", r.stderr)

    def test_crosscheck_runs_each_solver_on_each_component(self):
        # The default set: every solver converged on every component, each component solved by
        # the solver named (not by LAPACK for the small ones), a progress line per component.
        r = run("crosscheck", os.path.join(NET, "network50.json"), "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual([x["name"] for x in j["runs"]], ["slicing", "krylovschur", "lapack"])
        self.assertGreater(j["components"], 1)
        for run_ in j["runs"]:
            self.assertEqual(run_["n_converged"], run_["n_requested"], run_["name"])
            self.assertEqual(len(run_["components"]), j["components"])
            for c in run_["components"]:
                self.assertEqual(c["n_converged"], c["n_requested"])
                self.assertEqual(c["solver"].split("/")[0], "lapack" if run_["name"] == "lapack" else "krylovschur",
                                 (run_["name"], c))
        self.assertEqual(r.stderr.count("crosscheck: "), 3 * j["components"])
        for p in j["pairs"]:
            self.assertEqual(p["compared"], 20)
            self.assertLess(p["max_rel_diff"], 1e-9)

    def test_crosscheck_unknown_solvers_and_pairs_not_compared(self):
        net = os.path.join(NET, "network50.json")
        r = run("crosscheck", net, "--solvers", "slicing,foo")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown solver 'foo'", r.stderr)
        self.assertIn("krylovschur", r.stderr)  # the known ones are listed
        # lobpcg without a preconditioner does not converge here: its pairs are not compared.
        r = run("crosscheck", net, "--solvers", "slicing,lobpcg", "--nev", "3", "--quiet")
        self.assertEqual(r.returncode, 3)
        line = next(l for l in r.stdout.splitlines() if l.split()[:2] == ["slicing", "lobpcg"])
        self.assertEqual(line.split()[2:], ["n/a", "n/a", "n/a"])
        self.assertEqual(r.stderr, "")
        j = json.loads(run("crosscheck", net, "--solvers", "slicing,lobpcg", "--nev", "3", "--json", "--quiet").stdout)
        self.assertEqual(j["pairs"][0]["compared"], 0)
        self.assertIsNone(j["pairs"][0]["max_rel_diff"])

    def read_vtk(self, path):
        with open(path) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], "# vtk DataFile Version 3.0")
        self.assertEqual(lines[3], "DATASET POLYDATA")
        out = {}
        for i, l in enumerate(lines):
            w = l.split()
            if w and w[0] in ("POINTS", "LINES", "CELL_DATA", "POINT_DATA"):
                out[w[0]] = (int(w[1]), i)
            if w[:2] == ["SCALARS", "tension_pN"]:
                out["tension"] = [float(x) for x in lines[i + 2:i + 2 + out["CELL_DATA"][0]]]
            if w and w[0] == "VECTORS":
                n = out["POINT_DATA"][0]
                out["vectors"] = [list(map(float, x.split())) for x in lines[i + 1:i + 1 + n]]
        return out

    def test_export_vtk_with_mode_and_animation(self):
        net = os.path.join(NET, "two_filaments_linker.json")
        out = self.path("net.vtk")
        r = run("export", net, "--out", out, "--mode", "6")
        self.assertEqual(r.returncode, 0, r.stderr)
        v = self.read_vtk(out)
        self.assertEqual(v["POINTS"][0], 8 + 2)            # beads, then the linker's two sites
        self.assertEqual(v["LINES"][0], 6 + 1)             # cylinders, then the linker
        self.assertAlmostEqual(v["tension"][-1], 8.0 * 3.0, places=9)  # stretched 33 -> 36 nm
        self.assertTrue(all(abs(t) < 1e-9 for t in v["tension"][:-1]))
        norm2 = sum(c * c for p in v["vectors"][:8] for c in p)
        self.assertAlmostEqual(norm2, 1.0, places=9)       # a unit eigenvector on the beads
        self.assertEqual(v["vectors"][8:], [[0.0, 0.0, 0.0]] * 2)
        frames = self.path("anim.vtk")
        r = run("export", net, "--out", frames, "--mode", "6", "--animate", "4")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(f for f in os.listdir(self.tmp) if f.startswith("anim_")),
                         ["anim_0000.vtk", "anim_0001.vtk", "anim_0002.vtk", "anim_0003.vtk"])
        # ParaView's series file beside the frames: their names and phases (in periods).
        with open(self.path("anim.vtk.series")) as f:
            series = json.load(f)
        self.assertEqual(series["file-series-version"], "1.0")
        self.assertEqual([x["name"] for x in series["files"]], [f"anim_{i:04d}.vtk" for i in range(4)])
        self.assertEqual([x["time"] for x in series["files"]], [0.0, 0.25, 0.5, 0.75])
        r = run("export", net, "--out", self.path("no/such/dir/x.vtk"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("does not exist", r.stderr)
        r = run("export", net, "--out", self.path("y.vtk"), "--mode", "99")
        self.assertEqual(r.returncode, 1)
        self.assertIn("out of range", r.stderr)

    def test_crossing_cylinders_are_rejected_naming_the_input(self):
        # Two cylinders through one point: the excluded volume diverges. Once a "non-finite
        # energy" at the first evaluation; now an input error naming the file and both cylinders.
        net = self.write("overlap.json", json.dumps({
            "box_nm": [1000, 1000, 1000],
            "filaments": [{"beads_nm": [[473, 500, 500], [527, 500, 500]]},
                          {"beads_nm": [[500, 473, 500], [500, 527, 500]]}]}))
        for args in (("energy", net), ("minimize", net, "--out", self.path("o.json")), ("modes", net)):
            r = run(*args)
            self.assertEqual(r.returncode, 1, (args, r.stderr))
            self.assertIn(net + ": filaments[0] cylinder 0 and filaments[1] cylinder 0 cross", r.stderr)
        self.assertFalse(os.path.exists(self.path("o.json")))

    def test_export_format_follows_the_extension_and_meta_goes_through(self):
        net = os.path.join(NET, "two_filaments_linker.json")
        with open(net) as f:
            meta = json.load(f).get("meta", {})
        self.assertTrue(meta)  # the bundled file has a description to carry
        out = self.path("copy.json")
        r = run("export", net, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            doc = json.load(f)  # JSON, not VTK
        self.assertEqual({k: v for k, v in doc["meta"].items() if k != "export"}, meta)
        self.assertEqual(doc["meta"]["export"]["source"], net)
        # --format wins over the extension; an extension that says nothing needs --format.
        r = run("export", net, "--out", self.path("copy.txt"), "--format", "vtk")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("copy.txt")) as f:
            self.assertEqual(f.readline().strip(), "# vtk DataFile Version 3.0")
        r = run("export", net, "--out", self.path("copy.dat"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("--format vtk|json", r.stderr)
        self.assertFalse(os.path.exists(self.path("copy.dat")))
        r = run("export", net, "--out", self.path("c.json"), "--format", "xml")
        self.assertEqual(r.returncode, 2)

    def test_generate_is_reproducible(self):
        a, b = self.path("a.json"), self.path("b.json")
        self.assertEqual(run("generate", "--out", a, "--seed", "5", "--filaments", "10", "--linkers", "5",
                             "--motors", "2").returncode, 0)
        self.assertEqual(run("generate", "--out", b, "--seed", "5", "--filaments", "10", "--linkers", "5",
                             "--motors", "2").returncode, 0)
        with open(a) as fa, open(b) as fb:
            self.assertEqual(fa.read(), fb.read())

    def test_bundled_network_is_reproducible_from_its_command(self):
        out = self.path("n50.json")
        r = run("generate", "--out", out, "--seed", "2026")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f, open(os.path.join(NET, "network50.json")) as g:
            self.assertEqual(json.load(f)["filaments"], json.load(g)["filaments"])


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
