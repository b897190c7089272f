#!/usr/bin/env python3
"""`cytoquake simulate` end to end, read with h5py as users read it: the trajectory layout,
bad input before any output, no overwrite without --force, kill -9 of a real run at random
moments (the file opens with no repair, holds every flushed cycle, and --resume reproduces an
uninterrupted run cycle for cycle), readers during a run, export and modes on the trajectory,
and streaming stability results equal to the offline analysis of the same snapshots."""
import json
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

BIN = sys.argv[1]
DATA = sys.argv[2]
C33 = os.path.join(DATA, "conditions", "C33.toml")
# C33 keeps the default monomer length and k_B T (sim/core/mechanics_params.hpp)
LEGACY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io", "data", "run_files")
RUN_FORMAT_VERSION = 8  # io/run_file.hpp kRunFormatVersion
WALL_COLUMNS = {"wall_seconds", "chemistry_seconds", "minimization_seconds", "bookkeeping_seconds",
                "stability_seconds", "hessian_seconds", "eigen_seconds"}
NET = os.path.join(DATA, "networks")


def run(*args, check=True):
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"{args} failed ({p.returncode}): {p.stderr}")
    return p


def assert_same_tables(test, a_path, b_path, tables=("cycles", "snapshots")):
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        for t in tables:
            test.assertEqual(int(a.attrs["num_" + t]), int(b.attrs["num_" + t]), t)
            for k in a[t]:
                if k in WALL_COLUMNS:
                    continue
                np.testing.assert_array_equal(a[t][k][:], b[t][k][:], err_msg=f"{t}/{k}")


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.d = cls.tmp.name
        # The reference: 1.5 s of C33, uninterrupted.
        cls.ref = os.path.join(cls.d, "ref.h5")
        start = time.monotonic()
        run("simulate", C33, "--out", cls.ref, "--duration", "1.5", "--snapshot-every", "3", "--seed", "4",
            "--quiet")
        cls.ref_seconds = time.monotonic() - start  # its wall time here, start-up included

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_layout(self):
        with h5py.File(self.ref, "r") as f:
            self.assertEqual(f.attrs["format"].decode() if isinstance(f.attrs["format"], bytes) else f.attrs["format"],
                             "cytoquake-trajectory")
            n = int(f.attrs["num_cycles"])
            self.assertEqual(n, 30)
            np.testing.assert_allclose(f["/cycles/t"][:], 0.05 * np.arange(1, n + 1), rtol=0, atol=1e-12)
            self.assertEqual(len(f["/cycles/U"]), n)
            self.assertEqual(f["/cycles/t"].attrs["unit"].decode(), "s")
            self.assertEqual(int(f.attrs["num_snapshots"]), 10)
            np.testing.assert_array_equal(f["/snapshots/cycle"][:], np.arange(0, 30, 3))
            # A snapshot's arrays are consistent with each other.
            i = 9
            s, c = f["/snapshots/bead_positions_start"][i], f["/snapshots/bead_positions_count"][i]
            nb = f["/snapshots/filament_beads"][f["/snapshots/filament_beads_start"][i]:][
                 :f["/snapshots/filament_beads_count"][i]].sum()
            self.assertEqual(c, 3 * nb)
            self.assertEqual(f["/snapshots/bead_ids_count"][i], nb)
            self.assertIn("config_toml", f.attrs)
            self.assertEqual(int(f.attrs["seed"]), 4)
            self.assertEqual(int(f.attrs["run_format_version"]), RUN_FORMAT_VERSION)
            # Energies are finite and the per-term columns add up.
            # (U_before_minimization is the energy the minimiser started from, not a term)
            terms = sum(f["/cycles/" + k][:] for k in f["cycles"] if k.startswith("U_") and k != "U_before_minimization")
            np.testing.assert_allclose(terms, f["/cycles/U"][:], rtol=1e-12, atol=1e-9)

    def test_same_seed_same_trajectory(self):
        again = os.path.join(self.d, "again.h5")
        run("simulate", C33, "--out", again, "--duration", "1.5", "--snapshot-every", "3", "--seed", "4", "--quiet")
        assert_same_tables(self, self.ref, again)

    def test_bad_input_fails_before_any_output(self):
        bad = os.path.join(self.d, "bad.toml")
        with open(bad, "w") as fh:
            fh.write("[run]\nbox_size = 1200.0\n")
        out = os.path.join(self.d, "never.h5")
        p = run("simulate", bad, "--out", out, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("bad.toml", p.stderr)
        self.assertIn("box_size", p.stderr)
        self.assertFalse(os.path.exists(out))
        with open(bad, "w") as fh:
            fh.write("[chemistry]\nlinker_binding = -1.0\n")
        p = run("simulate", bad, "--out", out, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("linker_binding", p.stderr)
        self.assertFalse(os.path.exists(out))
        p = run("simulate", C33, "--out", out, "--stability", "every=0", check=False)
        self.assertNotEqual(p.returncode, 0)
        self.assertFalse(os.path.exists(out))

    def test_more_bad_input(self):
        out = os.path.join(self.d, "never2.h5")
        bad = os.path.join(self.d, "unknown.toml")
        with open(bad, "w") as fh:
            fh.write("[run]\ndt = 0.05\nno_such_key = 3\n")
        p = run("simulate", bad, "--out", out, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("no_such_key", p.stderr)
        self.assertIn(":3", p.stderr)  # the line
        self.assertFalse(os.path.exists(out))
        p = run("simulate", C33, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--out", p.stderr)
        p = run("simulate", "--resume", os.path.join(self.d, "missing.h5"), check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("missing.h5", p.stderr)
        p = run("simulate", "--resume", C33, check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("C33.toml", p.stderr)
        p = run("simulate", "--resume", self.ref, "--seed", "3", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--resume", p.stderr)
        p = run("simulate", "--resume", self.ref, "--duration", "1.0", check=False)
        self.assertEqual(p.returncode, 0)
        self.assertIn("already holds", p.stdout)
        p = run("export", self.ref, "--snapshot", "0:3", "--format", "json", "--out", os.path.join(self.d, "x.json"),
                check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("vtk", p.stderr)

    def assert_condition_refused(self, text, fragment):
        """simulate on a condition file holding `text`: exit 1 with a message naming the file and
        holding `fragment` (no bare std::bad_alloc), and no output at all."""
        cond = os.path.join(self.d, "refused.toml")
        out = os.path.join(self.d, "never_written.h5")
        with open(cond, "w") as fh:
            fh.write(text)
        p = run("simulate", cond, "--out", out, "--quiet", check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn(fragment, p.stderr)
        self.assertIn("refused.toml", p.stderr)
        self.assertNotIn("bad_alloc", p.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertFalse(os.path.exists(out + ".seg"))

    def test_set_overrides_equal_an_edited_condition_file(self):
        """`--set section.key=VALUE` gives the trajectory of a condition file with those values
        (wall-clock columns aside), records the overrides, and names a bad one."""
        with open(C33) as fh:
            text = fh.read()
        # The same values in a file: [run] dt edited in place, an [observables] section added.
        edited_text = re.sub(r"(?m)^dt\s*=.*$", "dt = 0.025", text) + "\n[observables]\nvoxel_nm = 150.0\n"
        self.assertIn("dt = 0.025", edited_text)
        edited = os.path.join(self.d, "edited.toml")
        with open(edited, "w") as fh:
            fh.write(edited_text)
        a = os.path.join(self.d, "set_a.h5")
        b = os.path.join(self.d, "set_b.h5")
        run("simulate", "--set", "observables.voxel_nm=150.0", C33, "--set", "run.dt=0.025", "--out", a,
            "--duration", "0.5", "--seed", "3", "--quiet")
        run("simulate", edited, "--out", b, "--duration", "0.5", "--seed", "3", "--quiet")
        assert_same_tables(self, a, b)
        with h5py.File(a, "r") as f, h5py.File(b, "r") as g:
            self.assertEqual(f.attrs["config_toml"], g.attrs["config_toml"])
            self.assertEqual(json.loads(f.attrs["overrides"]), ["observables.voxel_nm=150.0", "run.dt=0.025"])
            self.assertNotIn("overrides", g.attrs)
            self.assertEqual(int(f.attrs["num_cycles"]), 20)
        out = os.path.join(self.d, "never_set.h5")
        for arg, fragment in [("run.dt=abc", "--set run.dt=abc: run.dt: must be a number"),
                              ("run.nope=1", "--set run.nope=1: run.nope: unknown key"),
                              ("bogus.dt=1", "--set bogus.dt=1: bogus: unknown section"),
                              ("run.dt", "an override is section.key=VALUE"),
                              ("run.dt=-1", "run.dt = -1 is outside its valid range")]:
            with self.subTest(arg=arg):
                p = run("simulate", C33, "--set", arg, "--out", out, "--quiet", check=False)
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn(fragment, p.stderr)
                self.assertFalse(os.path.exists(out))
        p = run("simulate", "--resume", a, "--set", "run.dt=0.05", check=False)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--set applies to a new run", p.stderr)

    def test_condition_values_out_of_range_fail_before_any_output(self):
        # Each of these once crashed, ran with defaults or ran zero cycles with exit 0.
        cases = [("[run]\nbox_size = 1e300\n", "run.box_size"),
                 ("[run]\nseed = 9007199254740993\n", "run.seed = 9007199254740993"),
                 ("[run]\ndt = 1e-300\n", "run.dt"),
                 ("[run]\nduration = 0.01\n", "shorter than half a cycle"),
                 ("[run]\nbox_size = 100000.0\n", "compartments per side")]
        for text, fragment in cases:
            with self.subTest(text=text):
                self.assert_condition_refused(text, fragment)
        # An empty file is reported as empty, not as invalid JSON.
        empty = os.path.join(self.d, "zero_bytes.h5")
        open(empty, "w").close()
        for args in (("modes", empty), ("export", empty, "--out", os.path.join(self.d, "e.vtk")),
                     ("simulate", "--resume", empty)):
            p = run(*args, check=False)
            self.assertEqual(p.returncode, 1, args)
            self.assertIn("zero_bytes.h5: is empty (0 bytes)", p.stderr)
            self.assertNotIn("JSON", p.stderr)
        # A directory is not a condition file.
        p = run("simulate", self.d, "--out", os.path.join(self.d, "never_dir.h5"), check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("is a directory", p.stderr)
        # No filaments: the summary's mean length is n/a, not nan.
        cond = os.path.join(self.d, "empty.toml")
        with open(cond, "w") as fh:
            fh.write("[run]\nfilaments = 0\nduration = 0.1\n")
        p = run("simulate", cond, "--out", os.path.join(self.d, "empty.h5"), "--quiet")
        self.assertIn("mean length n/a", p.stdout)
        self.assertNotIn("nan", p.stdout)

    def test_physical_bounds_memory_estimate_and_cycle_time_limit(self):
        # Each of these once hung for minutes or ended in a bare std::bad_alloc; every one is
        # refused before any output exists, naming the key and its range.
        out = os.path.join(self.d, "never_bounds.h5")
        cond = os.path.join(self.d, "bounds.toml")
        for text, fragment in [("[chemistry]\npolymerization_plus = 1e300\n", "polymerization_plus = 1e+300 is outside "
                                "its valid range [0, 1000] uM^-1 s^-1"),
                               ("[chemistry]\nactin_concentration = 1e12\n", "[0, 10000] uM"),
                               ("[chemistry]\nlinker_binding = 1e12\n", "linker_binding"),
                               ("[chemistry]\nactin_diffusion = 1e300\n", "actin_diffusion"),
                               ("[chemistry]\ncompartment_size = 1e-3\n", "compartment_size"),
                               ("[chemistry]\nmotor_heads_max = 1000000\n", "motor_heads_max"),
                               ("[chemistry]\nlinker_sites_per_cylinder = 30\n", "at most one binding site per monomer"),
                               ("[chemistry]\nlinker_concentration = 1e9\n", "linker_concentration"),
                               # within every range, but 1.7e9 linker copies do not fit in memory
                               ("[run]\nbox_size = 100000.0\n[chemistry]\ncompartment_size = 1000.0\n",
                                "this machine's memory"),
                               ("[run]\nfilaments = 100000\n", "could not place 100000 filaments")]:
            with self.subTest(text=text):
                self.assert_condition_refused(text, fragment)
        # A configurable limit: 600,000 linker copies need about 260 MiB.
        with open(cond, "w") as fh:
            fh.write("[chemistry]\nlinker_concentration = 1000.0\n")
        p = run("simulate", cond, "--out", out, "--quiet", "--memory-limit", "0.1", check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("linker copies", p.stderr)
        self.assertIn("above the memory limit of 102.4 MiB (--memory-limit)", p.stderr)
        self.assertFalse(os.path.exists(out))
        # A cycle beyond its wall-time limit ends the run with exit 1; the file keeps its flush.
        with open(cond, "w") as fh:
            fh.write("[chemistry]\npolymerization_plus = 1000.0\n")
        slow = os.path.join(self.d, "slow.h5")
        p = run("simulate", cond, "--out", slow, "--quiet", "--cycle-time-limit", "0.5", check=False)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("beyond the wall-time limit of 0.5 s per cycle (--cycle-time-limit", p.stderr)
        self.assertIn("keeps the run as of its last flush", p.stderr)
        with h5py.File(slow, "r") as f:
            n = int(f.attrs["num_cycles"])
            self.assertFalse(np.isnan(f["/cycles/U"][:n]).any())

    def test_never_overwrites_without_force(self):
        before = os.stat(self.ref)
        p = run("simulate", C33, "--out", self.ref, "--duration", "0.1", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("--force", p.stderr)
        after = os.stat(self.ref)
        self.assertEqual((before.st_size, before.st_mtime_ns), (after.st_size, after.st_mtime_ns))

    def test_kill_minus_nine_then_resume(self):
        rng = random.Random(2026)
        for trial in range(2):
            path = os.path.join(self.d, f"killed{trial}.h5")
            p = subprocess.Popen([BIN, "simulate", C33, "--out", path, "--duration", "1.5", "--snapshot-every", "3",
                                  "--seed", "4", "--flush-interval", "0.05", "--quiet"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            while not os.path.exists(path):
                time.sleep(0.01)
            # Within the run: from a tenth to three fifths of the reference run's wall time on
            # this machine (a fixed delay outlasted the whole run on a fast one).
            time.sleep(rng.uniform(0.1, 0.6) * self.ref_seconds)
            self.assertIsNone(p.poll(), "the run finished before the kill")
            p.send_signal(signal.SIGKILL)
            p.wait()
            with h5py.File(path, "r") as f:  # no repair step
                n = int(f.attrs["num_cycles"])
                np.testing.assert_allclose(f["/cycles/t"][:], 0.05 * np.arange(1, n + 1), atol=1e-12)
                self.assertFalse(np.isnan(f["/cycles/U"][:]).any())
            r = run("simulate", "--resume", path, "--quiet")
            self.assertIn("finished", r.stdout)
            assert_same_tables(self, self.ref, path)

    def test_sigint_stops_cleanly_and_resumes(self):
        path = os.path.join(self.d, "interrupted.h5")
        p = subprocess.Popen([BIN, "simulate", C33, "--out", path, "--duration", "1.5", "--snapshot-every", "3",
                              "--seed", "4", "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        while not os.path.exists(path):
            time.sleep(0.01)
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=120)
        if p.returncode == 0:
            self.skipTest("the run finished before the signal arrived")  # a very fast machine
        self.assertEqual(p.returncode, 130, err)
        self.assertIn("interrupted", out)
        with h5py.File(path, "r") as f:
            self.assertLess(int(f.attrs["num_cycles"]), 30)
        run("simulate", "--resume", path, "--quiet")
        assert_same_tables(self, self.ref, path)

    def test_sigterm_inside_a_huge_chemistry_step_or_a_crawling_minimisation(self):
        # linker_binding = 1e12 made one step hold ~10^8 events and the run ignored SIGTERM for
        # minutes; such values are now out of range, but fast diffusion between small
        # compartments makes steps of ~10^9 events within range, and polymerization_plus at the
        # diffusion limit makes minimisations of thousands of line searches. The step and the
        # minimisation poll the signal; the cycle is abandoned 2 s after it: exit 130, the
        # file as of its last flush, and it opens.
        for key in ("actin_diffusion = 1000.0\ncompartment_size = 50.0", "polymerization_plus = 1000.0"):
            with self.subTest(key=key):
                cond = os.path.join(self.d, "huge.toml")
                with open(cond, "w") as fh:
                    fh.write("[chemistry]\n%s\n" % key)
                path = os.path.join(self.d, "huge.h5")
                p = subprocess.Popen([BIN, "simulate", cond, "--out", path, "--quiet", "--force"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                while not os.path.exists(path):
                    time.sleep(0.01)
                time.sleep(1.0)
                sent = time.monotonic()
                p.send_signal(signal.SIGTERM)
                out, err = p.communicate(timeout=60)
                waited = time.monotonic() - sent
                self.assertEqual(p.returncode, 130, err)
                if "diffusion" in key:
                    self.assertIn("cancelled during the chemistry of cycle", err)
                self.assertLess(waited, 6.0)  # the 2 s grace and the exit
                with h5py.File(path, "r") as f:
                    self.assertGreaterEqual(int(f.attrs["num_cycles"]), 0)

    def test_full_disk_stops_cleanly_and_resumes(self):
        # A file-size limit stands in for a full disk (writes fail with EFBIG; SIGXFSZ
        # ignored). The run once segfaulted after "cannot flush segment"; now it exits 1 with
        # the message, leaves no temporary, keeps its last complete state and resumes.
        import resource
        path = os.path.join(self.d, "full.h5")

        def limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (200 * 1024, 200 * 1024))
        p = subprocess.run([BIN, "simulate", C33, "--out", path, "--duration", "2", "--snapshot-every", "1",
                            "--flush-interval", "0.01", "--quiet"], capture_output=True, text=True,
                           preexec_fn=limit)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("cannot flush", p.stderr)  # a segment or the master, whichever fills the disk
        self.assertIn("disk full", p.stderr)
        self.assertEqual([f for f in os.listdir(path + ".seg") if f.endswith(".tmp")], [])
        with h5py.File(path, "r") as f:
            kept = int(f.attrs["num_cycles"])
        self.assertLess(kept, 40)
        run("simulate", "--resume", path, "--quiet")
        with h5py.File(path, "r") as f:
            self.assertEqual(int(f.attrs["num_cycles"]), 40)

    def test_readers_while_the_run_writes(self):
        path = os.path.join(self.d, "live.h5")
        p = subprocess.Popen([BIN, "simulate", C33, "--out", path, "--duration", "1.0", "--flush-interval", "0.05",
                              "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        seen = 0
        while p.poll() is None:
            if os.path.exists(path):
                with h5py.File(path, "r") as f:
                    n = int(f.attrs["num_cycles"])
                    self.assertEqual(len(f["/cycles/t"][:]), n)
                    seen = max(seen, n)
            time.sleep(0.02)
        self.assertEqual(p.returncode, 0, p.stderr.read())
        self.assertGreater(seen, 0)

    def test_export_and_modes_on_the_trajectory(self):
        js = os.path.join(self.d, "snap.json")
        run("export", self.ref, "--snapshot", "9", "--format", "json", "--out", js)
        e = json.loads(run("energy", js, "--json").stdout)
        with h5py.File(self.ref, "r") as f:
            u9 = f["/snapshots/U"][9]
        self.assertAlmostEqual(e["total_pN_nm"], u9, delta=1e-9 * abs(u9))
        vtk = os.path.join(self.d, "series.vtk")
        out = run("export", self.ref, "--snapshot", "0:3", "--format", "vtk", "--out", vtk).stdout
        self.assertIn("3 frames", out)
        for i in range(3):
            self.assertTrue(os.path.exists(os.path.join(self.d, f"series_{i:04d}.vtk")))
        # The series file gives ParaView each frame's time (s).
        with open(vtk + ".series") as f:
            series = json.load(f)
        with h5py.File(self.ref, "r") as f:
            t = f["/snapshots/t"][:3]
        self.assertEqual([x["name"] for x in series["files"]], [f"series_{i:04d}.vtk" for i in range(3)])
        self.assertEqual([x["time"] for x in series["files"]], list(t))
        # A snapshot exported as JSON says where it came from.
        with open(js) as f:
            meta = json.load(f)["meta"]["export"]
        self.assertEqual(meta["source"], self.ref + "#snapshot 9")
        self.assertEqual(meta["cycle"], 27)
        m = json.loads(run("modes", self.ref, "--snapshot", "2", "--json").stdout)
        self.assertEqual(len(m["eigenvalues"]), m["dofs"])
        # Every record says which configuration it is; -1 is the last snapshot.
        self.assertEqual((m["snapshot"], m["cycle"]), (2, 6))
        with h5py.File(self.ref, "r") as f:
            self.assertEqual(m["t"], f["/snapshots/t"][2])
        last = json.loads(run("modes", self.ref, "--snapshot", "-1", "--json").stdout)
        self.assertEqual((last["snapshot"], last["cycle"]), (9, 27))
        p = run("modes", self.ref, "--snapshot", "10", check=False)
        self.assertEqual(p.returncode, 1)
        self.assertIn("out of range", p.stderr)
        p = run("modes", self.ref, "--config", C33, check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--config", p.stderr)

    def test_sums_over_modes_of_a_partial_spectrum_are_nan(self):
        path = os.path.join(self.d, "partial.h5")
        out = run("simulate", C33, "--out", path, "--duration", "0.3", "--snapshot-every", "1", "--stability",
                  "every=1", "--nev", "6", "--quiet").stdout
        with h5py.File(path, "r") as f:
            s = f["stability"]
            projected = s["has_projection"][:] == 1
            self.assertTrue(projected.any())
            self.assertTrue((s["captured_weight"][:][projected] < 0.5).all())
            for k in ("lambda_p", "n_soft_projection", "n_stiff_projection", "soft_stiff_ratio"):
                self.assertTrue(np.isnan(s[k][:]).all(), k)
            self.assertTrue(np.isfinite(s["dHd"][:][projected]).all())  # exact whatever the modes
        self.assertIn("lambda_P of the last projected cycle", out)
        self.assertIn("n/a pN/nm", out)
        # The counts are the whole spectrum's (equal to a full analysis of the same snapshot),
        # the computed pairs' are apart.
        with h5py.File(path, "r") as f:
            s = f["stability"]
            self.assertTrue((s["n_converged"][:] == 6).all())
            self.assertTrue((s["n_unstable_computed"][:] + s["n_soft_computed"][:] + s["n_stiff_computed"][:] == 6).all())
            self.assertTrue((s["n_unstable"][:] + s["n_soft"][:] + s["n_stiff"][:] == s["dofs"][:]).all())
            last = int(f.attrs["num_snapshots"]) - 2  # analysed with a successor
        full = json.loads(run("modes", path, "--snapshot", str(last), "--json").stdout)
        with h5py.File(path, "r") as f:
            s = f["stability"]
            i = list(s["cycle"][:]).index(full["cycle"])
            for k in ("n_unstable", "n_soft", "n_stiff"):
                self.assertEqual(int(s[k][i]), full[k], k)

    def test_stability_window_and_minimal_store_survive_a_resume(self):
        # every=4 from 0.3 s to 1.2 s without the heavy arrays; a resume goes on the same way.
        path = os.path.join(self.d, "window.h5")
        run("simulate", C33, "--out", path, "--duration", "0.6", "--stability", "every=4,from=0.3,until=1.2,store=minimal",
            "--quiet")
        run("simulate", "--resume", path, "--duration", "1.5")
        with h5py.File(path, "r") as f:
            s = f["stability"]
            cycles = list(s["cycle"][:])
            # Cycle c ends at (c + 1) dt: the multiples of 4 ending in [0.3, 1.2) s.
            self.assertEqual(cycles, [c for c in range(30) if c % 4 == 0 and 0.3 <= 0.05 * (c + 1) < 1.2])
            for k in ("residuals", "dos", "spacing_histogram", "study_spacing_histogram"):
                self.assertTrue(np.all(s[k + "_count"][:] == 0), k)
            self.assertTrue(np.all(s["eigenvalues_count"][:] == 3 * f["cycles/beads"][:][s["cycle"][:]]))
            self.assertTrue(np.all(s["ipr_count"][:] == s["eigenvalues_count"][:]))
            settings = json.loads(f.attrs["stability"])
            self.assertEqual((settings["from_s"], settings["until_s"], settings["store"]), (0.3, 1.2, "minimal"))

    def test_offline_minimal_records_equal_the_streamed_ones(self):
        path = os.path.join(self.d, "minimal.h5")
        run("simulate", C33, "--out", path, "--duration", "0.3", "--snapshot-every", "1", "--stability",
            "every=2,store=minimal", "--quiet")
        off = os.path.join(self.d, "minimal_offline.h5")
        run("modes", path, "--snapshot", "0:6", "--store", "minimal", "--out", off)
        with h5py.File(path, "r") as a, h5py.File(off, "r") as b:
            sa, sb = a["stability"], b["stability"]
            self.assertEqual(json.loads(b.attrs["stability"])["store"], "minimal")
            where = {c: j for j, c in enumerate(sb["cycle"][:])}
            for i, c in enumerate(sa["cycle"][:]):
                if c >= 5:
                    continue  # the offline run has no successor for its last snapshot
                j = where[c]
                for k in sa:
                    if k in WALL_COLUMNS or k.endswith(("_start", "_count")) or k + "_start" in sa:
                        continue
                    np.testing.assert_array_equal(sa[k][i], sb[k][j], err_msg=k)
                for arr in ("residuals", "dos", "spacing_histogram", "eigenvalues", "ipr"):
                    self.assertEqual(sa[arr + "_count"][i], sb[arr + "_count"][j], arr)
        p = run("modes", path, "--store", "minimal", check=False)
        self.assertEqual(p.returncode, 2)
        self.assertIn("--store applies", p.stderr)

    def test_stability_time_is_its_own_column(self):
        path = os.path.join(self.d, "timed.h5")
        run("simulate", C33, "--out", path, "--duration", "0.3", "--stability", "every=2", "--quiet")
        with h5py.File(path, "r") as f:
            c, s = f["cycles"], f["stability"]
            self.assertEqual(c["stability_seconds"].attrs["unit"].decode(), "s")
            stab = c["stability_seconds"][:]
            analysed = s["cycle"][:]
            # Cycle k's analysis (Hessian and spectrum) ran within cycle k and is booked there.
            for i, k in enumerate(analysed):
                self.assertGreaterEqual(stab[k], s["hessian_seconds"][i] + s["eigen_seconds"][i])
            others = np.setdiff1d(np.arange(len(stab)), np.concatenate([analysed, analysed + 1]))
            self.assertTrue((stab[others] == 0).all())
            parts = (c["chemistry_seconds"][:] + c["minimization_seconds"][:] + c["bookkeeping_seconds"][:] + stab)
            self.assertTrue((parts <= c["wall_seconds"][:] + 1e-6).all())
            self.assertTrue((c["bookkeeping_seconds"][:] >= 0).all())

    def test_json_and_hdf5_share_one_vocabulary(self):
        # Every /stability column of modes --out is a key of modes --json, with the same value.
        out = os.path.join(self.d, "vocabulary.h5")
        j = json.loads(run("modes", os.path.join(NET, "two_filaments_linker.json"), "--json", "--out", out,
                           "--force").stdout)
        with h5py.File(out, "r") as f:
            st = f["stability"]
            ragged = {k[:-len("_start")] for k in st if k.endswith("_start")}
            columns = [k for k in st if not k.endswith(("_start", "_count"))]
            self.assertGreater(len(columns), 40)
            for k in columns:
                self.assertIn(k, j, k)
                if k in WALL_COLUMNS:
                    continue
                if k in ragged:
                    stored = st[k][int(st[k + "_start"][0]):][:int(st[k + "_count"][0])]
                    mine = np.array([np.nan if v is None else v for v in j[k]], dtype=float)
                    np.testing.assert_array_equal(mine, stored, err_msg=k)
                elif k in ("cycle", "t"):
                    self.assertIsNone(j[k])  # a network file: no cycle, no time
                elif np.isnan(st[k][0]):
                    self.assertIsNone(j[k], k)
                else:
                    self.assertEqual(j[k], st[k][0].item(), k)

    def test_streaming_equals_offline(self):
        path = os.path.join(self.d, "stream.h5")
        run("simulate", C33, "--out", path, "--duration", "0.3", "--snapshot-every", "1", "--stability", "every=2",
            "--quiet")
        off = os.path.join(self.d, "offline.h5")
        run("modes", path, "--snapshot", "all", "--out", off)
        with h5py.File(path, "r") as a, h5py.File(off, "r") as b:
            sa, sb = a["stability"], b["stability"]
            # The offline file says what it is, how it was analysed and in which units.
            self.assertEqual(int(b.attrs["run_format_version"]), RUN_FORMAT_VERSION)
            settings = json.loads(b.attrs["stability"])
            self.assertEqual(settings["hessian"], "colored")
            self.assertEqual(settings["lambda_T"], 40.0)
            self.assertIn("stiffness pN/nm", b.attrs["units"].decode())
            for k in ("eigenvalues", "noise_floor", "max_abs_eigenvalue", "antisymmetric_norm", "lambda_p"):
                self.assertEqual(sb[k].attrs["unit"].decode(), "pN/nm", k)
            self.assertEqual(sb["dos"].attrs["unit"].decode(), "nm/pN")
            self.assertEqual(list(sa["cycle"][:]), [0, 2, 4])
            where = {c: j for j, c in enumerate(sb["cycle"][:])}
            for i, c in enumerate(sa["cycle"][:]):
                j = where[c]
                ragged = [k[:-len("_start")] for k in sa if k.endswith("_start")]
                self.assertTrue({"eigenvalues", "ipr", "residuals", "dos", "spacing_histogram"} <= set(ragged))
                for arr in ragged:
                    x = sa[arr][sa[arr + "_start"][i]:][:sa[arr + "_count"][i]]
                    y = sb[arr][sb[arr + "_start"][j]:][:sb[arr + "_count"][j]]
                    np.testing.assert_array_equal(x, y, err_msg=arr)
                for k in sa:
                    if k in WALL_COLUMNS or k.endswith(("_start", "_count")) or k in ragged:
                        continue
                    np.testing.assert_array_equal(sa[k][i], sb[k][j], err_msg=k)
                self.assertEqual(sa["has_projection"][i], 1)


class Observables(unittest.TestCase):
    """The per-cycle observables of run format 8: streamed into /cycles by the simulator and
    computed offline by `observe` from the snapshots of the same run, equal bit for bit; the
    change columns continue across a resume; bad input to `observe`."""

    COLUMNS = ("displacement_nm", "mean_filament_speed_nm_s", "tension_entropy", "dH", "mean_node_connectivity",
               "graph_components")

    def test_streamed_equal_offline_and_resume_continues(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.h5")
            run("simulate", C33, "--out", path, "--duration", "1.0", "--snapshot-every", "1", "--seed", "6", "--quiet")
            obs = os.path.join(d, "o.h5")
            p = run("observe", path, "--out", obs)
            self.assertIn("20 snapshots", p.stdout)
            with h5py.File(path, "r") as a, h5py.File(obs, "r") as b:
                c, o = a["cycles"], b["observables"]
                self.assertEqual(list(o["cycle"][:]), list(range(20)))
                self.assertEqual(list(o["cycles_spanned"][:]), [0] + [1] * 19)
                for k in self.COLUMNS:
                    self.assertEqual(c[k].attrs.get("unit", b"").decode() if k in c else None,
                                     o[k].attrs.get("unit", b"").decode(), k)
                    # Row 0's changes need the seed configuration, which only the simulator has.
                    np.testing.assert_array_equal(c[k][1:], o[k][1:], err_msg=k)
                for k in ("tension_entropy", "mean_node_connectivity", "graph_components"):
                    self.assertEqual(c[k][0], o[k][0], k)
                self.assertTrue(np.isnan(o["displacement_nm"][0]))
                self.assertTrue(np.all(np.isfinite(c["displacement_nm"][:])))
                self.assertTrue(np.all(c["displacement_nm"][:] > 0))
                # The total is the sum of the per-filament values (in filament order).
                for i in (0, 7, 19):
                    s0, n0 = int(c["filament_displacement_nm_start"][i]), int(c["filament_displacement_nm_count"][i])
                    self.assertEqual(n0, int(c["filaments"][i]))
                    per = c["filament_displacement_nm"][s0:s0 + n0]
                    self.assertAlmostEqual(float(np.nansum(per)), float(c["displacement_nm"][i]), places=9)
                np.testing.assert_allclose(c["dH"][1:], np.diff(c["tension_entropy"][:]), rtol=0, atol=1e-12)
                # The chemistry hands the minimiser a configuration of higher energy.
                self.assertTrue(np.all(c["U_before_minimization"][:] >= c["U"][:]))
            # A run resumed halfway has the same observables as one written at once.
            half = os.path.join(d, "half.h5")
            run("simulate", C33, "--out", half, "--duration", "0.5", "--snapshot-every", "1", "--seed", "6", "--quiet")
            run("simulate", "--resume", half, "--duration", "1.0")
            assert_same_tables(self, path, half, tables=("cycles",))
            # Another voxel edge changes the entropy, not the displacements.
            coarse = os.path.join(d, "coarse.h5")
            run("observe", path, "--out", coarse, "--voxel-nm", "250")
            with h5py.File(obs, "r") as b, h5py.File(coarse, "r") as e:
                np.testing.assert_array_equal(b["observables/displacement_nm"][:], e["observables/displacement_nm"][:])
                self.assertFalse(np.array_equal(b["observables/tension_entropy"][:], e["observables/tension_entropy"][:]))
                self.assertEqual(json.loads(e.attrs["provenance"])["voxel_nm"], 250.0)

    def test_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "s.h5")
            run("simulate", C33, "--out", path, "--duration", "0.2", "--quiet")
            out = os.path.join(d, "o.h5")
            p = run("observe", path, check=False)
            self.assertEqual(p.returncode, 2)
            self.assertIn("--out", p.stderr)
            p = run("observe", os.path.join(d, "missing.h5"), "--out", out, check=False)
            self.assertEqual(p.returncode, 1)
            self.assertIn("missing.h5", p.stderr)
            p = run("observe", path, "--out", out, "--voxel-nm", "0", check=False)
            self.assertEqual(p.returncode, 2)
            self.assertIn("voxel_nm", p.stderr)
            self.assertFalse(os.path.exists(out))
            run("observe", path, "--out", out)
            p = run("observe", path, "--out", out, check=False)
            self.assertNotEqual(p.returncode, 0)
            self.assertIn("--force", p.stderr)
            run("observe", path, "--out", out, "--force")


class ResumeOlderVersions(unittest.TestCase):
    """The stored run files of every older format version (tests/io/data/run_files) resume:
    the run goes on from its checkpoint in the file's own format (its columns, its
    minimiser), and the file says from then on which version it is."""

    def test_every_version_resumes(self):
        import tarfile
        for v in range(1, RUN_FORMAT_VERSION):
            with self.subTest(version=v), tempfile.TemporaryDirectory() as d:
                with tarfile.open(os.path.join(LEGACY, f"run_v{v}.tar.xz")) as t:
                    t.extractall(d)
                path = os.path.join(d, f"run_v{v}.h5")
                with h5py.File(path, "r") as f:
                    self.assertEqual("run_format_version" in f.attrs, v >= 6)
                    columns = {t: sorted(f[t]) for t in ("cycles", "snapshots", "stability")}
                    u_before = f["/cycles/U"][:]
                p = run("simulate", "--resume", path, "--duration", "0.75")
                self.assertIn("finished", p.stdout)
                with h5py.File(path, "r") as f:
                    self.assertEqual(int(f.attrs["run_format_version"]), v)
                    self.assertEqual({t: sorted(f[t]) for t in columns}, columns)
                    self.assertEqual(int(f.attrs["num_cycles"]), 15)
                    np.testing.assert_array_equal(f["/cycles/U"][:10], u_before)
                    np.testing.assert_allclose(f["/cycles/t"][:], 0.05 * np.arange(1, 16), rtol=1e-12)
                    U, dU = f["/cycles/U"][:], f["/cycles/dU"][:]
                    np.testing.assert_allclose(dU[10:], U[10:] - U[9:-1], rtol=1e-9, atol=1e-9)
                    self.assertTrue(np.all(f["/cycles/stop_reason"][:] == 0))  # force tolerance
                    self.assertEqual(list(f["/stability/cycle"][:]), [0, 5, 10])
                    self.assertEqual(list(f["/snapshots/cycle"][:]), list(range(0, 15, 2)))
                    # The new record keeps the columns' old meanings: before version 7,
                    # n_spacings counted the levels of the study's selection (lambda in
                    # (tau, 10), IPR > 100).
                    st = f["stability"]
                    a, n = int(st["eigenvalues_start"][2]), int(st["eigenvalues_count"][2])
                    ev, ipr = st["eigenvalues"][a:a + n], st["ipr"][a:a + n]
                    tau = st["noise_floor"][2]
                    if v <= 6:
                        self.assertEqual(int(st["n_spacings"][2]), int(((ev > tau) & (ev < 10) & (ipr > 100)).sum()))
                    self.assertEqual(int(st["n_unstable"][2]), int((ev < -tau).sum()))
                # A second resume reads the version from the attribute now.
                run("simulate", "--resume", path, "--duration", "0.85")
                with h5py.File(path, "r") as f:
                    self.assertEqual(int(f.attrs["num_cycles"]), 17)
                    self.assertEqual(int(f.attrs["run_format_version"]), v)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
