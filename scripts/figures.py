#!/usr/bin/env python3
"""The reference study's panels, drawn from `cytoquake stats --out REPORT.h5` files.

  scripts/figures.py REPORT.h5 [REPORT.h5 ...] --out DIR [--pdf] [--run K]

Every number comes from the reports (docs/statistics.md, "Report file"); nothing is
recomputed here but what a plot needs (the increments of U within the window, the fitted
curves from their parameters). The CCDFs and the Weibull plot pool every run of every report;
the other panels show one run (`--run K`, the K-th record over all reports, default 0).
A panel whose data the run lacks (no per-cycle observables, no /stability records) is not
drawn, and the script says which and why. Python 3 with numpy, h5py and matplotlib (Debian:
python3-numpy, python3-h5py, python3-matplotlib).

Panels (DIR/<name>.png, and .pdf with --pdf):
  energy_trajectory      U(t) over the window with the cycles beyond +-T marked
  ccdf                   CCDFs of |dU-| and dU+ with the half-normal and Weibull fits
  weibull_plot           Q(u) = ln(-ln P(X >= u)) against ln u with the fitted lines
  psd_semivariogram      Welch PSD and semivariogram of U with their fitted slopes
  categories             the four categories per observable, violins and boxes, with stars
  rank_size              rank-size curves of the filament displacements per category
  eta_filament           eta_f of single filaments against the global eta of the total
  hessian_trends         <r_k>, geometric mean, spacing ratio and components over time
  du_lambda_p_density    the joint density of (dU, log10 lambda_P)
  dos_ipr                density of states with the (|lambda_k|, r_k) scatter
  level_spacings         spacing histograms of the first and last record against Poisson and
                         Wigner-Dyson
"""
import argparse
import json
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CATEGORIES = ["release", "small_release", "small_gain", "gain"]
CATEGORY_LABELS = ["ΔU < -T", "-T ≤ ΔU < 0", "0 ≤ ΔU ≤ T", "ΔU > T"]
CATEGORY_COLOURS = ["#b2182b", "#ef8a62", "#67a9cf", "#2166ac"]
CORRELATES = [("displacement_nm", "total filament displacement (nm)"),
              ("n_motor_walking", "motor walking events"),
              ("n_linker_unbinding", "α-actinin unbinding events"),
              ("dH", "ΔH (nats)"),
              ("soft_stiff_ratio", "n_soft / n_stiff"),
              ("lambda_p", "λ_P (pN/nm)")]


class Run:
    """One record of a report's /runs table."""

    def __init__(self, f, i, path):
        self.f, self.i, self.path = f, i, path
        inputs = json.loads(f.attrs["provenance"])["inputs"]
        self.name = os.path.basename(inputs[int(f["runs/input"][i])])
        self.provenance = json.loads(f.attrs["provenance"])

    def scalar(self, name):
        return float(self.f["runs/" + name][self.i])

    def array(self, name):
        s, n = int(self.f[f"runs/{name}_start"][self.i]), int(self.f[f"runs/{name}_count"][self.i])
        return self.f["runs/" + name][s:s + n]


def stars(p):
    if p is None or not math.isfinite(p):
        return "n/a"
    return "***" if p < 0.001 else "**" if p < 0.01 else "*" if p < 0.05 else "-"


def save(fig, out, name, pdf):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"), dpi=130)
    if pdf:
        fig.savefig(os.path.join(out, name + ".pdf"))
    plt.close(fig)
    print(f"wrote {os.path.join(out, name)}.png")


def energy_trajectory(run, out, pdf, threshold):
    t, u = run.array("u_t"), run.array("u_kT")
    if len(t) < 2:
        return "no U(t) in the report"
    du = np.diff(u)
    fig, ax = plt.subplots(figsize=(9, 3.4))
    ax.plot(t, u, lw=0.5, color="0.3")
    rel, gain = np.nonzero(du < -threshold)[0] + 1, np.nonzero(du > threshold)[0] + 1
    ax.plot(t[rel], u[rel], "v", ms=3, color=CATEGORY_COLOURS[0], label=f"ΔU < -{threshold:g} k_BT ({len(rel)})")
    ax.plot(t[gain], u[gain], "^", ms=3, color=CATEGORY_COLOURS[3], label=f"ΔU > +{threshold:g} k_BT ({len(gain)})")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("U (k_BT)")
    ax.set_title(run.name)
    ax.legend(loc="best", fontsize=8)
    save(fig, out, "energy_trajectory", pdf)


def weibull_ccdf(x, k, lam):
    return np.exp(-(x / lam) ** k)


def ccdf(runs, out, pdf):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, sign, label in ((axes[0], "neg", "|ΔU-| (k_BT)"), (axes[1], "pos", "ΔU+ (k_BT)")):
        pooled = np.sort(np.concatenate([r.array(f"ccdf_{sign}_x") for r in runs]))
        n = len(pooled)
        if n == 0:
            continue
        p = (n - np.arange(n)) / n
        ax.loglog(pooled, p, ".", ms=2, color="0.2", label=f"observed ({len(runs)} run{'s' if len(runs) > 1 else ''})")
        x = np.logspace(math.log10(max(pooled[pooled > 0].min(), 1e-3)), math.log10(pooled.max()), 200)
        # Parameters of the first run drawn as curves; the pooled fits are the runs' means.
        sigma = np.mean([r.scalar(f"sigma_{sign}_kT") for r in runs])
        k = np.nanmean([r.scalar(f"k_{sign}") for r in runs])
        lam = np.nanmean([r.scalar(f"lambda_{sign}_kT") for r in runs])
        km = np.nanmean([r.scalar(f"k_{sign}_mle") for r in runs])
        lm = np.nanmean([r.scalar(f"lambda_{sign}_mle_kT") for r in runs])
        from math import erfc
        ax.loglog(x, [erfc(v / (math.sqrt(2) * sigma)) for v in x], "--", color="0.5", label=f"half-normal σ = {sigma:.1f}")
        ax.loglog(x, weibull_ccdf(x, k, lam), "-", color=CATEGORY_COLOURS[0 if sign == "neg" else 3],
                  label=f"Weibull LSQ k = {k:.2f}, λ = {lam:.1f}")
        ax.loglog(x, weibull_ccdf(x, km, lm), ":", color="k", label=f"Weibull MLE k = {km:.2f}")
        ax.set_ylim(0.5 / n, 1.5)
        ax.set_xlabel(label)
        ax.set_ylabel("P(X ≥ x)")
        ax.legend(fontsize=7, loc="lower left")
    save(fig, out, "ccdf", pdf)


def weibull_plot(runs, out, pdf):
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for sign, colour, label in (("neg", CATEGORY_COLOURS[0], "|ΔU-|"), ("pos", CATEGORY_COLOURS[3], "ΔU+")):
        for j, r in enumerate(runs):
            lu, q = r.array(f"weibull_{sign}_ln_u"), r.array(f"weibull_{sign}_q")
            if len(lu) == 0:
                continue
            ax.plot(lu, q, ".", ms=1.5, color=colour, alpha=0.5, label=label if j == 0 else None)
        k = np.nanmean([r.scalar(f"weibull_plot_slope_{sign}") for r in runs])
        ax.plot([], [], " ", label=f"{label}: slope k = {k:.2f}")
    ax.set_xlabel("ln u")
    ax.set_ylabel("Q(u) = ln(-ln P(X ≥ u))")
    ax.legend(fontsize=8)
    save(fig, out, "weibull_plot", pdf)


def slope_line(x, y, slope, lo, hi):
    sel = (x > lo * (1 - 1e-9)) & (x <= hi * (1 + 1e-9)) & (y > 0)
    if not sel.any():
        return None, None
    lx, ly = np.log(x[sel]), np.log(y[sel])
    b = np.mean(ly - slope * lx)
    xs = np.exp(np.array([lx.min(), lx.max()]))
    return xs, np.exp(b + slope * np.log(xs))


def psd_semivariogram(run, out, pdf):
    f, s = run.array("psd_frequency"), run.array("psd_density")
    lag, g = run.array("semivariogram_lag").astype(float), run.array("semivariogram_gamma")
    if len(f) == 0 or len(lag) == 0:
        return "no PSD or semivariogram in the report"
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    beta, ha = run.scalar("beta"), run.scalar("H_a")
    dt = 1.0 / (2.0 * f.max()) if f.max() > 0 else 0.05
    ax = axes[0]
    ax.loglog(f[f > 0], s[f > 0], lw=0.8, color="0.3")
    xs, ys = slope_line(f, s, -beta, 0.0, 1.0 / (4.0 * dt))
    if xs is not None:
        ax.loglog(xs, ys, "--", color=CATEGORY_COLOURS[0], label=f"β = {beta:.2f}")
    ax.set_xlabel("f (Hz)")
    ax.set_ylabel("PSD of U (k_BT²/Hz)")
    ax.legend()
    ax = axes[1]
    ax.loglog(lag, g, "o", ms=3, color="0.3")
    xs, ys = slope_line(lag, g, 2.0 * ha, lag.min(), lag.max())
    if xs is not None:
        ax.loglog(xs, ys, "--", color=CATEGORY_COLOURS[3], label=f"H_a = {ha:.2f} (2 H_a + 1 = {2 * ha + 1:.2f})")
    ax.set_xlabel("lag τ (cycles)")
    ax.set_ylabel("γ(τ) (k_BT²)")
    ax.legend()
    save(fig, out, "psd_semivariogram", pdf)


def categories(run, out, pdf):
    present = [(c, label) for c, label in CORRELATES
               if sum(len(run.array(f"corr_{c}_{k}")) for k in CATEGORIES) > 0]
    if not present:
        return "no correlates in the report"
    cols = min(3, len(present))
    rows = math.ceil(len(present) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    for ax, (c, label) in zip(axes.flat, present):
        data = [run.array(f"corr_{c}_{k}") for k in CATEGORIES]
        p = run.array(f"corr_{c}_p").reshape(4, 4) if len(run.array(f"corr_{c}_p")) == 16 else np.full((4, 4), np.nan)
        pos = [i for i, d in enumerate(data) if len(d) > 1]
        if pos:
            parts = ax.violinplot([data[i] for i in pos], positions=pos, showextrema=False)
            for body, i in zip(parts["bodies"], pos):
                body.set_facecolor(CATEGORY_COLOURS[i])
                body.set_alpha(0.35)
        ax.boxplot([d if len(d) else [np.nan] for d in data], positions=range(4), widths=0.25, notch=True,
                   showfliers=False, medianprops={"color": "r"})
        for i, d in enumerate(data):
            if len(d):
                ax.plot(i, np.mean(d), "o", color="r", ms=4)
        ax.set_xticks(range(4))
        ax.set_xticklabels([f"{l}\nn={len(d)}" for l, d in zip(CATEGORY_LABELS, data)], fontsize=7)
        ax.set_ylabel(label, fontsize=8)
        # Stars of the pairs next to each other and of the extremes, above the data.
        finite = np.concatenate([d for d in data if len(d)]) if any(len(d) for d in data) else np.array([0.0])
        top, span = np.nanmax(finite), np.nanmax(finite) - np.nanmin(finite) + 1e-12
        for j, (a, b) in enumerate(((0, 1), (1, 2), (2, 3), (0, 3))):
            y = top + span * (0.06 + 0.08 * j)
            ax.plot([a, b], [y, y], lw=0.6, color="k")
            ax.text(0.5 * (a + b), y, stars(p[a][b]), ha="center", va="bottom", fontsize=7)
        ax.set_ylim(top=top + span * 0.45)
    for ax in list(axes.flat)[len(present):]:
        ax.axis("off")
    save(fig, out, "categories", pdf)


def rank_size(run, out, pdf):
    fig, ax = plt.subplots(figsize=(5.5, 4))
    drawn = False
    for k, label, colour in zip(CATEGORIES, CATEGORY_LABELS, CATEGORY_COLOURS):
        m, s = run.array(f"rank_size_{k}_mean"), run.array(f"rank_size_{k}_sd")
        if len(m) == 0:
            continue
        r = np.arange(1, len(m) + 1)
        ax.plot(r, m, "-", color=colour, label=label)
        ax.fill_between(r, m - np.nan_to_num(s), m + np.nan_to_num(s), color=colour, alpha=0.15)
        drawn = True
    if not drawn:
        plt.close(fig)
        return "no per-filament displacements (run format < 8)"
    ax.set_yscale("log")
    ax.set_xlabel("rank of the filament")
    ax.set_ylabel("filament displacement (nm)")
    ax.legend(fontsize=8)
    save(fig, out, "rank_size", pdf)


def eta_filament(runs, out, pdf):
    data = [(r.name, r.array("eta_filament"), r.scalar("eta_displacement")) for r in runs]
    data = [(n, e[np.isfinite(e)], g) for n, e, g in data if len(e)]
    if not data:
        return "no per-filament displacements (run format < 8)"
    fig, ax = plt.subplots(figsize=(max(4, 1.2 * len(data) + 2), 4))
    ax.boxplot([e for _, e, _ in data], positions=range(len(data)), widths=0.5)
    for i, (_, _, g) in enumerate(data):
        ax.plot(i, g, "D", color=CATEGORY_COLOURS[0], label="η of the total displacement" if i == 0 else None)
    ax.set_xticks(range(len(data)))
    ax.set_xticklabels([n for n, _, _ in data], fontsize=7, rotation=20)
    ax.set_ylabel("η_f of single filaments' displacements")
    ax.set_yscale("symlog")
    ax.legend(fontsize=8)
    save(fig, out, "eta_filament", pdf)


def hessian_trends(run, out, pdf):
    t = run.array("stab_t")
    if len(t) < 2:
        return "fewer than 2 /stability records in the window (simulate --stability)"
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.4))
    for ax, name, label in ((axes[0], "stab_mean_ipr", "<r_k> of the stable modes"),
                            (axes[1], "stab_geometric_mean", "geometric mean of λ (pN/nm)"),
                            (axes[2], "stab_spacing_ratio", "mean level-spacing ratio")):
        ax.plot(t, run.array(name), ".-", ms=2, lw=0.5, color="0.3")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(label)
    axes[3].plot(t, run.array("stab_components"), ".-", ms=2, lw=0.5, label="Hessian components")
    axes[3].plot(t, run.array("stab_graph_components"), ".-", ms=2, lw=0.5, label="filament-graph components")
    axes[3].set_xlabel("t (s)")
    axes[3].set_ylabel("components")
    axes[3].legend(fontsize=7)
    save(fig, out, "hessian_trends", pdf)


def du_lambda_p_density(run, out, pdf):
    x, y, d = run.array("kde_du_kT"), run.array("kde_log10_lambda_p"), run.array("kde_density")
    if len(d) == 0:
        return "no (dU, lambda_P) pairs for a density (needs /stability records with projections)"
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    cs = ax.contourf(x, y, d.reshape(len(y), len(x)), levels=14, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="density")
    ax.set_xlabel("ΔU (k_BT)")
    ax.set_ylabel("log10 λ_P (pN/nm)")
    save(fig, out, "du_lambda_p_density", pdf)


def dos_ipr(run, out, pdf):
    ev, ipr = run.array("qss_eigenvalues"), run.array("qss_ipr")
    if len(ev) == 0:
        return "no spectrum in the window (needs /stability records)"
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    a = np.abs(ev[np.abs(ev) > 0])
    axes[0].hist(np.log10(a), bins=60, color="0.4")
    axes[0].set_xlabel("log10 |λ_k| (pN/nm)")
    axes[0].set_ylabel("modes")
    axes[0].set_title("density of states")
    neg = ev < 0
    axes[1].loglog(np.abs(ev[~neg]), ipr[~neg], ".", ms=2, color=CATEGORY_COLOURS[3], label="λ ≥ 0")
    if neg.any():
        axes[1].loglog(np.abs(ev[neg]), ipr[neg], "x", ms=3, color=CATEGORY_COLOURS[0], label="λ < 0")
    axes[1].set_xlabel("|λ_k| (pN/nm)")
    axes[1].set_ylabel("r_k")
    axes[1].legend(fontsize=8)
    save(fig, out, "dos_ipr", pdf)


def level_spacings(run, out, pdf):
    early, late = run.array("spacing_histogram_early"), run.array("spacing_histogram_late")
    smax = run.scalar("spacing_histogram_max")
    if len(early) == 0 or not math.isfinite(smax):
        return "no spacing histograms (needs /stability records)"
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for h, label, colour in ((early, "first record", CATEGORY_COLOURS[1]), (late, "last record", CATEGORY_COLOURS[3])):
        edges = np.linspace(0, smax, len(h) + 1)
        ax.stairs(h, edges, color=colour, label=label)
    s = np.linspace(0, smax, 200)
    ax.plot(s, np.exp(-s), "--", color="0.4", label="Poisson")
    ax.plot(s, 0.5 * np.pi * s * np.exp(-0.25 * np.pi * s * s), ":", color="k", label="Wigner-Dyson")
    ax.set_xlabel("unfolded spacing s")
    ax.set_ylabel("P(s)")
    ax.legend(fontsize=8)
    save(fig, out, "level_spacings", pdf)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("reports", nargs="+", metavar="REPORT.h5")
    ap.add_argument("--out", required=True, help="directory for the panels (created)")
    ap.add_argument("--pdf", action="store_true", help="also write PDF")
    ap.add_argument("--run", type=int, default=0, help="the record the single-run panels show (default 0)")
    a = ap.parse_args()
    files = []
    runs = []
    for path in a.reports:
        try:
            f = h5py.File(path, "r")
        except OSError as e:
            sys.exit(f"figures.py: {path}: cannot open ({e})")
        if "runs" not in f or "report_version" not in f.attrs:
            sys.exit(f"figures.py: {path}: not a cytoquake stats report (cytoquake stats --out)")
        if int(f.attrs["report_version"]) < 2:
            sys.exit(f"figures.py: {path}: report version {int(f.attrs['report_version'])}; redo it with this "
                     "cytoquake's stats --out (version 2 has the curves the panels need)")
        files.append(f)
        runs.extend(Run(f, i, path) for i in range(len(f["runs/input"])))
    if not runs:
        sys.exit("figures.py: the reports hold no analysed run")
    if not 0 <= a.run < len(runs):
        sys.exit(f"figures.py: --run {a.run} is out of range [0, {len(runs)})")
    os.makedirs(a.out, exist_ok=True)
    one = runs[a.run]
    threshold = float(one.provenance.get("threshold_kT", 100.0))
    skipped = {}
    for name, draw in (("energy_trajectory", lambda: energy_trajectory(one, a.out, a.pdf, threshold)),
                       ("ccdf", lambda: ccdf(runs, a.out, a.pdf)),
                       ("weibull_plot", lambda: weibull_plot(runs, a.out, a.pdf)),
                       ("psd_semivariogram", lambda: psd_semivariogram(one, a.out, a.pdf)),
                       ("categories", lambda: categories(one, a.out, a.pdf)),
                       ("rank_size", lambda: rank_size(one, a.out, a.pdf)),
                       ("eta_filament", lambda: eta_filament(runs, a.out, a.pdf)),
                       ("hessian_trends", lambda: hessian_trends(one, a.out, a.pdf)),
                       ("du_lambda_p_density", lambda: du_lambda_p_density(one, a.out, a.pdf)),
                       ("dos_ipr", lambda: dos_ipr(one, a.out, a.pdf)),
                       ("level_spacings", lambda: level_spacings(one, a.out, a.pdf))):
        why = draw()
        if why:
            skipped[name] = why
            print(f"not drawn: {name}: {why}")
    for f in files:
        f.close()


if __name__ == "__main__":
    main()
