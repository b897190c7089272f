#!/usr/bin/env python3
"""The validation tables of the study's campaigns, from `cytoquake stats --campaign DIR --json`.

    scripts/campaign_tables.py REPORT.json --kind grid|controls|volumes [--group NAME ...]
        [--coarse COARSE.json]

One row per setting (the runs of a campaign that differ only in their seed; docs/campaigns.md,
"Aggregates"): the mean over its analysed runs with the sample sd when there are two or more,
n/a where no run has a value (the report's notes say why). Below each table, the study's
findings (SI and main text) next to what these settings show, computed here and reported as
they come out:

- grid: eta of releases falls as [M] rises (Spearman's rho of eta against [M] per
  [alpha-actinin]); <r_k> non-monotonic in [M] and tracking the mean node connectivity
  (where its largest value lies per [alpha-actinin]; Pearson's r over the conditions); eta and
  <r_k> against [alpha-actinin] per [M] (the grid's columns);
- controls: weak F_T dependence, more negative eigenvalues at larger F_T (rho of the unstable
  fraction against F_T); strong dt dependence (rho of eta against dt) that collapses when the
  increments are summed to 0.2 s windows (--coarse: the report of `stats --campaign DIR
  --coarse-seconds 0.2`, its eta per dt beside the plain one);
- volumes: distributions more Gaussian with V (rho of eta against V, the exponents of power
  laws eta ~ V^a fitted in log-log), eta of releases a roughly constant factor (about 3) above
  that of gains, Kohlrausch k growing slowly with V (rho of k against V).

--group keeps the settings of the named plan groups only. Rank correlations are given with their n; with fewer than three settings a trend is n/a.
Python 3 standard library only. Exit 1 on a report that cannot be read or holds no setting
of the kind asked for, naming the file; 2 on a usage error.
"""
import argparse
import json
import math
import sys

LINKER, MOTOR = "chemistry.linker_concentration", "chemistry.motor_concentration"
BOX, FILAMENTS, FT, DT = "run.box_size", "run.filaments", "minimizer.force_tolerance", "run.dt"


class TableError(Exception):
    pass


def number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def fmt(x, digits):
    return "%.*f" % (digits, x) if number(x) else "n/a"


def cell(setting, key, digits):
    """mean ± sd over the setting's analysed runs (the mean alone for one run)."""
    m = setting.get("mean", {}).get(key)
    if not number(m):
        return "n/a"
    sd = setting.get("sd", {}).get(key)
    if setting.get("analysed", 0) >= 2 and number(sd):
        return "%s ± %s" % (fmt(m, digits), fmt(sd, digits))
    return fmt(m, digits)


def ranks(v):
    order = sorted(range(len(v)), key=lambda i: v[i])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = 0.5 * (i + j) + 1.0  # ties share their mean rank
        i = j + 1
    return r


def pearson(x, y):
    n = len(x)
    if n < 3:
        return None
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    if sxx == 0.0 or syy == 0.0:
        return None
    return sxy / math.sqrt(sxx * syy)


def spearman(x, y):
    """Spearman's rho (Pearson's r of the ranks, ties at their mean rank), None below n = 3."""
    pairs = [(a, b) for a, b in zip(x, y) if number(a) and number(b)]
    if len(pairs) < 3:
        return None
    return pearson(ranks([a for a, _ in pairs]), ranks([b for _, b in pairs]))


def trend(x, y):
    pairs = [(a, b) for a, b in zip(x, y) if number(a) and number(b)]
    rho = spearman([a for a, _ in pairs], [b for _, b in pairs])
    if rho is None:
        return "n/a (%d setting%s)" % (len(pairs), "" if len(pairs) == 1 else "s")
    return "ρ = %+.2f (n = %d)" % (rho, len(pairs))


def load(path):
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        raise TableError("%s: cannot read the report: %s" % (path, e))
    if not isinstance(report, dict) or not isinstance(report.get("settings"), list):
        raise TableError("%s: not a `cytoquake stats --campaign --json` report (no \"settings\" list)" % path)
    return report


def with_params(report, path, keys, kind):
    out = [s for s in report["settings"] if all(number(s.get("parameters", {}).get(k)) for k in keys)]
    if not out:
        raise TableError("%s: no setting has the parameters of the %s tables (%s)" % (path, kind, ", ".join(keys)))
    return out


def mean_of(s, key):
    return s.get("mean", {}).get(key)


TAIL_COLUMNS = [("η of abs(ΔU-)", "eta_neg", 2), ("η of ΔU+", "eta_pos", 2), ("k of abs(ΔU-)", "k_neg", 2),
                ("k of ΔU+", "k_pos", 2)]


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def grid(report, path):
    settings = sorted(with_params(report, path, [LINKER, MOTOR], "grid"),
                      key=lambda s: (s["parameters"][LINKER], s["parameters"][MOTOR]))
    header = ["[α] (µM)", "[M] (µM)", "runs"] + [c[0] for c in TAIL_COLUMNS] + [
        "<r_k> stable, last 500 s", "geometric mean stable, last 500 s (pN/nm)", "mean node connectivity",
        "unstable fraction"]
    rows = []
    for s in settings:
        p = s["parameters"]
        rows.append([fmt(p[LINKER], 3), fmt(p[MOTOR], 4), "%d" % s.get("analysed", 0)] +
                    [cell(s, k, d) for _, k, d in TAIL_COLUMNS] +
                    [cell(s, "mean_ipr_stable_late", 1), cell(s, "geometric_mean_stable_late", 2),
                     cell(s, "mean_node_connectivity_mean", 2), cell(s, "unstable_fraction", 4)])
    out = table(header, rows)
    findings = []
    linkers = sorted({s["parameters"][LINKER] for s in settings})
    for a in linkers:
        row = [s for s in settings if s["parameters"][LINKER] == a]
        if len(row) < 2:
            continue  # a single condition at this [alpha-actinin]: no trend in [M]
        m = [s["parameters"][MOTOR] for s in row]
        ipr = [(mean_of(s, "mean_ipr_stable_late"), s["parameters"][MOTOR]) for s in row
               if number(mean_of(s, "mean_ipr_stable_late"))]
        where = "n/a"
        if ipr:
            best = max(ipr)[1]
            inner = min(x[1] for x in ipr) < best < max(x[1] for x in ipr)
            where = "[M] = %s µM (%s)" % (fmt(best, 4), "inside the range" if inner else "at its edge")
        findings.append("[α] = %s µM: η of abs(ΔU-) against [M] %s; <r_k> largest at %s" % (
            fmt(a, 3), trend(m, [mean_of(s, "eta_neg") for s in row]), where))
    # Along [alpha-actinin] at a fixed [M] (a column of the grid; the study's trajectories of
    # C23..C53 are the middle one).
    for m in sorted({s["parameters"][MOTOR] for s in settings}):
        column = [s for s in settings if s["parameters"][MOTOR] == m]
        if len(column) < 2:
            continue
        a = [s["parameters"][LINKER] for s in column]
        findings.append("[M] = %s µM: η of abs(ΔU-) against [α] %s; <r_k> (last 500 s) against [α] %s" % (
            fmt(m, 4), trend(a, [mean_of(s, "eta_neg") for s in column]),
            trend(a, [mean_of(s, "mean_ipr_stable_late") for s in column])))
    both = [(mean_of(s, "mean_ipr_stable_late"), mean_of(s, "mean_node_connectivity_mean")) for s in settings]
    both = [(x, y) for x, y in both if number(x) and number(y)]
    r = pearson([x for x, _ in both], [y for _, y in both])
    findings.append("<r_k> of the stable modes (last 500 s) against the mean node connectivity over the conditions: %s" % (
        "n/a (%d conditions)" % len(both) if r is None else "Pearson r = %+.2f (n = %d)" % (r, len(both))))
    for label, key in (("abs(ΔU-)", "eta_neg"), ("ΔU+", "eta_pos")):
        v = [mean_of(s, key) for s in settings if number(mean_of(s, key))]
        findings.append("η of %s over the conditions: %s" % (
            label, "%s-%s" % (fmt(min(v), 2), fmt(max(v), 2)) if v else "n/a"))
    out += "\n" + "".join("- %s\n" % f for f in findings)
    return out


def series(settings, varied, fixed):
    """One control series: the settings with a value of `varied`, at the value of `fixed` that has
    the most distinct values of it (the bundled plan's dt series is its dt group and the F_T
    group's run at dt = 0.05 s, F_T = 1 pN); empty when no value of `fixed` has two. Sorted by `varied`; also used
    by campaign_figures.py, on the settings of an HDF5 report."""
    # A report may leave out a key every setting shares (an HDF5 report's parameters are the
    # varied ones): its settings then form one series.
    absent = object()
    values = {}
    for s in settings:
        p = s.get("parameters", {})
        if number(p.get(varied)):
            values.setdefault(p.get(fixed, absent), set()).add(p[varied])
    if not values:
        return []
    at = max(values, key=lambda k: len(values[k]))
    if len(values[at]) < 2:
        return []
    return sorted((s for s in settings if number(s.get("parameters", {}).get(varied)) and s["parameters"].get(fixed, absent) == at),
                  key=lambda s: s["parameters"][varied])


def controls(report, path, coarse=None):
    out = []
    # A control series varies one of the two at a fixed value of the other.
    ft, dt = series(report["settings"], FT, DT), series(report["settings"], DT, FT)
    if not ft and not dt:
        raise TableError("%s: no group of settings varies %s or %s" % (path, FT, DT))
    header_tail = [c[0] for c in TAIL_COLUMNS]
    if ft:
        rows = [[fmt(s["parameters"][FT], 3), s["group"], "%d" % s.get("analysed", 0)] +
                [cell(s, k, d) for _, k, d in TAIL_COLUMNS] + [cell(s, "unstable_fraction", 4)] for s in ft]
        out.append(table(["F_T (pN)", "group", "runs"] + header_tail + ["unstable fraction"], rows))
        x = [s["parameters"][FT] for s in ft]
        out.append("\n- against F_T: η of abs(ΔU-) %s; η of ΔU+ %s; unstable fraction %s\n" % (
            trend(x, [mean_of(s, "eta_neg") for s in ft]), trend(x, [mean_of(s, "eta_pos") for s in ft]),
            trend(x, [mean_of(s, "unstable_fraction") for s in ft])))
    if dt:
        by_setting = {}
        if coarse is not None:
            by_setting = {s["setting"]: s for s in coarse["settings"]}
        header = ["dt (s)", "group", "runs"] + header_tail
        if coarse is not None:
            header += ["η of abs(ΔU-), 0.2 s windows", "η of ΔU+, 0.2 s windows"]
        rows = []
        for s in dt:
            r = [fmt(s["parameters"][DT], 4), s["group"], "%d" % s.get("analysed", 0)] + [
                cell(s, k, d) for _, k, d in TAIL_COLUMNS]
            if coarse is not None:
                c = by_setting.get(s["setting"])
                r += [cell(c, "eta_neg", 2), cell(c, "eta_pos", 2)] if c else ["n/a", "n/a"]
            rows.append(r)
        out.append(("\n" if out else "") + table(header, rows))
        x = [s["parameters"][DT] for s in dt]
        line = "\n- against dt: η of abs(ΔU-) %s; η of ΔU+ %s" % (
            trend(x, [mean_of(s, "eta_neg") for s in dt]), trend(x, [mean_of(s, "eta_pos") for s in dt]))
        if coarse is not None:
            cs = [by_setting.get(s["setting"]) for s in dt]
            line += "; over 0.2 s windows η of abs(ΔU-) %s" % trend(x, [mean_of(c, "eta_neg") if c else None for c in cs])
        out.append(line + "\n")
    return "".join(out)


def loglog_slope(x, y):
    """Least-squares slope of log y against log x over the pairs with both positive (the
    exponent of a power law y ~ x^a), with its n; None below two pairs."""
    pairs = [(math.log(a), math.log(b)) for a, b in zip(x, y) if number(a) and number(b) and a > 0 and b > 0]
    if len(pairs) < 2:
        return None, len(pairs)
    mx = sum(a for a, _ in pairs) / len(pairs)
    my = sum(b for _, b in pairs) / len(pairs)
    sxx = sum((a - mx) ** 2 for a, _ in pairs)
    if sxx == 0.0:
        return None, len(pairs)
    return sum((a - mx) * (b - my) for a, b in pairs) / sxx, len(pairs)


def power_law(x, y):
    a, n = loglog_slope(x, y)
    return "n/a (%d settings)" % n if a is None else "V^%+.2f (n = %d)" % (a, n)


def ratio(s, num, den):
    a, b = mean_of(s, num), mean_of(s, den)
    return a / b if number(a) and number(b) and b != 0.0 else None


def volumes(report, path):
    settings = sorted(with_params(report, path, [BOX], "volumes"), key=lambda s: s["parameters"][BOX])
    rows = []
    for s in settings:
        p = s["parameters"]
        v = (p[BOX] / 1000.0) ** 3
        rows.append([fmt(p[BOX] / 1000.0, 2), fmt(v, 3), fmt(p.get(FILAMENTS), 0), "%d" % s.get("analysed", 0)] +
                    [cell(s, k, d) for _, k, d in TAIL_COLUMNS] +
                    [fmt(ratio(s, "eta_neg", "eta_pos"), 2), cell(s, "eta_filament_median", 2)])
    out = table(["box edge (µm)", "V (µm³)", "filaments", "runs"] + [c[0] for c in TAIL_COLUMNS] +
                ["η of abs(ΔU-) / η of ΔU+", "median η_f of single filaments"], rows)
    x = [(s["parameters"][BOX] / 1000.0) ** 3 for s in settings]
    neg, pos = [mean_of(s, "eta_neg") for s in settings], [mean_of(s, "eta_pos") for s in settings]
    out += "\n- against V: η of abs(ΔU-) %s; η of ΔU+ %s\n" % (trend(x, neg), trend(x, pos))
    out += "- power laws (least squares in log-log): η of abs(ΔU-) ~ %s; η of ΔU+ ~ %s\n" % (
        power_law(x, neg), power_law(x, pos))
    r = [ratio(s, "eta_neg", "eta_pos") for s in settings]
    r = [v for v in r if number(v)]
    out += "- η of abs(ΔU-) / η of ΔU+ over the sizes: %s\n" % (
        "%s-%s (n = %d)" % (fmt(min(r), 2), fmt(max(r), 2), len(r)) if r else "n/a")
    out += "- against V: k of abs(ΔU-) %s; k of ΔU+ %s\n" % (
        trend(x, [mean_of(s, "k_neg") for s in settings]), trend(x, [mean_of(s, "k_pos") for s in settings]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("report")
    ap.add_argument("--kind", required=True, choices=["grid", "controls", "volumes"])
    ap.add_argument("--group", nargs="+", help="only the settings of these plan groups")
    ap.add_argument("--coarse", help="controls: the report of `stats --campaign DIR --coarse-seconds 0.2 --json`")
    a = ap.parse_args(argv)
    if a.coarse and a.kind != "controls":
        ap.error("--coarse: only for --kind controls")
    try:
        report = load(a.report)
        if a.group:
            report = dict(report, settings=[s for s in report["settings"] if s.get("group") in a.group])
            if not report["settings"]:
                raise TableError("%s: no setting of the groups %s" % (a.report, ", ".join(a.group)))
        if a.kind == "grid":
            sys.stdout.write(grid(report, a.report))
        elif a.kind == "volumes":
            sys.stdout.write(volumes(report, a.report))
        else:
            sys.stdout.write(controls(report, a.report, load(a.coarse) if a.coarse else None))
    except TableError as e:
        print("campaign_tables.py: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
