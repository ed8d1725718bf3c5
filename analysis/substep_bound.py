"""The final runout and height against SIMSAND's sub-step bound, with the round-off members'
spread (docs/validation.md, *The stress update's sub-step bound and the runout*).

    make study STUDY=substep_bound
    python -m analysis.substep_bound results/substep_bound/collapse.nc \
        --control results/paper_ensemble/collapse.nc

The variants of studies/substep_bound.yaml are named `dx<mm>_b<bound>[_a<a>]_m<member>`; the
members of one spacing and bound make an ensemble. `--control` adds the ensembles of another
study at the default bound (the paper grid's at 3.125 mm) for the aspect ratios and void ratios
this study runs at the same spacing. Four tables: every measure's mean ± standard error (members
at rest) with the median run time; the difference from the finest bound with its combined
standard error; the runout's spread over the storage order alone and over the bounds too; the
density order e0 = 0.75 against 1.05 judged as the report judges the paper's claims
(sphsand.paper.claims.pair_verdicts: holds / reversed / not resolved), per bound and with every
bound's members pooled.
"""

from __future__ import annotations

import argparse
import re

import numpy as np
import xarray as xr

from sphsand.materials import model_defaults
from sphsand.paper.claims import pair_verdicts

NAME = re.compile(r"dx(?P<dx>[0-9.]+)_b(?P<bound>[0-9.e-]+)(?:_a[0-9.]+)?_m(?P<member>\d+)$")
DEFAULT_BOUND = float(model_defaults("simsand")["max_substep_strain"])


def _append(out: dict, key: tuple, point: xr.Dataset) -> None:
    """A member's final runout, height and run time under `key`, if it came to rest."""
    if bool(point["failed"]) or str(point["stop_reason"].values) != "rest":
        return
    cell = out.setdefault(key, {"runout": [], "height": [], "wall": []})
    cell["runout"].append(float(point["runout_final"]))
    cell["height"].append(float(point["height_final"]))
    cell["wall"].append(float(point["wall_time"]))


def samples(path: str) -> dict:
    """{(a, spacing in mm, bound, e0): {"runout": [...], "height": [...], "wall": [...]}} of the
    members at rest of a study whose variants are named as studies/substep_bound.yaml's."""
    ds = xr.open_dataset(path)
    out: dict = {}
    for v in ds.variant.values:
        match = NAME.match(str(v))
        if not match:
            continue
        for a in ds.aspect_ratio.values:
            for e0 in ds.e0.values:
                point = ds.sel(aspect_ratio=a, e0=e0, variant=v)
                if np.isfinite(float(point["runout_final"])):  # NaN: a point the variant does not run
                    _append(out, (float(a), float(match["dx"]), float(match["bound"]), float(e0)), point)
    return out


def ensemble_samples(path: str) -> dict:
    """The same of an ensemble study (a member dimension) run at the default bound."""
    ds = xr.open_dataset(path)
    out: dict = {}
    for a in ds.aspect_ratio.values:
        for e0 in ds.e0.values:
            for m in ds.member.values:
                point = ds.sel(aspect_ratio=a, e0=e0, member=m)
                _append(out, (float(a), round(float(point["spacing"]) * 1000, 3), DEFAULT_BOUND, float(e0)), point)
    return out


def mean_se(values) -> tuple[float, float, int]:
    v = np.asarray(values, dtype=float)
    se = v.std(ddof=1) / np.sqrt(v.size) if v.size > 1 else np.nan
    return float(v.mean()), float(se), int(v.size)


def cell(values) -> str:
    mean, se, n = mean_se(values)
    return f"{mean:.3f}" if n == 1 else f"{mean:.3f} ± {se:.3f} ({n})"


def measure_table(data: dict) -> list[str]:
    rows = ["| a | spacing (mm) | bound | e0 | runout | height | run time (s, median) |",
            "|---|---|---|---|---|---|---|"]
    for (a, dx, bound, e0), c in sorted(data.items(), key=lambda kv: (kv[0][0], -kv[0][1], -kv[0][2], kv[0][3])):
        rows.append(f"| {a:g} | {dx:g} | {bound:g}{' (default)' if bound == DEFAULT_BOUND else ''} | {e0:g} | "
                    f"{cell(c['runout'])} | {cell(c['height'])} | {np.median(c['wall']):.0f} |")
    return rows


def finest_table(data: dict) -> list[str]:
    """Each bound's mean minus the finest bound's, with the combined standard error."""
    rows = ["| a | spacing (mm) | e0 | bound | runout - finest | height - finest |", "|---|---|---|---|---|---|"]
    for a, dx, e0 in sorted({(k[0], k[1], k[3]) for k in data}, key=lambda k: (k[0], -k[1], k[2])):
        bounds = sorted(k[2] for k in data if (k[0], k[1], k[3]) == (a, dx, e0))
        if len(bounds) < 2:
            continue
        ref = data[(a, dx, bounds[0], e0)]
        for bound in bounds[1:][::-1]:
            c, parts = data[(a, dx, bound, e0)], []
            for what in ("runout", "height"):
                m1, s1, _ = mean_se(c[what])
                m0, s0, _ = mean_se(ref[what])
                se = np.hypot(s1, s0)
                parts.append(f"{m1 - m0:+.3f}" + (f" ± {se:.3f} ({100 * (m1 - m0) / m0:+.1f} %)" if np.isfinite(se)
                                                   else f" ({100 * (m1 - m0) / m0:+.1f} %)"))
            rows.append(f"| {a:g} | {dx:g} | {e0:g} | {bound:g} against {bounds[0]:g} | {parts[0]} | {parts[1]} |")
    return rows


def pooled(data: dict) -> dict:
    """{(a, spacing, "pooled", e0): every bound's members together} where a spacing has more than
    one bound: the bound taken as one more perturbation of the run, beside the storage order."""
    out: dict = {}
    for (a, dx, bound, e0), c in data.items():
        if len({k[2] for k in data if (k[0], k[1], k[3]) == (a, dx, e0)}) > 1:
            cell = out.setdefault((a, dx, "pooled", e0), {"runout": [], "height": [], "wall": []})
            for what in cell:
                cell[what] += c[what]
    return out


def density_table(data: dict) -> list[str]:
    """Per (a, spacing, bound) with both e0: the loosest's mean minus the densest's and the verdict
    of the paper's claim (the looser runs out farther and stands lower); then per (a, spacing) the
    same of every bound's members pooled."""
    rows = ["| a | spacing (mm) | bound | runout, loosest - densest | verdict (looser farther) | "
            "height, loosest - densest | verdict (looser lower) |", "|---|---|---|---|---|---|---|"]
    data = {**data, **pooled(data)}
    order = {k[:3] for k in data}
    for a, dx, bound in sorted(order, key=lambda k: (k[0], -k[1], 1.0 if k[2] == "pooled" else -k[2])):
        e0s = sorted(k[3] for k in data if k[:3] == (a, dx, bound))
        if len(e0s) < 2:
            continue
        lo, hi = data[(a, dx, bound, e0s[0])], data[(a, dx, bound, e0s[-1])]
        parts = []
        for what, increasing in (("runout", True), ("height", False)):
            (m0, s0, _), (m1, s1, _) = mean_se(lo[what]), mean_se(hi[what])
            verdict = pair_verdicts(np.array([m0, m1]), np.array([s0, s1]), increasing)[0]
            se = np.hypot(s0, s1)
            parts += [f"{m1 - m0:+.3f}" + (f" ± {se:.3f}" if np.isfinite(se) else ""),
                      verdict if np.isfinite(se) else "one member"]
        label = f"all pooled ({len(lo['runout'])} / {len(hi['runout'])})" if bound == "pooled" else f"{bound:g}"
        rows.append(f"| {a:g} | {dx:g} | {label} | " + " | ".join(parts) + " |")
    return rows


def spread_table(data: dict) -> list[str]:
    """Per (a, spacing, e0) with more than one bound: the runout's standard deviation over the
    storage order alone (the root mean square of each bound's members' one) and over every bound's
    members pooled, in % of the pooled mean."""
    rows = ["| a | spacing (mm) | e0 | runout spread, storage order | runout spread, bounds and order pooled |",
            "|---|---|---|---|---|"]
    for (a, dx, _, e0), c in sorted(pooled(data).items(), key=lambda kv: (kv[0][0], -kv[0][1], kv[0][3])):
        within = [np.var(v["runout"], ddof=1) for k, v in data.items()
                  if (k[0], k[1], k[3]) == (a, dx, e0) and len(v["runout"]) > 1]
        mean = np.mean(c["runout"])
        order = f"{100 * np.sqrt(np.mean(within)) / mean:.1f} %" if within else "one member"
        rows.append(f"| {a:g} | {dx:g} | {e0:g} | {order} | {100 * np.std(c['runout'], ddof=1) / mean:.1f} % |")
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("collapse", help="results/substep_bound/collapse.nc")
    ap.add_argument("--control", help="an ensemble study's collapse.nc at the default bound")
    args = ap.parse_args(argv)
    data = samples(args.collapse)
    if args.control:
        points = {(k[0], k[1], k[3]) for k in data}
        control = ensemble_samples(args.control)
        for key, c in control.items():
            if (key[0], key[1], key[3]) in points and key not in data:
                data[key] = c
    for table in (measure_table(data), finest_table(data), spread_table(data), density_table(data)):
        print("\n".join(table) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
