#!/usr/bin/env python3
"""`cytoquake campaign` end to end on data/campaigns/smoke.toml and small plans: run naming and
plan errors (each naming the group and key), the local runner's trajectories equal to
`simulate` with the same arguments, skipping finished runs, resuming after SIGINT and after a
run is killed with SIGKILL (bit for bit the uninterrupted trajectory), refusing a changed
plan entry without --force, --status, and the Slurm array script run task by task giving
the local runner's files."""
import json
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

BIN = os.path.abspath(sys.argv[1])
DATA = os.path.abspath(sys.argv[2])
MPIEXEC = sys.argv[3] if len(sys.argv) > 3 else ""
SMOKE = os.path.join(DATA, "campaigns", "smoke.toml")
WALL = {"wall_seconds", "chemistry_seconds", "minimization_seconds", "bookkeeping_seconds", "stability_seconds",
        "hessian_seconds", "eigen_seconds"}
SMOKE_RUNS = ["c33-C33-s1", "c33-C33-s2", "ftol-C22-minimizer.force_tolerance=0.5-s3",
              "ftol-C22-minimizer.force_tolerance=2.0-s3"]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def run(*args, **kw):
    return subprocess.run([BIN, *args], capture_output=True, text=True, env=ENV, **kw)


def assert_same_run(test, a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        test.assertEqual(fa.attrs["config_toml"], fb.attrs["config_toml"])
        for table in ("cycles", "snapshots", "stability"):
            test.assertEqual(table in fa, table in fb, table)
            if table not in fa:
                continue
            test.assertEqual(int(fa.attrs["num_" + table]), int(fb.attrs["num_" + table]), table)
            for key in fa[table]:
                if key not in WALL:
                    np.testing.assert_array_equal(fa[table][key][:], fb[table][key][:], err_msg=f"{table}/{key}")


def write_plan(d, text, name="plan.toml"):
    path = os.path.join(d, name)
    with open(path, "w") as fh:
        fh.write(text.replace("@DATA@", DATA))
    return path


class Campaign(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = tempfile.mkdtemp(prefix="cq_campaign_")
        cls.local = os.path.join(cls.d, "local")
        p = run("campaign", SMOKE, "--out", cls.local, "-j", "2")
        assert p.returncode == 0, p.stdout + p.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.d, ignore_errors=True)

    def test_local_runs_equal_simulate(self):
        with open(os.path.join(self.local, "campaign.json")) as fh:
            c = json.load(fh)
        self.assertEqual([r["name"] for r in c["runs"]], SMOKE_RUNS)
        self.assertEqual({r["state"] for r in c["runs"]}, {"finished"})
        # The swept run with the streaming analysis, by hand.
        ref = os.path.join(self.d, "by_hand.h5")
        p = run("simulate", os.path.join(DATA, "conditions", "C22.toml"), "--out", ref, "--seed", "3", "--duration",
                "1.0", "--set", "run.dt=0.05", "--set", "minimizer.force_tolerance=2.0", "--stability", "every=10",
                "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        assert_same_run(self, os.path.join(self.local, "runs", SMOKE_RUNS[3] + ".h5"), ref)
        with h5py.File(os.path.join(self.local, "runs", SMOKE_RUNS[2] + ".h5"), "r") as f:
            self.assertIn("force_tolerance = 0.5", f.attrs["config_toml"].decode())
            self.assertEqual(int(f.attrs["num_stability"]), 2)

    def test_rerun_skips_finished_runs(self):
        files = [os.path.join(self.local, "runs", n + ".h5") for n in SMOKE_RUNS]
        before = [os.stat(f).st_mtime_ns for f in files]
        p = run("campaign", SMOKE, "--out", self.local)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("4 runs, 0 to run", p.stdout)
        self.assertEqual(before, [os.stat(f).st_mtime_ns for f in files])
        s = run("campaign", SMOKE, "--out", self.local, "--status")
        self.assertEqual(s.returncode, 0, s.stderr)
        for n in SMOKE_RUNS:
            self.assertIn(n, s.stdout)
        self.assertIn("4 runs: 4 finished", s.stdout)

    def test_stats_of_a_campaign_are_its_settings_ensembles(self):
        """`stats --campaign DIR`: one ensemble per setting (the runs that differ in their seed),
        each equal to `stats` of its runs together; the group's window unless --qss-start."""
        p = run("stats", "--campaign", self.local, "--json")
        self.assertEqual(p.returncode, 1, p.stderr)  # the c33 runs end before the default window (1000 s)
        j = json.loads(p.stdout)
        self.assertEqual([s["setting"] for s in j["settings"]],
                         ["c33-C33", "ftol-C22-minimizer.force_tolerance=0.5", "ftol-C22-minimizer.force_tolerance=2.0"])
        c33, ft = j["settings"][0], j["settings"][1]
        self.assertEqual(c33["window_start_s"], 1000.0)
        self.assertEqual(c33["analysed"], 0)
        self.assertIn("no cycle ends in the window", c33["runs"][0]["error"])
        self.assertEqual(ft["window_start_s"], 0.0)  # [group.analysis] qss_start = 0.0
        self.assertEqual(ft["analysed"], 1)
        out = os.path.join(self.d, "campaign_report.h5")
        p = run("stats", "--campaign", self.local, "--qss-start", "0", "--json", "--out", out, "--force")
        self.assertEqual(p.returncode, 0, p.stderr)
        j = json.loads(p.stdout)
        files = [os.path.join(self.local, "runs", n + ".h5") for n in SMOKE_RUNS[:2]]
        q = run("stats", *files, "--qss-start", "0", "--json")
        self.assertEqual(q.returncode, 0, q.stderr)
        both = json.loads(q.stdout)
        self.assertEqual(j["settings"][0]["mean"], both["mean"])
        self.assertEqual(j["settings"][0]["sd"], both["sd"])
        self.assertEqual(j["settings"][0]["pooled"], both["pooled"])
        # The parameters that tell the settings apart, and the Hessian measures over time.
        self.assertEqual([s["parameters"]["minimizer.force_tolerance"] for s in j["settings"]], [1.0, 0.5, 2.0])
        self.assertEqual(j["settings"][0]["parameters"]["chemistry.motor_concentration"], 0.04)
        self.assertNotIn("run.seed", j["settings"][0]["parameters"])
        with h5py.File(os.path.join(self.local, "runs", SMOKE_RUNS[3] + ".h5"), "r") as f:
            t = f["stability/t"][:]
            ipr = f["stability/mean_ipr_stable"][:]
        traj = j["settings"][2]["trajectory"]
        self.assertEqual(traj["t"], list(t))
        self.assertEqual(traj["mean_ipr_stable"], list(ipr))
        self.assertEqual(traj["runs"], [1] * len(t))
        self.assertEqual(j["settings"][0]["trajectory"]["t"], [])  # c33: no /stability
        with h5py.File(out, "r") as f:
            self.assertEqual(len(f["runs/input"]), 4)
            prov = json.loads(f.attrs["provenance"])
            self.assertEqual([s["inputs"] for s in prov["settings"]], [[0, 1], [2], [3]])
        # The collapse test's windows: 0.2 s is 4 cycles of dt = 0.05 s, as `stats --coarse 4`.
        p = run("stats", "--campaign", self.local, "--qss-start", "0", "--coarse-seconds", "0.2", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        coarse = json.loads(p.stdout)["settings"]
        self.assertEqual([s["coarse"] for s in coarse], [4, 4, 4])
        q = run("stats", *files, "--qss-start", "0", "--coarse", "4", "--json")
        self.assertEqual(coarse[0]["mean"], json.loads(q.stdout)["mean"])
        p = run("stats", "--campaign", self.local, "--coarse-seconds", "0.07")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("not a whole number of time steps", p.stderr)
        p = run("stats", "--campaign", self.local, files[0])
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("one of the three", p.stderr)

    def test_stats_of_a_campaign_in_progress(self):
        """A campaign partly run (runs taken with --only): the settings without a run file are
        listed with their runs not finished and no parameters; the others' parameters are the
        keys that tell them apart, not every key."""
        plan = write_plan(self.d, """
[[group]]
name = "part"
conditions = ["@DATA@/conditions/C1[1-3].toml"]
seeds = [1]
duration = 0.5
[group.analysis]
qss_start = 0.0
""", "part.toml")
        out = os.path.join(self.d, "in_progress")
        for k in ("1", "2"):
            p = run("campaign", plan, "--out", out, "--only", k)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = run("stats", "--campaign", out, "--json")
        self.assertEqual(p.returncode, 0, p.stderr)  # runs not finished yet are no failure
        s = json.loads(p.stdout)["settings"]
        self.assertEqual([x["setting"] for x in s], ["part-C11", "part-C12", "part-C13"])
        self.assertEqual(s[0]["analysed"], 0)
        self.assertIn("not finished", s[0]["runs"][0]["error"])
        self.assertEqual(sorted(s[1]["parameters"]), ["chemistry.motor_concentration"])
        self.assertEqual([x["parameters"]["chemistry.motor_concentration"] for x in s], [None, 0.0215, 0.04])
        # So with windows summed over a time (the controls' collapse test): the setting without a
        # run takes no part and its window length is undefined.
        p = run("stats", "--campaign", out, "--coarse-seconds", "0.1", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        s = json.loads(p.stdout)["settings"]
        self.assertEqual([x["coarse"] for x in s], [None, 2, 2])
        self.assertEqual([x["analysed"] for x in s], [0, 1, 1])

    def test_campaign_figures(self):
        """scripts/campaign_figures.py draws the grid and F_T panels from the smoke campaign's
        report, and the volume and dt panels from a small campaign that varies box and dt."""
        script = os.path.join(os.path.dirname(DATA), "scripts", "campaign_figures.py")
        report = os.path.join(self.d, "smoke_report.h5")
        self.assertEqual(run("stats", "--campaign", self.local, "--qss-start", "0", "--out", report, "--force").returncode, 0)
        figs = os.path.join(self.d, "figs_smoke")
        p = subprocess.run(["/usr/bin/python3", script, report, "--out", figs], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(os.listdir(figs)),
                         ["control_ccdf_ft.png", "control_ft.png", "grid_eta.png", "grid_maps.png"])
        self.assertIn("not drawn (grid): no /stability records at the middle [NMIIA]", p.stdout)
        self.assertIn("not drawn (volumes)", p.stdout)
        # A report of summed windows leaves the F_T panels to the plain report (drawn after it
        # into the same folder, it must not replace them).
        coarse = os.path.join(self.d, "smoke_coarse.h5")
        p = run("stats", "--campaign", self.local, "--qss-start", "0", "--coarse-seconds", "0.1", "--out", coarse, "--force")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        before = {n: os.path.getmtime(os.path.join(figs, n)) for n in os.listdir(figs)}
        p = subprocess.run(["/usr/bin/python3", script, coarse, "--out", figs], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("the F_T panels are drawn from a report of single increments", p.stdout)
        for name in ("control_ccdf_ft.png", "control_ft.png"):
            self.assertEqual(os.path.getmtime(os.path.join(figs, name)), before[name], name)
        plan = write_plan(self.d, """
[[group]]
name = "small"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [1, 2]
duration = 2.0
sweep = { "run.dt" = [0.05, 0.1] }
[group.analysis]
qss_start = 0.0

[[group]]
name = "large"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [1, 2]
duration = 2.0
[group.set]
"run.box_size" = 1500.0
"run.filaments" = 169
[group.analysis]
qss_start = 0.0
""", "figs.toml")
        out = os.path.join(self.d, "figs_campaign")
        p = run("campaign", plan, "--out", out, "-j", "2")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        report = os.path.join(self.d, "figs_report.h5")
        p = run("stats", "--campaign", out, "--out", report, "--force")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        figs = os.path.join(self.d, "figs_sizes")
        p = subprocess.run(["/usr/bin/python3", script, report, "--out", figs], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(os.listdir(figs)), ["control_ccdf_dt.png", "volume_ccdf.png", "volume_eta_filament.png",
                                                    "volume_tails.png", "volume_weibull.png"])
        # A report of windows summed over 0.1 s draws the coarse panel under its own name.
        coarse = os.path.join(self.d, "figs_coarse.h5")
        p = run("stats", "--campaign", out, "--coarse-seconds", "0.1", "--out", coarse, "--force")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        p = subprocess.run(["/usr/bin/python3", script, coarse, "--out", figs], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("control_ccdf_dt_coarse.png", os.listdir(figs))
        # A report of runs, not of a campaign, is refused with its reason.
        plain = os.path.join(self.d, "plain_report.h5")
        files = [os.path.join(self.local, "runs", n + ".h5") for n in SMOKE_RUNS[:2]]
        self.assertEqual(run("stats", *files, "--qss-start", "0", "--out", plain, "--force").returncode, 0)
        p = subprocess.run(["/usr/bin/python3", script, plain, "--out", figs], capture_output=True, text=True)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("not a campaign report", p.stderr)

    def test_bundled_plans_expand(self):
        for plan, runs in [("grid", 125), ("volumes", 20), ("controls", 27), ("forecast", 5), ("smoke", 4)]:
            with self.subTest(plan=plan):
                p = run("campaign", os.path.join(DATA, "campaigns", plan + ".toml"), "--out",
                        os.path.join(self.d, "never"), "--dry-run")
                self.assertEqual(p.returncode, 0, p.stderr)
                names = [l.split()[1].rstrip(":") for l in p.stdout.splitlines()]
                self.assertEqual(len(names), runs)
                self.assertEqual(len(set(names)), runs)
        self.assertFalse(os.path.exists(os.path.join(self.d, "never")))

    def test_dry_run_names_and_commands(self):
        p = run("campaign", SMOKE, "--out", os.path.join(self.d, "dry"), "--dry-run")
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertEqual([l.split()[1].rstrip(":") for l in lines], SMOKE_RUNS)
        self.assertIn("--set run.dt=0.05 --set minimizer.force_tolerance=2.0 --stability every=10", lines[3])
        self.assertFalse(os.path.exists(os.path.join(self.d, "dry")))

    def test_sigint_then_resume_and_sigkill_of_a_run(self):
        plan = write_plan(self.d, """
[[group]]
name = "long"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [5]
duration = 60.0
simulate_args = ["--flush-interval", "0.2"]
""", "long.toml")
        out = os.path.join(self.d, "interrupted")
        proc = subprocess.Popen([BIN, "campaign", plan, "--out", out, "-j", "1"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=ENV)
        run_file = os.path.join(out, "runs", "long-C33-s5.h5")
        deadline = time.time() + 120
        while time.time() < deadline and not self._cycles_at_least(run_file, 40):
            time.sleep(0.2)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 130, stdout + stderr)
        self.assertIn("interrupted long-C33-s5", stdout)
        with open(os.path.join(out, "state", "long-C33-s5.json")) as fh:
            self.assertEqual(json.load(fh)["state"], "interrupted")
        # Resumed, then its simulate killed with SIGKILL: reported failed, resumed again.
        proc = subprocess.Popen([BIN, "campaign", plan, "--out", out, "-j", "1"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=ENV)
        with h5py.File(run_file, "r") as f:
            first = int(f.attrs["num_cycles"])
        deadline = time.time() + 120
        while time.time() < deadline and not self._cycles_at_least(run_file, first + 20):
            time.sleep(0.2)
        child = subprocess.run(["pgrep", "-f", "simulate --resume " + run_file], capture_output=True, text=True)
        self.assertTrue(child.stdout.strip(), "the resumed simulate runs")
        os.kill(int(child.stdout.split()[0]), signal.SIGKILL)
        stdout, stderr = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 1, stdout + stderr)
        self.assertIn("failed long-C33-s5", stdout)
        p = run("campaign", plan, "--out", out, "-j", "1")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("started long-C33-s5 (resumed)", p.stdout)
        ref = os.path.join(self.d, "long_ref.h5")
        p = run("simulate", os.path.join(DATA, "conditions", "C33.toml"), "--out", ref, "--seed", "5", "--duration",
                "60", "--flush-interval", "0.2", "--quiet")
        self.assertEqual(p.returncode, 0, p.stderr)
        assert_same_run(self, run_file, ref)

    @staticmethod
    def _cycles_at_least(path, n):
        try:
            with h5py.File(path, "r") as f:
                return int(f.attrs["num_cycles"]) >= n
        except (OSError, KeyError):
            return False

    def test_changed_entry_is_refused_without_force(self):
        text = """
[[group]]
name = "g"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [1]
duration = 0.5
[group.set]
"minimizer.force_tolerance" = @FT@
"""
        plan = write_plan(self.d, text.replace("@FT@", "1.0"), "changed.toml")
        out = os.path.join(self.d, "changed")
        self.assertEqual(run("campaign", plan, "--out", out).returncode, 0)
        write_plan(self.d, text.replace("@FT@", "0.5"), "changed.toml")
        p = run("campaign", plan, "--out", out)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("g-C33-s1: its plan entry changed", p.stderr)
        p = run("campaign", plan, "--out", out, "--force")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with h5py.File(os.path.join(out, "runs", "g-C33-s1.h5"), "r") as f:
            self.assertIn("force_tolerance = 0.5", f.attrs["config_toml"].decode())
        # A longer duration extends the finished run (the same trajectory, continued).
        write_plan(self.d, text.replace("@FT@", "0.5").replace("duration = 0.5", "duration = 1.0"), "changed.toml")
        p = run("campaign", plan, "--out", out)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("(resumed)", p.stdout)
        with h5py.File(os.path.join(out, "runs", "g-C33-s1.h5"), "r") as f:
            self.assertEqual(int(f.attrs["num_cycles"]), 20)

    def test_slurm_array_tasks_give_the_local_files(self):
        out = os.path.join(self.d, "slurm")
        script = os.path.join(self.d, "array.sh")
        p = run("campaign", SMOKE, "--out", out, "--slurm", script)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(script) as fh:
            text = fh.read()
        self.assertIn("#SBATCH --array=0-3", text)
        self.assertIn("#SBATCH --time=", text)
        self.assertIn("#SBATCH --mem=", text)
        for k in range(4):
            t = subprocess.run(["bash", script], capture_output=True, text=True,
                               env=dict(ENV, SLURM_ARRAY_TASK_ID=str(k)))
            self.assertEqual(t.returncode, 0, t.stdout + t.stderr)
        for n in SMOKE_RUNS:
            assert_same_run(self, os.path.join(out, "runs", n + ".h5"), os.path.join(self.local, "runs", n + ".h5"))
        with open(os.path.join(out, "campaign.json")) as fh:
            self.assertEqual({r["state"] for r in json.load(fh)["runs"]}, {"finished"})

    @unittest.skipUnless(MPIEXEC, "no mpiexec given")
    def test_mpi_queue_gives_the_local_files(self):
        out = os.path.join(self.d, "mpi")
        p = subprocess.run([MPIEXEC, "--oversubscribe", "-n", "3", BIN, "campaign", SMOKE, "--out", out],
                           capture_output=True, text=True, env=ENV, timeout=600)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("1 on each of 2 other processes", p.stdout)
        for n in SMOKE_RUNS:
            assert_same_run(self, os.path.join(out, "runs", n + ".h5"), os.path.join(self.local, "runs", n + ".h5"))
        with open(os.path.join(out, "campaign.json")) as fh:
            self.assertEqual({r["state"] for r in json.load(fh)["runs"]}, {"finished"})
        p = subprocess.run([MPIEXEC, "--oversubscribe", "-n", "2", BIN, "campaign", SMOKE, "--out", out, "--status"],
                           capture_output=True, text=True, env=ENV, timeout=600)
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("run on one process", p.stderr)

    def test_status_eta_counts_what_is_left(self):
        """--status's ETA: each run's measured seconds per cycle (without its analyses) and per
        analysis, times the cycles and the analysed cycles its schedule leaves; the cost model
        (0.025 s per cycle, 1.2 s per analysis) for what is not measured yet."""
        def plan(duration, window_from, name):
            return write_plan(self.d, f"""
[[group]]
name = "eta"
conditions = ["@DATA@/conditions/C22.toml"]
seeds = [4, 5]
duration = {duration}
simulate_args = ["--stability", "every=2,from={window_from}"]
[group.set]
"run.dt" = 0.05
""", name)

        def status(plan_file, out):
            p = run("campaign", plan_file, "--out", out, "--status", "--json")
            self.assertEqual(p.returncode, 0, p.stderr)
            return json.loads(p.stdout)["runs"]

        def rates(h5, window_from):
            with h5py.File(h5, "r") as f:
                t, wall, stab = (f["cycles"][k][:] for k in ("t", "wall_seconds", "stability_seconds"))
            analysed = np.array([i % 2 == 0 and t[i] >= window_from for i in range(len(t))])
            def robust_mean(v):  # the mean without values beyond 20 times the median (pauses)
                med = np.sort(v)[len(v) // 2]
                return float(np.mean(v[v <= 20 * med]))
            cycle = robust_mean(wall - np.where(analysed, stab, 0.0))
            analysis = robust_mean(stab[analysed]) if analysed.any() else None
            return cycle, analysis

        # Analysed cycles c: even, ending at (c + 1) dt >= from.
        def analyses(first, last, window_from):
            return sum(1 for c in range(first, last) if c % 2 == 0 and (c + 1) * 0.05 >= window_from)

        for window_from in (0.5, 1.5):
            with self.subTest(window_from=window_from):
                out = os.path.join(self.d, f"eta{window_from}")
                short, long = plan(1.0, window_from, "eta_short.toml"), plan(2.0, window_from, "eta_long.toml")
                p = run("campaign", short, "--out", out, "--only", "0")
                self.assertEqual(p.returncode, 0, p.stderr)
                r, pending = status(short, out)
                self.assertEqual(r["state"], "finished")
                self.assertIsNone(r["eta_s"])
                self.assertEqual((pending["state"], pending["eta_basis"]), ("pending", "model"))
                self.assertAlmostEqual(pending["eta_s"], 20 * 0.025 + analyses(0, 20, window_from) * 1.2, places=9)
                # The same run, longer: 20 cycles left, of which analyses(20, 40) analysed.
                r = status(long, out)[0]
                self.assertNotEqual(r["state"], "finished")
                cycle, analysis = rates(os.path.join(out, "runs", "eta-C22-s4.h5"), window_from)
                left = analyses(20, 40, window_from)
                if analysis is None:
                    self.assertEqual(r["eta_basis"], "measured+model")
                    self.assertAlmostEqual(r["eta_s"], 20 * cycle + left * 1.2, places=9)
                else:
                    self.assertEqual(r["eta_basis"], "measured")
                    self.assertAlmostEqual(r["eta_s"], 20 * cycle + left * analysis, places=9)
                    # Twice the analyses of the first half are left: more than the extrapolation
                    # of the simulated time's rate (wall x left / done = wall) would say.
                    self.assertGreater(r["eta_s"], r["wall_s"])
                text = run("campaign", long, "--out", out, "--status").stdout
                self.assertIn("of one core's time left", text)
                (line,) = [x for x in text.splitlines() if "eta-C22-s4" in x]
                self.assertEqual(line.rstrip().endswith("*"), analysis is None, line)
                (line,) = [x for x in text.splitlines() if "eta-C22-s5" in x]
                self.assertTrue(line.rstrip().endswith("*"), line)
                self.assertIn("in part from the cost model", text)

    def test_status_rates_leave_out_a_pause(self):
        """A run stopped for a while (SIGSTOP) books the pause in the wall time of one cycle;
        the ETA's rate leaves that cycle out (values beyond 20 times the median)."""
        def plan(duration, name):
            return write_plan(self.d, f"""
[[group]]
name = "pause"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [6]
duration = {duration}
""", name)

        out = os.path.join(self.d, "pause")
        short, long = plan(20.0, "pause_short.toml"), plan(22.0, "pause_long.toml")
        run_file = os.path.join(out, "runs", "pause-C33-s6.h5")
        proc = subprocess.Popen([BIN, "campaign", short, "--out", out, "-j", "1"], env=ENV,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        child, deadline = None, time.time() + 60
        while child is None and time.time() < deadline:
            for pid in os.listdir("/proc"):
                if not pid.isdigit():
                    continue
                try:
                    with open(f"/proc/{pid}/cmdline", "rb") as fh:
                        cmd = fh.read().split(b"\0")
                except OSError:
                    continue
                if b"simulate" in cmd and run_file.encode() in cmd:
                    child = int(pid)
            time.sleep(0.05)
        self.assertIsNotNone(child, "the campaign's simulate process")
        time.sleep(1.0)  # into its cycles (a 20 s C33 run takes a few seconds)
        os.kill(child, signal.SIGSTOP)
        time.sleep(3.0)
        os.kill(child, signal.SIGCONT)
        self.assertEqual(proc.wait(timeout=300), 0)
        with h5py.File(run_file, "r") as f:
            wall = f["cycles/wall_seconds"][:]
        self.assertGreater(wall.max(), 2.5)  # the pause, in one cycle
        p = run("campaign", long, "--out", out, "--status", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        (r,) = json.loads(p.stdout)["runs"]
        med = np.sort(wall)[len(wall) // 2]
        kept = wall[wall <= 20 * med]
        self.assertEqual(len(kept), len(wall) - 1)
        self.assertEqual(r["eta_basis"], "measured")
        self.assertAlmostEqual(r["eta_s"], 40 * float(np.mean(kept)), places=9)
        self.assertLess(r["eta_s"], 0.5 * 40 * float(np.mean(wall)))

    def test_bad_plans(self):
        good = """
[[group]]
name = "g"
conditions = ["@DATA@/conditions/C33.toml"]
seeds = [1]
duration = 1.0
"""
        cases = [
            (good.replace('name = "g"', 'name = "g/x"'), "name: 'g/x' must be letters, digits and '-'"),
            (good + "colour = 1\n", "group 'g': unknown key 'colour'"),
            (good.replace("seeds = [1]", "seeds = []"), "group 'g': seeds: required"),
            (good.replace("seeds = [1]", "seeds = [1, 1]"), "group 'g': seeds: 1 twice"),
            (good.replace("duration = 1.0", "duration = -1.0"), "group 'g': duration: must be > 0"),
            (good.replace("C33.toml", "C99*.toml"), "group 'g': conditions: '@DATA@/conditions/C99*.toml' matches no file"),
            (good.replace("C33.toml", "C99.toml"), "group 'g': conditions: '@DATA@/conditions/C99.toml' is not a file"),
            (good + 'simulate_args = ["--seed", "3"]\n', "group 'g': simulate_args: --seed is set by the campaign"),
            (good + '[group.set]\n"run.nope" = 1\n', "group 'g': --set run.nope=1: run.nope: unknown key"),
            (good + '[group.set]\n"run.dt" = -1.0\n', "run.dt = -1 is outside its valid range"),
            (good + 'sweep = { "run.dt" = [0.05] }\n[group.set]\n"run.dt" = 0.05\n', "sweep: run.dt is also in [group.set]"),
            (good + good, "group 'g': name: another group has the same name"),
            (good.replace('name = "g"', 'name = "a"') + good.replace('name = "g"', 'name = "a-C33"').replace(
                "seeds = [1]", "seeds = [2]"), None),
            ("[[group]]\n", "group 1: name: required"),
            ("title = 1\n", "unknown key 'title'"),
            ("", "no [[group]]"),
        ]
        for text, fragment in cases:
            with self.subTest(fragment=fragment):
                plan = write_plan(self.d, text, "bad.toml")
                p = run("campaign", plan, "--out", os.path.join(self.d, "bad"), "--dry-run")
                if fragment is None:
                    self.assertEqual(p.returncode, 0, p.stderr)
                    continue
                self.assertEqual(p.returncode, 1, p.stderr)
                self.assertIn(fragment.replace("@DATA@", DATA), p.stderr)
                self.assertIn("bad.toml", p.stderr)
        p = run("campaign", SMOKE, "--out", os.path.join(self.d, "bad"), "--only", "4")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("the plan has runs 0 to 3", p.stderr)
        p = run("campaign", SMOKE, "--out", os.path.join(self.d, "never"), "--status")
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("not a campaign folder", p.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
