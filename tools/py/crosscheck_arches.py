"""The removed arches of two engines side by side, for `clogsim crosscheck` (crosscheck.py).

Per configuration (r, chi) and engine, from the arches.jsonl of every run with a folder (the
found arches only, clogsim_data.read_arches): how many, the disks per arch (mean), the largest
branch-vector angle theta_max of each arch that has inner disks (quartiles; core/arch_angles.hpp
defines the angle, on the aperture side), the share of weak arches (theta_max > 180 degrees),
and a two-sample Kolmogorov-Smirnov test on theta_max. This describes the arches; it is not part
of the verdict, which is about the flow (crosscheck.py)."""

from __future__ import annotations

import math

import clogsim_data as cd


def arch_stats(runs):
    """{n, disks_per_arch, angles (numpy array of theta_max), weak_share} over the runs' arches."""
    import numpy as np
    arches = [a for x in runs if x.folder for a in x.arches()]
    sizes = [len(a.get("disks", [])) for a in arches]
    angles = np.array([a["max_angle_deg"] for a in arches
                       if a.get("max_angle_deg") is not None], dtype=float)
    return {
        "n": len(arches),
        "disks_per_arch": float(np.mean(sizes)) if sizes else math.nan,
        "angles": angles,
        "weak_share": float(np.mean(angles > cd.WEAK_ANGLE)) if angles.size else math.nan,
    }


def compare_arches(a_runs, b_runs):
    """arch_stats of both sides and the KS test on theta_max (None if a side has no angle)."""
    from scipy import stats
    a, b = arch_stats(a_runs), arch_stats(b_runs)
    ks = (stats.ks_2samp(a["angles"], b["angles"])
          if a["angles"].size and b["angles"].size else None)
    return {"a": a, "b": b, "ks": ks}


def _angle_cell(s):
    lo, mid, hi = cd.quartiles(s["angles"])
    return f"{cd.fmt(mid, 1)} [{cd.fmt(lo, 1)}, {cd.fmt(hi, 1)}]"


def _share(s):
    return "-" if not math.isfinite(s["weak_share"]) else f"{100 * s['weak_share']:.0f} %"


def section(runs, engines, configs):
    """(Markdown lines, {(r, chi): compare_arches}) for the configurations where both engines have
    runs; configurations without any arch on either side are left out."""
    ea, eb = engines
    results = {}
    for r, chi in configs:
        sel = [[x for x in runs if x.engine == e and x.r == r and x.chi == chi] for e in engines]
        if all(sel):
            res = compare_arches(*sel)
            if res["a"]["n"] or res["b"]["n"]:
                results[(r, chi)] = res
    lines = ["## Arches side by side", "",
             "The removed arches found in the runs' arches.jsonl: how many, disks per arch, the "
             "largest branch-vector angle theta_max of each arch with inner disks (median "
             "[quartiles], degrees), the share of weak arches "
             f"(theta_max > {cd.WEAK_ANGLE:g}°), and "
             "a two-sample Kolmogorov-Smirnov test on theta_max (scipy.stats.ks_2samp, "
             "two-sided). Descriptive: not part of the verdict.", ""]
    if not results:
        return lines + ["(No removed arches in these runs.)", ""], results
    lines += [f"| r | chi | arches {ea} / {eb} | disks per arch {ea} / {eb} | "
              f"theta_max {ea} | theta_max {eb} | weak {ea} / {eb} | KS D, p (theta_max) |",
              "|---|---|---|---|---|---|---|---|"]
    for (r, chi), res in results.items():
        a, b = res["a"], res["b"]
        ks = (f"{res['ks'].statistic:.3f}, {res['ks'].pvalue:.3g}" if res["ks"] is not None
              else "-")
        lines.append(f"| {r:g} | {chi:g} | {a['n']} / {b['n']} | "
                     f"{cd.fmt(a['disks_per_arch'], 2)} / {cd.fmt(b['disks_per_arch'], 2)} | "
                     f"{_angle_cell(a)} | {_angle_cell(b)} | {_share(a)} / {_share(b)} | {ks} |")
    return lines + [""], results


def figure(results, engines, figures_dir, colours, styles):
    """Distribution functions of theta_max, both engines overlaid, one panel per configuration;
    the two paths written (crosscheck_arch_angles.{png,svg}), or [] without results."""
    import numpy as np
    if not results:
        return []
    fig, axes = cd.panel_grid(len(results))
    for ax, ((r, chi), res) in zip(axes, results.items()):
        for k, (side, engine) in enumerate(zip(("a", "b"), engines)):
            v = np.sort(res[side]["angles"])
            if v.size:
                ax.step(np.concatenate([[v[0]], v]), np.arange(v.size + 1) / v.size,
                        where="post", color=colours[k], ls=styles[k],
                        label=f"{engine} ({v.size} arches)")
        ax.axvline(cd.WEAK_ANGLE, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel(r"$\theta$ [deg]")
        ax.set_ylabel(r"$P(\theta_\mathrm{max} \leq \theta)$")
        title = rf"$r = {r:g}$, $\chi = {chi:g}$"
        if res["ks"] is not None:
            title += f"  (KS p = {res['ks'].pvalue:.2g})"
        ax.set_title(title, fontsize=10)
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.25)
        ax.legend(frameon=False, loc="upper left")
    fig.suptitle("Removed arches: distribution of the largest inner angle (> 180°: weak), "
                 + " vs ".join(engines), fontsize=10)
    fig.tight_layout()
    return cd.save_figure(fig, figures_dir, "crosscheck_arch_angles")
