#!/usr/bin/env python3
"""Cross-checks slabtrack's sensitivity indices against SALib.

Usage: check_sensitivity.py FOLDER [FOLDER ...] [--known ishigami|gfun] [--strict-sobol]

Each FOLDER is a slabtrack results folder with design.parquet, cases.parquet and
sensitivity.parquet. For every output in sensitivity.parquet with non-null indices the
design rows are joined to the cases on case_id, X (the x_unit.* columns, in design
`point` order) and Y are handed to SALib, and:

* Morris: our mu, mu_star, sigma must equal SALib's `morris.analyze(problem, X, Y,
  num_levels=levels)` (bounds [0, 1]) within 1e-9 relative (absolute floor 1e-12, or
  1e-12 x mu_star when mu_star > 1, for outputs in large SI units);
  mu_star_conf is a bootstrap, both are printed.
* Sobol: Y is reordered into SALib's layout (for each sample j: A_j, AB_1j .. AB_Dj, B_j)
  and `sobol.analyze(problem, Y, calc_second_order=False)` is run. Our s1/st must lie
  within SALib's confidence half-width (|ours - SALib| <= SALib's conf); the relative
  difference of the point estimates (deterministic in SALib, so reproducible exactly) is
  printed, and with --strict-sobol it must also be within 1e-9 relative.
* --known ishigami|gfun: the analytic indices (closed forms below) are checked for
  Sobol designs within max(3 x our conf, 0.02); for Morris a ranking check is printed.

Prints one line per check, then `N passed, N failed`; exits 1 if any check failed or a
folder had nothing to check. The formulas of SALib that our indices follow are in the
docstrings of `salib_morris_reference` / `salib_sobol_reference` below (SALib 1.6.0).
"""
import argparse
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

try:
    import SALib
    from SALib.analyze import morris as salib_morris
    from SALib.analyze import sobol as salib_sobol
except ImportError:  # pragma: no cover
    sys.exit("check_sensitivity: needs SALib (python3 -m pip install SALib pandas pyarrow)")

try:
    from importlib.metadata import version as _pkg_version

    SALIB_VERSION = _pkg_version("SALib")
except Exception:  # pragma: no cover
    SALIB_VERSION = getattr(SALib, "__version__", "?")

RTOL = 1e-9
ATOL = 1e-12
SEED = 20240601  # fixed seed for SALib's bootstraps, so the printed conf values repeat

# --------------------------------------------------------------------------------------
# Analytic reference values
# --------------------------------------------------------------------------------------


def ishigami_indices(a: float = 7.0, b: float = 0.1) -> dict:
    """Ishigami function Y = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi).

    Ishigami & Homma (1990); closed forms as in Saltelli et al. (2008), "Global
    Sensitivity Analysis: The Primer", Wiley, sect. on test functions (also Sobol' &
    Levitan 1999):
        V1  = 1/2 (1 + b pi^4 / 5)^2
        V2  = a^2 / 8
        V3  = 0
        V13 = b^2 pi^8 (1/18 - 1/50) = 8 b^2 pi^8 / 225     (only interaction)
        V   = 1/2 + a^2/8 + b pi^4/5 + b^2 pi^8/18          (= V1 + V2 + V13)
        S1 = V1/V, S2 = V2/V, S3 = 0
        ST1 = (V1 + V13)/V, ST2 = V2/V, ST3 = V13/V
    a = 7, b = 0.1: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
    """
    pi = math.pi
    v1 = 0.5 * (1.0 + b * pi**4 / 5.0) ** 2
    v2 = a**2 / 8.0
    v13 = 8.0 * b**2 * pi**8 / 225.0
    v = 0.5 + a**2 / 8.0 + b * pi**4 / 5.0 + b**2 * pi**8 / 18.0
    s1 = {"x1": v1 / v, "x2": v2 / v, "x3": 0.0}
    st = {"x1": (v1 + v13) / v, "x2": v2 / v, "x3": v13 / v}
    return {"s1": s1, "st": st}


def ishigami_model(x: np.ndarray, a: float = 7.0, b: float = 0.1) -> np.ndarray:
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


GFUN_A = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0]


def gfun_indices(a=GFUN_A) -> dict:
    """Sobol' G function Y = prod_i g_i, g_i = (|4 x_i - 2| + a_i) / (1 + a_i), x_i ~ U(0,1).

    Sobol' (1998) "On quasi-Monte Carlo integrations", Math. Comput. Simul. 47:103-112
    (also Saltelli & Sobol' 1995; Saltelli et al. 2008, The Primer). E[g_i] = 1 and
        V_i = Var(g_i) = 1 / (3 (1 + a_i)^2)
        V   = prod_i (1 + V_i) - 1
        S_i  = V_i / V
        ST_i = V_i prod_{j != i} (1 + V_j) / V
    """
    vi = [1.0 / (3.0 * (1.0 + ai) ** 2) for ai in a]
    prod = float(np.prod([1.0 + v for v in vi]))
    v = prod - 1.0
    names = [f"x{i + 1}" for i in range(len(a))]
    s1 = {n: vi[i] / v for i, n in enumerate(names)}
    st = {n: vi[i] * prod / (1.0 + vi[i]) / v for i, n in enumerate(names)}
    return {"s1": s1, "st": st}


def gfun_model(x: np.ndarray, a=GFUN_A) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return np.prod((np.abs(4.0 * x - 2.0) + a) / (1.0 + a), axis=1)


KNOWN = {
    "ishigami": {
        "factors": ["x1", "x2", "x3"],
        "indices": ishigami_indices,
        "to_si": lambda u: -math.pi + 2.0 * math.pi * u,
        "model": ishigami_model,
    },
    "gfun": {
        "factors": [f"x{i + 1}" for i in range(8)],
        "indices": gfun_indices,
        "to_si": lambda u: u,
        "model": gfun_model,
    },
}

# --------------------------------------------------------------------------------------
# Reporting
# --------------------------------------------------------------------------------------


class Report:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok: bool, label: str, detail: str = "") -> bool:
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        print(f"{'PASS' if ok else 'FAIL'} {label}" + (f": {detail}" if detail else ""))
        return ok

    @staticmethod
    def info(label: str, detail: str = "") -> None:
        print(f"info {label}" + (f": {detail}" if detail else ""))


def close(ours: float, ref: float, atol: float = ATOL) -> bool:
    if not (np.isfinite(ours) and np.isfinite(ref)):
        return bool(np.isnan(ours) and np.isnan(ref))
    return abs(ours - ref) <= max(RTOL * abs(ref), atol)


def rel(ours: float, ref: float) -> float:
    return abs(ours - ref) / max(abs(ref), ATOL)


def fnum(v) -> str:
    return "null" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v:.12g}"


def getf(row, col):
    """Float value of a sensitivity row column, NaN when absent or null."""
    if col not in row.index:
        return float("nan")
    v = row[col]
    try:
        return float("nan") if pd.isna(v) else float(v)
    except (TypeError, ValueError):
        return float("nan")


# --------------------------------------------------------------------------------------
# SALib references (documentation of the formulas we must match)
# --------------------------------------------------------------------------------------


def salib_morris_reference(problem, X, Y, levels):
    """SALib morris.analyze (1.6.0): EE_i = (Y at higher x_i - Y at lower x_i) / delta,
    delta = p / (2 (p - 1)) from num_levels (X is used only for the sign of each step);
    mu = mean EE, mu_star = mean |EE|, sigma = std(EE, ddof=1); mu_star_conf =
    norm.ppf(0.975) * std_ddof1 of 100 bootstrap means of |EE| (numpy default_rng)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return salib_morris.analyze(problem, X, Y, num_levels=int(levels), seed=SEED)


def salib_sobol_reference(problem, Y):
    """SALib sobol.analyze (1.6.0), calc_second_order=False: Y standardised over all
    N(D+2) values, V = var([A; B], ddof=0), S1_i = mean(B (AB_i - A)) / V (Saltelli 2010),
    ST_i = mean((A - AB_i)^2) / (2 V) (Jansen); conf = norm.ppf(0.975) * std_ddof1 of 100
    bootstrap estimates over the samples j."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return salib_sobol.analyze(problem, Y, calc_second_order=False, seed=SEED)


# --------------------------------------------------------------------------------------
# Folder handling
# --------------------------------------------------------------------------------------


def factor_names(design: pd.DataFrame) -> list:
    return [c[len("x_unit."):] for c in design.columns if c.startswith("x_unit.")]


def output_values(design: pd.DataFrame, cases: pd.DataFrame, output: str) -> np.ndarray:
    """Y for each design row (in the design's current row order); NaN where the case
    failed, is missing, or has a null output."""
    c = cases[["case_id", "status", output]].copy()
    c[output] = pd.to_numeric(c[output], errors="coerce").astype(float)
    c.loc[c["status"].astype(str) != "ok", output] = np.nan
    if c["case_id"].duplicated().any():
        raise ValueError("cases.parquet has duplicate case_id")
    m = design[["case_id"]].merge(c, on="case_id", how="left", validate="m:1")
    return m[output].to_numpy(dtype=float)


def ours_for(sens: pd.DataFrame, output: str, factors: list) -> dict:
    rows = sens[sens["output"] == output]
    out = {}
    for f in factors:
        r = rows[rows["factor"] == f]
        out[f] = r.iloc[0] if len(r) else None
    return out


def select_outputs(sens: pd.DataFrame, cols: list):
    """Outputs with at least one non-null value of `cols`; and those skipped (all null)."""
    have = [c for c in cols if c in sens.columns]
    if not have:
        return [], list(dict.fromkeys(sens["output"]))
    nonnull = sens[have].notna().any(axis=1)
    used = list(dict.fromkeys(sens.loc[nonnull, "output"]))
    skipped = [o for o in dict.fromkeys(sens["output"]) if o not in used]
    return used, skipped


def print_skipped(tag, sens, skipped):
    for o in skipped:
        notes = sens.loc[sens["output"] == o, "note"] if "note" in sens.columns else pd.Series([], dtype=object)
        notes = sorted({str(n) for n in notes.dropna()})
        Report.info(f"{tag} output {o}", "all indices null, skipped" + (f" (note: {'; '.join(notes)})" if notes else ""))


def check_n_cases(tag, row, used):
    if row is not None and "n_cases" in row.index and not pd.isna(row["n_cases"]):
        Report.info(f"{tag} n_cases", f"ours {int(row['n_cases'])}, rows given to SALib {used}")


# ---------------------------------- Morris --------------------------------------------


def morris_layout(design: pd.DataFrame, factors: list, rep: Report, tag: str):
    """Returns the design sorted into SALib order (trajectories consecutive, D+1 steps
    each), or None if the layout is unusable."""
    d = len(factors)
    for col in ["trajectory", "step", "levels"]:
        if col not in design.columns:
            rep.check(False, f"{tag} design", f"column {col!r} missing")
            return None
    by_point = design.sort_values("point", kind="stable").reset_index(drop=True)
    by_traj = design.sort_values(["trajectory", "step"], kind="stable").reset_index(drop=True)
    sizes = by_traj.groupby("trajectory")["step"].apply(list)
    bad = [t for t, steps in sizes.items() if steps != list(range(d + 1))]
    if not rep.check(not bad, f"{tag} design: every trajectory has steps 0..{d}",
                     f"{len(sizes)} trajectories" + (f", bad: {bad[:5]}" if bad else "")):
        return None
    same = (by_point["trajectory"].to_numpy() == by_traj["trajectory"].to_numpy()).all() and (
        by_point["step"].to_numpy() == by_traj["step"].to_numpy()).all()
    if not same:
        Report.info(f"{tag} design", "point order is not (trajectory, step) order; reordered by (trajectory, step)")
    levels = by_traj["levels"].unique()
    if not rep.check(len(levels) == 1, f"{tag} design: one value of levels", f"{list(levels)}"):
        return None
    # each step moves exactly one factor (SALib assumes it; it sums EE over steps)
    xu = by_traj[[f"x_unit.{f}" for f in factors]].to_numpy(dtype=float).reshape(-1, d + 1, d)
    dx = np.diff(xu, axis=1)
    moved = (dx != 0).sum(axis=2)
    once = ((dx != 0).sum(axis=1) == 1).all()
    rep.check(bool((moved == 1).all() and once), f"{tag} design: each step moves one factor, each factor once per trajectory")
    p = int(levels[0])
    delta = p / (2.0 * (p - 1))
    steps = np.abs(dx[dx != 0])
    if steps.size and np.allclose(steps, delta, rtol=1e-12, atol=1e-15):
        Report.info(f"{tag} design", f"levels {p}, all steps |dx| = delta = p/(2(p-1)) = {delta:.12g}")
    else:
        Report.info(f"{tag} design", f"levels {p}: step sizes {np.unique(np.round(steps, 12))[:6]} differ from SALib's "
                    f"delta = p/(2(p-1)) = {delta:.12g} (SALib divides by delta, not by dx)")
    return by_traj


def check_morris(tag, design, cases, sens, factors, known, rep):
    d = len(factors)
    lay = morris_layout(design, factors, rep, tag)
    if lay is None:
        return 0
    levels = int(lay["levels"].iloc[0])
    X_all = lay[[f"x_unit.{f}" for f in factors]].to_numpy(dtype=float)
    problem = {"num_vars": d, "names": list(factors), "bounds": [[0.0, 1.0]] * d}
    outputs, skipped = select_outputs(sens, ["mu", "mu_star", "sigma"])
    print_skipped(tag, sens, skipped)
    n_checked = 0
    for out in outputs:
        if out not in cases.columns:
            rep.check(False, f"{tag} {out}", "output not a column of cases.parquet")
            continue
        Y_all = output_values(lay, cases, out)
        ok_traj = np.isfinite(Y_all.reshape(-1, d + 1)).all(axis=1)
        if not ok_traj.all():
            Report.info(f"{tag} {out}", f"{(~ok_traj).sum()} of {ok_traj.size} trajectories have failed/missing cases, dropped")
        if ok_traj.sum() < 2:
            rep.check(False, f"{tag} {out}", f"fewer than 2 complete trajectories ({ok_traj.sum()})")
            continue
        mask = np.repeat(ok_traj, d + 1)
        X, Y = X_all[mask], Y_all[mask]
        si = salib_morris_reference(problem, X, Y, levels)
        ours = ours_for(sens, out, factors)
        for i, f in enumerate(factors):
            row = ours[f]
            label = f"{tag} {out} {f}"
            if row is None:
                rep.check(False, label, "no row in sensitivity.parquet")
                continue
            # absolute floor 1e-12, times mu_star when the EEs are large (SI outputs such as
            # N/m ~ 1e8): a mu that cancels to ~0 carries rounding of order eps * |EE|
            atol = ATOL * max(1.0, float(si["mu_star"][i]))
            for key in ["mu", "mu_star", "sigma"]:
                o, s = getf(row, key), float(si[key][i])
                rep.check(close(o, s, atol), f"{label} {key}",
                          f"ours {fnum(o)} SALib {fnum(s)} rel {rel(o, s):.2e}")
            Report.info(f"{label} mu_star_conf (bootstrap)",
                        f"ours {fnum(getf(row, 'mu_star_conf'))} SALib {fnum(float(si['mu_star_conf'][i]))}")
            n_checked += 1
        check_n_cases(f"{tag} {out}", ours[factors[0]], int(ok_traj.sum()) * (d + 1))
        if known and out == "y" and factors == KNOWN[known]["factors"]:
            morris_known(f"{tag} (r = {int(ok_traj.sum())}, levels = {levels})", known, factors, ours, rep)
    return n_checked


def morris_known(tag, known, factors, ours, rep):
    ms = {f: getf(ours[f], "mu_star") if ours[f] is not None else float("nan") for f in factors}
    if known == "gfun":
        # G function: the EE of x_i is proportional to 1/(1+a_i), so mu_star should fall
        # with a_i; checked for the distinct a in {0, 1, 4.5, 9} (x1..x4). A sampling
        # statement: with SALib's sampler and p = 4 it failed in 1 % of seeds at r = 10 and
        # 0 % at r >= 20; with p = 6 (steps that straddle x = 1/2 give EE = 0) in 20 % at
        # r = 10, 5 % at r = 20, 1.5 % at r = 40. Use r >= 20, p = 4 for the known runs.
        sub = [f for f in ["x1", "x2", "x3", "x4"] if f in ms]
        vals = [ms[f] for f in sub]
        ok = len(sub) == 4 and all(vals[k] > vals[k + 1] for k in range(3))
        rep.check(ok, f"{tag} y known gfun Morris ranking mu_star(x1) > mu_star(x2) > mu_star(x3) > mu_star(x4)",
                  ", ".join(f"{f} {fnum(v)}" for f, v in zip(sub, vals)))
    elif known == "ishigami":
        # Ishigami: S1_3 = 0 but x3 acts through the x1-x3 interaction, so Morris' mu_star
        # of x3 is clearly > 0 (print only).
        Report.info(f"{tag} y known ishigami Morris", "mu_star " + ", ".join(f"{f} {fnum(v)}" for f, v in ms.items())
                    + f"; x3 mu_star > 0 (though S1_3 = 0): {ms.get('x3', float('nan')) > 0}")


# ---------------------------------- Sobol ---------------------------------------------


def sobol_layout(design, factors, rep, tag):
    """Returns an (N, D+2) array of design-row indices into `design` in SALib order
    (A_j, AB_1j, ..., AB_Dj, B_j), or None."""
    d = len(factors)
    for col in ["matrix", "sample", "factor"]:
        if col not in design.columns:
            rep.check(False, f"{tag} design", f"column {col!r} missing")
            return None
    samples = np.sort(design["sample"].unique())
    n = len(samples)
    idx = np.full((n, d + 2), -1, dtype=np.int64)
    pos = {s: k for k, s in enumerate(samples)}
    col_of = {f: 1 + i for i, f in enumerate(factors)}
    problems = []
    for r, (m, s, f) in enumerate(zip(design["matrix"], design["sample"], design["factor"])):
        if m == "A":
            c = 0
        elif m == "B":
            c = d + 1
        elif m == "AB":
            c = col_of.get(f)
            if c is None:
                problems.append(f"AB row with factor {f!r}")
                continue
        else:
            problems.append(f"matrix {m!r}")
            continue
        if idx[pos[s], c] != -1:
            problems.append(f"duplicate ({m}, sample {s}, factor {f})")
            continue
        idx[pos[s], c] = r
    missing = int((idx == -1).sum())
    ok = (not problems and missing == 0 and list(samples) == list(range(n)))
    if not rep.check(ok, f"{tag} design: N = {n} samples x (A, AB_1..AB_{d}, B)",
                     "; ".join(problems[:5]) + (f"; {missing} slots missing" if missing else "")
                     + ("" if list(samples) == list(range(n)) else "; samples not 0..N-1")):
        return None
    # AB_i must be A with column i taken from B
    xu = design[[f"x_unit.{f}" for f in factors]].to_numpy(dtype=float)
    A, B = xu[idx[:, 0]], xu[idx[:, d + 1]]
    bad = 0
    for i in range(d):
        expect = A.copy()
        expect[:, i] = B[:, i]
        bad += int((xu[idx[:, 1 + i]] != expect).any(axis=1).sum())
    rep.check(bad == 0, f"{tag} design: each AB_i row is A with column i from B", f"{bad} bad rows" if bad else "")
    pts = design["point"].to_numpy()
    if not (np.diff(pts[idx.reshape(-1)]) > 0).all():
        Report.info(f"{tag} design", "point order differs from SALib's (A_j, AB_1j..AB_Dj, B_j) order; reordered")
    return idx


def check_sobol(tag, design, cases, sens, factors, known, strict, rep):
    d = len(factors)
    design = design.sort_values("point", kind="stable").reset_index(drop=True)
    idx = sobol_layout(design, factors, rep, tag)
    if idx is None:
        return 0
    problem = {"num_vars": d, "names": list(factors), "bounds": [[0.0, 1.0]] * d}
    outputs, skipped = select_outputs(sens, ["s1", "st"])
    print_skipped(tag, sens, skipped)
    # analytic values only when the factors are the known function's (else failed above)
    ref = KNOWN[known]["indices"]() if known and factors == KNOWN[known]["factors"] else None
    n_checked = 0
    for out in outputs:
        if out not in cases.columns:
            rep.check(False, f"{tag} {out}", "output not a column of cases.parquet")
            continue
        y_rows = output_values(design, cases, out)
        Ymat = y_rows[idx]  # (N, D+2) in SALib's order
        ok = np.isfinite(Ymat).all(axis=1)
        if not ok.all():
            Report.info(f"{tag} {out}", f"{(~ok).sum()} of {ok.size} samples have failed/missing cases, dropped")
        if ok.sum() < 2:
            rep.check(False, f"{tag} {out}", f"fewer than 2 complete samples ({ok.sum()})")
            continue
        Y = Ymat[ok].reshape(-1)
        si = salib_sobol_reference(problem, Y)
        ours = ours_for(sens, out, factors)
        for i, f in enumerate(factors):
            row = ours[f]
            label = f"{tag} {out} {f}"
            if row is None:
                rep.check(False, label, "no row in sensitivity.parquet")
                continue
            for key, skey in [("s1", "S1"), ("st", "ST")]:
                o, oc = getf(row, key), getf(row, f"{key}_conf")
                s, sc = float(si[skey][i]), float(si[f"{skey}_conf"][i])
                diff = abs(o - s)
                rep.check(bool(np.isfinite(o) and diff <= sc), f"{label} {key} within SALib conf",
                          f"ours {fnum(o)} (conf {fnum(oc)}) SALib {fnum(s)} (conf {fnum(sc)}) "
                          f"|diff| {diff:.3g} rel {rel(o, s):.2e}")
                if strict:
                    rep.check(close(o, s), f"{label} {key} equals SALib's point estimate", f"rel {rel(o, s):.2e}")
            n_checked += 1
        check_n_cases(f"{tag} {out}", ours[factors[0]], int(ok.sum()) * (d + 2))
        if ref is not None and out == "y":
            for f in factors:
                row = ours[f]
                if row is None:
                    continue
                for key in ["s1", "st"]:
                    o, oc = getf(row, key), getf(row, f"{key}_conf")
                    a = ref[key][f]
                    tol = max(3.0 * (oc if np.isfinite(oc) else 0.0), 0.02)
                    rep.check(bool(np.isfinite(o) and abs(o - a) <= tol), f"{tag} y {f} {key} vs analytic {known}",
                              f"ours {fnum(o)} analytic {a:.6f} |diff| {abs(o - a):.3g} tol {tol:.3g}")
    return n_checked


# ---------------------------------- driver --------------------------------------------


def check_known_model(tag, design, cases, factors, known, rep):
    """With --known, the design's SI values and the case outputs must be the analytic model."""
    spec = KNOWN[known]
    if factors != spec["factors"]:
        rep.check(False, f"{tag} --known {known}", f"factors {factors}, expected {spec['factors']}")
        return
    if "y" not in cases.columns:
        rep.check(False, f"{tag} --known {known}", "cases.parquet has no output 'y'")
        return
    u = design[[f"x_unit.{f}" for f in factors]].to_numpy(dtype=float)
    if all(f"x.{f}" in design.columns for f in factors):
        x = design[[f"x.{f}" for f in factors]].to_numpy(dtype=float)
        err = float(np.max(np.abs(x - spec["to_si"](u))))
        rep.check(err <= 1e-12 * max(1.0, float(np.max(np.abs(x)))), f"{tag} --known {known}: x = map(x_unit)", f"max err {err:.2e}")
    else:
        x = spec["to_si"](u)
    y = output_values(design, cases, "y")
    fin = np.isfinite(y)
    ym = spec["model"](x)
    err = float(np.max(np.abs(y[fin] - ym[fin]))) if fin.any() else float("nan")
    scale = max(1.0, float(np.max(np.abs(ym))))
    rep.check(bool(fin.any() and err <= 1e-9 * scale), f"{tag} --known {known}: cases y = model(x)",
              f"{fin.sum()} rows, max err {err:.2e}")


def check_folder(folder: Path, known, strict, rep: Report) -> bool:
    tag = folder.name or str(folder)
    files = {n: folder / f"{n}.parquet" for n in ["design", "cases", "sensitivity"]}
    missing = [n for n, p in files.items() if not p.exists()]
    if missing:
        rep.check(False, f"{tag}", f"nothing to check: missing {', '.join(m + '.parquet' for m in missing)}")
        return False
    design = pd.read_parquet(files["design"])
    cases = pd.read_parquet(files["cases"])
    sens = pd.read_parquet(files["sensitivity"])
    factors = factor_names(design)
    if not factors:
        rep.check(False, f"{tag}", "nothing to check: design.parquet has no x_unit.* columns")
        return False
    methods = list(dict.fromkeys(design["method"]))
    Report.info(f"{tag}", f"{len(design)} design rows, {len(cases)} cases ({(cases['status'] == 'ok').sum()} ok), "
                f"methods {methods}, factors {factors}, outputs {list(dict.fromkeys(sens['output']))}")
    if known:
        check_known_model(tag, design, cases, factors, known, rep)
    n = 0
    for method in methods:
        dm = design[design["method"] == method]
        sm = sens[sens["method"] == method] if "method" in sens.columns else sens
        mtag = f"{tag} [{method}]"
        if method == "morris":
            n += check_morris(mtag, dm, cases, sm, factors, known, rep)
        elif method == "sobol":
            n += check_sobol(mtag, dm, cases, sm, factors, known, strict, rep)
        else:
            Report.info(mtag, f"method {method!r} has no SALib counterpart, not checked")
    if n == 0:
        rep.check(False, f"{tag}", "nothing to check: no Morris/Sobol output with non-null indices "
                  "in sensitivity.parquet (or the design was unusable, see above)")
        return False
    return True


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="+", type=Path)
    ap.add_argument("--known", choices=sorted(KNOWN), help="also check against the analytic indices")
    ap.add_argument("--strict-sobol", action="store_true",
                    help="also require s1/st to equal SALib's point estimates within 1e-9 relative")
    args = ap.parse_args(argv)
    print(f"check_sensitivity: SALib {SALIB_VERSION}, numpy {np.__version__}, pandas {pd.__version__}")
    rep = Report()
    for folder in args.folders:
        try:
            check_folder(folder, args.known, args.strict_sobol, rep)
        except Exception as e:  # a broken folder is a failed check, not a crash
            rep.check(False, f"{folder}", f"error: {type(e).__name__}: {e}")
    print(f"{rep.passed} passed, {rep.failed} failed")
    return 1 if rep.failed else 0


if __name__ == "__main__":
    sys.exit(main())
