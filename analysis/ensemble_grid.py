"""The paper's grid with round-off ensembles, as docs/validation.md shows it: per aspect ratio
and initial void ratio the final runout (the record's primary measure, the 1 % front) and
height over di, the members' mean ± standard error (members used); each neighbouring pair of
e0 judged as the report judges the paper's density claims (sphsand.paper.claims: holds /
reversed / not resolved, a difference beyond twice the combined standard error); the means
against Lube et al. (2005); and the claims' rows.

    python -m analysis.ensemble_grid results/paper_ensemble/collapse.nc
    python -m analysis.ensemble_grid results/paper_pair_2mm_low/collapse.nc results/paper_pair_2mm_a7/collapse.nc
    python -m analysis.ensemble_grid --study studies/paper_ensemble.yaml --results DIR

Several collapse.nc are the parts of one grid split by aspect ratio (the same e0, spacing and
members; each a in one part only), joined along a before the tables: the claims across a
(the runout and height growing with a) then see the whole grid. With --study the records under
DIR/runs are combined first, in memory (a study still running: its missing members are left out
of the statistics and the tables count the members used). Markdown on standard output.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from sphsand.paper.claims import claims, column_measures, pair_verdicts
from sphsand.paper.deviation import deviation_table
from sphsand.study import combine, finest, load_study

#: the claims on the density: the paper's order along e0 (runout rises with e0, height falls)
ORDERS = {"runout_final": True, "height_final": False}


def combined_from_records(study_file: Path, results: Path) -> xr.Dataset:
    """collapse.nc of the records found so far (missing points and members: NaN, left out)."""
    study = load_study(study_file)
    paths = sorted((results / "runs").glob("*.nc"))
    with tempfile.TemporaryDirectory() as tmp:
        return combine(paths, Path(tmp) / "collapse.nc", study).load()


def joined_parts(datasets: list[xr.Dataset], names: list[str]) -> xr.Dataset:
    """One grid from parts split by aspect ratio. Refused: an a in two parts, or parts whose
    other axes (e0, members, spacing, the t/tc axis) differ, which the join would fill with NaN."""
    seen: dict[float, str] = {}
    for ds, name in zip(datasets, names):
        for a in ds.aspect_ratio.values:
            if float(a) in seen:
                raise ValueError(f"aspect ratio {float(a):g} is in both {seen[float(a)]} and {name}: "
                                 "parts of a grid must not share an a")
            seen[float(a)] = name
    try:
        joined = xr.concat(datasets, dim="aspect_ratio", data_vars="minimal", coords="minimal",
                           compat="override", join="exact", combine_attrs="drop_conflicts")
    except ValueError as err:
        raise ValueError(f"the parts {', '.join(names)} do not share their other axes "
                         f"(e0, member, spacing, t): {err}") from None
    return joined.sortby("aspect_ratio")


def _cell(mean: float, se: float, used: int) -> str:
    if not np.isfinite(mean):
        return "-"
    spread = f" ± {se:.3f}" if np.isfinite(se) else ""
    return f"{mean:.3f}{spread} ({used})"


def grid_tables(ds: xr.Dataset) -> list[str]:
    """Per measure a table a x e0 of mean ± standard error (members), with the pairs' verdicts."""
    m = column_measures(ds)
    reduced = finest(ds)
    used = reduced["members_used"] if "members_used" in reduced else None
    e0s = sorted(m.e0.unique())
    lines = []
    for what, increasing in ORDERS.items():
        name = what.split("_")[0]
        claim = "rises" if increasing else "falls"
        pairs = [f"{a:g}-{b:g}" for a, b in zip(e0s, e0s[1:])]
        lines += ["", f"**Final {name} / di**, mean ± standard error (members), and each pair of neighbouring "
                      f"e0 against the paper's order ({name} {claim} as e0 grows):", "",
                  "| a | " + " | ".join(f"e0 = {e:g}" for e in e0s) + " | " + " | ".join(pairs) + " |",
                  "|---" * (1 + len(e0s) + len(pairs)) + "|"]
        for a, s in m.groupby("aspect_ratio"):
            s = s.set_index("e0").reindex(e0s)
            n = [int(used.sel(aspect_ratio=a, e0=e)) if used is not None else 1 for e in e0s]
            cells = [_cell(s.loc[e, what], s.loc[e, f"{what}_se"], k) for e, k in zip(e0s, n)]
            verdicts = pair_verdicts(s[what].values, s[f"{what}_se"].values, increasing)
            lines.append(f"| {a:g} | " + " | ".join(cells) + " | " + " | ".join(verdicts) + " |")
    return lines


def lube_table(ds: xr.Dataset) -> list[str]:
    """Per a, the mean over e0 of the study's deviation table (sphsand.paper.deviation: the
    members' means against Lube's laws)."""
    d = deviation_table(ds)
    lines = ["", "**Against Lube et al. (2005)**, per a the mean over e0 (the e0 range in brackets):", "",
             "| a | runout | Lube | deviation | height | Lube | deviation |", "|---|---|---|---|---|---|---|"]
    for a, s in d.groupby("aspect_ratio"):
        r, h = s.runout, s.height
        lr, lh = float(s.runout_lube.iloc[0]), float(s.height_lube.iloc[0])
        lines.append(f"| {a:g} | {r.mean():.3f} ({r.min():.3f}-{r.max():.3f}) | {lr:.3f} | {r.mean() / lr - 1:+.1%} "
                     f"| {h.mean():.3f} ({h.min():.3f}-{h.max():.3f}) | {lh:.3f} | {h.mean() / lh - 1:+.1%} |")
    return lines


def claims_table(ds: xr.Dataset) -> list[str]:
    rows = claims(ds)
    lines = ["", "**The paper's claims** (the report's paper_claims.csv):", "",
             "| claim | measured | slices meeting it | by the ensembles | pairs |", "|---|---|---|---|---|"]
    for r in rows.itertuples():
        lines.append(f"| {r.claim} | {r.measured} | {r.met} of {r.of} | {r.significance or '-'} | {r.pairs or '-'} |")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("collapse", nargs="*", type=Path,
                    help="a study's collapse.nc, or the collapse.nc of the parts of a grid split by a")
    ap.add_argument("--study", type=Path, help="the study file, to combine the records found so far")
    ap.add_argument("--results", type=Path, help="with --study: the study's results folder")
    args = ap.parse_args(argv)
    if args.study:
        ds = combined_from_records(args.study, args.results or Path("results") / load_study(args.study)["name"])
    elif args.collapse:
        parts = [xr.open_dataset(path).load() for path in args.collapse]
        try:
            ds = parts[0] if len(parts) == 1 else joined_parts(parts, [str(p) for p in args.collapse])
        except ValueError as err:
            ap.error(str(err))
    else:
        ap.error("give a collapse.nc or --study")
    print("\n".join(grid_tables(ds) + lube_table(ds) + claims_table(ds)).lstrip("\n"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
