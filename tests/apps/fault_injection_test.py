#!/usr/bin/env python3
"""Faults a user's machine produces, injected into real runs of `cytoquake` (docs/reliability.md):
a full filesystem and a read-only one (small tmpfs mounts in a private mount namespace, where
the machine allows mounting), one flipped byte or a truncation in masters and segments of a
trajectory, and a trajectory read while it is written and killed. Each must end in a clear
error naming the file (exit 1) or a correct result; never a crash, a hang or silently damaged
data."""
import os
import shutil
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
NET50 = os.path.join(DATA, "networks", "network50.json")
SALVAGE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "salvage_prefix.py")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(*args, **kw):
    return subprocess.run([BIN, *args], capture_output=True, text=True, env=ENV, **kw)


def can_mount():
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        return False
    p = subprocess.run(["unshare", "-m", "sh", "-c", "d=$(mktemp -d) && mount -t tmpfs -o size=64k tmpfs $d"],
                       capture_output=True)
    return p.returncode == 0


MOUNT = can_mount()


def in_tmpfs(mount_point, options, script):
    """Runs the shell `script` in a private mount namespace with a tmpfs at mount_point."""
    return subprocess.run(["unshare", "-m", "sh", "-c",
                           "mount -t tmpfs -o %s tmpfs %s && %s" % (options, mount_point, script)],
                          capture_output=True, text=True, env=ENV)


def flip(path, offset):
    with open(path, "r+b") as f:
        f.seek(offset if offset >= 0 else os.path.getsize(path) + offset)
        b = f.read(1)
        f.seek(-1, os.SEEK_CUR)
        f.write(bytes([b[0] ^ 0x10]))


class Faults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="cq_faults_")
        cls.ref = os.path.join(cls.d, "ref.h5")
        p = run("simulate", C33, "--out", cls.ref, "--duration", "2.5", "--snapshot-every", "5", "--seed", "3",
                "--flush-interval", "0.02", "--quiet")
        assert p.returncode == 0, p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d, ignore_errors=True)

    def copy_run(self, name):
        # A copy keeps the file's name (its virtual datasets name the segments by it): each in
        # its own directory.
        where = os.path.join(self.d, name)
        shutil.rmtree(where, ignore_errors=True)
        os.makedirs(where)
        path = os.path.join(where, os.path.basename(self.ref))
        shutil.copy(self.ref, path)
        shutil.copytree(self.ref + ".seg", path + ".seg")
        return path

    def assert_refused(self, path, fragment):
        for args in (("modes", path, "--snapshot", "0"),
                     ("export", path, "--snapshot", "0", "--out", os.path.join(self.d, "x.vtk")),
                     ("simulate", "--resume", path, "--duration", "3.0", "--quiet")):
            p = run(*args)
            self.assertEqual(p.returncode, 1, (args, p.returncode, p.stderr))
            self.assertIn(fragment, p.stderr, args)
            self.assertIn(path, p.stderr, args)

    def test_flipped_bytes_in_the_master(self):
        # One flipped byte made modes and export segfault inside HDF5.
        size = os.path.getsize(self.ref)
        for offset in (520, 700, size // 3, size // 2, size - 1):
            with self.subTest(offset=offset):
                path = self.copy_run("flipped.h5")
                flip(path, offset)
                self.assert_refused(path, "do not match its checksum")

    def test_damaged_segments(self):
        segs = sorted(os.listdir(self.ref + ".seg"))
        self.assertGreater(len(segs), 1)
        # Truncated by one byte: --resume once exited 0 and left 40 of 50 /cycles/U values NaN.
        path = self.copy_run("truncated.h5")
        seg = os.path.join(path + ".seg", segs[-1])
        os.truncate(seg, os.path.getsize(seg) - 1)
        self.assert_refused(path, "truncated")
        # The documented recovery: every record of the segments before the damaged one.
        salvaged = os.path.join(self.d, "salvaged.h5")
        p = subprocess.run([sys.executable, SALVAGE, path, salvaged], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("stopped at %s (truncated or extended)" % seg, p.stdout)
        with h5py.File(self.ref, "r") as r, h5py.File(salvaged, "r") as s:
            kept = int(r["/_writer/rows"][:-1, 0].sum())  # /cycles rows of every segment but the last
            self.assertGreater(kept, 0)
            self.assertEqual(int(s.attrs["num_cycles"]), kept)
            np.testing.assert_array_equal(s["/cycles/U"][:], r["/cycles/U"][:kept])
            n_snap = int(r["/_writer/rows"][:-1, 1].sum())
            last = n_snap - 1
            a, b = r["/snapshots/bead_positions_start"][last], r["/snapshots/bead_positions_count"][last]
            c, d = s["/snapshots/bead_positions_start"][last], s["/snapshots/bead_positions_count"][last]
            np.testing.assert_array_equal(s["/snapshots/bead_positions"][c:c + d], r["/snapshots/bead_positions"][a:a + b])
        path = self.copy_run("flipped_segment.h5")
        flip(os.path.join(path + ".seg", segs[0]), -20)
        self.assert_refused(path, "do not match its checksum")
        path = self.copy_run("missing_segment.h5")
        os.remove(os.path.join(path + ".seg", segs[0]))
        self.assert_refused(path, "is missing")
        path = self.copy_run("truncated_master.h5")
        os.truncate(path, os.path.getsize(path) - 1)
        self.assert_refused(path, "truncated")
        # The undamaged run resumes as before.
        path = self.copy_run("intact.h5")
        self.assertEqual(run("simulate", "--resume", path, "--duration", "3.0", "--quiet").returncode, 0)

    def test_kill_minus_nine_with_a_concurrent_reader(self):
        # A reader opens the trajectory again and again while the run writes and is killed: every
        # open sees a complete prefix (no NaN, times in order), never an error or a crash.
        path = os.path.join(self.d, "killed.h5")
        w = subprocess.Popen([BIN, "simulate", C33, "--out", path, "--duration", "20", "--snapshot-every", "1",
                              "--flush-interval", "0.01", "--quiet", "--force"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV)
        while not os.path.exists(path):
            time.sleep(0.01)
        seen = []
        t0 = time.monotonic()
        killed = False
        while time.monotonic() - t0 < 3.0:
            if not killed and time.monotonic() - t0 > 1.5:
                w.send_signal(signal.SIGKILL)
                killed = True
            with h5py.File(path, "r") as f:
                n = int(f.attrs["num_cycles"])
                U = f["/cycles/U"][:]
                t = f["/cycles/t"][:]
            self.assertEqual(len(U), n)
            self.assertFalse(np.isnan(U).any())
            np.testing.assert_allclose(t, 0.05 * np.arange(1, n + 1), atol=1e-9)
            seen.append(n)
            if n > 0 and len(seen) % 5 == 0:
                p = run("modes", path, "--snapshot", "0")
                self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(w.wait(), -signal.SIGKILL)
        self.assertEqual(seen, sorted(seen))
        self.assertGreater(len(set(seen)), 3)  # the reader saw the run grow
        self.assertEqual(run("simulate", "--resume", path, "--duration", "1.0", "--quiet").returncode, 0)

    @unittest.skipUnless(MOUNT, "mounting a tmpfs is not allowed here (the RLIMIT_FSIZE test in simulate_test covers simulate)")
    def test_full_filesystem(self):
        # modes --out once segfaulted (exit 139) at MPI_Finalize after the failed write.
        mnt = tempfile.mkdtemp(prefix="cq_full_")
        out = os.path.join(mnt, "m.h5")
        p = in_tmpfs(mnt, "size=64k", "%s modes %s --out %s; echo rc=$?; ls -A %s" % (BIN, NET50, out, mnt))
        self.assertIn("rc=1", p.stdout, p.stderr)
        self.assertIn("disk full", p.stderr)
        self.assertIn("the incomplete output %s was removed" % out, p.stderr)
        self.assertEqual(p.stdout.split("rc=1")[1].split(), [])  # nothing left behind
        # simulate: exit 1, no temporary, the last complete state kept; with space again
        # (the tmpfs grown), --resume continues it.
        run_path = os.path.join(mnt, "r.h5")
        script = ("{bin} simulate {c33} --out {r} --duration 2 --snapshot-every 1 --flush-interval 0.01 --quiet; "
                  "echo rc=$?; ls -A {m} {r}.seg; {py} -c \"import h5py; print('kept', h5py.File('{r}')"
                  ".attrs['num_cycles'])\"; mount -o remount,size=20m {m}; "
                  "{bin} simulate --resume {r} --quiet; echo resumed=$?").format(
                      bin=BIN, c33=C33, r=run_path, m=mnt, py=sys.executable)
        p = in_tmpfs(mnt, "size=200k", script)
        self.assertIn("rc=1", p.stdout, p.stderr)
        self.assertIn("disk full", p.stderr)
        self.assertNotIn(".tmp", p.stdout)
        self.assertIn("kept", p.stdout)
        self.assertIn("resumed=0", p.stdout, p.stderr)
        os.rmdir(mnt)

    @unittest.skipUnless(MOUNT, "mounting a tmpfs is not allowed here")
    def test_read_only_directory(self):
        # Once "cannot remove: Read-only file system [r.h5]" for a file that never existed.
        mnt = tempfile.mkdtemp(prefix="cq_ro_")
        cmds = [("simulate", C33, "--out", os.path.join(mnt, "r.h5"), "--duration", "0.1"),
                ("modes", NET50, "--out", os.path.join(mnt, "m.h5")),
                ("minimize", NET50, "--out", os.path.join(mnt, "m.json")),
                ("export", NET50, "--out", os.path.join(mnt, "m.vtk"))]
        script = "; ".join("%s %s; echo rc=$?" % (BIN, " ".join(c)) for c in cmds)
        p = in_tmpfs(mnt, "size=64k,ro", script)
        self.assertEqual(p.stdout.split(), ["rc=1"] * len(cmds), p.stderr)
        self.assertEqual(p.stderr.count("Read-only file system"), len(cmds), p.stderr)
        self.assertNotIn("cannot remove", p.stderr)
        os.rmdir(mnt)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
