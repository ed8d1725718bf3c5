"""The per-run record: one CF-style xarray Dataset (then one NetCDF file) per run.

Coordinates: `t` = t/tc (tc = sqrt(hi/g) with hi the initial material height; 1 s without
gravity), `snapshot`, `particle`, `component`. Every variable has `units` and `long_name`;
the global attributes hold the resolved scene (JSON), engine version and git revision, thread
count, wall time (summed over resumed parts), whether it was resumed from a checkpoint, steps, particle count and the stop reason.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from . import _core, outputs, probes
from ._version import __version__



def characteristic_time(scene) -> float:
    g = float(np.linalg.norm(scene.engine["gravity"]))
    if "geometry" in scene.extras:
        hi = scene.extras["geometry"]["hi"]
    else:
        z = scene.engine["positions"][:, -1]
        hi = float(z.max() - z.min() + scene.config["spacing"])
    return math.sqrt(hi / g) if g > 0 else 1.0


def build(outcome) -> xr.Dataset:
    """The record of a run's outcome (sphsand.runner.RunOutcome). A failed run's record has every
    variable a finished one has that it could measure: the series up to the failure (none when it
    failed before its first output) and the final values as NaN."""
    sim, scene = outcome.sim, outcome.scene
    tc = characteristic_time(scene)
    t = np.asarray(outcome.series.t, dtype=float) / tc
    ds = xr.Dataset(coords={"t": ("t", t, {"units": "1", "long_name": "normalized time t/tc"})})
    for name, values in outcome.series.values.items():
        ds[name] = ("t", np.asarray(values, dtype=float), outputs.attrs(name))
    probe = probes.for_scene(scene)
    collapse = isinstance(probe, probes.CollapseProbe)
    for name in outputs.FINAL_OF:
        if name in ds or collapse:  # a collapse's record has them all, NaN where the run failed
            final = float(ds[name].values[-1]) if name in ds and ds.sizes["t"] and not outcome.failed else np.nan
            ds[f"{name}_final"] = ((), final, outputs.attrs(f"{name}_final"))
    if collapse:
        ds["runout_final"].attrs["comment"] = f"the primary measure: {probes.PRIMARY_RUNOUT}_final"
        ds["runout_thickness_final"].attrs["comment"] = f"h_c = {probe.front_thickness:g} m"
    ds["tc"] = ((), tc, outputs.attrs("tc"))
    if outcome.snapshots:
        dim = scene.dimension
        ds = ds.assign_coords(
            snapshot=("snapshot", np.arange(len(outcome.snapshots)), {"units": "1", "long_name": "snapshot index"}),
            particle=("particle", np.arange(len(outcome.snapshots[0]["position"])), {"units": "1", "long_name": "original particle index"}),
            component=("component", ["x", "y", "z"][:dim - 1] + ["z" if dim == 3 else "y"], {"long_name": "vector component"}),
        )
        ds["snapshot_t"] = ("snapshot", np.array([s["time"] for s in outcome.snapshots]) / tc,
                            {"units": "1", "long_name": "snapshot normalized time t/tc"})
        for name in outcome.snapshots[0]:
            if name == "time":
                continue
            data = np.stack([s[name] for s in outcome.snapshots])
            dims = ("snapshot", "particle", "component") if data.ndim == 3 else ("snapshot", "particle")
            ds[name] = (dims, data, outputs.attrs(name))
    steps = sim.steps if sim is not None else 0
    ds.attrs.update({
        "Conventions": "CF-1.8",
        "title": f"sphsand run: {scene.config.get('name', scene.config.get('scene', 'custom'))}",
        "source": f"sphsand {__version__}",
        "engine_version": _core.version,
        "git_revision": _core.git_revision,
        "engine_identity": _core.engine_identity,
        "scene": json.dumps(scene.config, sort_keys=True),
        "derived": json.dumps({k: v for k, v in scene.derived.items()}, sort_keys=True, default=float),
        "threads": np.int32(sim.threads if sim is not None else 0),
        "wall_time": float(outcome.wall_time),
        "resumed": np.int32(getattr(outcome, "resumed", False)),
        "steps": np.int32(steps) if steps < 2**31 else float(steps),
        "n_particles": np.int32(scene.derived["n_particles"]),
        "stop_reason": outcome.stop_reason,
        "failed": np.int32(outcome.failed),
        "error": outcome.error,
        "geostatic": json.dumps(outcome.geostatic, sort_keys=True, default=float),
        "model": sim.engine.model_name if sim is not None else scene.config["material"]["model"],
    })
    return ds
