"""Studies: a grid of aspect ratio a x initial void ratio e0 over one scene template.

Used by the Snakemake workflow (workflow/) and directly:
  load_study(path) -> validated study (the study schema, workflow/schemas/study.schema.yaml,
                      and the scene schema for every grid point)
  grid_scene(study, a, e0) -> the scene of one grid point
  run_point(study, a, e0, out) -> runs it, writes the per-run record atomically
  combine(paths, out, study) -> results/<study>/collapse.nc with dims (aspect_ratio, e0, t)
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from . import _core, __version__, io, record, runner
from .config import ConfigError, fill_defaults, read_yaml, validate
from .resolve import resolve
from .scenes import lube_height, lube_runout

ROOT = Path(__file__).resolve().parents[2]


def study_schema(path: str | Path | None = None) -> dict:
    candidates = [Path(path)] if path else [Path.cwd() / "workflow/schemas/study.schema.yaml",
                                           ROOT / "workflow/schemas/study.schema.yaml"]
    for c in candidates:
        if c.is_file():
            return yaml.safe_load(c.read_text())
    raise ConfigError("study schema workflow/schemas/study.schema.yaml not found (run from the repository)")


def point_label(a: float, e0: float) -> str:
    return f"a{a:g}_e{e0:g}"


def grid_scene(study: dict, a: float, e0: float) -> dict:
    scene = copy.deepcopy(study["scene"])
    scene.setdefault("name", f"{study['name']}_{point_label(a, e0)}")
    if scene.get("scene", "column") == "column":
        scene["scene"] = "column"
        scene.setdefault("column", {})["aspect_ratio"] = float(a)
    elif scene["scene"] == "channel":  # the grid's a = height / length of the block
        channel = scene.setdefault("channel", {})
        channel["height"] = float(a) * float(channel.get("length", 0.2))
    mat = scene.setdefault("material", {})
    if mat.get("model") == "simsand":
        mat.setdefault("parameters", {})["initial_void_ratio"] = float(e0)
    return scene


def load_study(source, schema: str | Path | None = None) -> dict:
    """Validates a study (path or mapping) and every grid point's scene; returns it with defaults
    filled. `schema`: the study schema file (default: found from the working directory)."""
    study = read_yaml(source, what="study") if isinstance(source, (str, Path)) else copy.deepcopy(dict(source))
    schema = study_schema(schema)
    validate(study, schema=schema, what="study")
    study = fill_defaults(study, schema)
    for a in study["grid"]["aspect_ratio"]:
        for e0 in study["grid"]["e0"]:
            try:
                resolve(grid_scene(study, a, e0))
            except ConfigError as exc:
                raise ConfigError(f"study {study['name']}: grid point a = {a:g}, e0 = {e0:g}: {exc}") from None
    return study


def run_point(study: dict, a: float, e0: float, out: str | Path, threads: int | None = None,
              checkpoint: str | Path | None = None) -> xr.Dataset:
    """Runs one grid point; the record is written atomically and marked failed on a guard.
    With `checkpoint`, the run is checkpointed (and resumed from a matching checkpoint); the
    checkpoint is removed once the record is written."""
    scene = resolve(grid_scene(study, a, e0))
    outcome = runner.run(scene, threads=threads or study["threads"], checkpoint=checkpoint)
    ds = record.build(outcome)
    ds = ds.expand_dims(aspect_ratio=[float(a)], e0=[float(e0)])
    ds.attrs["grid_point"] = point_label(a, e0)
    io.write_netcdf(ds, out)
    if checkpoint:
        Path(checkpoint).unlink(missing_ok=True)
    return ds


def _series_on_grid(ds: xr.Dataset, name: str, t: np.ndarray) -> np.ndarray:
    """A run's series on the common t axis: interpolated; held at its last value once the run
    stopped at rest (the material does not move any more); NaN after a failure or t_end."""
    src_t = ds["t"].values
    values = ds[name].values.reshape(-1)
    out = np.interp(t, src_t, values, right=np.nan)
    if ds.attrs.get("stop_reason") == "rest":
        out[t > src_t[-1]] = values[-1]
    return out


def combine(paths, out: str | Path, study: dict) -> xr.Dataset:
    a_vals = sorted(float(a) for a in study["grid"]["aspect_ratio"])
    e_vals = sorted(float(e) for e in study["grid"]["e0"])
    t = np.linspace(0.0, float(study["t_max"]), int(study["t_samples"]))
    shape = (len(a_vals), len(e_vals))
    runout = np.full(shape + (t.size,), np.nan)
    height = np.full(shape + (t.size,), np.nan)
    kinetic = np.full(shape + (t.size,), np.nan)
    finals = {k: np.full(shape, np.nan) for k in ("runout_final", "height_final")}
    meta_f = {k: np.full(shape, np.nan) for k in ("spacing", "wall_time", "tc")}
    meta_i = {k: np.zeros(shape, np.int32) for k in ("particles", "steps", "threads", "failed")}
    reason = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    seen = set()
    for path in paths:
        ds = io.open_record(path)
        a, e0 = float(ds["aspect_ratio"].values[0]), float(ds["e0"].values[0])
        i, j = a_vals.index(a), e_vals.index(e0)
        seen.add((i, j))
        run = ds.isel(aspect_ratio=0, e0=0)
        failed = int(ds.attrs["failed"])
        for name, arr in (("runout", runout), ("height", height), ("kinetic_energy", kinetic)):
            arr[i, j] = _series_on_grid(run, name, t)
        if not failed:
            finals["runout_final"][i, j] = float(run["runout_final"])
            finals["height_final"][i, j] = float(run["height_final"])
        scene = json.loads(ds.attrs["scene"])
        meta_f["spacing"][i, j] = scene["spacing"]
        meta_f["wall_time"][i, j] = float(ds.attrs["wall_time"])
        meta_f["tc"][i, j] = float(run["tc"])
        meta_i["particles"][i, j] = int(ds.attrs["n_particles"])
        meta_i["steps"][i, j] = int(ds.attrs["steps"])
        meta_i["threads"][i, j] = int(ds.attrs["threads"])
        meta_i["failed"][i, j] = failed
        reason[i, j] = ds.attrs["stop_reason"]
        error[i, j] = ds.attrs.get("error", "")
    dims3, dims2 = ("aspect_ratio", "e0", "t"), ("aspect_ratio", "e0")
    coords = {
        "aspect_ratio": ("aspect_ratio", np.array(a_vals), {"units": "1", "long_name": "initial aspect ratio hi/di"}),
        "e0": ("e0", np.array(e_vals), {"units": "1", "long_name": "initial void ratio"}),
        "t": ("t", t, {"units": "1", "long_name": "normalized time t/tc"}),
    }
    out_ds = xr.Dataset(coords=coords)
    out_ds["runout"] = (dims3, runout, {"units": "1", "long_name": "normalized runout (d - di)/di"})
    out_ds["height"] = (dims3, height, {"units": "1", "long_name": "normalized deposit height h/di"})
    out_ds["kinetic_energy"] = (dims3, kinetic, {"units": "J", "long_name": "kinetic energy (per metre in 2D)"})
    out_ds["runout_final"] = (dims2, finals["runout_final"], {"units": "1", "long_name": "final normalized runout"})
    out_ds["height_final"] = (dims2, finals["height_final"], {"units": "1", "long_name": "final normalized deposit height"})
    out_ds["runout_lube"] = ("aspect_ratio", [lube_runout(a) for a in a_vals],
                             {"units": "1", "long_name": "Lube et al. (2005) runout: 1.2 a (a < 1.8), 1.9 a^(2/3) (a > 2.8)"})
    out_ds["height_lube"] = ("aspect_ratio", [lube_height(a) for a in a_vals],
                             {"units": "1", "long_name": "Lube et al. (2005) height: a (a < 1.15), a^(2/5) (a > 1.15)"})
    out_ds["spacing"] = (dims2, meta_f["spacing"], {"units": "m", "long_name": "particle spacing"})
    out_ds["wall_time"] = (dims2, meta_f["wall_time"], {"units": "s", "long_name": "wall time of the run"})
    out_ds["tc"] = (dims2, meta_f["tc"], {"units": "s", "long_name": "characteristic time sqrt(hi/g)"})
    for k, long_name in (("particles", "material particles"), ("steps", "time steps"),
                         ("threads", "OpenMP threads"), ("failed", "1 if the run failed a guard")):
        out_ds[k] = (dims2, meta_i[k], {"units": "1", "long_name": long_name})
    out_ds["stop_reason"] = (dims2, reason.astype(str), {"long_name": "rest, t_end, max_steps, failed or missing"})
    out_ds["error"] = (dims2, error.astype(str), {"long_name": "failure reason of the run"})
    out_ds.attrs.update({"Conventions": "CF-1.8", "title": f"sphsand study {study['name']}",
                         "source": f"sphsand {__version__}", "engine_version": _core.version,
                         "git_revision": _core.git_revision, "study": json.dumps(study, sort_keys=True)})
    missing = [(a_vals[i], e_vals[j]) for i in range(len(a_vals)) for j in range(len(e_vals)) if (i, j) not in seen]
    out_ds.attrs["missing_points"] = json.dumps(missing)
    io.write_netcdf(out_ds, out)
    return out_ds


def failures(ds: xr.Dataset) -> list[str]:
    """One line per failed or missing grid point, with its reason."""
    lines = []
    for a in ds.aspect_ratio.values:
        for e0 in ds.e0.values:
            p = ds.sel(aspect_ratio=a, e0=e0)
            if str(p.stop_reason.values) in ("failed", "missing"):
                lines.append(f"a = {a:g}, e0 = {e0:g}: {p.stop_reason.values} {p.error.values}")
    return lines
