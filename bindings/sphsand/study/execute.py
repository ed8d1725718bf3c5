"""A study's execution: one grid point run into its record (the point as scalar coordinates,
the expected error of its spacing attached), a record's point read back, and the workflow's
files of a point."""

from __future__ import annotations

import json
from pathlib import Path

import xarray as xr

from .. import io, runner, templates
from ..paper import accuracy
from ..resolve import resolve
from .spec import grid_scene, point_label


def run_point(study: dict, a: float, e0: float, out: str | Path, threads: int | None = None,
              checkpoint: str | Path | None = None, variant: str | None = None) -> xr.Dataset:
    """Runs one grid point; the record is written atomically and marked failed on a guard.
    With `checkpoint`, the run is checkpointed (and resumed from a matching checkpoint); the
    checkpoint, holding the finished state, stays after the record is written: a scheduler may
    still discard the record of a job that ended at its time limit, and the job run again then
    rebuilds it from the checkpoint without a step. The workflow's `combine` removes the
    checkpoints of the records it takes (:func:`remove_checkpoints`)."""
    scene = resolve(grid_scene(study, a, e0, variant))
    label = f"a = {a:g}, e0 = {e0:g}" + (f", {variant}" if variant else "")

    def on_the_grid(ds: xr.Dataset) -> xr.Dataset:  # an ordinary run record, the point as scalar coordinates
        ds = ds.assign_coords(aspect_ratio=((), float(a), {"units": "1", "long_name": "initial aspect ratio hi/di"}),
                              e0=((), float(e0), {"units": "1", "long_name": "initial void ratio"}))
        if variant is not None:
            ds = ds.assign_coords(variant=((), variant, {"long_name": "numerics variant"}))
        ds.attrs["grid_point"] = point_label(a, e0, variant)
        return accuracy.attach(ds, scene)

    return runner.run_and_record(scene, out, progress=runner.log_progress(60.0, label, scene),
                                 threads=threads or study["threads"], checkpoint=checkpoint, decorate=on_the_grid,
                                 keep_checkpoint=True)[1]


def remove_checkpoints(results: str | Path, records) -> None:
    """Removes the checkpoints of the grid points whose `records` (paths under `results`/runs)
    the workflow has taken: from then on a record is the point's result."""
    for path in records:
        io.remove_with_temporaries(point_paths(results, Path(path).stem)["checkpoint"])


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
    return None, templates.get(scene["scene"]).grid_point(scene), e0


def point_paths(results: str | Path, label: str) -> dict[str, str]:
    """The workflow's files of one grid point under `results` (Snakefile rules and `status` both
    use this): its record, checkpoint, Snakemake benchmark and log. With label "{point}" the
    values are the rules' wildcard patterns."""
    return {"record": f"{results}/runs/{label}.nc", "checkpoint": f"{results}/checkpoints/{label}.npz",
            "benchmark": f"{results}/benchmarks/{label}.tsv", "log": f"{results}/logs/{label}.log"}
