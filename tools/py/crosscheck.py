#!/usr/bin/env python3
"""clogsim crosscheck: the same sweep on both engines, and a statistical comparison.

    clogsim crosscheck --r LIST --chi LIST --realizations N --out DIR
                       [--duration S] [--jobs N] [--set section.key=value ...]
    clogsim crosscheck --report-only --out DIR [--with SWEEP_DIR ...]

1. Writes DIR/crosscheck.ini, a sweep config ([sweep] engines = box2d, edmd, size_ratios,
   mixing_ratios, realizations, base_seed; [run] duration; every --set as [section] key =
   value) and runs `$CLOGSIM_BIN sweep DIR/crosscheck.ini --out DIR --jobs N`. The sweep is
   resumable: running the same command again finishes what is missing. A DIR that holds a
   crosscheck.ini with other settings is refused; one the sweep refused is not kept.
2. Writes DIR/crosscheck.md and DIR/figures/crosscheck_survival.{png,svg}: for each
   configuration (r, chi), for each engine the median Q_tilde with a percentile-bootstrap 95 %
   interval (10000 resamples, numpy default_rng seeded with 20120815), the Mann-Whitney U test
   on the per-realization Q_tilde (two-sided), the two-sample Kolmogorov-Smirnov test on the
   gaps between consecutive exits of original disks (cut at the clog rule) pooled over
   realizations (two-sided),
   N_arch side by side, and one verdict:

       differ  if the Mann-Whitney p < 0.01, or the two bootstrap intervals do not overlap, or
               the Kolmogorov-Smirnov p < 0.01;
       agree   otherwise.

   (The gaps of one run are not independent, clogs come in bursts, so the KS p-value is
   optimistic; with thousands of gaps it also flags small differences. It is part of the
   verdict because the survival function is one of the paper's results.) Then the paper's
   headline numbers beside ours, what ends the clogs (crosscheck_clogs.py: the share of clogs
   of 1 s the kicks break, the removals that let originals out and how many leave per removal),
   and the removed arches side by side (crosscheck_arches.py: disks per arch, the largest
   branch-vector angle, weak arches; DIR/figures/crosscheck_arch_angles.{png,svg}).
3. --with SWEEP_DIR adds the finished runs of another sweep folder to the report (for example
   the event-driven realizations of a sweep of its own, which take hours each): refused unless
   its sweep.ini has the same settings but the engines' own, every seed is the same for the
   same (r, chi, realization), and no run is in two folders.

Exit status: 0 done, 2 bad arguments or nothing to compare, the sweep's status if it failed,
130 if interrupted.
"""

from __future__ import annotations

import argparse
import collections
import itertools
import math
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import clogsim_data as cd  # noqa: E402
import crosscheck_arches  # noqa: E402
import crosscheck_clogs  # noqa: E402

ALPHA_MW = 0.01
ALPHA_KS = 0.01
MIN_REALIZATIONS = 3  # per engine and configuration, for a verdict that is not "preliminary"
CONFIG_NAME = "crosscheck.ini"
REPORT_NAME = "crosscheck.md"
ENGINE_COLOURS = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
ENGINE_STYLES = ["-", "--", "-.", ":"]


class UsageError(Exception):
    pass


# ------------------------------------------------------------------------------- sweep config

def parse_sets(items):
    """['section.key=value', ...] -> {section: {key: value}}; UsageError when malformed."""
    out = {}
    for item in items or []:
        name, eq, value = item.partition("=")
        section, dot, k = name.strip().partition(".")
        if not eq or not dot or not section or not k.strip():
            raise UsageError(f"--set {item}: expected section.key=value")
        if section == "sweep":
            raise UsageError(f"--set {item}: the [sweep] section is set by --r, --chi, "
                             "--realizations and --engines")
        out.setdefault(section, {})[k.strip()] = value.strip()
    return out


def sweep_config(args) -> str:
    sections = {"run": {}}
    if args.duration is not None:
        sections["run"]["duration"] = f"{args.duration:g}"
    for section, values in parse_sets(args.set).items():
        sections.setdefault(section, {}).update(values)
    lines = ["# Written by clogsim crosscheck: the same sweep on every engine.", "[sweep]",
             f"engines = {', '.join(args.engines)}",
             f"size_ratios = {', '.join(cd.fmt_g(r) for r in args.r)}",
             f"mixing_ratios = {', '.join(cd.fmt_g(c) for c in args.chi)}",
             f"realizations = {args.realizations}",
             f"base_seed = {args.base_seed}"]
    for section, values in sections.items():
        if not values:
            continue
        lines += ["", f"[{section}]"] + [f"{k} = {v}" for k, v in values.items()]
    return "\n".join(lines) + "\n"


def write_config(out_dir: str, text: str) -> str:
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, CONFIG_NAME)
    if os.path.exists(path):
        with open(path) as f:
            old = f.read()
        if old != text:
            raise UsageError(f"{path} exists with other settings; resume with the same "
                             "arguments, or choose another --out")
        return path
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
    return path


def sweep_once_accepted(out_dir: str, text: str, jobs: int) -> int:
    """Runs the sweep of config `text` into out_dir; its status. Only clogsim can check the
    settings (the --set values), and the sweep checks the whole config before it writes anything
    (DIR/sweep.ini first). So a crosscheck.ini new to out_dir stands only once the sweep has
    accepted it: one the sweep refused (status 2, no sweep.ini) or could not be started for is
    removed, with out_dir if this call made it, so that the corrected command is not refused as
    "other settings"."""
    binary = clogsim_binary()
    path = os.path.join(out_dir, CONFIG_NAME)
    made_dir, fresh = not os.path.exists(out_dir), not os.path.exists(path)
    accepted = False
    try:
        status = run_sweep(binary, write_config(out_dir, text), out_dir, jobs)
        accepted = status != 2 or os.path.exists(os.path.join(out_dir, "sweep.ini"))
        return status
    finally:
        if fresh and not accepted and os.path.exists(path):
            os.remove(path)
            if made_dir:
                try:
                    os.rmdir(out_dir)
                except OSError:  # (not empty: something else is there now)
                    pass


def clogsim_binary() -> str:
    binary = os.environ.get("CLOGSIM_BIN")
    if not binary:
        raise UsageError("CLOGSIM_BIN is not set: run this as `clogsim crosscheck ...`")
    return binary


def run_sweep(binary: str, config: str, out_dir: str, jobs: int) -> int:
    cmd = [binary, "sweep", config, "--out", out_dir, "--jobs", str(jobs)]
    print("clogsim crosscheck: " + " ".join(cmd), flush=True)
    try:
        return subprocess.call(cmd)
    except KeyboardInterrupt:
        return 130
    except OSError as e:
        raise UsageError(f"cannot run {binary}: {e}") from None


# ------------------------------------------------------------------------------------ the report

def compare(a_runs, b_runs, resamples, seed):
    """Statistics of one configuration for two engines (lists of cd.Run)."""
    import numpy as np
    from scipy import stats
    res = {}
    for side, runs in (("a", a_runs), ("b", b_runs)):
        qt = np.array([x.Q_tilde for x in runs if math.isfinite(x.Q_tilde)])
        gaps = [x.gaps() for x in runs if x.folder]
        res[side] = {
            "n": len(runs),
            "qt": qt,
            "median": cd.median(qt),
            "ci": cd.bootstrap_median_ci(qt, resamples=resamples, seed=seed),
            "median_q": cd.median([x.Q for x in runs]),
            "n_arch": cd.mean_sd([x.arches_removed for x in runs]),
            "gaps": np.concatenate(gaps) if gaps else np.zeros(0),
        }
    a, b = res["a"], res["b"]
    res["mw"] = mann_whitney(a["qt"], b["qt"]) if a["qt"].size and b["qt"].size else None
    res["ks"] = (stats.ks_2samp(a["gaps"], b["gaps"])
                 if a["gaps"].size and b["gaps"].size else None)
    reasons = []
    if res["mw"] is not None and res["mw"].pvalue < ALPHA_MW:
        reasons.append(f"Mann-Whitney p = {res['mw'].pvalue:.2g} < {ALPHA_MW:g}")
    (alo, ahi), (blo, bhi) = a["ci"], b["ci"]
    if all(math.isfinite(v) for v in (alo, ahi, blo, bhi)) and (ahi < blo or bhi < alo):
        reasons.append("the 95 % intervals of the median Q_tilde do not overlap")
    if res["ks"] is not None and res["ks"].pvalue < ALPHA_KS:
        reasons.append(f"Kolmogorov-Smirnov p = {res['ks'].pvalue:.2g} < {ALPHA_KS:g}")
    res["verdict"] = "differ" if reasons else "agree"
    res["preliminary"] = min(a["n"], b["n"]) < MIN_REALIZATIONS
    if not reasons:
        if res["mw"] is not None:
            reasons.append(f"Mann-Whitney p = {res['mw'].pvalue:.2g}")
        reasons.append("the intervals overlap")
        if res["ks"] is not None:
            reasons.append(f"Kolmogorov-Smirnov p = {res['ks'].pvalue:.2g}")
    res["reasons"] = reasons
    res["mw_min_p"] = smallest_mw_p(a["qt"].size, b["qt"].size)
    return res


# Up to this many ways of splitting the pooled values into the two samples, the Mann-Whitney p
# is exact: every split is enumerated (U with mid-ranks, so ties are handled too); beyond it,
# scipy's normal approximation. scipy's own choice (method="auto") is exact only when a sample
# has fewer than 8 values and there are no ties: for 8 values all above 10 others, one pair of
# them equal, it gives 4.5e-4 where the exact p is 2 / C(18, 8) = 4.6e-5.
MW_EXACT_MAX_SPLITS = 200_000
MannWhitney = collections.namedtuple("MannWhitney", "statistic pvalue")


def mann_whitney(x, y):
    """Two-sided Mann-Whitney U test: MannWhitney(U of x, p). Exact (all splits enumerated) when
    C(n1 + n2, n1) <= MW_EXACT_MAX_SPLITS, otherwise the normal approximation with tie and
    continuity corrections."""
    import numpy as np
    from scipy import stats
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    asymptotic = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic")
    if math.comb(x.size + y.size, x.size) > MW_EXACT_MAX_SPLITS:
        return MannWhitney(float(asymptotic.statistic), float(asymptotic.pvalue))
    ranks = stats.rankdata(np.concatenate([x, y]))
    splits = np.array(list(itertools.combinations(range(ranks.size), x.size)))
    u = ranks[splits].sum(axis=1) - x.size * (x.size + 1) / 2.0
    centre = x.size * y.size / 2.0
    observed = abs(float(asymptotic.statistic) - centre)
    # U is a multiple of 1/2 (mid-ranks): the comparison is exact in floating point
    p = float(np.mean(np.abs(u - centre) >= observed))
    return MannWhitney(float(asymptotic.statistic), p)


SignedRank = collections.namedtuple("SignedRank", "statistic pvalue")


def signed_rank(x, y):
    """Two-sided Wilcoxon signed-rank test of the paired differences y - x: (T, p), T the sum of
    the mid-ranks of |difference| over the positive differences, zero differences dropped
    (Wilcoxon's convention), p exact: every sign pattern of the nonzero differences is
    enumerated, so ties are handled too (up to 20 pairs; more are refused). p is nan when every
    difference is zero. The differences are rounded to 1e-9 first: the rates 135/150 - 0 and
    136/150 - 1/150 differ in their last bits (0.9000000000000004, 0.8999999999999995) and lost
    their tie."""
    import numpy as np
    from scipy import stats
    d = np.round(np.asarray(y, dtype=float) - np.asarray(x, dtype=float), 9)
    d = d[d != 0.0]
    if d.size > 20:
        raise ValueError(f"signed_rank: {d.size} nonzero differences, at most 20 are enumerated")
    if d.size == 0:
        return SignedRank(0.0, math.nan)
    ranks = stats.rankdata(np.abs(d))
    t = float(ranks[d > 0].sum())
    centre = ranks.sum() / 2.0
    signs = (np.arange(2 ** d.size)[:, None] >> np.arange(d.size)) & 1
    # ranks are multiples of 1/2: these sums and the comparison are exact in floating point
    p = float(np.mean(np.abs(signs @ ranks - centre) >= abs(t - centre)))
    return SignedRank(t, p)


def smallest_mw_p(n1: int, n2: int) -> float:
    """The smallest two-sided p-value of the exact Mann-Whitney test with n1 and n2 values and
    no ties: 2 / C(n1 + n2, n1)."""
    if n1 == 0 or n2 == 0:
        return math.nan
    return min(1.0, 2.0 / math.comb(n1 + n2, n1))


def headline_rows(runs, engines):
    """[(quantity, paper, [ours per engine])] of the paper's headline numbers."""
    def med(engine, attr, r=None, chi=None):
        sel = [x for x in runs if x.engine == engine and (chi is None or x.chi == chi)
               and (r is None or x.r == r)]
        return cd.median([getattr(x, attr) for x in sel]) if sel else math.nan

    qps = {e: cd.q_pure(runs, e)[0] for e in engines}
    rows = [("Q_P [1/s] (median Q, chi = 0)", "≈ 1.57",
             [cd.fmt(qps[e], 3) for e in engines])]

    def ratio(e, attr, r, chi):
        v = med(e, attr, r, chi)
        return cd.fmt(v / qps[e], 3) if math.isfinite(v) and math.isfinite(qps[e]) else "-"

    rows.append(("Q_tilde/Q_P at r = 0.4, chi = 0.4 (the optimum)", "≈ 1.5",
                 [ratio(e, "Q_tilde", 0.4, 0.4) for e in engines]))
    chis = sorted({x.chi for x in runs if x.chi > 0 and x.r == 1.0})
    for chi in chis or [0.4]:
        rows.append((f"Q/Q_P at r = 1, chi = {chi:g}", "→ 1",
                     [ratio(e, "Q", 1.0, chi) for e in engines]))
        rows.append((f"Q_tilde/Q_P at r = 1, chi = {chi:g}", f"= 1 - chi = {1 - chi:g}",
                     [ratio(e, "Q_tilde", 1.0, chi) for e in engines]))
    return rows


def survival_figure(results, engines, figures_dir, runs):
    """One panel per configuration; where only one engine has runs (incomplete), its curve."""
    import numpy as np
    fig, axes = cd.panel_grid(len(results))
    for ax, ((r, chi), res) in zip(axes, results.items()):
        drawn = 0
        for k, (side, engine) in enumerate(zip(("a", "b"), engines)):
            if res is not None:
                gaps = res[side]["gaps"]
            else:
                own = [x.gaps() for x in runs
                       if x.engine == engine and x.r == r and x.chi == chi and x.folder]
                gaps = np.concatenate(own) if own else np.zeros(0)
            tau, p = cd.survival(gaps)
            if tau.size:
                ax.step(tau, p, where="pre", color=ENGINE_COLOURS[k], ls=ENGINE_STYLES[k],
                        label=f"{engine} ({gaps.size} gaps)")
                drawn += 1
        ax.set_yscale("log")
        ax.set_xlabel(r"$\tau$ [s]")
        ax.set_ylabel(r"$\tilde{P}(\Delta t \geq \tau)$")
        title = rf"$r = {r:g}$, $\chi = {chi:g}$"
        if res is not None and res["ks"] is not None:
            title += f"  (KS p = {res['ks'].pvalue:.2g})"
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.25, which="both")
        if drawn:
            ax.legend(frameon=False)
        else:
            ax.text(0.5, 0.5, "no gaps", ha="center", va="center", transform=ax.transAxes)
    fig.suptitle("Survival of the gaps between exits of original disks: "
                 + " vs ".join(engines), fontsize=10)
    fig.tight_layout()
    return cd.save_figure(fig, figures_dir, "crosscheck_survival")


ENGINES = cd.ENGINES


def read_sweep_ini(directory):
    """The parsed directory/sweep.ini (the resolved config a sweep writes), or None."""
    import configparser
    path = os.path.join(directory, "sweep.ini")
    if not os.path.isfile(path):
        return None
    ini = configparser.ConfigParser(comment_prefixes=("#",), inline_comment_prefixes=None)
    try:
        ini.read(path)
    except configparser.Error as e:
        raise cd.DataError(f"{path} cannot be read: {e}") from None
    return ini


def sweep_settings(directory):
    """{section.key: value} of directory/sweep.ini without the per-sweep [sweep] section and the
    engines' own sections; None if there is none."""
    ini = read_sweep_ini(directory)
    if ini is None:
        return None
    return {f"{sec}.{k}": v.strip() for sec in ini.sections()
            if sec not in ("sweep",) + ENGINES for k, v in ini[sec].items()}


def engine_settings(directory):
    """{engine: {section.key: value}}: the own settings of each engine that directory/sweep.ini
    runs (its [sweep] engines); {} if there is no sweep.ini."""
    ini = read_sweep_ini(directory)
    if ini is None or not ini.has_section("sweep"):
        return {}
    runs = {e.strip() for e in ini["sweep"].get("engines", "").split(",")}
    return {e: {f"{e}.{k}": v.strip() for k, v in ini[e].items()}
            for e in ENGINES if e in runs and ini.has_section(e)}


def first_difference(a, b):
    """The first key named by both settings dicts whose values differ, or None (a key only one
    names is skipped: an older clogsim wrote it, with that setting at its default)."""
    return next((k for k in sorted(set(a) & set(b)) if a[k] != b[k]), None)


def load_runs(out_dir, with_dirs):
    """The runs of out_dir and of every sweep folder of --with, checked to be one experiment:
    the same settings but the engines' own (a key that only one sweep.ini names is skipped: an
    older clogsim wrote it, with that setting at its default), the same own settings of an engine
    among the folders that run it, no run twice, and one seed per (r, chi, realization) whatever
    the engine (the same deposits and kicks)."""
    runs = cd.load_sweep(out_dir)
    origin = {cd.key(x.engine, x.r, x.chi, x.realization): out_dir for x in runs}
    base = sweep_settings(out_dir)
    # The folders that run one engine pool its runs: they must run it with the same settings
    # (a tc = 1e-6 sweep beside a tc = 1e-7 one is another engine).
    own = {e: (out_dir, s) for e, s in engine_settings(out_dir).items()}
    for d in with_dirs:
        if not os.path.isfile(os.path.join(d, "sweep.ini")):
            raise cd.DataError(f"--with {d}: no sweep.ini there (not a `clogsim sweep` folder)")
        if not os.path.isfile(os.path.join(d, "results.csv")):
            sys.stderr.write(f"clogsim crosscheck: --with {d}: no results.csv yet, nothing "
                             "added\n")
            continue
        try:
            more = cd.load_sweep(d)
        except cd.NoFinishedRuns:
            sys.stderr.write(f"clogsim crosscheck: --with {d}: no finished run yet\n")
            continue
        theirs = sweep_settings(d)
        if base is not None and theirs is not None:
            k = first_difference(base, theirs)
            if k is not None:
                raise cd.DataError(f"--with {d}: {k} = {theirs[k]} there, {base[k]} in "
                                   f"{out_dir}: not the same experiment")
        for e, mine in engine_settings(d).items():
            where, first = own.setdefault(e, (d, mine))
            k = first_difference(first, mine)
            if k is not None:
                raise cd.DataError(f"--with {d}: {k} = {mine[k]} there, {first[k]} in {where}: "
                                   f"not the same {e} engine, and its runs cannot be pooled")
        for x in more:
            k = cd.key(x.engine, x.r, x.chi, x.realization)
            if k in origin:
                raise cd.DataError(f"--with {d}: {x.engine} r = {x.r:g}, chi = {x.chi:g}, "
                                   f"realization {x.realization} is also in {origin[k]}")
            origin[k] = d
        runs += more
    seeds = {}
    for x in runs:
        k = (round(x.r, 9), round(x.chi, 9), x.realization)
        if x.seed is not None and seeds.setdefault(k, (x.seed, x.engine))[0] != x.seed:
            raise cd.DataError(
                f"r = {x.r:g}, chi = {x.chi:g}, realization {x.realization} has seed {x.seed} "
                f"on {x.engine} and {seeds[k][0]} on {seeds[k][1]}: not the same realizations "
                "(use the same base_seed)")
    return runs


def write_report(out_dir, engines, resamples, seed, with_dirs=()):
    runs = load_runs(out_dir, with_dirs)
    present = sorted({x.engine for x in runs})
    lacking = [e for e in engines if e not in present]
    if len(lacking) == len(engines):
        raise cd.DataError(f"{out_dir}: no results for {', '.join(engines)}")
    configs = sorted({(x.r, x.chi) for x in runs if x.engine in engines})
    results = {}
    for r, chi in configs:
        sel = [[x for x in runs if x.engine == e and x.r == r and x.chi == chi]
               for e in engines]
        results[(r, chi)] = compare(sel[0], sel[1], resamples, seed) if all(sel) else None
    ea, eb = engines
    lines = [f"# clogsim crosscheck: {ea} vs {eb}", "",
             f"Folder `{out_dir}`"
             + "".join(f", with `{d}`" for d in with_dirs)
             + f": {len(runs)} runs.", ""]
    if lacking:
        lines += [f"**No results for {', '.join(lacking)}**: nothing to compare yet.", ""]
    lines += cd.lacking_note([x for x in runs if x.engine in engines])
    lines += [
        "## Method", "",
        f"* Median Q_tilde per engine with a percentile-bootstrap 95 % interval: {resamples} "
        f"resamples of the realizations with replacement (numpy default_rng, seed {seed}).",
        "* Mann-Whitney U test (scipy.stats.mannwhitneyu, two-sided) on the per-realization "
        "Q_tilde of the two engines; p exact (every split of the pooled values into the two "
        f"samples enumerated, ties as mid-ranks) up to {MW_EXACT_MAX_SPLITS} splits, beyond "
        "that the normal approximation with tie and continuity corrections.",
        "* Two-sample Kolmogorov-Smirnov test (scipy.stats.ks_2samp, two-sided) on the gaps "
        "between consecutive exits of original disks (cut where the 5 s clog rule fired), "
        "pooled over realizations. The gaps of "
        "one run are correlated (clogs come in bursts), so this p-value is optimistic.",
        f"* Verdict **differ** if the Mann-Whitney p < {ALPHA_MW:g}, or the two 95 % "
        f"intervals do not overlap, or the Kolmogorov-Smirnov p < {ALPHA_KS:g}; **agree** "
        "otherwise; **incomplete** when an engine has no runs of the configuration; "
        f"**preliminary** beside it when an engine has fewer than {MIN_REALIZATIONS}.",
        "* N_arch: arches removed per run, mean ± sample standard deviation.", "",
        "## Per configuration", "",
        f"| r | chi | runs {ea} / {eb} | median Q_tilde {ea} [95 % CI] | "
        f"median Q_tilde {eb} [95 % CI] | MW U, p | KS D, p (gaps {ea} / {eb}) | "
        f"N_arch {ea} | N_arch {eb} | verdict |",
        "|---|---|---|---|---|---|---|---|---|---|"]
    verdicts = []
    for (r, chi), res in results.items():
        if res is None:
            have = [e for e in engines
                    if any(x.engine == e and x.r == r and x.chi == chi for x in runs)]
            lines.append(f"| {r:g} | {chi:g} | - | - | - | - | - | - | - | incomplete "
                         f"(only {', '.join(have)}) |")
            verdicts.append(f"r = {r:g}, chi = {chi:g}: incomplete (only {', '.join(have)})")
            continue
        a, b = res["a"], res["b"]

        def cell(s):
            return f"{cd.fmt(s['median'])} [{cd.fmt(s['ci'][0])}, {cd.fmt(s['ci'][1])}]"

        mw = (f"{res['mw'].statistic:g}, {res['mw'].pvalue:.3g}" if res["mw"] is not None
              else "-")
        ks = (f"{res['ks'].statistic:.3f}, {res['ks'].pvalue:.3g} "
              f"({a['gaps'].size} / {b['gaps'].size})" if res["ks"] is not None else "-")
        na = f"{cd.fmt(a['n_arch'][0], 2)} ± {cd.fmt(a['n_arch'][1], 2)}"
        nb = f"{cd.fmt(b['n_arch'][0], 2)} ± {cd.fmt(b['n_arch'][1], 2)}"
        lines.append(f"| {r:g} | {chi:g} | {a['n']} / {b['n']} | {cell(a)} | {cell(b)} | "
                     f"{mw} | {ks} | {na} | {nb} | {res['verdict']}"
                     f"{' (preliminary)' if res['preliminary'] else ''} |")
        why = "; ".join(res["reasons"])
        if res["mw_min_p"] >= ALPHA_MW:
            why += (f"; with {a['qt'].size} + {b['qt'].size} realizations the Mann-Whitney "
                    f"p cannot go below {res['mw_min_p']:.2g}")
        verdict = res["verdict"]
        if res["preliminary"]:
            verdict += ", preliminary"
            why += (f"; fewer than {MIN_REALIZATIONS} realizations of an engine "
                    f"({a['n']} / {b['n']}): its bootstrap interval is hardly an interval")
        verdicts.append(f"r = {r:g}, chi = {chi:g}: **{verdict}** ({why})")
    lines += ["", "## Verdicts", ""] + [f"* {v}" for v in verdicts]
    lines += ["", "## The paper's headline numbers (Box2D) beside ours", "",
              f"| quantity | paper | {ea} | {eb} |", "|---|---|---|---|"]
    for quantity, paper, ours in headline_rows(runs, engines):
        lines.append(f"| {quantity} | {paper} | " + " | ".join(ours) + " |")
    lines += ["", "(\"-\": the configuration is not in this cross-check. Q_P needs chi = 0 "
              "in --chi.)", ""]
    figures_dir = os.path.join(out_dir, "figures")
    figs = [p for p in survival_figure({k: v for k, v in results.items()}, engines,
                                       figures_dir, runs)]
    lines += ["## Survival functions", "",
              "![survival functions](figures/crosscheck_survival.png)", "",
              "*P(dt >= tau) of the gaps between exits of original disks, pooled over "
              "realizations, both engines overlaid, one panel per configuration* "
              "([SVG](figures/crosscheck_survival.svg))", ""]
    lines += crosscheck_clogs.section(runs, engines, configs, mann_whitney)
    arch_lines, arch_results = crosscheck_arches.section(runs, engines, configs)
    lines += arch_lines
    arch_figs = crosscheck_arches.figure(arch_results, engines, figures_dir, ENGINE_COLOURS,
                                         ENGINE_STYLES)
    if arch_figs:
        figs += arch_figs
        lines += ["![arch angles](figures/crosscheck_arch_angles.png)", "",
                  "*The fraction of removed arches whose largest inner angle is at most theta, "
                  "both engines overlaid, one panel per configuration* "
                  "([SVG](figures/crosscheck_arch_angles.svg))", ""]
    path = os.path.join(out_dir, REPORT_NAME)
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    os.replace(path + ".tmp", path)
    return path, figs, verdicts


# --------------------------------------------------------------------------------------- main

def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="clogsim crosscheck",
        description="Runs the same sweep on both engines (`clogsim sweep`, resumable) and "
                    "writes OUT/crosscheck.md: median Q_tilde with bootstrap 95 % intervals, "
                    "Mann-Whitney U on Q_tilde, Kolmogorov-Smirnov on the gaps between exits "
                    "of original disks (cut where the 5 s clog rule fired), N_arch, a verdict per configuration (differ if MW p < "
                    "0.01, or the intervals do not overlap, or KS p < 0.01), overlaid survival "
                    "functions, and the paper's headline numbers.",
        epilog="Example: clogsim crosscheck --r 0.4,1 --chi 0,0.4 --realizations 10 "
               "--duration 150 --jobs 2 --out runs/xcheck. "
               "Exit status: 0 done, 2 bad arguments or nothing to compare, the sweep's own "
               "status if it failed, 130 if interrupted.")
    p.add_argument("--r", metavar="LIST", help="size ratios r_a/r_o, comma-separated")
    p.add_argument("--chi", metavar="LIST",
                   help="mixing ratios N_a/N, comma-separated (include 0 for Q_P)")
    p.add_argument("--realizations", type=int, metavar="N", help="runs per configuration")
    p.add_argument("--out", required=True, metavar="DIR", help="the sweep's output folder")
    p.add_argument("--duration", type=float, metavar="S", help="discharge time per run [s]")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="runs at once (default 1)")
    p.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE",
                   help="any other setting, for every run (repeatable)")
    p.add_argument("--engines", default="box2d,edmd", metavar="A,B",
                   help="the two engines to compare (default box2d,edmd)")
    p.add_argument("--base-seed", type=int, default=1, metavar="SEED",
                   help="seed of the first realization (default 1)")
    p.add_argument("--resamples", type=int, default=cd.BOOTSTRAP_RESAMPLES, metavar="N",
                   help=f"bootstrap resamples (default {cd.BOOTSTRAP_RESAMPLES})")
    p.add_argument("--report-only", action="store_true",
                   help="do not run the sweep: write the report from the results in --out")
    p.add_argument("--with", dest="with_dirs", action="append", default=[], metavar="DIR",
                   help="also the finished runs of this sweep folder (repeatable), e.g. one "
                        "engine's realizations run elsewhere; it must be the same experiment "
                        "(settings, seeds), and no run may be in two folders")
    args = p.parse_args(argv)
    try:
        args.engines = cd.split_list(args.engines, "--engines")
    except ValueError as e:
        p.error(str(e))
    if len(args.engines) != 2 or args.engines[0] == args.engines[1]:
        p.error("--engines: give two different engines, e.g. box2d,edmd")
    if unknown := [e for e in args.engines if e not in ENGINES]:
        p.error(f"--engines: unknown engine '{unknown[0]}' (clogsim's engines are "
                f"{', '.join(ENGINES)})")
    if args.resamples < 100:
        p.error("--resamples: at least 100")
    if args.report_only:
        return args
    missing = [f"--{n}" for n in ("r", "chi", "realizations") if getattr(args, n) is None]
    if missing:
        p.error(f"{', '.join(missing)} required (or --report-only)")
    try:
        args.r = cd.parse_float_list(args.r, "--r")
        args.chi = cd.parse_float_list(args.chi, "--chi")
    except ValueError as e:
        p.error(str(e))
    if any(not (0 < r <= 1) for r in args.r):
        p.error("--r: size ratios must be in (0, 1]")
    if any(not (0 <= c < 1) for c in args.chi):
        p.error("--chi: mixing ratios must be in [0, 1)")
    if args.realizations < 1:
        p.error("--realizations: at least 1")
    if args.jobs < 1:
        p.error("--jobs: at least 1")
    if args.duration is not None and not (args.duration > 0 and math.isfinite(args.duration)):
        p.error("--duration: a positive number of seconds")
    try:
        parse_sets(args.set)
    except UsageError as e:
        p.error(str(e))
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if not args.report_only:
            status = sweep_once_accepted(args.out, sweep_config(args), args.jobs)
            if status != 0:
                hint = ("the sweep refused its settings (see above)" if status == 2 else
                        "run the same command again to resume")
                sys.stderr.write(f"clogsim crosscheck: the sweep stopped with status {status}; "
                                 f"{hint}\n")
                return status
        path, figs, verdicts = write_report(args.out, args.engines, args.resamples,
                                            cd.BOOTSTRAP_SEED, args.with_dirs)
    except (UsageError, cd.DataError) as e:
        sys.stderr.write(f"clogsim crosscheck: {e}\n")
        return 2
    for v in verdicts:
        print(v.replace("**", ""))
    print(f"clogsim crosscheck: wrote {path} and {len(figs)} figure files")
    return 0


if __name__ == "__main__":
    cd.ensure_scientific_python(__file__)
    sys.exit(main())
