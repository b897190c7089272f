#!/usr/bin/env python3
"""The figures the docs quote from commands, regenerated from the programs.

A doc marks each such figure as a block:

    <!-- figure NAME: scripts/doc_figures.py regenerates this block; change its generator, not the text -->
    ...
    <!-- end figure -->

and FIGURES below says which command produces NAME. `--check` (the ctest `doc_figures`) reruns
every generator and fails, naming the doc and the figure, when a block differs from what the
programs print now, so that a doc cannot go stale; `--update` (make doc-figures) rewrites the
blocks. Measured timings and long runs are not figures of this kind: those pages give the
command, the machine and the date instead.

    doc_figures.py BUILD_DIR [--check | --update] [--only NAME ...]
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DOCS = os.path.join(ROOT, "docs")
DATA = os.path.join(ROOT, "data")
BLOCK = re.compile(r"(<!-- figure (?P<name>[a-z0-9-]+):[^\n]*-->\n)(?P<body>.*?)(<!-- end figure -->)", re.S)


def environment():
    env = dict(os.environ)
    # One BLAS thread: the same numbers on every run (LAPACK reductions split by thread).
    env["OPENBLAS_NUM_THREADS"] = "1"
    env["OMP_NUM_THREADS"] = "1"
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def run(*cmd):
    p = subprocess.run(list(cmd), capture_output=True, text=True, env=environment())
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stderr))
    return p.stdout


def fig_params(build):
    return "```toml\n" + run(os.path.join(build, "apps", "cytoquake"), "params") + "```\n"


def fig_param_bounds(build):
    return run(os.path.join(build, "apps", "cytoquake"), "params", "--bounds")


def fig_bundled_networks(build):
    rows = ["| file | filaments | beads | linkers | motors | U (pN nm) | largest bead force (pN) |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for name in ("single_filament", "two_filaments_linker", "network50"):
        path = os.path.join(DATA, "networks", name + ".json")
        with open(path) as f:
            net = json.load(f)
        e = json.loads(run(os.path.join(build, "apps", "cytoquake"), "energy", path, "--json"))
        beads = sum(len(fl["beads_nm"]) for fl in net["filaments"])
        rows.append("| `%s.json` | %d | %d | %d | %d | %s | %s |" % (
            name, len(net["filaments"]), beads, len(net.get("linkers", [])), len(net.get("motors", [])),
            "%.5g" % e["total_pN_nm"], "%.4g" % e["max_force_pN"]))
    return "\n".join(rows) + "\n"


def sci(x, digits):
    """x in scientific notation with `digits` decimals and no padded exponent: 7.3e-9."""
    m, e = ("%.*e" % (digits, x)).split("e")
    return "%se%d" % (m, int(e))


def fig_hessian_step(build):
    cq = os.path.join(build, "apps", "cytoquake")
    with tempfile.TemporaryDirectory() as d:
        minimized = os.path.join(d, "network50.min.json")
        run(cq, "minimize", os.path.join(DATA, "networks", "network50.json"), "--out", minimized)
        out = run(os.path.join(build, "scripts", "studies", "hessian_step_study"), minimized)
    lines = out.strip().splitlines()
    dofs = re.search(r"(\d+) dofs", lines[0]).group(1)
    rows = ["Output of `hessian_step_study` on the minimised bundled network (`cytoquake minimize "
            "data/networks/network50.json`, %s dofs):" % dofs, "",
            "| h (nm) | ‖(H-Hᵀ)/2‖₂ (pN/nm) | ‖H_h - H_ref‖_F / ‖H_ref‖_F | max abs(Δλ) (pN/nm) |",
            "| --- | --- | --- | --- |"]
    ratios = []
    for line in lines[2:]:
        h, antisym, rel, dl, _ = line.split()
        ratios.append(float(dl) / float(antisym))
        cells = [sci(float(h), 0), sci(float(antisym), 1), sci(float(rel), 1), sci(float(dl), 1)]
        if abs(float(h) - 1e-4) < 1e-12:
            cells = ["**%s**" % c for c in cells]
        rows.append("| " + " | ".join(cells) + " |")
    rows += ["", "Across these steps the largest eigenvalue error max abs(Δλ) lies between %.2f and %.2f times "
             "‖(H-Hᵀ)/2‖₂." % (min(ratios), max(ratios))]
    return "\n".join(rows) + "\n"


def check_parameter_keys(build):
    """Every key `cytoquake params` prints has a line in docs/parameters.md's table, and the
    table names no key that does not exist."""
    keys = set(re.findall(r"^([a-z_A-Z]+) = ", run(os.path.join(build, "apps", "cytoquake"), "params"), re.M))
    with open(os.path.join(DOCS, "parameters.md")) as f:
        text = f.read()
    table = text[text.index("## What the keys mean"):]
    named = set(re.findall(r"`([a-z_A-Z]+)`", table))
    problems = ["docs/parameters.md: key '%s' has no meaning in the table" % k for k in sorted(keys - named)]
    problems += ["docs/parameters.md: the table names '%s', which is no key" % k for k in sorted(named - keys)
                 if re.match(r"^[a-z]+(_[a-z]+)+$", k) or k in ("kT", "dt", "seed", "filaments", "duration")]
    return problems


# Consistency checks of the docs against the programs (run with --check and --update alike).
CHECKS = [check_parameter_keys]

def minimized_network50(build, d):
    out = os.path.join(d, "network50.min.json")
    run(os.path.join(build, "apps", "cytoquake"), "minimize", os.path.join(DATA, "networks", "network50.json"),
        "--out", out)
    return out


def fig_cutoff(build):
    cq = os.path.join(build, "apps", "cytoquake")
    cutoffs = [20, 30, 50, 100, 200, 400]
    ev, force, pairs = [], [], []
    with tempfile.TemporaryDirectory() as d:
        net = minimized_network50(build, d)
        for c in cutoffs:
            cfg = os.path.join(d, "c%d.toml" % c)
            with open(cfg, "w") as f:
                f.write("[mechanics]\nexcluded_volume_cutoff = %d.0\n" % c)
            e = json.loads(run(cq, "energy", net, "--config", cfg, "--json"))
            ev.append("%.2f" % e["terms"]["excluded_volume"])
            force.append("%.5f" % e["max_force_pN"])
    return "\n".join([
        "| cut-off (nm) | " + " | ".join(str(c) for c in cutoffs) + " |",
        "| --- |" + " --- |" * len(cutoffs),
        "| excluded volume (pN nm) | " + " | ".join(ev) + " |",
        "| largest bead force (pN) | " + " | ".join(force) + " |"]) + "\n"


def fig_minimizer_methods(build):
    cq = os.path.join(build, "apps", "cytoquake")
    methods = [("plain CG, every pair exact (the reference study's method)",
                "preconditioner_refresh = 0\nfar_pair_distance = 0.0\n"),
               ("preconditioned, filament-wise, distant pairs linearised (the defaults)", ""),
               ("preconditioned with cross-links, distant pairs linearised", "preconditioner_cross_links = true\n")]
    tolerances = [1.0, 0.1, 0.01]
    net = os.path.join(DATA, "networks", "network50.json")
    start = json.loads(run(cq, "energy", net, "--json"))["total_pN_nm"]
    rows = ["Starting from U = %s pN nm (`cytoquake energy data/networks/network50.json`):" % "{:,.0f}".format(start), "",
            "| method | " + " | ".join("F_T = %g pN" % t for t in tolerances) + " |",
            "| --- |" + " --- |" * len(tolerances)]
    with tempfile.TemporaryDirectory() as d:
        for name, keys in methods:
            cfg = os.path.join(d, "m.toml")
            with open(cfg, "w") as f:
                f.write("[minimizer]\nmax_iterations = 20000\n" + keys)
            cells = []
            for t in tolerances:
                p = subprocess.run([cq, "minimize", net, "--out", os.path.join(d, "o.json"), "--force", "--config", cfg,
                                    "--ftol", str(t), "--json"], capture_output=True, text=True, env=environment())
                if p.returncode not in (0, 3):
                    raise RuntimeError("minimize: exit %d\n%s" % (p.returncode, p.stderr))
                r = json.loads(p.stdout)
                cell = "%.1f pN nm (%d evaluations)" % (r["energy_after_pN_nm"], r["evaluations"])
                if r["stop_reason"] != "force_tolerance":
                    cell += ", %s at %.2f pN" % (r["stop_reason"].replace("_", " "), r["max_force_pN"])
                cells.append(cell)
            rows.append("| %s | %s |" % (name, " | ".join(cells)))
    return "\n".join(rows) + "\n"


def fig_modes_network50(build):
    cq = os.path.join(build, "apps", "cytoquake")
    with tempfile.TemporaryDirectory() as d:
        m = json.loads(run(cq, "modes", minimized_network50(build, d), "--json"))
    return ("%d dofs, %d components, asymmetry %s, tau = %s pN/nm; %d unstable, %d soft and %d stiff modes; "
            "lowest eigenvalue %s pN/nm, highest %s pN/nm; mean IPR of the stable modes %.1f.\n" % (
                m["dofs"], m["components"], sci(m["asymmetry"], 1), sci(m["noise_floor"], 1), m["n_unstable"],
                m["n_soft"], m["n_stiff"], sci(m["eigenvalues"][0], 1), "%.1f" % m["eigenvalues"][-1],
                m["mean_ipr_stable"]))


def fig_spacings_network50(build):
    cq = os.path.join(build, "apps", "cytoquake")
    with tempfile.TemporaryDirectory() as d:
        net = minimized_network50(build, d)
        m = json.loads(run(cq, "modes", net, "--json"))
        a = json.loads(run(cq, "modes", net, "--json", "--spacing-ipr-min", "0"))
    ev = sorted(e for e, r in zip(m["eigenvalues"], m["ipr"])
                if m["noise_floor"] < e < m["spacing_lambda_max"] and r > m["spacing_ipr_min"])

    def na(v, fmt="%.3f"):
        return "n/a" if v is None else fmt % v

    rows = ["| selection | recipe | levels | spacings | mean ratio | KS to Poisson | KS to Wigner-Dyson |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for sel, j in (("r > 100 (default)", m), ("`--spacing-ipr-min 0`", a)):
        rows.append("| %s | per component, pooled over %d | %d | %d | %s | %s | %s |" % (
            sel, j["spacing_components"], j["n_levels"], j["n_spacings"], na(j["mean_spacing_ratio"]),
            na(j["ks_poisson"]), na(j["ks_wigner"])))
        rows.append("| %s | largest component | %d | %d | %s | %s | %s |" % (
            sel, j["largest_n_levels"], j["largest_n_spacings"], na(j["largest_mean_spacing_ratio"]),
            na(j["largest_ks_poisson"]), na(j["largest_ks_wigner"])))
        rows.append("| %s | the study's | %d | %d | %s | %s | %s |" % (
            sel, j["study_n_levels"], j["study_n_spacings"], na(j["study_mean_spacing_ratio"]),
            na(j["study_ks_poisson"]), na(j["study_ks_wigner"])))
    rows += ["", "With r > 100 the study's recipe takes %d levels between %s and %s pN/nm, all below the "
             "floppy threshold of %s pN/nm (`cytoquake modes MIN.json --json`, and with "
             "`--spacing-ipr-min 0`)." % (len(ev), sci(ev[0], 1), sci(ev[-1], 1), sci(m["spacing_floor"], 1))
             if ev else ""]
    return "\n".join(rows) + "\n"


def fig_crosscheck_network50(build):
    cq = os.path.join(build, "apps", "cytoquake")
    with tempfile.TemporaryDirectory() as d:
        j = json.loads(run(cq, "crosscheck", minimized_network50(build, d), "--json", "--quiet"))
    rows = ["| solver | ran | converged | worst residual |", "| --- | --- | --- | --- |"]
    for r in j["runs"]:
        rows.append("| `%s` | %s | %d/%d | %s |" % (r["name"], r["solver"], r["n_converged"], r["n_requested"],
                                                   sci(r["worst_residual"], 1)))
    worst = max(p["max_rel_diff"] for p in j["pairs"])
    rows += ["", "%d dofs in %d components; every pair of solvers agrees to %s relative (`cytoquake crosscheck "
             "MIN.json --json`)." % (j["dofs"], j["components"], sci(worst, 0))]
    return "\n".join(rows) + "\n"


def fig_colours_network50(build):
    cq = os.path.join(build, "apps", "cytoquake")
    m = json.loads(run(cq, "modes", os.path.join(DATA, "networks", "network50.json"), "--nev", "1", "--json"))
    return ("The bundled 50-filament network needs %d colours (`cytoquake modes data/networks/network50.json "
            "--json`: `hessian_colors`).\n" % m["hessian_colors"])


def fig_floor_single_filament(build):
    cq = os.path.join(build, "apps", "cytoquake")
    m = json.loads(run(cq, "modes", os.path.join(DATA, "networks", "single_filament.json"), "--json"))
    tau = m["noise_floor"]
    zero = [e for e in m["eigenvalues"] if abs(e) <= 10 * tau]
    return ("On the single free filament (`cytoquake modes data/networks/single_filament.json --json`), "
            "tau = %s pN/nm, and its %d modes within 10 tau of 0 lie between %s and %s pN/nm.\n" % (
                sci(tau, 1), len(zero), sci(min(zero), 1), sci(max(zero), 1)))


# The validation tables of docs/validation.md, rendered from the stats reports committed under
# docs/validation/ (the runs themselves stay out of git; `cytoquake stats ... --json` made them).
VALIDATION = os.path.join(DOCS, "validation")


def fmt(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if isinstance(x, int):
        return "{:,}".format(x)
    return "%.*f" % (digits, x)


def mean_sd(runs, key, digits=2, scale=1.0):
    v = [r[key] * scale for r in runs if isinstance(r.get(key), (int, float)) and math.isfinite(r[key])]
    if not v:
        return "n/a"
    m = sum(v) / len(v)
    if len(v) < 2:
        return fmt(m, digits)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return "**%s ± %s**" % (fmt(m, digits), fmt(sd, digits))


def load_validation(name):
    with open(os.path.join(VALIDATION, name)) as f:
        j = json.load(f)
    return [r for r in j["runs"] if "error" not in r], j


def fig_validation_c33(build):
    runs, _ = load_validation("C33_stats.json")
    seeds = [os.path.basename(r["file"]).replace(".h5", "") for r in runs]
    rows = ["| quantity (1000-2000 s) | " + " | ".join(seeds) + " | mean ± sd | study (5 runs) |",
            "| --- | " + " | ".join("---" for _ in runs) + " | --- | --- |"]

    def row(label, key, digits=2, study="", scale=1.0):
        cells = [fmt(r.get(key) * scale if isinstance(r.get(key), (int, float)) else None, digits) for r in runs]
        rows.append("| %s | %s | %s | %s |" % (label, " | ".join(cells), mean_sd(runs, key, digits, scale), study))

    row("η of abs(ΔU-)", "eta_neg", 2, "11.37 ± 5.37")
    row("η of ΔU+", "eta_pos", 2, "1.96 ± 0.58")
    row("k of abs(ΔU-), the study's LSQ", "k_neg", 2, "0.60 ± 0.06")
    row("k of ΔU+, the study's LSQ", "k_pos", 2, "0.83 ± 0.07")
    row("λ of abs(ΔU-), LSQ (k_BT)", "lambda_neg_kT", 1)
    row("λ of ΔU+, LSQ (k_BT)", "lambda_pos_kT", 1)
    row("k of abs(ΔU-), MLE", "k_neg_mle", 3)
    row("k of ΔU+, MLE", "k_pos_mle", 3)
    row("Weibull-plot slope, abs(ΔU-)", "weibull_plot_slope_neg", 2)
    row("Weibull-plot slope, ΔU+", "weibull_plot_slope_pos", 2)
    row("half-normal σ of abs(ΔU-) (k_BT)", "sigma_neg_kT", 1)
    row("half-normal σ of ΔU+ (k_BT)", "sigma_pos_kT", 1)
    row("cycles with ΔU < -100 k_BT", "n_release_gt_threshold", 0)
    row("cycles with ΔU > +100 k_BT", "n_accum_gt_threshold", 0)
    row("largest release (k_BT)", "max_release_kT", 0)
    row("largest gain (k_BT)", "max_gain_kT", 0)
    row("β (PSD of U)", "beta", 3, "1.72 ± 0.02")
    row("H_a (semivariogram of U)", "H_a", 3, "0.36 ± 0.01")
    row("mean U (k_BT)", "U_mean_kT", 0)
    row("drift of U (k_BT per 1000 s)", "U_drift_kT_per_1000s", 0)
    row("radius of gyration (nm)", "Rg_nm", 1)
    row("filament length, mean (µm)", "filament_length_mean_nm", 3, "0.48", 1e-3)
    row("filament length, sd over filaments (µm)", "filament_length_sd_nm", 3, "0.26", 1e-3)
    row("bound alpha-actinin", "bound_linkers", 0)
    row("largest cluster (fraction of the filaments)", "largest_cluster_fraction", 2)
    row("snapshots whose largest cluster spans the box", "spanning_fraction", 2)
    row("filament-graph components", "graph_components_mean", 1)
    row("mean node connectivity", "mean_node_connectivity_mean", 2)
    row("tension entropy H (nats)", "tension_entropy_mean", 3)
    row("total displacement per cycle (nm)", "displacement_mean_nm", 1)
    row("η of the total displacement", "eta_displacement", 2)
    row("median η_f of single filaments", "eta_filament_median", 2)
    row("released by the minimisation per cycle (k_BT)", "minimization_release_mean_kT", 1)
    row("unstable modes (fraction of 3N)", "unstable_fraction", 4)
    row("soft modes (fraction of 3N)", "soft_fraction", 3)
    row("mean r_k of the stable modes", "mean_ipr_stable_mean", 1)
    row("median λ_P (pN/nm)", "lambda_p_median", 1)
    return "\n".join(rows) + "\n"


CORRELATE_LABELS = [("displacement_nm", "total filament displacement (nm)"),
                    ("n_motor_walking", "motor walking events"),
                    ("n_linker_unbinding", "alpha-actinin unbinding events"),
                    ("dH", "ΔH (nats)"),
                    ("lambda_p", "λ_P (pN/nm)"),
                    ("soft_stiff_ratio", "n_soft / n_stiff")]
PAIRS = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]


def stars(p):
    if p is None or not math.isfinite(p):
        return "n/a"
    return "\\*\\*\\*" if p < 0.001 else "\\*\\*" if p < 0.01 else "\\*" if p < 0.05 else "-"


def correlate_table(runs, digits):
    rows = ["| observable | runs | median, ΔU < -T | -T ≤ ΔU < 0 | 0 ≤ ΔU ≤ T | ΔU > T | rank-sum stars per run: r-sr, r-sg, r-g, sr-sg, sr-g, sg-g |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for key, label in CORRELATE_LABELS:
        have = [r["correlates"][key] for r in runs if key in r.get("correlates", {})]
        if not have:
            continue
        meds = []
        for c in range(4):
            v = [h["median"][c] for h in have if h["median"][c] is not None]
            meds.append(fmt(sum(v) / len(v), digits.get(key, 2)) if v else "n/a")
        cells = ["; ".join(" ".join(stars(h["p_value"][a][b]) for a, b in PAIRS) for h in have)]
        rows.append("| %s | %d | %s | %s |" % (label, len(have), " | ".join(meds), cells[0]))
    return "\n".join(rows) + "\n"


def fig_validation_c33_correlates(build):
    runs, _ = load_validation("C33_stats.json")
    return correlate_table(runs, {"displacement_nm": 1, "n_motor_walking": 1, "n_linker_unbinding": 1, "dH": 4,
                                  "lambda_p": 1, "soft_stiff_ratio": 2})


def fig_validation_voxel(build):
    runs, _ = load_validation("voxel_stats.json")
    rows = ["| voxel edge | mean H (nats) | median ΔH, ΔU < -T | -T ≤ ΔU < 0 | 0 ≤ ΔU ≤ T | ΔU > T | stars r-sr, r-sg, r-g, sr-sg, sr-g, sg-g |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        c = r["correlates"]["dH"]
        voxel = re.search(r"(\d+)", os.path.basename(r["file"])).group(1)  # the runs are v<edge>.h5
        rows.append("| %s nm | %s | %s | %s |" % (voxel, fmt(r["tension_entropy_mean"], 3),
                                                   " | ".join(fmt(m, 4) for m in c["median"]),
                                                   " ".join(stars(c["p_value"][a][b]) for a, b in PAIRS)))
    return "\n".join(rows) + "\n"


def fig_validation_forecast(build):
    with open(os.path.join(VALIDATION, "forecast.json")) as f:
        ex = json.load(f)["experiments"]
    rows = ["| experiment | runs | samples (events) | variance in 30 PCs | ROC AUC | trainings with ROC AUC exactly 0.5 | PR AUC* | study's ROC AUC | command (besides the run files) |",
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]

    def pm(r, key, digits=3):
        return "%s ± %s" % (fmt(r[key], digits), fmt(r[key + "_sd"], digits))

    def variance(r):
        v = [x for x in r["explained_variance"] if x is not None]
        if not v:
            return "n/a"
        return fmt(min(v), 3) if len(v) == 1 else "%s-%s" % (fmt(min(v), 3), fmt(max(v), 3))

    order = sorted(ex, key=lambda k: (ex[k]["group"] == "pooled", k.split("/")[1] != "lambda", k))
    for k in order:
        e = ex[k]
        r = e["result"]
        flags = " ".join(a for a in e["command"][2:] if not a.endswith(".h5") and a != "--json")
        constant = sum(1 for v in r["evaluations"] if v["roc_auc"] == 0.5)  # a constant score
        rows.append("| %s | %s | %s (%s) | %s | %s | %d of %d | %s | %s | `%s` |" % (
            e["label"], e["run"], fmt(r["samples"]), fmt(r["events"]), variance(r), pm(r, "roc_auc"),
            constant, len(r["evaluations"]), pm(r, "pr_auc_star"), fmt(e["study_roc_auc"], 2) if e["study_roc_auc"] is not None else "",
            flags))
    return "\n".join(rows) + "\n"


def fig_physics_comparison(build):
    """Issue 19's check that the chemistry's summed reactions keep the physics of the code
    before them, from the committed `stats --json` reports of ten runs each
    (docs/performance.md)."""
    return run(sys.executable, os.path.join(ROOT, "scripts", "physics_comparison.py"),
               os.path.join(VALIDATION, "physics_before_summed_reactions.json"),
               os.path.join(VALIDATION, "physics_summed_reactions.json"))


def campaign_table(report, kind, *extra):
    """A campaign's validation table (docs/validation.md), from its committed `stats --campaign
    --json` report, by scripts/campaign_tables.py."""
    return run(sys.executable, os.path.join(ROOT, "scripts", "campaign_tables.py"),
               os.path.join(VALIDATION, report), "--kind", kind, *extra)


def fig_validation_grid(build):
    return campaign_table("grid_campaign.json", "grid")


def fig_validation_volumes(build):
    return campaign_table("volumes_campaign.json", "volumes")


def fig_validation_controls(build):
    return campaign_table("controls_campaign.json", "controls",
                          "--coarse", os.path.join(VALIDATION, "controls_coarse.json"))


FIGURES = {
    "params": fig_params,
    "param-bounds": fig_param_bounds,
    "bundled-networks": fig_bundled_networks,
    "hessian-step": fig_hessian_step,
    "cutoff": fig_cutoff,
    "modes-network50": fig_modes_network50,
    "spacings-network50": fig_spacings_network50,
    "crosscheck-network50": fig_crosscheck_network50,
    "colours-network50": fig_colours_network50,
    "floor-single-filament": fig_floor_single_filament,
    "minimizer-methods": fig_minimizer_methods,
    "validation-c33": fig_validation_c33,
    "validation-c33-correlates": fig_validation_c33_correlates,
    "validation-voxel": fig_validation_voxel,
    "validation-forecast": fig_validation_forecast,
    "physics-comparison": fig_physics_comparison,
    "validation-grid": fig_validation_grid,
    "validation-volumes": fig_validation_volumes,
    "validation-controls": fig_validation_controls,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="fail if a block differs (default)")
    mode.add_argument("--update", action="store_true", help="rewrite the blocks")
    ap.add_argument("--only", nargs="+", choices=sorted(FIGURES))
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    wanted = set(args.only or FIGURES)
    cache = {}
    found, stale = set(), []
    for doc in sorted(os.listdir(DOCS)):
        if not doc.endswith(".md"):
            continue
        path = os.path.join(DOCS, doc)
        with open(path) as f:
            text = f.read()

        def replace(m):
            name = m.group("name")
            if name not in FIGURES:
                raise SystemExit("%s: figure '%s' has no generator in scripts/doc_figures.py" % (path, name))
            found.add(name)
            if name not in wanted:
                return m.group(0)
            if name not in cache:
                cache[name] = FIGURES[name](build)
            if m.group("body") != cache[name]:
                stale.append("docs/%s: figure '%s'" % (doc, name))
            return m.group(1) + cache[name] + m.group(4)

        new = BLOCK.sub(replace, text)
        if args.update and new != text:
            with open(path, "w") as f:
                f.write(new)
            print("updated docs/%s" % doc)
    problems = [] if args.only else [p for c in CHECKS for p in c(build)]
    for p in problems:
        print(p)
    missing = wanted - found
    if missing:
        print("no block in docs/ for: %s" % ", ".join(sorted(missing)))
        return 1
    if stale and not args.update:
        for s in stale:
            print("%s differs from what the programs print now (make doc-figures rewrites it)" % s)
        return 1
    if problems:
        return 1
    print("%d figures %s" % (len(wanted), "updated" if args.update else "match the programs"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
