"""Where a study's runs stand, read from its results folder without running anything.

A grid point is `done` (its record exists and the run finished), `failed` (its record exists,
marked failed with the reason), `running` (no record, its job's log written to within the last
`RUNNING_WITHIN` seconds and not ending with the job's termination: a running job logs a
progress line every minute), `checkpointed` (no
record, a checkpoint of a stopped job), or `pending`. Time spent comes from the record or the
checkpoint; the time left of a point not done is the cost model's estimate minus what it spent
(sphsand.cost), marked as an estimate.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import xarray as xr

from .. import checkpoint, io
from .execute import point_paths
from .schedule import estimated_wall_seconds
from .spec import grid_points

#: a job whose log changed within this many seconds counts as running (it logs every 60 s)
RUNNING_WITHIN = 150.0


def results_folder(study: dict, study_path: str | Path | None = None, results: str | Path | None = None) -> Path:
    """The study's results folder: `results` when given; else `results/<name>` beside the
    project the study file belongs to (the nearest folder above it that holds a Snakefile),
    else under the working directory."""
    if results is not None:
        return Path(results)
    if study_path is not None:
        for folder in Path(study_path).resolve().parents:
            if (folder / "Snakefile").is_file():
                return folder / "results" / study["name"]
    return Path("results") / study["name"]


def _benchmark(path: Path) -> dict:
    """CPU and wall seconds from a Snakemake benchmark file (columns `s` and `cpu_time`; its
    last row), or nothing when there is none."""
    if not path.is_file():
        return {}
    lines = path.read_text().strip().splitlines()
    if len(lines) < 2:
        return {}
    row = dict(zip(lines[0].split("\t"), lines[-1].split("\t")))
    try:
        return {"cpu_time": float(row["cpu_time"]), "piece_wall_time": float(row["s"])}
    except (KeyError, ValueError):
        return {}


def _ended(log: Path) -> bool:
    """Whether a job's log ends with its job stopping (terminated with its checkpoint kept: a
    time limit, SIGTERM or Ctrl-C), so that a log written to just now is not a running job."""
    lines = log.read_text(errors="replace").strip().splitlines()
    return bool(lines) and "kept for the rerun" in lines[-1]


def _final(ds: xr.Dataset, name: str) -> float:
    return float(np.asarray(ds[name]).ravel()[0]) if name in ds else float("nan")


def status(study: dict, results: str | Path, now: float | None = None) -> list[dict]:
    """Per grid point (in grid order): `point`, `state` (see the module) and, as they apply,
    `steps`, `wall_time` (s spent), `runout` and `height` (done), `stop_reason` and `error`
    (done, failed), `time` (simulated s of a checkpoint), `estimate` (the cost model's wall
    seconds for the point on the study's threads) and `left` (s, an estimate, for points not
    done). A finished point with a Snakemake benchmark file also gets `cpu_time` and
    `piece_wall_time`, the CPU and wall seconds of the job that finished it, and `resumed` when
    that job was only the last piece of a run resumed from a checkpoint."""

    now = time.time() if now is None else now
    rows = []
    for label, point in grid_points(study).items():
        paths = point_paths(results, label)
        row = {"point": label, "state": "pending", "estimate": estimated_wall_seconds(study, *point)}
        if Path(paths["record"]).is_file():
            with io.open_record(paths["record"]) as ds:
                failed = bool(int(ds.attrs.get("failed", 0)))
                row.update(state="failed" if failed else "done", steps=int(ds.attrs["steps"]),
                           wall_time=float(ds.attrs["wall_time"]), stop_reason=str(ds.attrs.get("stop_reason")),
                           error=str(ds.attrs.get("error", "")),
                           runout=_final(ds, "runout_final"), height=_final(ds, "height_final"))
            row.update(_benchmark(Path(paths["benchmark"])))
            if "piece_wall_time" in row:
                row["resumed"] = row["piece_wall_time"] < row["wall_time"] - max(5.0, 0.02 * row["wall_time"])
            rows.append(row)
            continue
        progress = checkpoint.peek(paths["checkpoint"])
        if progress is not None:
            row.update(state="checkpointed", time=progress["time"], steps=progress["steps"],
                       wall_time=progress["wall_time"])
        log = Path(paths["log"])
        if log.is_file() and now - log.stat().st_mtime < RUNNING_WITHIN and not _ended(log):
            row["state"] = "running"
            row.setdefault("wall_time", max(0.0, log.stat().st_mtime - log.stat().st_ctime))
        row["left"] = max(0.0, row["estimate"] - row.get("wall_time", 0.0))
        rows.append(row)
    return rows


def summary(rows: list[dict]) -> str:
    """One line: how many points are done, failed, running, checkpointed and pending, the wall
    time spent and the estimated wall time left (one core per job, the study's threads)."""
    count = {s: sum(r["state"] == s for r in rows) for s in ("done", "failed", "running", "checkpointed", "pending")}
    spent = sum(r.get("wall_time", 0.0) for r in rows)
    left = sum(r.get("left", 0.0) for r in rows)
    parts = [f"{count['done']} of {len(rows)} done"] + [f"{n} {s}" for s, n in count.items() if n and s != "done"]
    return (", ".join(parts) + f"; {spent / 3600:.2f} h of run wall time spent"
            + (f", about {left / 3600:.2f} h left in jobs (an estimate: sphsand.cost)" if left else ""))
