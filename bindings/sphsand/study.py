"""Studies: a grid of aspect ratio a x initial void ratio e0 over one scene template.

Used by the Snakemake workflow (workflow/) and directly:
  load_study(path) -> validated study (the study schema, sphsand/schemas/study.schema.yaml,
                      and the scene schema for every grid point)
  grid_scene(study, a, e0) -> the scene of one grid point
  run_point(study, a, e0, out) -> runs it, writes the per-run record atomically
  combine(paths, out, study) -> results/<study>/collapse.nc with dims (aspect_ratio, e0, t)
"""

from __future__ import annotations

import copy
import itertools
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from . import _core, __version__, accuracy, cost, ensemble, io, probes, record, richardson, runner
from .config import ConfigError, fill_defaults, model_schemas, read_yaml, validate
from .materials import parameter_names
from .resolve import resolve
from .simulation import Simulation
from .lube import lube_height, lube_runout


def study_schema(path: str | Path | None = None) -> dict:
    """The study schema: the package's (schemas/study.schema.yaml, the one the workflow uses
    too), or the file given."""
    source = Path(path) if path else Path(__file__).resolve().parent / "schemas" / "study.schema.yaml"
    if not source.is_file():
        raise ConfigError(f"study schema {source} not found")
    return yaml.safe_load(source.read_text())


def point_label(a: float, e0: float, variant: str | None = None) -> str:
    return f"a{a:g}_e{e0:g}" + (f"_{variant}" if variant else "")


def variant_names(study: dict) -> list:
    """The study's variants, or [None] when it has none."""
    return [v["name"] for v in study.get("variants", [])] or [None]


def grid_points(study: dict) -> dict:
    """{label: (a, e0, variant)} of every run of the study (variant None without variants)."""
    points = {}
    for variant in study.get("variants", [None]):
        name = variant["name"] if variant else None
        aspect = variant.get("aspect_ratio", study["grid"]["aspect_ratio"]) if variant else study["grid"]["aspect_ratio"]
        for a in aspect:
            for e0 in study["grid"]["e0"]:
                points[point_label(a, e0, name)] = (float(a), float(e0), name)
    return points


# the grid's own axes: a dotted key may not set them
GRID_AXES = ("column.aspect_ratio", "channel.height", "material.parameters.initial_void_ratio")
# the dimensions of a study's combined record; a grid point's own record carries each with one element
GRID_DIMS = io.GRID_DIMS


def set_dotted(scene: dict, path: str, value) -> None:
    """scene[a][b][c] = value for path 'a.b.c', creating the blocks on the way."""
    *blocks, last = path.split(".")
    node = scene
    for i, key in enumerate(blocks):
        node = node.setdefault(key, {})
        if not isinstance(node, dict):
            raise ConfigError(f"study: {path}: {'.'.join(blocks[:i + 1])} is not a block of keys")
    node[last] = copy.deepcopy(value)


def dotted_axes(study: dict) -> dict:
    """{dotted path: values} of the grid's axes beyond aspect_ratio and e0."""
    return {k: v for k, v in study["grid"].items() if "." in k}


def _dotted_variants(study: dict) -> list:
    """Every combination of the dotted axes' values as a variant with `set`."""
    axes = dotted_axes(study)
    out = []
    for values in itertools.product(*axes.values()):
        pairs = dict(zip(axes, values))
        name = "_".join(f"{k}-{v:g}" if isinstance(v, (int, float)) and not isinstance(v, bool) else f"{k}-{v}"
                        for k, v in pairs.items())
        out.append({"name": name, "set": pairs})
    return out


def grid_scene(study: dict, a: float, e0: float, variant: str | None = None) -> dict:
    scene = copy.deepcopy(study["scene"])
    scene.setdefault("name", f"{study['name']}_{point_label(a, e0, variant)}")
    if variant is not None:
        v = next(x for x in study["variants"] if x["name"] == variant)
        for key in ("spacing", "dimension"):
            if key in v:
                scene[key] = v[key]
        if "numerics" in v:
            scene["numerics"] = {**scene.get("numerics", {}), **v["numerics"]}
        for block in ("column", "channel"):  # the template's block, key by key (base, gate, walls)
            if block in v:
                scene[block] = {**scene.get(block, {}), **copy.deepcopy(v[block])}
        for path, value in v.get("set", {}).items():
            set_dotted(scene, path, value)
    if scene["scene"] == "column":
        scene.setdefault("column", {})["aspect_ratio"] = float(a)
    elif scene["scene"] == "channel":  # the grid's a = height / length of the block
        channel = scene.setdefault("channel", {})
        channel["height"] = float(a) * float(channel.get("length", 0.2))
    mat = scene.setdefault("material", {})
    if "initial_void_ratio" in parameter_names(mat.get("model", "")):
        mat.setdefault("parameters", {})["initial_void_ratio"] = float(e0)
    return scene


def spacing_variants(study: dict, a: float | None = None) -> list:
    """The variants that change only the spacing (and run at aspect ratio a, when given)."""
    return [v for v in study.get("variants", []) if set(v) <= {"name", "description", "spacing", "aspect_ratio"}
            and (a is None or a in v.get("aspect_ratio", study["grid"]["aspect_ratio"]))]


def reference_variant(study: dict, a: float | None = None) -> str | None:
    """The variant the others are compared with at aspect ratio a: reference_variant if given,
    else the finest spacing among the variants that run at a and change only the spacing."""
    if not study.get("variants"):
        return None
    if "reference_variant" in study:
        return study["reference_variant"]
    plain = spacing_variants(study, a) or study["variants"]
    return min(plain, key=lambda v: v.get("spacing", study["scene"].get("spacing", 1.0)))["name"]


def ladder(study: dict) -> list:
    """The study's spacing ladder, coarse to fine, or [] without one."""
    return sorted((float(dx) for dx in study.get("resolution", {}).get("ladder", [])), reverse=True)


def ensemble_size(study: dict) -> int:
    """The members of the study's round-off ensemble (resolution.ensemble), 1 without one."""
    return int(study.get("resolution", {}).get("ensemble", 1))


def ladder_variant(dx: float) -> str:
    return f"dx{dx * 1000:g}mm"


def member_variant(rung: str | None, member: int) -> str:
    """The variant of an ensemble's member at a ladder's rung (None without a ladder)."""
    return f"{rung}_m{member}" if rung else f"m{member}"


def members(study: dict) -> list:
    """[(rung variant or None, member index or None, variant name)] of every variant a
    `resolution` block makes, in the study's order: the ladder's rungs coarse first (None
    without a ladder), and per rung its ensemble's members (None without an ensemble)."""
    rungs = [ladder_variant(dx) for dx in ladder(study)] or [None]
    n = ensemble_size(study)
    return [(r, k if n > 1 else None, member_variant(r, k) if n > 1 else r) for r in rungs for k in range(n)]


def _resolution_variants(study: dict) -> list:
    """The variants a `resolution` block makes (`members`): a rung sets the spacing; member 0
    runs in the lattice order, member k > 0 with numerics.order_seed = k: the same physics,
    another order of every floating-point sum."""
    spacing = {ladder_variant(dx): dx for dx in ladder(study)}
    out = []
    for rung, k, name in members(study):
        v = {"name": name, **({"spacing": spacing[rung]} if rung else {})}
        if k:
            v["numerics"] = {"order_seed": k}
        out.append(v)
    return out


def figure_points(study: dict) -> list:
    """The grid points whose records the deposit figures draw: every point without a ladder or
    an ensemble; on a ladder its finest rung; in an ensemble its member 0."""
    points = grid_points(study)
    if "resolution" not in study:
        return sorted(points)
    finest = members(study)
    keep = {name for rung, k, name in finest if (not ladder(study) or rung == ladder_variant(ladder(study)[-1]))
            and not k}
    return sorted(p for p, (a, e0, v) in points.items() if v in keep)


def estimated_core_seconds(study: dict, a: float, e0: float, variant: str | None = None) -> float:
    """The estimated core-seconds of one grid point (sphsand.cost)."""
    scene = grid_scene(study, a, e0, variant)
    cfl = float(scene.get("numerics", {}).get("cfl", fill_defaults({})["numerics"]["cfl"]))
    return cost.estimate(scene, cfl, a)["core_seconds"]


def estimated_wall_seconds(study: dict, a: float, e0: float, variant: str | None = None) -> float:
    """The estimated wall seconds of one grid point's job on the study's threads (sphsand.cost)."""
    return cost.wall_seconds(estimated_core_seconds(study, a, e0, variant), int(study.get("threads", 1)))


def runtime_minutes(study: dict, a: float, e0: float, variant: str | None = None) -> int:
    """What a grid point's job asks of a cluster: the study's `runtime`, or the cost model's
    (sphsand.cost.runtime_minutes: three times the estimate on the study's threads, at least 10)."""
    if "runtime" in study:
        return int(study["runtime"])
    return cost.runtime_minutes(estimated_core_seconds(study, a, e0, variant), int(study.get("threads", 1)))


def job_priorities(study: dict) -> dict:
    """{label: priority} for the workflow's scheduler (higher first): in an ensemble member 0 of
    every point first, then member 1 and so on; within a member, on a ladder the coarse rungs
    first, so that a partial result is useful early; within a rung (and without a ladder) the
    longest runs first, so that the cores finish together."""
    points = grid_points(study)
    cost = {label: estimated_core_seconds(study, *point) for label, point in points.items()}
    order = sorted(points, key=lambda label: -cost[label])
    n_rungs, n_members = max(1, len(ladder(study))), ensemble_size(study)
    rung_rank = {ladder_variant(dx): k for k, dx in enumerate(ladder(study))}
    # member by member, within a member rung by rung: the earlier the higher the tier
    tier = {name: (n_members - 1 - (k or 0)) * n_rungs + (n_rungs - 1 - rung_rank.get(rung, 0))
            for rung, k, name in members(study)} if "resolution" in study else {}
    n = len(order)
    return {label: tier.get(points[label][2], 0) * n + (n - order.index(label)) for label in points}


def load_study(source, schema: str | Path | None = None) -> dict:
    """Validates a study (path or mapping) and every grid point's scene; returns it with defaults
    filled. `schema`: the study schema file (default: the package's). Every point is resolved and
    its engine built, so a point the engine would refuse at start stops the study here, before
    any job runs."""
    study = read_yaml(source, what="study") if isinstance(source, (str, Path)) else copy.deepcopy(dict(source))
    schema = study_schema(schema)
    validate(study, schema=schema, what="study")
    study = fill_defaults(study, schema)
    template = study["scene"].get("scene")
    if template not in ("column", "channel"):
        raise ConfigError(f"study: scene.scene = {template!r}; allowed: 'column' or 'channel' (a study varies "
                          "the template's aspect ratio; a custom scene has none)")
    model = study["scene"].get("material", {}).get("model")
    if "initial_void_ratio" not in parameter_names(model or ""):
        sands = [m for m in model_schemas() if "initial_void_ratio" in parameter_names(m)]
        raise ConfigError(f"study: scene.material.model = {model!r} with grid.e0 = {study['grid']['e0']}; allowed: "
                          + ", ".join(map(repr, sands)) + " (the grid's e0 is a model's initial void ratio, "
                          f"initial_void_ratio; {model!r} has none)")
    if "resolution" in study:  # the ladder's rungs (and members) become the study's variants, coarse first
        generated = _resolution_variants(study)
        if study.get("variants", generated) != generated:
            raise ConfigError(f"study: resolution.{' and resolution.'.join(sorted(study['resolution']))} and variants "
                              "together; allowed: one of the two (a ladder runs every grid point at every spacing, "
                              "an ensemble every grid point n times)")
        study["variants"] = generated
    if dotted_axes(study):  # the dotted axes' combinations become the study's variants
        if "variants" in study or "resolution" in study:
            raise ConfigError(f"study: grid keys {', '.join(dotted_axes(study))} together with "
                              f"{'variants' if 'variants' in study else 'resolution.ladder'}; allowed: one of the two "
                              "(each makes the study's variant axis)")
        study["variants"] = _dotted_variants(study)
    for v in study.get("variants", []):
        for path in v.get("set", {}):
            if path in GRID_AXES or path.split(".")[0] == "scene":
                raise ConfigError(f"study: {path} set by variant {v['name']!r} or the grid; allowed: any scene key "
                                  f"but the template and the grid's own axes ({', '.join(GRID_AXES)})")
    names = [v["name"] for v in study.get("variants", [])]
    if len(set(names)) != len(names):
        raise ConfigError(f"study: variants have repeated names {names}; allowed: unique names")
    if "reference_variant" in study and study["reference_variant"] not in names:
        raise ConfigError(f"study: reference_variant = {study['reference_variant']!r} is not a variant; "
                          f"allowed: {', '.join(names) or 'none (the study has no variants)'}")
    for v in study.get("variants", []):
        extra = [a for a in v.get("aspect_ratio", []) if a not in study["grid"]["aspect_ratio"]]
        if extra:
            raise ConfigError(f"study: variants[{v['name']}].aspect_ratio {extra} not in grid.aspect_ratio; "
                              f"allowed: {study['grid']['aspect_ratio']}")
    for label, (a, e0, variant) in grid_points(study).items():
        try:  # every start-up check a run applies, the engine's own included (refused: an error now)
            Simulation(resolve(grid_scene(study, a, e0, variant)))
        except ConfigError as exc:
            where = f"a = {a:g}, e0 = {e0:g}" + (f", variant {variant}" if variant else "")
            raise ConfigError(f"study {study['name']}: grid point {where}: {exc}") from None
    return study


def run_point(study: dict, a: float, e0: float, out: str | Path, threads: int | None = None,
              checkpoint: str | Path | None = None, variant: str | None = None) -> xr.Dataset:
    """Runs one grid point; the record is written atomically and marked failed on a guard.
    With `checkpoint`, the run is checkpointed (and resumed from a matching checkpoint); the
    checkpoint is removed once the record is written."""
    scene = resolve(grid_scene(study, a, e0, variant))
    label = f"a = {a:g}, e0 = {e0:g}" + (f", {variant}" if variant else "")

    def on_the_grid(ds: xr.Dataset) -> xr.Dataset:  # an ordinary run record, the point as scalar coordinates
        ds = ds.assign_coords(aspect_ratio=((), float(a), {"units": "1", "long_name": "initial aspect ratio hi/di"}),
                              e0=((), float(e0), {"units": "1", "long_name": "initial void ratio"}))
        if variant is not None:
            ds = ds.assign_coords(variant=((), variant, {"long_name": "numerics variant"}))
        ds.attrs["grid_point"] = point_label(a, e0, variant)
        return ds

    return runner.run_and_record(scene, out, progress=runner.log_progress(60.0, label, scene),
                                 threads=threads or study["threads"], checkpoint=checkpoint, decorate=on_the_grid)[1]


def point_record(ds: xr.Dataset) -> xr.Dataset:
    """A grid point's record as a single run's record (sphsand.io.as_run_record: the one-element
    grid dimensions of a record written before 0.2.0 become scalar coordinates)."""
    return io.as_run_record(ds)


def record_point(ds: xr.Dataset) -> tuple:
    """(variant or None, a, e0) of a run record: a study's record's scalar coordinates; a
    `sphsand run` record's from its scene (the template's aspect ratio, the initial void ratio)."""
    if "aspect_ratio" in ds.coords and "e0" in ds.coords:
        return (str(ds["variant"].values) if "variant" in ds.coords else None,
                float(ds["aspect_ratio"]), float(ds["e0"]))
    scene = json.loads(ds.attrs["scene"])
    e0 = float(scene["material"]["parameters"]["initial_void_ratio"])
    if scene.get("scene") == "channel":
        return None, float(scene["channel"]["height"]) / float(scene["channel"]["length"]), e0
    return None, float(scene["column"]["aspect_ratio"]), e0


def point_paths(results: str | Path, label: str) -> dict[str, str]:
    """The workflow's files of one grid point under `results` (Snakefile rules and `status` both
    use this): its record, checkpoint, Snakemake benchmark and log. With label "{point}" the
    values are the rules' wildcard patterns."""
    return {"record": f"{results}/runs/{label}.nc", "checkpoint": f"{results}/checkpoints/{label}.npz",
            "benchmark": f"{results}/benchmarks/{label}.tsv", "log": f"{results}/logs/{label}.log"}


def _series_on_grid(ds: xr.Dataset, name: str, t: np.ndarray) -> np.ndarray:
    """A run's series on the common t axis: interpolated; held at its last value once the run
    stopped at rest (the material does not move any more); NaN after a failure or t_end."""
    src_t = ds["t"].values
    values = ds[name].values.reshape(-1)
    out = np.interp(t, src_t, values, right=np.nan)
    if ds.attrs.get("stop_reason") == "rest":
        out[t > src_t[-1]] = values[-1]
    return out


def _final_measures(ds: xr.Dataset, run: xr.Dataset) -> dict:
    """{measure_final: value} of every runout measure (sphsand.probes.RUNOUT_MEASURES) and the
    height: the record's; for a record written before a measure existed, the measure from its last
    snapshot when that is the final state (the particles' masses equal, as on the lattice); NaN
    otherwise."""
    names = [f"{name}_final" for name in record.FINAL_SERIES]
    out = {name: float(run[name]) for name in names if name in run}
    if _before_measures(run):  # its runout is the connected front: the primary comes from the snapshot
        out["runout_connected_final"] = out.pop("runout_final")
    if len(out) == len(names):
        return out
    lost = {name: np.nan for name in names if name not in out}
    if "position" not in run or "snapshot_t" not in run or not run.sizes.get("t"):
        return {**out, **lost}
    if abs(float(run.snapshot_t.values[-1]) - float(run.t.values[-1])) > 1e-9:
        return {**out, **lost}
    probe = probes.for_scene(resolve(json.loads(ds.attrs["scene"])))
    if not isinstance(probe, probes.CollapseProbe):
        return {**out, **lost}
    x = run.position.isel(snapshot=-1).values
    x = x[np.isfinite(x).all(axis=1)]
    measured = {f"{k}_final": v for k, v in probe.runouts(x, np.ones(len(x))).items()}
    measured["runout_final"] = measured[f"{probes.PRIMARY_RUNOUT}_final"]
    return {**out, **{name: measured.get(name, np.nan) for name in lost}}


def _before_measures(run: xr.Dataset) -> bool:
    """Whether a record was written before the runout measures: its `runout` is the connected front."""
    return "runout" in run and "runout_connected" not in run


def _series(run: xr.Dataset, name: str) -> str | None:
    """The record's variable that holds series `name` (a record from before the runout measures
    holds the connected front as `runout`, and no primary unless that is the connected front)."""
    if _before_measures(run):
        if name == "runout_connected":
            return "runout"
        if name == "runout":
            return "runout" if probes.PRIMARY_RUNOUT == "runout_connected" else None
    return name if name in run else None


#: the time series collapse.nc carries on its common t axis
COMBINED_SERIES = ("runout", "height", "kinetic_energy", *probes.RUNOUT_MEASURES)


def combine(paths, out: str | Path, study: dict) -> xr.Dataset:
    """results/<study>/collapse.nc: dims (aspect_ratio, e0, t), with a leading `variant` dim when
    the study has variants (points a variant skips are 'missing' with NaN values)."""
    v_vals = variant_names(study)
    a_vals = sorted(float(a) for a in study["grid"]["aspect_ratio"])
    e_vals = sorted(float(e) for e in study["grid"]["e0"])
    t = np.linspace(0.0, float(study["t_max"]), int(study["t_samples"]))
    shape = (len(v_vals), len(a_vals), len(e_vals))
    series = {k: np.full(shape + (t.size,), np.nan) for k in COMBINED_SERIES}
    final_names = [f"{name}_final" for name in record.FINAL_SERIES]
    expected_names = [f"{q}_expected_error" for q in accuracy.quantities()]
    finals = {k: np.full(shape, np.nan) for k in (*final_names, *expected_names)}
    meta_f = {k: np.full(shape, np.nan) for k in ("spacing", "wall_time", "tc")}
    meta_i = {k: np.zeros(shape, np.int32) for k in ("particles", "steps", "threads", "failed", "dimension")}
    reason = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    revision = np.full(shape, "", dtype=object)
    seen = set()
    for path in paths:
        run = ds = io.open_record(path)
        variant, a, e0 = record_point(ds)
        key = (v_vals.index(variant), a_vals.index(a), e_vals.index(e0))
        seen.add(key)
        failed = int(ds.attrs["failed"])
        for name, arr in series.items():
            source = _series(run, name)
            if source is not None:
                arr[key] = _series_on_grid(run, source, t)
        if not failed:
            for name, value in _final_measures(ds, run).items():
                finals[name][key] = value
            for name in expected_names:
                if name in run:
                    finals[name][key] = float(run[name])
        scene = json.loads(ds.attrs["scene"])
        meta_f["spacing"][key] = scene["spacing"]
        meta_f["wall_time"][key] = float(ds.attrs["wall_time"])
        meta_f["tc"][key] = float(run["tc"])
        meta_i["particles"][key] = int(ds.attrs["n_particles"])
        meta_i["steps"][key] = int(ds.attrs["steps"])
        meta_i["threads"][key] = int(ds.attrs["threads"])
        meta_i["failed"][key] = failed
        meta_i["dimension"][key] = int(scene.get("dimension", 2))
        reason[key] = ds.attrs["stop_reason"]
        error[key] = ds.attrs.get("error", "")
        revision[key] = ds.attrs.get("git_revision", "")
    expected = {(v_vals.index(v), a_vals.index(a), e_vals.index(e)) for a, e, v in grid_points(study).values()}
    for key in np.ndindex(*shape):
        if key not in expected:
            reason[key] = "not_in_study"  # a variant restricted to some aspect ratios
    dims3, dims2 = (*GRID_DIMS, "t"), GRID_DIMS
    coords = {
        "variant": ("variant", np.array([v or "" for v in v_vals], dtype=str), {"long_name": "numerics variant"}),
        "aspect_ratio": ("aspect_ratio", np.array(a_vals), {"units": "1", "long_name": "initial aspect ratio hi/di"}),
        "e0": ("e0", np.array(e_vals), {"units": "1", "long_name": "initial void ratio"}),
        "t": ("t", t, {"units": "1", "long_name": "normalized time t/tc"}),
    }
    out_ds = xr.Dataset(coords=coords)
    for name in COMBINED_SERIES:
        if name == "runout" or np.isfinite(series[name]).any():
            units, long_name = record.SERIES_META[name]
            out_ds[name] = (dims3, series[name], {"units": units, "long_name": long_name})
    for name in final_names:
        if name in ("runout_final", "height_final") or np.isfinite(finals[name]).any():
            out_ds[name] = (dims2, finals[name], {"units": "1", "long_name": f"final {record.SERIES_META[name[:-6]][1]}"})
    out_ds["runout_final"].attrs["comment"] = f"the primary measure: {probes.PRIMARY_RUNOUT}_final"
    for what in accuracy.quantities():
        if np.isfinite(finals[f"{what}_expected_error"]).any():
            out_ds[f"{what}_expected_error"] = (dims2, finals[f"{what}_expected_error"], {
                "units": "1", "long_name": f"expected relative error of {what}_final at its spacing (an estimate)",
                "comment": "(value - converged) / converged from the convergence study of sphsand, interpolated in a "
                           "and di/dx (docs/validation.md); NaN where the study says nothing"})
    out_ds["runout_lube"] = ("aspect_ratio", [lube_runout(a) for a in a_vals],
                             {"units": "1", "long_name": "Lube et al. (2005) runout: 1.2 a (a < 1.8), 1.9 a^(2/3) (a > 2.8), linear between"})
    out_ds["height_lube"] = ("aspect_ratio", [lube_height(a) for a in a_vals],
                             {"units": "1", "long_name": "Lube et al. (2005) height: a (a < 1.15), a^(2/5) (a > 1.15)"})
    out_ds["spacing"] = (dims2, meta_f["spacing"], {"units": "m", "long_name": "particle spacing"})
    out_ds["wall_time"] = (dims2, meta_f["wall_time"], {"units": "s", "long_name": "wall time of the run"})
    out_ds["tc"] = (dims2, meta_f["tc"], {"units": "s", "long_name": "characteristic time sqrt(hi/g)"})
    for k, long_name in (("particles", "material particles"), ("steps", "time steps"),
                         ("threads", "OpenMP threads"), ("failed", "1 if the run failed a guard"),
                         ("dimension", "2 (plane strain) or 3")):
        out_ds[k] = (dims2, meta_i[k], {"units": "1", "long_name": long_name})
    out_ds["stop_reason"] = (dims2, reason.astype(str), {"long_name": "rest, t_end, max_steps, failed, missing or not_in_study"})
    out_ds["error"] = (dims2, error.astype(str), {"long_name": "failure reason of the run"})
    out_ds["engine_revision"] = (dims2, revision.astype(str), {"long_name": "git revision of the engine that ran the point (its wall time belongs to it)"})
    if v_vals == [None]:
        out_ds = out_ds.isel(variant=0, drop=True)
    else:
        if ensemble_size(study) > 1:
            out_ds = ensemble.with_member_dimension(out_ds, [r for r, k, n in members(study) if not k],
                                                    ensemble_size(study), member_variant)
        if ladder(study):
            out_ds = _with_spacing_dimension(out_ds, study)
    out_ds.attrs.update({"Conventions": "CF-1.8", "title": f"sphsand study {study['name']}",
                         "source": f"sphsand {__version__}", "engine_version": _core.version,
                         "git_revision": _core.git_revision, "engine_identity": _core.engine_identity,
                         "study": json.dumps(study, sort_keys=True)})
    missing = [[v_vals[k], a_vals[i], e_vals[j]] if v_vals != [None] else [a_vals[i], e_vals[j]]
               for k, i, j in sorted(expected - seen)]
    out_ds.attrs["missing_points"] = json.dumps(missing)
    io.write_netcdf(out_ds, out)
    return out_ds


FLAG_ATTRS = {"flag_values": np.array(sorted(richardson.FLAGS), dtype=np.int8),
              "flag_meanings": " ".join(richardson.FLAGS[k] for k in sorted(richardson.FLAGS))}


def _with_spacing_dimension(ds: xr.Dataset, study: dict) -> xr.Dataset:
    """A ladder study's collapse.nc: the rungs as a `spacing` dimension (coarse to fine), and per
    grid point, for the final height and every final runout measure, the limit as the spacing
    goes to zero, its error bar, the observed order and the flag (sphsand.richardson). In an
    ensemble the ladder takes the rungs' ensemble means, and the error bar folds in the finest
    rung's ensemble standard deviation (in quadrature): the limit is never known better than a
    single run's round-off allows."""
    spacings = np.array(ladder(study))
    ds = ds.drop_vars("spacing").rename({"variant": "spacing"})
    ds = ds.assign_coords(spacing=("spacing", spacings, {"units": "m", "long_name": "particle spacing of the ladder's rung"}))
    in_ensemble = "member" in ds.dims
    quantities = [q for q in ("runout", "height", *probes.RUNOUT_MEASURES) if f"{q}_final" in ds]
    shape = (len(quantities), ds.sizes["aspect_ratio"], ds.sizes["e0"])
    limit, error, order = (np.full(shape, np.nan) for _ in range(3))
    flag = np.zeros(shape, np.int8)
    for q, name in enumerate(quantities):
        values = ds[f"{name}_final_mean" if in_ensemble else f"{name}_final"].values
        spread = ds[f"{name}_final_std"].values[-1] if in_ensemble else np.zeros(shape[1:])
        errors = ensemble.standard_error(ds, f"{name}_final").values if in_ensemble else np.full(values.shape, np.nan)
        for i in range(shape[1]):
            for j in range(shape[2]):
                est = richardson.extrapolate(spacings, values[:, i, j], errors[:, i, j])
                limit[q, i, j], order[q, i, j], flag[q, i, j] = est.limit, est.order, est.flag
                error[q, i, j] = math.hypot(est.error, spread[i, j]) if np.isfinite(spread[i, j]) else est.error
    method = (f"Richardson extrapolation of the three finest rungs, f = f0 + C dx^p; error: the grid convergence "
              f"index F_s |f_fine - f_next| / (r^p - 1), F_s = {richardson.SAFETY_FACTOR} (Roache 1998); NaN "
              f"where the flag is not asymptotic (or two_rungs_assumed_order: p = {richardson.ASSUMED_ORDER:g}, "
              f"F_s = {richardson.SAFETY_FACTOR_TWO_RUNGS:g})")
    if in_ensemble:
        method += ("; of the rungs' ensemble means, the error combined in quadrature with the finest rung's "
                   "ensemble standard deviation; where the three finest means differ by no more than "
                   f"{richardson.RESOLVED:g} standard errors (within_ensemble_spread) the finest mean, its error "
                   "the larger of the last change and that many standard errors")
    dims = ("aspect_ratio", "e0")
    for q, what in enumerate(quantities):
        long = ds[f"{what}_final"].attrs.get("long_name", what)
        ds[f"{what}_limit"] = (dims, limit[q], {"units": "1", "long_name": f"{long} extrapolated to zero spacing",
                                                 "comment": method})
        ds[f"{what}_error"] = (dims, error[q], {"units": "1", "long_name": f"error bar of {what}_limit (the finest "
                                                 f"rung's estimated discretisation error)", "comment": method})
    ds["quantity"] = ("quantity", np.array(quantities), {"long_name": "extrapolated quantity"})
    ds["convergence_order"] = (("quantity",) + dims, order, {"units": "1", "long_name": "observed order of "
                               "convergence p of each final quantity over the ladder's three finest rungs"})
    ds["convergence_flag"] = (("quantity",) + dims, flag, {"long_name": "whether the ladder is in the asymptotic "
                              "range (0: the limit and error are meaningful)", **FLAG_ATTRS})
    return ds


def finest(ds: xr.Dataset) -> xr.Dataset:
    """A ladder study's finest rung (the dataset itself without a spacing dimension), and of an
    ensemble the members' means (sphsand.ensemble.reduce_members)."""
    ds = ds.sel(spacing=float(ds.spacing.min())) if "spacing" in ds.dims else ds
    return ensemble.reduce_members(ds)


def failed_points(ds: xr.Dataset) -> list[dict]:
    """The failed or missing grid points of a collapse.nc (points a variant does not run are not
    listed): per point its `where` (a, e0, and the variant or rung and member where the study has
    them), `a`, `e0`, `stop_reason` and `error`."""
    points = []
    axis = "variant" if "variant" in ds.dims else "spacing" if "spacing" in ds.dims else None
    variants = list(ds[axis].values) if axis else [None]
    member_ids = list(ds["member"].values) if "member" in ds.dims else [None]
    for v in variants:
        for a in ds.aspect_ratio.values:
            for e0 in ds.e0.values:
                for k in member_ids:
                    p = ds.sel(aspect_ratio=a, e0=e0, **({axis: v} if v is not None else {}),
                               **({"member": k} if k is not None else {}))
                    if str(p.stop_reason.values) in ("failed", "missing"):
                        where = (f"a = {a:g}, e0 = {e0:g}" + (f", {axis} {v}" if v is not None else "")
                                 + (f", member {k}" if k is not None else ""))
                        points.append({"where": where, "a": float(a), "e0": float(e0),
                                       "stop_reason": str(p.stop_reason.values), "error": str(p.error.values)})
    return points


def failures(ds: xr.Dataset) -> list[str]:
    """One line per failed or missing grid point, with its reason (failed_points)."""
    return [f"{p['where']}: {p['stop_reason']} {p['error']}" for p in failed_points(ds)]
