"""Which runout measure converges: one table per measure from a ladder study with a round-off
ensemble (studies/runout_convergence.yaml), each checked against the targets of a primary
runout (docs/validation.md, *The runout: which measure converges*).

    make study STUDY=runout_convergence
    python -m analysis.runout_convergence studies/runout_convergence.yaml [--thickness 0.01 0.015 0.02] \\
        [--markdown FILE]

Every measure is taken from each record's final snapshot (sphsand.fronts), the thickness and
extrapolated fronts at every h_c given, so that h_c can be chosen by measurement; a record that
did not come to rest is left out. Per rung and aspect ratio: the ensemble mean, its standard
deviation (ddof = 1) and range, and the count of members; per aspect ratio the ladder's limit at
zero spacing from the rungs' means (sphsand.richardson) with its error bar, the finest rung's
standard deviation folded in as collapse.nc does, the observed order and the flag. The targets,
per aspect ratio: the spread at the finest rung at most 2 % of its mean, the change of the mean
between the two finest rungs at most 3 %, the ladder asymptotic with an error bar of at most
3 % of the limit, and the 5 mm mean within 5 % of the limit.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from sphsand import fronts, io, richardson
from sphsand.resolve import resolve
from sphsand.study import grid_points, load_study, point_paths, point_record

TARGETS = {"spread": 0.02, "last_change": 0.03, "error_bar": 0.03, "at_5mm": 0.05}


def measures(ds, thicknesses) -> dict:
    """{measure: (d - di)/di} of a record's final snapshot (and h/di as `height`)."""
    scene = resolve(json.loads(ds.attrs["scene"]))
    geo, dx = scene.extras["geometry"], float(scene.config["spacing"])
    x = ds.position.isel(snapshot=-1).values
    along, up = geo["sign"] * x[:, geo["axis"]] - geo["back_x"], x[:, -1] - geo["base_z"]
    mass = np.ones(len(x))

    def norm(d):
        return (d - geo["di"]) / geo["di"]

    out = {"height": float(ds.height_final),
           "connected": norm(fronts.connected_extent(along, 0.0, dx, fronts.GAP)),
           "connected_wide": norm(fronts.connected_extent(along, 0.0, dx, fronts.WIDE_GAP)),
           "q99": norm(fronts.mass_quantile_front(along, mass, dx, 0.01)),
           "q995": norm(fronts.mass_quantile_front(along, mass, dx, 0.005))}
    for h_c in thicknesses:
        out[f"thickness_{h_c * 1000:g}mm"] = norm(fronts.thickness_front(along, up, dx, h_c))
        out[f"extrapolated_{h_c * 1000:g}mm"] = norm(fronts.extrapolated_front(along, up, dx, h_c))
    return out


def records_at_rest(study: dict, results: Path):
    """(a, variant, record) of every grid point of the study whose record came to rest."""
    for label, (a, e0, variant) in grid_points(study).items():
        path = Path(point_paths(results, label)["record"])
        if path.is_file():
            ds = point_record(io.open_record(path))
            if ds.attrs.get("stop_reason") == "rest":
                yield a, variant, ds


def collect(study: dict, results: Path, thicknesses) -> dict:
    """{(a, spacing): [measures of each member at rest]}"""
    rungs = {v["name"]: float(v["spacing"]) for v in study["variants"] if "spacing" in v}
    runs: dict = {}
    for a, variant, ds in records_at_rest(study, results):
        runs.setdefault((a, rungs[variant]), []).append(measures(ds, thicknesses))
    return runs


def summary(runs: dict, a: float, spacings, name: str) -> dict:
    rows = []
    for dx in spacings:
        values = np.array([m[name] for m in runs.get((a, dx), [])])
        rows.append({"spacing": dx, "n": values.size, "mean": values.mean() if values.size else math.nan,
                     "std": values.std(ddof=1) if values.size > 1 else math.nan,
                     "min": values.min() if values.size else math.nan, "max": values.max() if values.size else math.nan})
    means = np.array([r["mean"] for r in rows])
    errors = np.array([r["std"] / math.sqrt(r["n"]) if r["n"] > 1 else math.nan for r in rows])
    est = richardson.extrapolate(np.array(spacings), means, errors)
    spread = rows[-1]["std"]
    error = math.hypot(est.error, spread) if np.isfinite(spread) else est.error
    targets = {"spread": spread / abs(rows[-1]["mean"]),
               "last_change": abs(rows[-1]["mean"] - rows[-2]["mean"]) / abs(rows[-1]["mean"]),
               "error_bar": error / abs(est.limit) if est.flag in (0, 6) else math.nan,
               "at_5mm": next((abs(r["mean"] - est.limit) / abs(est.limit) for r in rows
                               if math.isclose(r["spacing"], 0.005)), math.nan) if est.flag in (0, 6) else math.nan}
    met = all(np.isfinite(v) and v <= TARGETS[k] for k, v in targets.items()) and est.flag == 0
    return {"rows": rows, "limit": est.limit, "error": error, "order": est.order, "flag": richardson.FLAGS[est.flag],
            "targets": targets, "met": met}


def target_table(runs: dict, names, a_vals, spacings) -> list:
    """One row per measure: per aspect ratio the spread at the finest rung, the last change, the
    limit's error bar and the 5 mm value's distance from the limit (all relative)."""
    lines = ["| measure | " + " | ".join(f"a = {a:g}: spread / change / error bar / 5 mm" for a in a_vals) + " |",
             "|---|" + "---|" * len(a_vals)]
    for name in names:
        cells = []
        for a in a_vals:
            s = summary(runs, a, spacings, name)
            t = s["targets"]
            cells.append(" / ".join(f"{100 * t[k]:.1f} %" if np.isfinite(t[k]) else "-"
                                    for k in ("spread", "last_change", "error_bar", "at_5mm"))
                         + (" (met)" if s["met"] else ""))
        lines.append(f"| `{name}` | " + " | ".join(cells) + " |")
    return lines + [""]


def tables(runs: dict) -> str:
    a_vals = sorted({a for a, _ in runs})
    spacings = sorted({dx for _, dx in runs}, reverse=True)
    names = list(next(iter(runs.values()))[0])
    lines = target_table(runs, names, a_vals, spacings)
    for name in names:
        lines += [f"**`{name}`**", "",
                  "| spacing (mm) | " + " | ".join(f"a = {a:g}: mean ± std (range, n)" for a in a_vals) + " |",
                  "|---|" + "---|" * len(a_vals)]
        s = {a: summary(runs, a, spacings, name) for a in a_vals}
        for k, dx in enumerate(spacings):
            cells = []
            for a in a_vals:
                r = s[a]["rows"][k]
                cells.append("-" if r["n"] == 0 else f"{r['mean']:.3f}" if r["n"] == 1 else
                             f"{r['mean']:.3f} ± {r['std']:.3f} ({r['min']:.3f}-{r['max']:.3f}, {r['n']})")
            lines.append(f"| {dx * 1000:g} | " + " | ".join(cells) + " |")
        lines.append("| limit | " + " | ".join(
            (f"{s[a]['limit']:.3f} ± {s[a]['error']:.3f} (p = {s[a]['order']:.2f}, {s[a]['flag']})"
             if np.isfinite(s[a]["limit"]) else f"none ({s[a]['flag']})") for a in a_vals) + " |")
        lines.append("| targets | " + " | ".join(
            ", ".join(f"{k} {100 * v:.1f} %" if np.isfinite(v) else f"{k} -" for k, v in s[a]["targets"].items())
            + (": **met**" if s[a]["met"] else "") for a in a_vals) + " |")
        lines.append("")
    return "\n".join(lines)


def resolution_table(study: dict, results: Path, runs: dict, name: str = "q99") -> str:
    """docs/validation.md, *Choosing a resolution*: per rung the primary runout's error against
    its reference (the ladder's limit where it is asymptotic or the finest rungs agree within the
    ensemble spread, else the finest mean), its spread over the members, the height's largest
    error against the finest rung's mean, and the median wall time of one run at a = 1.5 and 7."""
    a_vals = sorted({a for a, _ in runs})
    spacings = sorted({dx for _, dx in runs}, reverse=True)
    rungs = {v["name"]: float(v["spacing"]) for v in study["variants"] if "spacing" in v}
    walls: dict = {}
    for a, variant, ds in records_at_rest(study, results):
        walls.setdefault((a, rungs[variant]), []).append(float(ds.attrs["wall_time"]))
    di = float(study["scene"].get("column", {}).get("base_length", 0.1))
    heads = ["spacing (particles across di)", "runout error, " + " / ".join(f"a = {a:g}" for a in a_vals),
             "spread, " + " / ".join(f"a = {a:g}" for a in a_vals), "height error (largest)",
             "one run, " + " / ".join(f"a = {a:g}" for a in a_vals if a >= 1.5)]
    lines = ["| " + " | ".join(heads) + " |", "|" + "---|" * len(heads)]
    primary = {a: summary(runs, a, spacings, name) for a in a_vals}
    height = {a: summary(runs, a, spacings, "height") for a in a_vals}
    for k, dx in enumerate(spacings):
        err, spread, h_err, wall = [], [], [], []
        for a in a_vals:
            s = primary[a]
            finest = next((row for row in reversed(s["rows"]) if row["n"]), s["rows"][-1])
            ref = s["limit"] if np.isfinite(s["limit"]) else finest["mean"]
            r = s["rows"][k]
            err.append(f"{100 * (r['mean'] / ref - 1):+.1f} %" if r["n"] else "-")
            spread.append(f"{100 * r['std'] / r['mean']:.1f} %" if r["n"] > 1 else "-")
            hr = height[a]["rows"][k]
            hf = next((row for row in reversed(height[a]["rows"]) if row["n"]), hr)
            if hr["n"] and hf["n"]:
                h_err.append(abs(hr["mean"] / hf["mean"] - 1))
            if a >= 1.5:
                times = walls.get((a, dx), [])
                wall.append(f"{np.median(times) / 60:.1f} min" if times else "-")
        lines.append(f"| {dx * 1000:g} mm ({di / dx:.0f}) | " + " / ".join(err) + " | " + " / ".join(spread) + " | "
                     + (f"{100 * max(h_err):.1f} %" if h_err else "-") + " | " + " / ".join(wall) + " |")
    def reference(a):
        s = primary[a]
        if np.isfinite(s["limit"]):
            return f"the limit {s['limit']:.3f} ({s['flag']})"
        row = next((r for r in reversed(s["rows"]) if r["n"]), s["rows"][-1])
        return f"the {row['spacing'] * 1000:g} mm mean {row['mean']:.3f} (no limit: {s['flag']})"

    refs = ", ".join(f"a = {a:g}: {reference(a)}" for a in a_vals)
    return "\n".join(lines) + f"\n\nReferences of `{name}`: {refs}.\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="the study's YAML (a ladder with an ensemble)")
    ap.add_argument("--results", help="its results folder (default results/<name>)")
    ap.add_argument("--thickness", type=float, nargs="+", default=[0.01], help="h_c of the thickness fronts (m)")
    ap.add_argument("--markdown", help="also write the tables to this file")
    ap.add_argument("--resolution", action="store_true",
                    help="also print the table of docs/validation.md, Choosing a resolution (the primary runout)")
    args = ap.parse_args(argv)
    study = load_study(args.study)
    results = Path(args.results or f"results/{study['name']}")
    runs = collect(study, results, args.thickness)
    if not runs:
        raise SystemExit(f"{results}: no record at rest")
    text = tables(runs)
    if args.resolution:
        text += "\n" + resolution_table(study, results, runs)
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
