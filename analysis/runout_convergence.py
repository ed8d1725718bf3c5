"""Which runout measure converges: one table per measure from a ladder study with a round-off
ensemble (studies/runout_convergence.yaml), and each measure checked against the targets of a
primary runout (docs/validation.md, *The runout: which measure converges*).

    make study STUDY=runout_convergence
    python -m analysis.runout_convergence results/runout_convergence/collapse.nc [--markdown FILE]

Per rung and aspect ratio: the ensemble mean, its standard deviation and range over the members
that ran, and their count; per aspect ratio the ladder's limit at zero spacing with its error
bar (the ensemble spread folded in), the observed order and the flag. The targets, each per
aspect ratio: the spread at the finest rung at most 2 % of the mean, the change of the mean
between the two finest rungs at most 3 %, the ladder flagged asymptotic with an error bar of at
most 3 % of the limit, and the 5 mm mean within 5 % of the limit.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from sphsand import probes
from sphsand.richardson import FLAGS

MEASURES = ("runout", "height", *probes.RUNOUT_MEASURES)
TARGETS = {"spread_at_finest": 0.02, "change_between_finest": 0.03, "error_bar": 0.03, "at_5mm_from_limit": 0.05}


def targets(ds: xr.Dataset, measure: str, i: int, j: int = 0) -> dict:
    """The target figures of one measure at aspect ratio index i (relative, NaN where not known)."""
    mean = ds[f"{measure}_final_mean"].values[:, i, j]
    std = ds[f"{measure}_final_std"].values[:, i, j]
    limit = float(ds[f"{measure}_limit"].values[i, j])
    error = float(ds[f"{measure}_error"].values[i, j])
    flag = int(ds.convergence_flag.sel(quantity=measure).values[i, j])
    spacings = ds.spacing.values
    at5 = np.flatnonzero(np.isclose(spacings, 0.005))
    out = {"spread_at_finest": std[-1] / abs(mean[-1]),
           "change_between_finest": abs(mean[-1] - mean[-2]) / abs(mean[-1]),
           "error_bar": error / abs(limit) if flag == 0 else np.nan,
           "at_5mm_from_limit": abs(mean[at5[0]] - limit) / abs(limit) if at5.size and flag == 0 else np.nan}
    out["met"] = all(np.isfinite(v) and v <= TARGETS[k] for k, v in out.items())
    return out


def tables(ds: xr.Dataset) -> str:
    lines = []
    a_vals = ds.aspect_ratio.values
    for measure in [m for m in MEASURES if f"{m}_final_mean" in ds]:
        long_name = ds[f"{measure}_final"].attrs.get("long_name", measure)
        lines += [f"### `{measure}`: {long_name}", "",
                  "| spacing (mm) | " + " | ".join(f"a = {a:g}: mean ± std (min-max, n)" for a in a_vals) + " |",
                  "|---|" + "---|" * len(a_vals)]
        for k, dx in enumerate(ds.spacing.values):
            cells = []
            for i in range(len(a_vals)):
                n = int(ds.members_used.values[k, i, 0])
                mean, std = ds[f"{measure}_final_mean"].values[k, i, 0], ds[f"{measure}_final_std"].values[k, i, 0]
                lo, hi = ds[f"{measure}_final_min"].values[k, i, 0], ds[f"{measure}_final_max"].values[k, i, 0]
                cells.append("not run" if n == 0 else f"{mean:.3f}" if n == 1 else
                             f"{mean:.3f} ± {std:.3f} ({lo:.3f}-{hi:.3f}, {n})")
            lines.append(f"| {dx * 1000:g} | " + " | ".join(cells) + " |")
        limit_cells, target_cells = [], []
        for i in range(len(a_vals)):
            flag = int(ds.convergence_flag.sel(quantity=measure).values[i, 0])
            limit, error = ds[f"{measure}_limit"].values[i, 0], ds[f"{measure}_error"].values[i, 0]
            order = ds.convergence_order.sel(quantity=measure).values[i, 0]
            limit_cells.append(f"{limit:.3f} ± {error:.3f} (p = {order:.2f}, {FLAGS[flag]})" if np.isfinite(limit)
                               else f"none (p = {order:.2f}, {FLAGS[flag]})")
            t = targets(ds, measure, i)
            target_cells.append(", ".join(f"{k.replace('_', ' ')} {100 * v:.1f} %" if np.isfinite(v) else
                                          f"{k.replace('_', ' ')} -" for k, v in t.items() if k != "met")
                                + (": **met**" if t["met"] else ": not met"))
        lines.append("| limit | " + " | ".join(limit_cells) + " |")
        lines.append("| targets | " + " | ".join(target_cells) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("collapse", help="collapse.nc of a ladder study with an ensemble")
    ap.add_argument("--markdown", help="also write the tables to this file")
    args = ap.parse_args(argv)
    with xr.open_dataset(args.collapse) as ds:
        if "member" not in ds.dims or "spacing" not in ds.dims:
            raise SystemExit(f"{args.collapse}: not a ladder study with an ensemble (no spacing and member dimensions)")
        text = tables(ds.load())
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
