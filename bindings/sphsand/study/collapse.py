"""A study's records combined into results/<study>/collapse.nc (docs/outputs.md): the series on
a common t/tc axis, the final values, the Lube columns, an ensemble's member dimension and
statistics (sphsand.study.ensemble), a ladder's spacing dimension with the limits at zero spacing
(sphsand.richardson); and the failed points read back from it."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from .. import _core, io, outputs, probes, richardson
from .._version import __version__
from ..paper import accuracy
from ..paper.lube import lube_height, lube_runout
from ..resolve import resolve
from .ensemble import reduce_members, standard_error, with_member_dimension
from .execute import record_point
from .spec import GRID_DIMS, ensemble_size, grid_points, ladder, member_variant, members, variant_names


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
    names = list(outputs.finals())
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


#: the time series collapse.nc carries on its common t axis (sphsand.outputs)
COMBINED_SERIES = outputs.on_t_axis()


def combine(paths, out: str | Path, study: dict) -> xr.Dataset:
    """results/<study>/collapse.nc: dims (aspect_ratio, e0, t), with a leading `variant` dim when
    the study has variants (points a variant skips are 'missing' with NaN values)."""
    v_vals = variant_names(study)
    a_vals = sorted(float(a) for a in study["grid"]["aspect_ratio"])
    e_vals = sorted(float(e) for e in study["grid"]["e0"])
    t = np.linspace(0.0, float(study["t_max"]), int(study["t_samples"]))
    shape = (len(v_vals), len(a_vals), len(e_vals))
    series = {k: np.full(shape + (t.size,), np.nan) for k in COMBINED_SERIES}
    final_names = list(outputs.finals())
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
            out_ds[name] = (dims3, series[name], outputs.attrs(name))
    for name in final_names:
        if name in ("runout_final", "height_final") or np.isfinite(finals[name]).any():
            out_ds[name] = (dims2, finals[name], outputs.attrs(name))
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
    out_ds["tc"] = (dims2, meta_f["tc"], outputs.attrs("tc"))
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
            out_ds = with_member_dimension(out_ds, [r for r, k, n in members(study) if not k],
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
    quantities = [q for q in outputs.FINAL_OF if f"{q}_final" in ds]
    shape = (len(quantities), ds.sizes["aspect_ratio"], ds.sizes["e0"])
    limit, error, order = (np.full(shape, np.nan) for _ in range(3))
    flag = np.zeros(shape, np.int8)
    for q, name in enumerate(quantities):
        values = ds[f"{name}_final_mean" if in_ensemble else f"{name}_final"].values
        spread = ds[f"{name}_final_std"].values[-1] if in_ensemble else np.zeros(shape[1:])
        errors = standard_error(ds, f"{name}_final").values if in_ensemble else np.full(values.shape, np.nan)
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
    ensemble the members' means (sphsand.study.ensemble.reduce_members)."""
    ds = ds.sel(spacing=float(ds.spacing.min())) if "spacing" in ds.dims else ds
    return reduce_members(ds)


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
