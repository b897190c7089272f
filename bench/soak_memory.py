#!/usr/bin/env python3
"""Soak benchmark: the resident memory of a long `cytoquake simulate` run, sampled along it.

    bench/soak_memory.py BUILD/apps/cytoquake [--condition data/conditions/C33.toml]
                         [--duration 2000] [--every 5] [--out soak.csv]

Samples VmRSS and VmHWM of the running process (/proc/PID/status) every `--every` wall
seconds together with the simulated time reached (the progress line), and prints the table
and a summary: RSS at each quarter of the run and its growth over the second half, the
figure docs/reliability.md ("Memory") quotes. Not part of `make test` (a 2000 s run takes
about 12 minutes of one core).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time


def status_kb(pid, key):
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except FileNotFoundError:
        return None
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cytoquake")
    ap.add_argument("--condition", default=os.path.join(os.path.dirname(__file__), "..", "data", "conditions", "C33.toml"))
    ap.add_argument("--duration", type=float, default=2000.0)
    ap.add_argument("--every", type=float, default=5.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out")
    a = ap.parse_args()
    d = tempfile.mkdtemp(prefix="cq_soak_")
    run = os.path.join(d, "soak.h5")
    p = subprocess.Popen([a.cytoquake, "simulate", a.condition, "--out", run, "--duration", str(a.duration),
                          "--seed", str(a.seed)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    sim_t = [0.0]

    def progress():
        for line in p.stderr:
            m = re.search(r"t = ([0-9.]+) /", line)
            if m:
                sim_t[0] = float(m.group(1))
    threading.Thread(target=progress, daemon=True).start()
    rows = []
    t0 = time.monotonic()
    while p.poll() is None:
        rss, hwm = status_kb(p.pid, "VmRSS"), status_kb(p.pid, "VmHWM")
        if rss is not None:
            rows.append((time.monotonic() - t0, sim_t[0], rss / 1024.0, hwm / 1024.0))
        time.sleep(a.every)
    if p.returncode != 0:
        sys.exit("soak: simulate exited %d" % p.returncode)
    lines = ["wall_s,sim_t_s,rss_MiB,peak_MiB"] + ["%.1f,%.2f,%.1f,%.1f" % r for r in rows]
    if a.out:
        with open(a.out, "w") as f:
            f.write("\n".join(lines) + "\n")
    def rss_at(frac):
        target = frac * a.duration
        return min(rows, key=lambda r: abs(r[1] - target))
    print("| simulated time (s) | wall (s) | RSS (MiB) |")
    print("| --- | --- | --- |")
    for frac in (0.05, 0.25, 0.5, 0.75, 1.0):
        r = rss_at(frac)
        print("| %.0f | %.0f | %.1f |" % (r[1], r[0], r[2]))
    half, end = rss_at(0.5)[2], rss_at(1.0)[2]
    print("RSS growth over the second half: %+.1f MiB (%+.1f%%); peak %.1f MiB; %d samples every %.0f s"
          % (end - half, 100.0 * (end - half) / half, max(r[3] for r in rows), len(rows), a.every))


if __name__ == "__main__":
    main()
