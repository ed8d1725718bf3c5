"""The numerical error a single run can expect at its spacing, from the project's own
convergence study (docs/validation.md, *Convergence*; the table is data/expected_error.yaml).

The study ran the column template at a = 0.5, 1.5 and 7, e0 = 0.95, with the default numerics
on the paper's fixed base, from 12.5 mm down to 2 mm (1.25 mm at a = 1.5). For each rung it
gives the signed relative difference (value - reference) / reference of the final runout and
height, where the reference is the ladder's limit at zero spacing when the ladder is in its
asymptotic range, and the finest run otherwise (then the error is a lower bound: the finest run
is not converged either). A run in between is interpolated in log(di/dx) along each measured
aspect ratio, then in log a; one outside the study's range takes its nearest edge, marked as
such, and one at or finer than the finest rung of a neighbouring aspect ratio gets NaN (the
study has nothing finer to compare it with). This is an estimate
for the template column: a channel, a custom scene, another model or other numerics get none.
"""

from __future__ import annotations

import functools
import math
from importlib import resources

import numpy as np

from ..config import yaml_load


def quantities() -> tuple[str, str]:
    """The finals the table's two columns are of: the runout measure it was built from (the
    table's `measure`; the connected front) and the height. A record names its expected errors
    after them: `<measure>_expected_error`, `height_expected_error`."""
    return str(table().get("measure", "runout_connected")), "height"


@functools.cache
def table() -> dict:
    """{"basis": str, "columns": {a: {"particles_across": [...], "runout": [...], "height": [...]}}}"""
    text = resources.files("sphsand").joinpath("data/expected_error.yaml").read_text()
    data = yaml_load(text)
    data.setdefault("measure", "runout_connected")
    data["columns"] = {float(a): {k: np.asarray(v, dtype=float) for k, v in col.items() if k != "reference"}
                       for a, col in data["columns"].items()}
    return data


def _bracket(values, x: float) -> tuple[int, int, float, bool]:
    """Indices and weight of x between the sorted values (in log), and whether x lay outside."""
    logs = np.log(np.asarray(values, dtype=float))
    lx = math.log(x)
    if lx <= logs[0] or lx >= logs[-1]:
        k = 0 if lx <= logs[0] else len(logs) - 1
        return k, k, 0.0, not math.isclose(lx, logs[k], abs_tol=1e-9)
    hi = int(np.searchsorted(logs, lx))
    return hi - 1, hi, (lx - logs[hi - 1]) / (logs[hi] - logs[hi - 1]), False


def expected_error(aspect_ratio: float, particles_across: float) -> dict:
    """{runout, height: signed relative error; outside: bool; basis: str} for a column of
    aspect ratio a with di/dx = particles_across particles across its base: interpolated in
    log(di/dx) along each measured aspect ratio's rungs, then in log a between them."""
    data = table()
    columns = data["columns"]
    ratios = sorted(columns)
    i0, i1, wa, outside = _bracket(ratios, aspect_ratio)
    result = {"outside": outside, "basis": data["basis"]}
    along = []
    for a, weight in ((ratios[i0], 1 - wa), (ratios[i1], wa)):
        col = columns[a]
        if weight == 0.0:  # at a measured aspect ratio: its own rungs alone (0 x NaN would be NaN)
            along.append({"runout": 0.0, "height": 0.0})
            continue
        if particles_across >= col["particles_across"][-1] * (1 - 1e-9):
            # at or beyond the reference (the finest rung) of this aspect ratio: no estimate
            along.append({"runout": math.nan, "height": math.nan})
            result["outside"] = True
            continue
        j0, j1, wr, out_r = _bracket(col["particles_across"], particles_across)
        result["outside"] = result["outside"] or out_r
        along.append({key: (1 - wr) * col[key][j0] + wr * col[key][j1] for key in ("runout", "height")})
    for key in ("runout", "height"):
        result[key] = float((1 - wa) * along[0][key] + wa * along[1][key])
    return result


def for_scene(scene) -> dict | None:
    """The expected error of a resolved scene, or None where the study says nothing (not the
    column template with SIMSAND on its default base and numerics)."""
    from ..config import fill_defaults
    from ..templates import column  # the table was measured on the column template

    config = scene.config
    if config.get("scene") != column.NAME or config["material"]["model"] != "simsand" or int(config["dimension"]) != 2:
        return None
    if config[column.NAME].get("base", {}).get("condition", "no_slip") != "no_slip":
        return None
    defaults = fill_defaults({})["numerics"]
    physics = ("kernel", "h_over_dx", "cfl", "viscosity_alpha", "viscosity_beta", "viscosity_wave_speed_floor",
               "viscosity_shear_switch",
               "artificial_stress",
               "gradient_correction", "correction_floor", "damping")
    if any(config["numerics"].get(k) != defaults[k] for k in physics):
        return None
    return expected_error(column.grid_point(config), column.reference_length(config[column.NAME]) / float(config["spacing"]))


def attach(ds, scene):
    """The record `ds` of a resolved `scene` with the expected error of its spacing (for_scene) as
    `<quantity>_expected_error` variables; unchanged where the convergence study says nothing or
    the record has no final runout (a study attaches it to each grid point's record)."""
    expected = for_scene(scene)
    if expected is None or "runout_final" not in ds:
        return ds
    ds = ds.copy()
    for name, quantity in zip(("runout", "height"), quantities()):
        ds[f"{quantity}_expected_error"] = ((), expected[name], {
            "units": "1", "long_name": f"expected relative error of {quantity}_final at this spacing (an estimate)",
            "comment": f"from the convergence study of sphsand (docs/validation.md), {expected['basis']}; "
                       + ("outside the study's range: its nearest edge" if expected["outside"] else "interpolated")})
    return ds


def build_table(finals: dict, base_length: float = 0.1) -> dict:
    """{a: {spacing: (runout, height)}} of a convergence study -> the table's data: per aspect
    ratio, the signed relative error of each rung against the reference (the Richardson limit
    of the finest three rungs when they are in the asymptotic range, the finest run otherwise)."""
    from ..richardson import extrapolate

    columns = {}
    for a in sorted(finals):
        rungs = sorted(finals[a], reverse=True)  # coarse to fine
        dx = np.array(rungs)
        col = {"particles_across": [round(base_length / d, 6) for d in rungs], "reference": {}}
        for k, key in enumerate(("runout", "height")):
            values = np.array([finals[a][d][k] for d in rungs])
            est = extrapolate(dx[-3:], values[-3:]) if len(rungs) >= 3 else None
            asymptotic = est is not None and est.flag == 0
            ref = est.limit if asymptotic else values[-1]
            col["reference"][key] = {"value": round(float(ref), 4),
                                     "kind": "limit" if asymptotic else f"finest run ({rungs[-1] * 1000:g} mm)"}
            col[key] = [round(float(v / ref - 1.0), 4) for v in values]
        columns[float(a)] = col
    return {"columns": columns}


def finals_of_study(ds, measure: str = "runout_connected") -> dict:
    """{a: {spacing: (runout, height)}} from a convergence study's collapse.nc: its
    spacing-only variants at e0 = 0.95 that came to rest, the runout of `measure`."""
    out: dict = {}
    for v in ds.variant.values:
        for a in ds.aspect_ratio.values:
            p = ds.sel(variant=v, aspect_ratio=a, e0=0.95)
            name = str(v)
            if str(p.stop_reason.values) == "rest" and name.startswith("dx") and name[2:].replace(".", "").isdigit():
                out.setdefault(float(a), {})[float(p.spacing)] = (float(p[f"{measure}_final"]), float(p.height_final))
    return out


def write_table(data: dict, path, source: str) -> None:
    import yaml

    header = ("# The error of a single run's final runout and height at its resolution (particles across\n"
              "# the base, di/dx), signed (value - reference) / reference, from the convergence study of\n"
              "# sphsand: the column template, e0 = 0.95, default numerics, the paper's fixed base.\n"
              f"# Written by sphsand.paper.accuracy from {source}; docs/validation.md shows it as a table.\n")
    body = {"measure": data.get("measure", "runout_connected"), "basis": data["basis"], "columns": data["columns"]}
    with open(path, "w") as f:
        f.write(header + yaml.safe_dump(body, sort_keys=False, default_flow_style=None, width=100))


def main(argv=None) -> int:
    """`python -m sphsand.paper.accuracy results/convergence/collapse.nc`: rewrites the package's
    table of expected errors from a run of studies/convergence.yaml."""
    import argparse

    import xarray as xr

    ap = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    ap.add_argument("collapse")
    args = ap.parse_args(argv)
    with xr.open_dataset(args.collapse) as ds:
        data = build_table(finals_of_study(ds, quantities()[0]))
    data["basis"], data["measure"] = basis(data), quantities()[0]
    target = resources.files("sphsand").joinpath("data/expected_error.yaml")
    write_table(data, str(target), args.collapse)
    print(f"wrote {target}")
    return 0


def basis(data: dict) -> str:
    kinds = sorted({r["kind"].split(" (")[0] for col in data["columns"].values() for r in col["reference"].values()})
    return "relative to the " + " or the ".join(kinds) + " of each measured aspect ratio (the table says which)"


if __name__ == "__main__":
    raise SystemExit(main())
