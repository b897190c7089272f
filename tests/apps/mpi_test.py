#!/usr/bin/env python3
"""The stability analysis under MPI (mpirun -n 2) gives the serial results: the same
eigenvalues (to solver round-off), mode counts and noise floor."""
import json
import os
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


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
