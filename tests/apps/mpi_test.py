#!/usr/bin/env python3
"""The stability analysis under MPI (mpirun -n 2) gives the serial results: the same
eigenvalues (to solver round-off), mode counts and noise floor; the streaming analysis of
`simulate` under mpirun writes the serial run's file."""
import json
import os
import re
import subprocess
import sys
import unittest

MPIEXEC, BIN, DATA = sys.argv[1], sys.argv[2], sys.argv[3]
NET = os.path.join(DATA, "networks", "network50.json")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def modes(*args, nproc=None):
    cmd = [BIN, "modes", NET, "--json", *args]
    if nproc:
        cmd = [MPIEXEC, "-n", str(nproc), *cmd]
    r = subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=600)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr[-3000:]}")
    return json.loads(r.stdout)


class Mpi(unittest.TestCase):
    def compare(self, *args):
        a, b = modes(*args), modes(*args, nproc=2)
        self.assertEqual(len(a["eigenvalues"]), len(b["eigenvalues"]))
        scale = max(abs(x) for x in a["eigenvalues"])
        for x, y in zip(a["eigenvalues"], b["eigenvalues"]):
            self.assertLess(abs(x - y), 1e-9 * scale)
        for key in ("n_unstable", "n_soft", "n_stiff", "components", "n_converged", "n_requested", "dofs"):
            self.assertEqual(a[key], b[key], key)
        self.assertEqual(a["noise_floor"], b["noise_floor"])  # the Hessian is assembled identically
        return a, b

    def test_components_shared_out_give_the_serial_result(self):
        # Below --distributed-dofs each component is solved by one process: every field but
        # the wall times is the serial run's, bit for bit.
        for args in (("--nev", "20"), ("--full",), ("--interval", "0.5:0.9")):
            with self.subTest(args=args):
                a, b = modes(*args), modes(*args, nproc=2)
                for key in a:
                    if key.endswith("_seconds"):
                        continue
                    self.assertEqual(a[key], b[key], key)

    def test_distributed_solves(self):
        # Forced to distribute the large component: ScaLAPACK and parallel MUMPS, eigenvalues to
        # 1e-9 of the largest (another algorithm), counts exactly. The serial run warns that the
        # option does nothing there.
        force = ("--distributed-dofs", "600")
        _, b = self.compare("--full", *force)
        self.assertIn("scalapack", b["solver"])
        self.compare("--nev", "20", *force)
        self.compare("--interval", "0.5:0.9", *force)
        r = subprocess.run([BIN, "modes", NET, "--nev", "3", *force], capture_output=True, text=True, env=ENV)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("--distributed-dofs has no effect on one process", r.stderr)


class MpiTrajectory(unittest.TestCase):
    """`mpirun -n 2 cytoquake modes RUN.h5 --snapshot all` spreads the snapshots over the
    processes; the results equal the serial ones."""

    def test_snapshots_spread_over_processes(self):
        import tempfile

        import h5py  # Debian's python3-h5py: the suite runs this file with /usr/bin/python3
        import numpy as np
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "run.h5")
            subprocess.run([BIN, "simulate", os.path.join(DATA, "conditions", "C33.toml"), "--out", run,
                            "--duration", "0.25", "--snapshot-every", "1", "--quiet"], check=True, env=ENV,
                           capture_output=True)
            ser, par = os.path.join(d, "ser.h5"), os.path.join(d, "par.h5")
            subprocess.run([BIN, "modes", run, "--snapshot", "all", "--out", ser], check=True, env=ENV,
                           capture_output=True)
            r = subprocess.run([MPIEXEC, "-n", "2", BIN, "modes", run, "--snapshot", "all", "--out", par], env=ENV,
                               capture_output=True, text=True, timeout=600)
            self.assertEqual(r.returncode, 0, r.stderr[-3000:])
            with h5py.File(ser, "r") as fa, h5py.File(par, "r") as fb:
                a, b = fa["stability"], fb["stability"]
                self.assertEqual(int(fa.attrs["num_stability"]), 5)
                self.assertEqual(int(fb.attrs["num_stability"]), 5)
                # Every stored field is the serial run's, bit for bit (each snapshot is solved
                # whole on one process, with the same number of BLAS threads as a serial run).
                columns = [k for k in a if not k.endswith("_seconds")]
                self.assertGreater(len(columns), 50)
                self.assertEqual(sorted(columns), sorted(k for k in b if not k.endswith("_seconds")))
                for key in columns:
                    np.testing.assert_array_equal(a[key][:], b[key][:], err_msg=key)



class MpiStreaming(unittest.TestCase):
    """`mpirun -n P cytoquake simulate ... --stability every=N`: process 0 simulates and streams
    each configuration to the others, which analyse it and send the record back; the file is the
    serial run's, bit for bit, resumed or not."""

    C33 = os.path.join(DATA, "conditions", "C33.toml")

    def simulate(self, *args, nproc=None, check=True):
        cmd = [BIN, "simulate", *args, "--quiet"]
        if nproc:
            cmd = [MPIEXEC, "-n", str(nproc), *cmd]
        r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=900)
        if check:
            self.assertEqual(r.returncode, 0, r.stderr[-3000:])
        return r

    PROJECTION = ("lambda_p", "dHd", "captured_weight", "n_soft_projection", "n_stiff_projection", "soft_stiff_ratio",
                  "has_projection")

    def assert_same_run(self, a_path, b_path, extended_at=None):
        # `extended_at`: the cycle where a finished run was extended; its record has no
        # projection (docs/trajectory-format.md), every other field is the same.
        import h5py
        import numpy as np
        with h5py.File(a_path, "r") as fa, h5py.File(b_path, "r") as fb:
            for table in ("cycles", "snapshots", "stability"):
                self.assertEqual(int(fa.attrs["num_" + table]), int(fb.attrs["num_" + table]), table)
                for key in fa[table]:
                    if key.endswith("_seconds"):
                        continue
                    x, y = fa[table][key][:], fb[table][key][:]
                    if table == "stability" and key in self.PROJECTION and extended_at is not None:
                        row = list(fa["stability/cycle"][:]).index(extended_at)
                        self.assertEqual(int(fb["stability/has_projection"][row]), 0)
                        x, y = np.delete(x, row), np.delete(y, row)
                    np.testing.assert_array_equal(x, y, err_msg=f"{table}/{key}")

    def test_streamed_analysis_equals_the_serial_run(self):
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            ser = os.path.join(d, "ser.h5")
            self.simulate(self.C33, "--out", ser, "--duration", "1.2", "--stability", "every=1")
            for nproc in (2, 3):
                with self.subTest(nproc=nproc):
                    par = os.path.join(d, f"par{nproc}.h5")
                    r = self.simulate(self.C33, "--out", par, "--duration", "1.2", "--stability", "every=1", nproc=nproc)
                    self.assert_same_run(ser, par)
                    # Which process analyses a cycle depends on when results come back (process
                    # 0 takes one itself when the others are full: tests/apps/test_analysis_queue.cpp);
                    # the first always goes to process 1, and the records are the same either way.
                    m = re.search(r"24 configurations analysed in this session \((\d+) by process 0", r.stdout)
                    self.assertIsNotNone(m, r.stdout)
                    self.assertLess(int(m.group(1)), 24)
            # Half serially, the rest resumed under mpirun (and the other way round).
            half = os.path.join(d, "half.h5")
            self.simulate(self.C33, "--out", half, "--duration", "0.5", "--stability", "every=1")
            self.simulate("--resume", half, "--duration", "1.2", nproc=2)
            self.assert_same_run(ser, half, extended_at=9)
            half2 = os.path.join(d, "half2.h5")
            self.simulate(self.C33, "--out", half2, "--duration", "0.6", "--stability", "every=1", nproc=3)
            self.simulate("--resume", half2, "--duration", "1.2")
            self.assert_same_run(ser, half2, extended_at=11)

    def test_sigint_under_mpirun_stops_cleanly_and_resumes(self):
        # mpirun passes the signal to every process: process 0 finishes its cycle, takes every
        # record due, flushes and tells the others to stop; --resume (on one process) goes on
        # as if uninterrupted.
        import signal
        import tempfile
        import time

        import h5py
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "sig.h5")
            p = subprocess.Popen([MPIEXEC, "-n", "2", BIN, "simulate", self.C33, "--out", path, "--duration", "3",
                                  "--stability", "every=1", "--flush-interval", "0.2", "--quiet"], env=ENV,
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            deadline = time.time() + 300
            while time.time() < deadline:
                time.sleep(0.5)
                try:
                    with h5py.File(path, "r") as f:
                        if int(f.attrs.get("num_stability", 0)) >= 5:
                            break
                except OSError:
                    pass
            p.send_signal(signal.SIGINT)
            out, err = p.communicate(timeout=300)
            with h5py.File(path, "r") as f:
                cycles = int(f.attrs["num_cycles"])
            self.assertLess(cycles, 60, "the signal came too late to interrupt the run")
            self.assertIn("interrupted", out)
            self.simulate("--resume", path, "--duration", "3")
            ser = os.path.join(d, "ser.h5")
            self.simulate(self.C33, "--out", ser, "--duration", "3", "--stability", "every=1")
            self.assert_same_run(ser, path)

    def test_a_run_without_the_analysis_needs_one_process(self):
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "r.h5")
            r = self.simulate(self.C33, "--out", out, "--duration", "0.2", nproc=2, check=False)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("give --stability every=N", r.stderr)
            self.assertFalse(os.path.exists(out))

if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
