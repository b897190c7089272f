#!/usr/bin/env python3
"""The reference study's campaign panels, drawn from `cytoquake stats --campaign DIR --out REPORT.h5`.

  scripts/campaign_figures.py REPORT.h5 --out DIR [--pdf]

A campaign report holds a record per analysed run and, in its provenance, the campaign's
settings (the runs that differ only in seed) with the parameters that tell them apart
(docs/campaigns.md, "Aggregates"). Every point is the mean over a setting's runs with their
sample sd as the error bar; curves pool a setting's runs. Which panels are drawn follows from
the parameters that vary: the concentration grid ([alpha-actinin] and [NMIIA]), the system
sizes (the box edge), the controls (F_T, dt); the script says which panels it leaves out and
why. Python 3 with numpy, h5py and matplotlib (Debian packages).

Panels (DIR/<name>.png, and .pdf with --pdf):
  grid_eta               eta of releases and gains against [NMIIA], one line per [alpha-actinin]
  grid_maps              <r_k> and geometric mean of the stable modes (last 500 s), mean node
                         connectivity and unstable fraction over the grid
  grid_trajectories      <r_k> and geometric mean over time at the middle [NMIIA]
  volume_ccdf            CCDFs of |dU-| / V per box volume
  volume_tails           eta and Weibull k of both tails against V
  volume_weibull         the Weibull plots Q(u) per V with their fitted lines
  volume_eta_filament    eta_f of single filaments per V against the global eta
  control_ccdf_ft        CCDFs of |dU-| per F_T
  control_ft             eta of both tails and the unstable fraction against F_T
  control_ccdf_dt        CCDFs of |dU| / dt per dt (a report of single increments)
  control_ccdf_dt_coarse the same for a report made with --coarse-seconds (its summed windows)
"""
import argparse
import json
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figures import plt, save  # noqa: E402  (the single-run panels' backend and file naming)
import campaign_tables  # noqa: E402  (the control series, as the tables take them)

LINKER, MOTOR = "chemistry.linker_concentration", "chemistry.motor_concentration"
BOX, FT, DT = "run.box_size", "minimizer.force_tolerance", "run.dt"


class Report:
    def __init__(self, path):
        self.f = h5py.File(path, "r")
        if "runs" not in self.f or "provenance" not in self.f.attrs:
            sys.exit(f"campaign_figures.py: {path}: not a stats report")
        self.prov = json.loads(self.f.attrs["provenance"])
        if "settings" not in self.prov:
            sys.exit(f"campaign_figures.py: {path}: not a campaign report (cytoquake stats --campaign DIR --out ...)")
        if int(self.f.attrs["report_version"]) < 3:
            sys.exit(f"campaign_figures.py: {path}: report version {int(self.f.attrs['report_version'])}; "
                     "redo it with this version's `cytoquake stats --campaign`")
        record_of_input = {int(v): i for i, v in enumerate(self.f["runs/input"][:])}
        self.settings = []
        for s in self.prov["settings"]:
            records = [record_of_input[k] for k in s["inputs"] if k in record_of_input]
            if records:
                self.settings.append({"name": s["setting"], "parameters": s["parameters"], "records": records,
                                      "coarse": s.get("coarse", 1)})

    def varying(self, key):
        values = {s["parameters"].get(key) for s in self.settings}
        return len(values - {None}) > 1

    def scalars(self, setting, name):
        v = self.f["runs/" + name][:][setting["records"]]
        return v[np.isfinite(v)]

    def mean_sd(self, setting, name):
        v = self.scalars(setting, name)
        return (float(np.mean(v)) if len(v) else math.nan, float(np.std(v, ddof=1)) if len(v) > 1 else 0.0)

    def array(self, record, name):
        s, n = int(self.f[f"runs/{name}_start"][record]), int(self.f[f"runs/{name}_count"][record])
        return self.f["runs/" + name][s:s + n]

    def pooled(self, setting, name):
        return np.sort(np.concatenate([self.array(r, name) for r in setting["records"]]))


def by(report, key):
    return sorted([s for s in report.settings if s["parameters"].get(key) is not None],
                  key=lambda s: s["parameters"][key])


def ccdf_axes(ax, x, label):
    x = np.sort(x[x > 0])
    if len(x) == 0:
        return False
    ax.loglog(x, (len(x) - np.arange(len(x))) / len(x), drawstyle="steps-post", label=label)
    return True


def grid(report, out, pdf):
    if not (report.varying(LINKER) and report.varying(MOTOR)):
        return "the grid panels need settings that differ in both [alpha-actinin] and [NMIIA]"
    linkers = sorted({s["parameters"][LINKER] for s in report.settings})
    motors = sorted({s["parameters"][MOTOR] for s in report.settings})
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, label in ((axes[0], "eta_neg", "η of releases"), (axes[1], "eta_pos", "η of gains")):
        for a in linkers:
            pts = [(s["parameters"][MOTOR],) + report.mean_sd(s, key) for s in by(report, MOTOR)
                   if s["parameters"][LINKER] == a]
            if pts:
                x, m, e = zip(*pts)
                ax.errorbar(x, m, yerr=e, marker="o", capsize=2, label=f"[α] = {a:g} µM")
        ax.set_xlabel("[NMIIA] (µM)")
        ax.set_ylabel(label)
        ax.set_yscale("log")  # η spans two decades between the phases
        ax.legend(fontsize=7)
    save(fig, out, "grid_eta", pdf)

    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for ax, key, label in ((axes[0][0], "mean_ipr_stable_late", "<r_k> of stable modes (last 500 s)"),
                           (axes[0][1], "geometric_mean_stable_late", "geometric mean (pN/nm, last 500 s)"),
                           (axes[1][0], "mean_node_connectivity_mean", "mean node connectivity"),
                           (axes[1][1], "unstable_fraction_late", "unstable fraction (last 500 s)")):
        grid_values = np.full((len(linkers), len(motors)), np.nan)
        for s in report.settings:
            grid_values[linkers.index(s["parameters"][LINKER]), motors.index(s["parameters"][MOTOR])] = \
                report.mean_sd(s, key)[0]
        im = ax.imshow(grid_values, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(motors)), [f"{m:g}" for m in motors], fontsize=7)
        ax.set_yticks(range(len(linkers)), [f"{a:g}" for a in linkers], fontsize=7)
        ax.set_xlabel("[NMIIA] (µM)")
        ax.set_ylabel("[α-actinin] (µM)")
        ax.set_title(label, fontsize=9)
        fig.colorbar(im, ax=ax)
    save(fig, out, "grid_maps", pdf)

    middle = motors[len(motors) // 2]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    drawn = False
    for s in by(report, LINKER):
        if s["parameters"][MOTOR] != middle:
            continue
        series = {}
        for r in s["records"]:
            for t, ipr, gm in zip(report.array(r, "stab_t"), report.array(r, "stab_mean_ipr"),
                                  report.array(r, "stab_geometric_mean")):
                series.setdefault(float(t), []).append((ipr, gm))
        if not series:
            continue
        t = sorted(series)
        axes[0].plot(t, [np.mean([v[0] for v in series[x]]) for x in t], label=f"[α] = {s['parameters'][LINKER]:g} µM")
        axes[1].plot(t, [np.mean([v[1] for v in series[x]]) for x in t])
        drawn = True
    if not drawn:
        plt.close(fig)
        return "no /stability records at the middle [NMIIA] for the trajectories"
    axes[0].set_ylabel("<r_k> of stable modes")
    axes[1].set_ylabel("geometric mean (pN/nm)")
    for ax in axes:
        ax.set_xlabel("t (s)")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"[NMIIA] = {middle:g} µM, mean over seeds")
    save(fig, out, "grid_trajectories", pdf)


def volumes(report, out, pdf):
    if not report.varying(BOX):
        return "the volume panels need settings that differ in the box edge (run.box_size)"
    sizes = by(report, BOX)
    volume = {s["name"]: (s["parameters"][BOX] / 1000.0) ** 3 for s in sizes}  # um^3
    fig, ax = plt.subplots(figsize=(5, 4))
    for s in sizes:
        ccdf_axes(ax, report.pooled(s, "ccdf_neg_x") / volume[s["name"]], f"V = {volume[s['name']]:.3g} µm³")
    ax.set_xlabel("|ΔU-| / V (k_BT / µm³)")
    ax.set_ylabel("P(X ≥ x)")
    ax.legend(fontsize=7)
    save(fig, out, "volume_ccdf", pdf)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    v = [volume[s["name"]] for s in sizes]
    for ax, keys, label in ((axes[0], ("eta_neg", "eta_pos"), "η"), (axes[1], ("k_neg", "k_pos"), "Weibull k")):
        for key, tail in zip(keys, ("releases", "gains")):
            m, e = zip(*[report.mean_sd(s, key) for s in sizes])
            ax.errorbar(v, m, yerr=e, marker="o", capsize=2, label=tail)
        ax.set_xscale("log")
        ax.set_xlabel("V (µm³)")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    save(fig, out, "volume_tails", pdf)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, sign, label in ((axes[0], "neg", "releases"), (axes[1], "pos", "gains")):
        for s in sizes:
            lnu = np.concatenate([report.array(r, f"weibull_{sign}_ln_u") for r in s["records"]])
            q = np.concatenate([report.array(r, f"weibull_{sign}_q") for r in s["records"]])
            line = ax.plot(lnu, q, ".", ms=2, label=f"V = {volume[s['name']]:.3g} µm³")[0]
            k, lam = report.mean_sd(s, f"k_{sign}")[0], report.mean_sd(s, f"lambda_{sign}_kT")[0]
            if len(lnu) and math.isfinite(k) and math.isfinite(lam):
                x = np.linspace(lnu.min(), lnu.max(), 20)
                ax.plot(x, k * (x - math.log(lam)), color=line.get_color(), lw=0.8)
        ax.set_xlabel("ln u")
        ax.set_ylabel("Q(u) = ln(-ln P(X ≥ u))")
        ax.set_title(label)
        ax.legend(fontsize=7)
    save(fig, out, "volume_weibull", pdf)

    fig, ax = plt.subplots(figsize=(6, 4))
    for i, s in enumerate(sizes):
        eta_f = np.concatenate([report.array(r, "eta_filament") for r in s["records"]])
        eta_f = eta_f[np.isfinite(eta_f)]
        if len(eta_f):
            ax.violinplot([eta_f], positions=[i], showmedians=True)
        ax.plot(i, report.mean_sd(s, "eta_displacement")[0], "r*", ms=10)
    ax.set_xticks(range(len(sizes)), [f"{volume[s['name']]:.3g}" for s in sizes])
    ax.set_xlabel("V (µm³)")
    ax.set_ylabel("η_f of single filaments (★: global η)")
    save(fig, out, "volume_eta_filament", pdf)


def controls(report, out, pdf):
    notes = []
    window = report.prov.get("coarse_seconds")
    # The F_T series at one dt (the bundled plan's F_T group, not the dt group's runs at 1 pN).
    fts = campaign_tables.series(report.settings, FT, DT)
    if window:
        # Summed windows are the dt panel's collapse test; the F_T panels are the plain report's
        # and keep their names.
        notes.append("the F_T panels are drawn from a report of single increments (no --coarse-seconds)")
    elif fts:
        fig, ax = plt.subplots(figsize=(5, 4))
        for s in fts:
            ccdf_axes(ax, report.pooled(s, "ccdf_neg_x"), f"F_T = {s['parameters'][FT]:g} pN")
        ax.set_xlabel("|ΔU-| (k_BT)")
        ax.set_ylabel("P(X ≥ x)")
        ax.legend(fontsize=7)
        save(fig, out, "control_ccdf_ft", pdf)
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        x = [s["parameters"][FT] for s in fts]
        for key, label in (("eta_neg", "releases"), ("eta_pos", "gains")):
            m, e = zip(*[report.mean_sd(s, key) for s in fts])
            axes[0].errorbar(x, m, yerr=e, marker="o", capsize=2, label=label)
        axes[0].set_ylabel("η")
        axes[0].legend(fontsize=7)
        m, e = zip(*[report.mean_sd(s, "unstable_fraction") for s in fts])
        axes[1].errorbar(x, m, yerr=e, marker="o", capsize=2)
        axes[1].set_ylabel("fraction of negative eigenvalues")
        for ax in axes:
            ax.set_xscale("log")
            ax.set_xlabel("F_T (pN)")
        save(fig, out, "control_ft", pdf)
    else:
        notes.append("the F_T panels need settings that differ in minimizer.force_tolerance at one run.dt")
    if report.varying(DT):
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        # In a campaign that varies F_T too: the dt series at one F_T, not every F_T at 0.05 s.
        for s in campaign_tables.series(report.settings, DT, FT):
            dt = s["parameters"][DT] * s["coarse"]
            for ax, sign in ((axes[0], "neg"), (axes[1], "pos")):
                ccdf_axes(ax, report.pooled(s, f"ccdf_{sign}_x") / dt, f"dt = {s['parameters'][DT]:g} s")
        for ax, label in ((axes[0], "|ΔU-|"), (axes[1], "ΔU+")):
            ax.set_xlabel(f"{label} / Δt (k_BT/s)" + (f", increments summed over {window:g} s" if window else ""))
            ax.set_ylabel("P(X ≥ x)")
            ax.legend(fontsize=7)
        # The coarse report's panel is the study's Figure S6 C, beside the plain report's B.
        save(fig, out, "control_ccdf_dt_coarse" if window else "control_ccdf_dt", pdf)
    else:
        notes.append("the dt panel needs settings that differ in run.dt")
    return "; ".join(notes) or None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("report", metavar="REPORT.h5")
    ap.add_argument("--out", required=True, help="directory for the panels (created)")
    ap.add_argument("--pdf", action="store_true", help="also write PDF")
    a = ap.parse_args()
    report = Report(a.report)
    if not report.settings:
        sys.exit(f"campaign_figures.py: {a.report}: no analysed run in any setting")
    os.makedirs(a.out, exist_ok=True)
    for name, panel in (("grid", grid), ("volumes", volumes), ("controls", controls)):
        why = panel(report, a.out, a.pdf)
        if why:
            print(f"not drawn ({name}): {why}")


if __name__ == "__main__":
    main()
