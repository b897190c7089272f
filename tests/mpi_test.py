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
        for key in ("n_unstable", "n_soft", "n_stiff", "components", "converged", "requested", "dofs"):
            self.assertEqual(a[key], b[key], key)
        self.assertEqual(a["noise_floor"], b["noise_floor"])  # the Hessian is assembled identically
        return a, b

    def test_smallest(self):
        self.compare("--nev", "20")

    def test_full_spectrum_scalapack(self):
        _, b = self.compare("--full")
        self.assertIn("scalapack", b["solver"])

    def test_interval(self):
        self.compare("--interval", "0.5:0.9")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
