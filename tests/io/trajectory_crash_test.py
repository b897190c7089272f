#!/usr/bin/env python3
"""kill -9 survival of trajectory files, checked with h5py exactly as users open them:
after every kill the file opens with no repair step and holds every cycle up to the last
announced flush; h5py readers can open the file while the writer runs."""
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

DRIVER = sys.argv[1]


class CrashSafety(unittest.TestCase):
    def check(self, path, at_least):
        with h5py.File(path, "r") as f:
            n = int(f.attrs["num_cycles"])
            self.assertGreaterEqual(n, at_least)
            self.assertEqual(n % 20, 0)
            t = f["/cycles/t"][:]
            self.assertEqual(len(t), n)
            np.testing.assert_array_equal(t, 0.05 * np.arange(n))
            self.assertFalse(np.isnan(f["/cycles/U"][:]).any())
            ns = int(f.attrs["num_snapshots"])
            self.assertEqual(ns, n // 10)
            if ns:
                last = ns - 1
                start = int(f["/snapshots/positions_start"][last])
                count = int(f["/snapshots/positions_count"][last])
                self.assertEqual(count, 3000)
                np.testing.assert_array_equal(f["/snapshots/positions"][start:start + count], 10.0 * last)
            return n

    def test_kill_minus_nine_at_random_moments(self):
        rng = random.Random(2026)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.h5")
            for trial in range(6):
                p = subprocess.Popen([DRIVER, path], stdout=subprocess.PIPE, text=True)
                announced = 0
                deadline = time.time() + rng.uniform(0.2, 1.5)
                while time.time() < deadline:
                    line = p.stdout.readline()
                    if line.startswith("flushed"):
                        announced = int(line.split()[1])
                p.send_signal(signal.SIGKILL)
                p.wait()
                n = self.check(path, announced)
                self.assertGreater(n, 0, f"trial {trial}: nothing was flushed")

    def test_readers_while_writing(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "run.h5")
            p = subprocess.Popen([DRIVER, path], stdout=subprocess.PIPE, text=True)
            try:
                while not os.path.exists(path):
                    time.sleep(0.01)
                seen = 0
                for _ in range(200):
                    seen = max(seen, self.check(path, 0))
                self.assertGreater(seen, 0)
                self.assertIsNone(p.poll(), "the writer died while being read")
            finally:
                p.kill()
                p.wait()


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
