#!/usr/bin/env python3
"""Validation figures of a simulator run (docs/validation.md), read from the HDF5 trajectory
with h5py + numpy only (Debian: python3-h5py).

  scripts/validation.py RUN.h5 [RUN2.h5 ...] [--steady-from S] [--kT 4.1]

Prints, for each run: filament length distribution at the steady state, radius of gyration
and largest cross-linked cluster over time, U(t) in windows, and the statistics of the energy
increments dU over the steady state (counts beyond +-100 kT, non-Gaussian parameter of each
tail). With several runs, also the mean and standard deviation over the runs of each tail's
parameter (the study's five-run summary). The monomer length and k_B T default to the run's
own parameters (its config_toml attribute)."""
import argparse
import sys
import tomllib

import h5py
import numpy as np

# cytoquake's defaults (sim/core/mechanics_params.hpp), used only if a run's config_toml lacks the key
DEFAULT_KT_PN_NM = 4.1
DEFAULT_MONOMER_NM = 2.7


def ragged(f, name, i):
    s = int(f[f"/snapshots/{name}_start"][i])
    n = int(f[f"/snapshots/{name}_count"][i])
    return f[f"/snapshots/{name}"][s:s + n]


def largest_cluster(nfil, pairs):
    parent = list(range(nfil))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in pairs:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    roots = [find(a) for a in range(nfil)]
    counts = np.bincount(roots, minlength=nfil)
    big = int(np.argmax(counts))
    return counts[big], [k for k in range(nfil) if roots[k] == big]


def eta(x):
    """Non-Gaussian parameter <x^4> / (3 <x^2>^2) - 1 (0 for a Gaussian)."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        return float("nan")
    m2 = np.mean(x ** 2)
    return float(np.mean(x ** 4) / (3.0 * m2 ** 2) - 1.0)


def analyze(path, a):
    with h5py.File(path, "r") as f:
        t = f["/cycles/t"][:]
        # --until: the run as it was at that simulated time (a run that went on past it)
        n = len(t) if a.until is None else int(np.searchsorted(t, a.until, side="right"))
        t = t[:n]
        U = f["/cycles/U"][:n]
        dU = f["/cycles/dU"][:n]
        if n == 0:
            sys.exit(f"{path}: no cycles")
        t_ss = a.steady_from if a.steady_from is not None else 0.5 * t[-1]
        def attr(k):
            v = f.attrs[k]
            return v.decode() if isinstance(v, bytes) else v
        mech = tomllib.loads(attr("config_toml")).get("mechanics", {})
        kT = a.kT if a.kT is not None else float(mech.get("kT", DEFAULT_KT_PN_NM))
        monomer_um = 1e-3 * float(mech.get("monomer_length", DEFAULT_MONOMER_NM))  # nm -> um
        print(f"run {path}: {n} cycles, t = {t[-1]:.2f} s, condition {attr('condition')}, seed {attr('seed')}")
        wall = f["/cycles/wall_seconds"][:n]
        print(f"wall time {wall.sum():.0f} s ({1e3 * wall.mean():.1f} ms/cycle; last 10%: "
              f"{1e3 * wall[-max(1, n // 10):].mean():.1f} ms/cycle, minimisation "
              f"{1e3 * f['/cycles/minimization_seconds'][n - max(1, n // 10):n].mean():.1f} ms, chemistry "
              f"{1e3 * f['/cycles/chemistry_seconds'][n - max(1, n // 10):n].mean():.1f} ms)")
        # The streaming stability analysis has its own column from run-file version 7 on
        # (before, it was booked under bookkeeping_seconds).
        if "stability_seconds" in f["/cycles"]:
            stab = f["/cycles/stability_seconds"][:n]
            busy = stab > 0
            if busy.any():
                print(f"stability analysis {stab.sum():.0f} s of the wall time ({busy.sum()} cycles, "
                      f"{1e3 * stab[busy].mean():.1f} ms each)")
        # Snapshots: lengths, Rg, clusters.
        ns = int(f.attrs["num_snapshots"])
        st = f["/snapshots/t"][:ns]
        if a.until is not None:
            ns = int(np.searchsorted(st, a.until, side="right"))
            st = st[:ns]
        box = ragged(f, "box", 0) if ns else None
        print("\n   t (s)   U (kT)  Rg (nm)  L mean+-sd (um)  linkers  motors  largest cluster  spans box")
        lengths_ss, linkers_ss = [], []
        step = max(1, ns // 25)
        for i in range(ns):
            mono = ragged(f, "cylinder_monomers", i)
            fb = ragged(f, "filament_beads", i)
            ncyl = fb - 1
            per_fil = np.add.reduceat(mono, np.concatenate([[0], np.cumsum(ncyl)[:-1]])) * monomer_um
            if st[i] >= t_ss:
                lengths_ss.extend(per_fil)
                linkers_ss.append(int(f["/snapshots/linker_sites_count"][i]) // 4)
            if i % step and i != ns - 1:
                continue
            x = ragged(f, "bead_positions", i).reshape(-1, 3)
            rg = np.sqrt(np.mean(np.sum((x - x.mean(axis=0)) ** 2, axis=1)))
            ls = ragged(f, "linker_sites", i).reshape(-1, 4)
            ms = ragged(f, "motor_sites", i).reshape(-1, 4)
            pairs = [(p[0], p[2]) for p in ls] + [(p[0], p[2]) for p in ms]
            size, members = largest_cluster(len(fb), pairs)
            # Does the largest cluster reach across the box (beads within 10% of opposite walls)?
            starts = np.concatenate([[0], np.cumsum(fb)[:-1]])
            pts = np.concatenate([x[starts[k]:starts[k] + fb[k]] for k in members])
            spans = all(pts[:, d].min() < 0.1 * box[d] and pts[:, d].max() > 0.9 * box[d] for d in range(3))
            k = min(int(f["/snapshots/cycle"][i]), n - 1)
            print(f"{st[i]:8.1f} {U[k] / kT:8.1f} {rg:8.1f} {per_fil.mean():9.3f}+-{per_fil.std():.3f} {len(ls):8d} {len(ms):7d}"
                  f" {size:8d}/{len(fb):<4d} {str(spans):>10}")
        if lengths_ss:
            L = np.array(lengths_ss)
            print(f"\nfilament length at the steady state (t >= {t_ss:.0f} s, {len(L)} filament samples): "
                  f"{L.mean():.3f} +- {L.std():.3f} um")
        # Energy statistics over the steady state.
        sel = t > t_ss
        x = dU[sel] / kT
        print(f"\nU over the steady state: mean {U[sel].mean() / kT:.1f} kT, sd {U[sel].std() / kT:.1f} kT")
        # ten windows of (nearly) equal length; the remainder cycles go to the first ones
        means = [w.mean() / kT for w in np.array_split(U[sel], 10) if w.size]
        print(f"U(t) in {len(means)} windows of the steady state (kT): " + " ".join(f"{m:.0f}" for m in means))
        if len(means) >= 3:
            # Drift: least-squares line through the window means (treated as independent,
            # which holds when U decorrelates within a window), with its standard error.
            mids = np.array([w.mean() for w in np.array_split(t[sel], 10) if w.size])
            A = np.vstack([mids - mids.mean(), np.ones_like(mids)]).T
            coef = np.linalg.lstsq(A, np.array(means), rcond=None)[0]
            resid = np.array(means) - A @ coef
            se = np.sqrt(resid @ resid / (len(means) - 2) / ((mids - mids.mean()) ** 2).sum())
            print(f"drift of U over the steady state: {1e3 * coef[0]:+.0f} +- {1e3 * se:.0f} kT per 1000 s "
                  f"(mean {coef[1]:.0f} kT; least squares over the window means)")
        neg, pos = -x[x < 0], x[x > 0]
        print(f"dU over {sel.sum()} steady-state cycles ({t[sel][-1] - t[sel][0]:.0f} s): "
              f"{(x < -a.threshold_kT).sum()} cycles with dU < -{a.threshold_kT:.0f} kT, "
              f"{(x > a.threshold_kT).sum()} with dU > +{a.threshold_kT:.0f} kT; "
              f"largest release {x.min():.1f} kT, largest gain {x.max():.1f} kT")
        print(f"non-Gaussian parameter eta: |dU-| {eta(neg):.2f} ({len(neg)} cycles), dU+ {eta(pos):.2f} "
              f"({len(pos)} cycles)")
        # The streaming stability analysis over the steady state, if the run has one.
        stab = {}
        nst = int(f.attrs.get("num_stability", 0))
        if nst:
            ts = f["/stability/t"][:nst]
            keep = ts >= t_ss
            if a.until is not None:
                keep &= ts <= a.until
            if keep.any():
                dofs = f["/stability/dofs"][:nst][keep].astype(float)
                unstable = f["/stability/n_unstable"][:nst][keep] / dofs
                soft = f["/stability/n_soft"][:nst][keep] / dofs
                ipr = f["/stability/mean_ipr_stable"][:nst][keep]
                lam_p = f["/stability/lambda_p"][:nst][keep]
                stab = {"unstable_fraction": float(unstable.mean()), "soft_fraction": float(soft.mean()),
                        "mean_ipr": float(ipr.mean()), "lambda_p_median": float(np.nanmedian(lam_p))}
                print(f"stability over the steady state ({int(keep.sum())} analysed configurations, "
                      f"{dofs.mean():.0f} dofs on average): unstable {100 * unstable.mean():.2f}% of the modes, soft "
                      f"{100 * soft.mean():.1f}%, mean IPR of the stable modes {ipr.mean():.1f}, median lambda_P "
                      f"{np.nanmedian(lam_p):.2f} pN/nm")
        L = np.array(lengths_ss) if lengths_ss else np.array([np.nan])
        return {"run": path, "seconds": float(t[sel][-1] - t[sel][0]) if sel.any() else 0.0,
                "releases": int((x < -a.threshold_kT).sum()), "gains": int((x > a.threshold_kT).sum()),
                "eta_release": eta(neg), "eta_gain": eta(pos), "length_mean": float(L.mean()),
                "length_sd": float(L.std()), "linkers": float(np.mean(linkers_ss)) if linkers_ss else float("nan"),
                "U_mean": float(U[sel].mean() / kT), **stab}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+", metavar="RUN.h5")
    ap.add_argument("--steady-from", type=float, default=None,
                    help="start of the steady state, s (default: the later half of each run)")
    ap.add_argument("--until", type=float, default=None,
                    help="end of the analysed part, s (default: the whole run)")
    ap.add_argument("--kT", type=float, default=None, help="pN nm (default: the run's kT)")
    ap.add_argument("--threshold-kT", type=float, default=100.0)
    a = ap.parse_args()
    stats = []
    for k, path in enumerate(a.runs):
        if k:
            print("\n" + "-" * 72 + "\n")
        stats.append(analyze(path, a))
    if len(stats) > 1:
        print("\nover the runs (steady-state windows):")
        for s in stats:
            print(f"  {s['run']}: {s['seconds']:.0f} s, {s['releases']} releases and {s['gains']} gains beyond "
                  f"{a.threshold_kT:.0f} kT, eta |dU-| {s['eta_release']:.2f}, dU+ {s['eta_gain']:.2f}")
        print(f"  mean +- sd over {len(stats)} runs:")
        for key, label in (("eta_release", "eta |dU-|"), ("eta_gain", "eta dU+"), ("releases", "releases"),
                           ("gains", "gains"), ("U_mean", "mean U (kT)"), ("length_mean", "filament length (um)"),
                           ("linkers", "bound alpha-actinin"), ("unstable_fraction", "unstable fraction"),
                           ("soft_fraction", "soft fraction"), ("mean_ipr", "mean IPR (stable)"),
                           ("lambda_p_median", "median lambda_P (pN/nm)")):
            v = np.array([s.get(key, np.nan) for s in stats], dtype=float)
            if np.isfinite(v).any():
                print(f"    {label:26s} {np.nanmean(v):10.4g} +- {np.nanstd(v, ddof=1):.3g}")


if __name__ == "__main__":
    main()
