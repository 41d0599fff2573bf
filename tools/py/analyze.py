#!/usr/bin/env python3
"""clogsim analyze DIR: the paper's figures and tables from a sweep folder.

Reads DIR/results.csv and the run folders DIR/runs/*/ (egress.csv, arches.jsonl) written by
`clogsim sweep`, and writes DIR/report.md and, for each engine E, in DIR/figures/ (PNG and SVG):

  E_flow      Q/Q_P (a) and Q_tilde/Q_P (b) vs r, one box plot per (r, chi) over realizations:
              box at the quartiles, line at the median, whiskers at the 0.065 % and 99.35 %
              quantiles, diamonds beyond them; horizontal lines at the pure system's quartiles;
              arrows at the r -> 0 limit Q/Q_P = 1/(1 - chi). (The paper's Fig. 2.)
  E_survival  P(dt >= tau) of the gaps between consecutive exits of original disks (cut where
              the clog rule fired: clogsim_data.py), pooled over realizations: (a) several chi at one r (default 0.4), (b) several r at one chi
              (default 0.4), with the pure system in both. (Fig. 4.)
  E_arches    (a) N_arch, arches removed per run, mean +- standard deviation over realizations,
              vs r; (b) added disks per removed arch vs r (all arches pooled; bars: standard
              deviation over realizations). (Fig. 5.)
  E_angles    the distribution function of the largest branch-vector angle of the removed
              arches (over their inner disks; core/arch_angles.hpp), for arches with and
              without added disks in mixed systems, and for the pure system.

Q_P is the median Q of the engine's pure-system runs (chi = 0, any r). Without them the flow
rates are shown in s^-1, not scaled. Exit status 2 for a missing DIR or no results, a damaged
results.csv or run file (named, with its line), or a survival panel's r or chi out of range.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clogsim_data as cd  # noqa: E402

# The paper's colours: chi = 0.2 blue, 0.4 orange; the pure system black.
CHI_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
               "tab:pink", "tab:olive", "tab:cyan"]
PURE_COLOUR = "black"


def chi_colour(chis_mixed, chi):
    if chi == 0.0:
        return PURE_COLOUR
    preferred = {0.2: "tab:blue", 0.4: "tab:orange"}
    if chi in preferred:
        return preferred[chi]
    others = [c for c in CHI_COLOURS if c not in preferred.values()]
    rest = [c for c in chis_mixed if c not in preferred]
    return others[rest.index(chi) % len(others)] if chi in rest else "tab:gray"


def nearest(values, target):
    return min(values, key=lambda v: (abs(v - target), v)) if values else None


def n_arch(run):
    if run.arches_removed is not None:
        return run.arches_removed
    return len(run.arches()) if run.folder else None


def integrity(run):
    """The run's summary.json "integrity" (escapes, max_overlap, max_outside), or None for
    runs written before clogsim recorded it."""
    if not run.folder:
        return None
    try:
        with open(os.path.join(run.folder, "summary.json"), encoding="utf-8") as f:
            return json.load(f).get("integrity")
    except (OSError, ValueError):
        return None


def added_in_arches(run):
    """Total added disks in the run's removed arches (results.csv, else arches.jsonl)."""
    # No arch removed: clogsim leaves added_per_arch empty (0 / 0), but the run adds 0 disks
    # and 0 arches to the sums, whether its folder is there or not.
    if run.arches_removed == 0:
        return 0
    if run.arches_removed is not None and math.isfinite(run.added_per_arch):
        return run.added_per_arch * run.arches_removed
    if run.folder:
        return sum(a.get("n_added", 0) for a in run.arches())
    return None


class Analysis:
    def __init__(self, directory, runs, r_focus, chi_focus, survival_chis):
        self.dir = directory
        self.runs = runs
        self.r_focus = r_focus
        self.chi_focus = chi_focus
        self.survival_chis = survival_chis
        self.figures_dir = os.path.join(directory, "figures")
        self.plt = cd.setup_matplotlib()
        self.engines = sorted({x.engine for x in runs})
        self.written = []

    # ------------------------------------------------------------------------------ per engine
    def engine_runs(self, engine):
        return [x for x in self.runs if x.engine == engine]

    def scale(self, engine):
        qp, _, n = cd.q_pure(self.runs, engine)
        return (qp, True) if n and math.isfinite(qp) and qp > 0 else (1.0, False)

    def unscaled_reason(self, engine):
        """Why the flow rates of `engine` are not divided by Q_P (None if they are): no pure run,
        or pure runs whose median Q is 0 (the pure system clogged for good) or unknown."""
        qp, _, n = cd.q_pure(self.runs, engine)
        if not n:
            return "no pure-system runs (chi = 0): Q_P is unknown"
        if math.isfinite(qp) and qp > 0:
            return None
        if not math.isfinite(qp):
            return f"none of the {n} pure-system runs (chi = 0) has a Q: Q_P is unknown"
        return f"Q_P = {cd.fmt_g(qp)} /s, the median Q of the {n} pure-system runs (chi = 0)"

    def mixed_grid(self, engine):
        mixed = [x for x in self.engine_runs(engine) if not x.pure]
        return sorted({x.r for x in mixed}), sorted({x.chi for x in mixed})

    def fig_flow(self, engine):
        plt = self.plt
        runs = self.engine_runs(engine)
        qp, scaled = self.scale(engine)
        rs, chis = self.mixed_grid(engine)
        pure = cd.pure_runs(self.runs, engine)
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
        spacing = min([b - a for a, b in zip(rs, rs[1:])] + [0.2])
        width = 0.7 * spacing / max(1, len(chis))
        for panel, (ax, attr, sym) in enumerate(zip(axes, ("Q", "Q_tilde"),
                                                    ("Q", r"\tilde{Q}"))):
            handles = []
            if pure:
                q25, q50, q75 = cd.quartiles([x.Q / qp for x in pure])
                h = ax.axhline(q50, color=PURE_COLOUR, lw=1.2, label="pure system: median")
                ax.axhline(q25, color="0.45", lw=1.0, ls="--")
                h2 = ax.axhline(q75, color="0.45", lw=1.0, ls="--",
                                label="pure system: quartiles")
                handles += [h, h2]
            for j, chi in enumerate(chis):
                colour = chi_colour(chis, chi)
                data, pos = [], []
                for r in rs:
                    vals = [getattr(x, attr) / qp for x in runs
                            if x.chi == chi and x.r == r and math.isfinite(getattr(x, attr))]
                    if vals:
                        data.append(vals)
                        pos.append(r + (j - (len(chis) - 1) / 2) * width)
                if not data:
                    continue
                bp = ax.bxp([cd.box_stats(v) for v in data], positions=pos,
                            widths=0.9 * width, patch_artist=True, manage_ticks=False,
                            flierprops=dict(marker="D", markersize=3.5,
                                            markerfacecolor=colour, markeredgecolor=colour),
                            medianprops=dict(color="black", lw=1.2),
                            boxprops=dict(facecolor=colour, alpha=0.55, edgecolor=colour),
                            whiskerprops=dict(color=colour), capprops=dict(color=colour))
                bp["boxes"][0].set_label(rf"$\chi = {chi:g}$")
                handles.append(bp["boxes"][0])
                if panel == 0 and scaled and chi < 1:
                    y = 1.0 / (1.0 - chi)
                    ax.annotate("", xy=(0.0, y), xytext=(0.08 * max(rs + [1.0]), y),
                                arrowprops=dict(arrowstyle="->", color=colour, lw=1.6),
                                annotation_clip=False)
            if panel == 0 and scaled and chis:
                from matplotlib.lines import Line2D
                handles.append(Line2D([], [], color="0.3", marker=r"$\leftarrow$", ls="none",
                                      markersize=12,
                                      label=r"$r \to 0$ limit $Q_P/(1-\chi)$"))
            ax.set_xlabel(r"size ratio $r = r_a / r_o$")
            ax.set_ylabel(rf"${sym} / Q_P$" if scaled else rf"${sym}$ [s$^{{-1}}$]")
            ax.set_title(f"({'ab'[panel]}) " + ("total flow rate" if panel == 0
                                                else "flow rate of the original disks"))
            ax.set_xlim(0.0, max(rs + [1.0]) + spacing / 2)
            if rs:
                ax.set_xticks(rs)
                ax.set_xticklabels([cd.fmt_g(r) for r in rs])
            ax.grid(alpha=0.25)
            if handles:
                ax.legend(handles=handles, loc="best", frameon=False)
        note = (rf"$Q_P = {qp:.3f}$ s$^{{-1}}$ (median over {len(pure)} pure runs)" if scaled
                else f"not scaled: {self.unscaled_reason(engine)}")
        fig.suptitle(f"{engine}: flow rates vs size ratio; {note}", fontsize=10)
        fig.tight_layout()
        self.written += cd.save_figure(fig, self.figures_dir, f"{engine}_flow")

    def pooled_gaps(self, runs):
        import numpy as np
        parts = [x.gaps() for x in runs if x.folder]
        return np.concatenate(parts) if parts else np.zeros(0)

    def survival_sets(self, engine):
        """[(title, [(label, colour, gaps)])] for the two panels."""
        runs = self.engine_runs(engine)
        pure = cd.pure_runs(self.runs, engine)
        rs, chis = self.mixed_grid(engine)
        panels = []
        r0 = nearest(rs, self.r_focus)
        curves = []
        if pure:
            curves.append(("pure system", PURE_COLOUR, self.pooled_gaps(pure)))
        if r0 is not None:
            for chi in sorted({nearest(chis, c) for c in self.survival_chis if c > 0}):
                sel = [x for x in runs if x.r == r0 and x.chi == chi]
                if sel:
                    curves.append((rf"$\chi = {chi:g}$", chi_colour(chis, chi),
                                   self.pooled_gaps(sel)))
        panels.append((rf"(a) $r = {r0:g}$" if r0 is not None else "(a)", curves))
        chi0 = nearest(chis, self.chi_focus)
        curves = []
        if pure:
            curves.append(("pure system", PURE_COLOUR, self.pooled_gaps(pure)))
        if chi0 is not None:
            import matplotlib
            cmap = matplotlib.colormaps["viridis"]
            rsel = [r for r in rs if any(x.r == r and x.chi == chi0 for x in runs)]
            for k, r in enumerate(rsel):
                sel = [x for x in runs if x.r == r and x.chi == chi0]
                curves.append((rf"$r = {r:g}$", cmap(k / max(1, len(rsel) - 1) * 0.9),
                               self.pooled_gaps(sel)))
        panels.append((rf"(b) $\chi = {chi0:g}$" if chi0 is not None else "(b)", curves))
        return panels

    def fig_survival(self, engine):
        plt = self.plt
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
        for ax, (title, curves) in zip(axes, self.survival_sets(engine)):
            drawn = 0
            for label, colour, gaps in curves:
                tau, p = cd.survival(gaps)
                if tau.size == 0:
                    continue
                ax.step(tau, p, where="pre", color=colour,
                        lw=1.8 if colour == PURE_COLOUR else 1.4,
                        label=f"{label} ({gaps.size} gaps)")
                drawn += 1
            ax.set_yscale("log")
            ax.set_xlabel(r"$\tau$ [s]")
            ax.set_title(title)
            ax.grid(alpha=0.25, which="both")
            if drawn:
                ax.legend(frameon=False)
            else:
                ax.text(0.5, 0.5, "no gaps between original exits", ha="center",
                        va="center", transform=ax.transAxes)
        axes[0].set_ylabel(r"$\tilde{P}(\Delta t \geq \tau)$")
        fig.suptitle(f"{engine}: survival of the time gaps between exits of original disks",
                     fontsize=10)
        fig.tight_layout()
        self.written += cd.save_figure(fig, self.figures_dir, f"{engine}_survival")

    def fig_arches(self, engine):
        plt = self.plt
        runs = self.engine_runs(engine)
        pure = cd.pure_runs(self.runs, engine)
        rs, chis = self.mixed_grid(engine)
        spacing = min([b - a for a, b in zip(rs, rs[1:])] + [0.2])
        fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
        ax = axes[0]
        if pure:
            m, sd = cd.mean_sd([n_arch(x) for x in pure])
            ax.axhline(m, color=PURE_COLOUR, lw=1.2, label="pure system (mean)")
            ax.axhspan(m - sd, m + sd, color="0.85", zorder=0, label=r"pure system $\pm$ sd")
        for j, chi in enumerate(chis):
            off = (j - (len(chis) - 1) / 2) * 0.12 * spacing
            pts = [(r, *cd.mean_sd([n_arch(x) for x in runs if x.r == r and x.chi == chi]))
                   for r in rs]
            pts = [p for p in pts if math.isfinite(p[1])]
            if pts:
                ax.errorbar([p[0] + off for p in pts], [p[1] for p in pts],
                            yerr=[p[2] for p in pts], marker="o", capsize=3,
                            color=chi_colour(chis, chi), label=rf"$\chi = {chi:g}$")
        ax.set_ylabel(r"$N_\mathrm{arch}$ (arches removed per run)")
        ax.set_title("(a) long-lasting arches")
        ax = axes[1]
        for j, chi in enumerate(chis):
            off = (j - (len(chis) - 1) / 2) * 0.12 * spacing
            xs, ys, es = [], [], []
            for r in rs:
                sel = [x for x in runs if x.r == r and x.chi == chi]
                arches = sum(n_arch(x) or 0 for x in sel)
                added = [added_in_arches(x) for x in sel]
                if arches == 0 or any(a is None for a in added):
                    continue
                per_run = [a / n_arch(x) for a, x in zip(added, sel) if n_arch(x)]
                xs.append(r + off)
                ys.append(sum(added) / arches)
                es.append(cd.mean_sd(per_run)[1])
            if xs:
                ax.errorbar(xs, ys, yerr=es, marker="s", capsize=3,
                            color=chi_colour(chis, chi), label=rf"$\chi = {chi:g}$")
        ax.set_ylabel(r"$N_a$ (added disks per removed arch)")
        ax.set_title("(b) added disks in the removed arches")
        for ax in axes:
            ax.set_xlabel(r"size ratio $r = r_a / r_o$")
            if rs:
                ax.set_xticks(rs)
                ax.set_xticklabels([cd.fmt_g(r) for r in rs])
            ax.set_xlim(0.0, max(rs + [1.0]) + spacing / 2)
            ax.set_ylim(bottom=0)
            ax.grid(alpha=0.25)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(frameon=False)
        fig.suptitle(f"{engine}: arches removed by the clog rule", fontsize=10)
        fig.tight_layout()
        self.written += cd.save_figure(fig, self.figures_dir, f"{engine}_arches")

    def angle_groups(self, engine):
        """{group: [largest inner angle of each removed arch]} (None where there is none)."""
        groups = {"pure system": [], "mixed, with added disks": [],
                  "mixed, without added disks": []}
        for x in self.engine_runs(engine):
            for a in x.arches():
                g = ("pure system" if x.pure else
                     "mixed, with added disks" if a.get("n_added", 0) > 0 else
                     "mixed, without added disks")
                groups[g].append(a.get("max_angle_deg"))
        return groups

    def fig_angles(self, engine):
        import numpy as np
        plt = self.plt
        groups = self.angle_groups(engine)
        fig, ax = plt.subplots(figsize=(6, 4.8))
        colours = {"pure system": PURE_COLOUR, "mixed, with added disks": "tab:orange",
                   "mixed, without added disks": "tab:blue"}
        drawn = 0
        for g, vals in groups.items():
            v = np.sort(np.array([x for x in vals if x is not None], dtype=float))
            if v.size == 0:
                continue
            weak = np.mean(v > cd.WEAK_ANGLE) * 100
            # The empirical distribution function, readable at any number of arches.
            ax.step(np.concatenate([[v[0]], v]), np.arange(v.size + 1) / v.size, where="post",
                    color=colours[g], lw=1.6,
                    label=f"{g}: {v.size} arches, {weak:.0f} % > {cd.WEAK_ANGLE:g}°")
            drawn += 1
        ax.axvline(cd.WEAK_ANGLE, color="0.4", ls=":", lw=1.2)
        ax.set_ylim(0, 1.02)
        if drawn:
            ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.16))
        else:
            ax.text(0.5, 0.5, "no branch-vector angles in arches.jsonl", ha="center",
                    va="center", transform=ax.transAxes)
        ax.set_xlabel(r"largest branch-vector angle $\theta$ of an arch [deg]")
        ax.set_ylabel(r"$P(\theta_\mathrm{max} \leq \theta)$")
        ax.set_title(f"{engine}: removed arches (inner disks; > 180° weak)", fontsize=10)
        ax.grid(alpha=0.25)
        fig.tight_layout()
        self.written += cd.save_figure(fig, self.figures_dir, f"{engine}_angles")

    # ---------------------------------------------------------------------------------- report
    def engine_report(self, engine):
        runs = self.engine_runs(engine)
        qp, (p25, p50, p75), n_pure = cd.q_pure(self.runs, engine)
        why = self.unscaled_reason(engine)
        scaled = why is None
        out = [f"## Engine `{engine}`", ""]
        if scaled:
            out += [f"Pure system (chi = 0, {n_pure} realizations): **Q_P = {cd.fmt(qp)} /s** "
                    f"(quartiles {cd.fmt(p25)}, {cd.fmt(p75)}; the paper: 1.57 /s).", ""]
        else:
            out += [f"{why[0].upper() + why[1:]}; ratios are not given.", ""]
        out += ["### Flow rates and arches", "",
                "Per (r, chi), over realizations: medians and quartiles (25 %, 75 %) of Q and "
                "Q_tilde [1/s], their medians divided by Q_P, N_arch (arches removed per run) "
                "mean ± sample standard deviation, and added disks per removed arch (all "
                "arches pooled). Pure-system rows (chi = 0) are the same system at every r.", "",
                "| r | chi | runs | median Q | Q 25 % | Q 75 % | Q/Q_P | median Q_tilde "
                "| Q_tilde 25 % | Q_tilde 75 % | Q_tilde/Q_P | N_arch | added per arch |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for (chi, r), sel in cd.group(runs, "chi", "r").items():
            q = cd.quartiles([x.Q for x in sel])
            qt = cd.quartiles([x.Q_tilde for x in sel])
            m, sd = cd.mean_sd([n_arch(x) for x in sel])
            arches = sum(n_arch(x) or 0 for x in sel)
            added = [added_in_arches(x) for x in sel]
            per_arch = (sum(added) / arches if arches and all(a is not None for a in added)
                        else math.nan)
            out.append(
                f"| {cd.fmt_g(r)} | {cd.fmt_g(chi)} | {len(sel)} | {cd.fmt(q[1])} | "
                f"{cd.fmt(q[0])} | {cd.fmt(q[2])} | {cd.fmt(q[1] / qp if scaled else None, 3)} | "
                f"{cd.fmt(qt[1])} | {cd.fmt(qt[0])} | {cd.fmt(qt[2])} | "
                f"{cd.fmt(qt[1] / qp if scaled else None, 3)} | "
                f"{cd.fmt(m, 2)} ± {cd.fmt(sd, 2)} | {cd.fmt(per_arch, 3)} |")
        out += ["", "### Gaps between exits of original disks", "",
                "| r | chi | gaps (pooled) | mean gap [s] | P(dt >= 1 s) | P(dt >= 5 s) | "
                "longest [s] |", "|---|---|---|---|---|---|---|"]
        for (chi, r), sel in cd.group(runs, "chi", "r").items():
            g = self.pooled_gaps(sel)
            if g.size:
                out.append(f"| {cd.fmt_g(r)} | {cd.fmt_g(chi)} | {g.size} | "
                           f"{cd.fmt(float(g.mean()))} | {cd.fmt(float((g >= 1).mean()))} | "
                           f"{cd.fmt(float((g >= 5).mean()))} | {cd.fmt(float(g.max()), 3)} |")
            else:
                out.append(f"| {cd.fmt_g(r)} | {cd.fmt_g(chi)} | 0 | - | - | - | - |")
        out += ["", "### Largest branch-vector angle of the removed arches", "",
                "theta: at each inner disk of an arch (not the two that touch the walls), the "
                "angle swept counter-clockwise from the branch vector towards its left "
                "neighbour to the one towards its right neighbour, i.e. through the downward "
                "direction, on the aperture side; an arch is weak when its largest theta "
                "exceeds 180° (core/arch_angles.hpp).", "",
                "| arches | count | with an angle | median largest angle [deg] | weak (> 180°) |",
                "|---|---|---|---|---|"]
        for g, vals in self.angle_groups(engine).items():
            v = [x for x in vals if x is not None]
            weak = sum(x > cd.WEAK_ANGLE for x in v)
            out.append(f"| {g} | {len(vals)} | {len(v)} | {cd.fmt(cd.median(v), 1)} | "
                       f"{weak} ({cd.fmt(100 * weak / len(v) if v else None, 0)} %) |")
        out += ["", "### Integrity", "",
                "What the engine got wrong, from each run's summary.json \"integrity\" "
                "(core/integrity.hpp): escapes (disks that crossed the exit line outside the "
                "aperture, not counted as flow), the deepest disk-disk overlap relative to the "
                "smaller radius and the most disks outside the container at once, checked "
                "every simulated second and at every clog. Runs written before these checks "
                "existed are not counted.", "",
                "| r | chi | runs checked | escapes (all runs) | deepest overlap (max, median "
                "over runs) | most disks outside |", "|---|---|---|---|---|---|"]
        for (chi, r), sel in cd.group(runs, "chi", "r").items():
            found = [i for i in (integrity(x) for x in sel) if i]
            if not found:
                out.append(f"| {cd.fmt_g(r)} | {cd.fmt_g(chi)} | 0 | - | - | - |")
                continue
            overlaps = [i["max_overlap"] for i in found]
            out.append(f"| {cd.fmt_g(r)} | {cd.fmt_g(chi)} | {len(found)} | "
                       f"{sum(i['escapes'] for i in found)} | {cd.fmt(max(overlaps), 3)}, "
                       f"{cd.fmt(cd.median(overlaps), 3)} | "
                       f"{max(i['max_outside'] for i in found)} |")
        out += ["", "### Figures", ""]
        for name, caption in (
                ("flow", "Q/Q_P (a) and Q_tilde/Q_P (b) vs r: boxes at the quartiles, whiskers "
                 "at the 0.065 % and 99.35 % quantiles, diamonds beyond; lines: the pure "
                 "system's quartiles; arrows: the r -> 0 limit Q_P/(1 - chi)."),
                ("survival", "Survival function of the gaps between exits of original disks, "
                 "pooled over realizations: (a) several chi at r = "
                 f"{cd.fmt_g(self.r_focus)}, (b) several r at chi = {cd.fmt_g(self.chi_focus)} "
                 "(the nearest values in the sweep)."),
                ("arches", "N_arch (mean ± sd over realizations) and added disks per removed "
                 "arch vs r."),
                ("angles", "Distribution function of the largest branch-vector angle (inner "
                 "disks) of the removed arches: mixed systems with and without added disks in "
                 "the arch, and the pure system; dotted: 180°.")):
            out += [f"![{engine} {name}](figures/{engine}_{name}.png)", "",
                    f"*{caption}* ([SVG](figures/{engine}_{name}.svg))", ""]
        return out

    def report(self):
        lines = ["# clogsim sweep analysis", "",
                 f"Sweep folder: `{os.path.abspath(self.dir)}`; {len(self.runs)} runs in "
                 f"results.csv; engines: {', '.join(self.engines)}.", ""]
        lines += cd.lacking_note(self.runs)
        lines += ["Q = all exits / duration, Q_tilde = exits of original disks / duration; "
                  "Q_P = median Q of the pure system (chi = 0, all its runs, whatever r). "
                  "Quantiles are linear interpolations between order statistics. Gaps are the "
                  "time lapses between consecutive exits of original disks within a run, cut "
                  "where the 5 s clog rule fired (the removal ends a clog, as in the paper), "
                  "pooled over realizations; P(dt >= tau) is their empirical survival "
                  "function.", ""]
        for engine in self.engines:
            lines += self.engine_report(engine)
        path = os.path.join(self.dir, "report.md")
        with open(path + ".tmp", "w") as f:
            f.write("\n".join(lines).rstrip() + "\n")
        os.replace(path + ".tmp", path)
        self.written.append(path)

    def run(self):
        for engine in self.engines:
            self.fig_flow(engine)
            self.fig_survival(engine)
            self.fig_arches(engine)
            self.fig_angles(engine)
        self.report()


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="clogsim analyze",
        description="Figures (PNG + SVG in DIR/figures/) and DIR/report.md from a sweep folder "
                    "written by `clogsim sweep`: flow rates vs r as box plots (whiskers at the "
                    "0.065 % and 99.35 % quantiles), survival functions of the gaps between "
                    "exits of original disks, N_arch and added disks per arch vs r, and the "
                    "largest branch-vector angles of the removed arches.",
        epilog="Exit status: 0 done, 2 bad arguments or nothing to analyse.")
    p.add_argument("dir", metavar="DIR", help="sweep output folder (holds results.csv, runs/)")
    p.add_argument("--engine", action="append", metavar="NAME",
                   help="analyse only this engine (repeatable; default: all in results.csv)")
    p.add_argument("--survival-r", type=float, default=0.4, metavar="R",
                   help="size ratio of the survival panel (a) (default 0.4; the nearest r in "
                        "the sweep is used)")
    p.add_argument("--survival-chi", default="0,0.2,0.4", metavar="LIST",
                   help="mixing ratios of the survival panel (a) (default 0,0.2,0.4)")
    p.add_argument("--chi", type=float, default=0.4, metavar="CHI",
                   help="mixing ratio of the survival panel (b) (default 0.4)")
    args = p.parse_args(argv)
    try:
        args.survival_chi = cd.parse_float_list(args.survival_chi, "--survival-chi")
    except ValueError as e:
        p.error(str(e))
    # The ranges of experiment.size_ratio and experiment.mixing_ratio: outside them (or NaN) the
    # nearest r or chi of the sweep was picked all the same, under a caption naming the nonsense.
    if not 0 < args.survival_r <= 1:
        p.error(f"--survival-r {args.survival_r:g}: a size ratio in (0, 1]")
    for name, chis in (("--chi", [args.chi]), ("--survival-chi", args.survival_chi)):
        if bad := [c for c in chis if not 0 <= c < 1]:
            p.error(f"{name} {cd.fmt_g(bad[0])}: a mixing ratio in [0, 1)")
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        runs = cd.load_sweep(args.dir)
        if args.engine:
            unknown = sorted(set(args.engine) - {x.engine for x in runs})
            if unknown:
                raise cd.DataError(f"{args.dir}: no results for engine(s) {', '.join(unknown)}")
            runs = [x for x in runs if x.engine in args.engine]
        a = Analysis(args.dir, runs, args.survival_r, args.chi, args.survival_chi)
        a.run()  # (reads every run's arches.jsonl)
    except cd.DataError as e:
        sys.stderr.write(f"clogsim analyze: {e}\n")
        return 2
    print(f"clogsim analyze: {len(runs)} runs, engines {', '.join(a.engines)}; wrote "
          f"{os.path.join(args.dir, 'report.md')} and {len(a.written) - 1} figure files in "
          f"{a.figures_dir}")
    return 0


if __name__ == "__main__":
    cd.ensure_scientific_python(__file__)
    sys.exit(main())
