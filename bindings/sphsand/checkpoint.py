"""Checkpoints of a run in its release stage: everything needed to continue it bit for bit.

A checkpoint holds the engine's evolving arrays in the engine's current storage order (the
material is re-sorted by cell, so the order is part of the state), the wall dummies' positions,
the clock (time, dt, previous dt, step count), the energy ledger, and the runner's own state
(recorded series, snapshots taken, output counter, rest timer, geostatic summary, wall time
spent). Restoring it into a freshly built Simulation of the same scene and continuing gives the
same bits as the uninterrupted run, at any thread count (the engine's loops are gather-style).

The file is a NumPy ``.npz`` archive without pickled objects (metadata is a JSON string), written
to a temporary file beside the target and renamed: a job killed while writing leaves the
previous checkpoint intact. A checkpoint carries a fingerprint of the resolved scene and the
engine; one that does not match the scene being run is never used.
"""

from __future__ import annotations

import copy
import hashlib
import json
import logging
import os
import zipfile
from pathlib import Path

import numpy as np

from . import _core
from .io import atomic_target
from .run_state import RunState

log = logging.getLogger("sphsand")

FORMAT = 1
ENGINE_FIELDS = tuple(_core.particle_fields)


# settings of how a run executes, not of what it computes: a checkpoint resumes across them
EXECUTION_KEYS = {"numerics": ("threads", "max_particles"), "run": ("checkpoint_interval",)}


def physics(config: dict) -> dict:
    """The resolved scene without its execution settings (EXECUTION_KEYS)."""
    out = copy.deepcopy(config)
    for block, keys in EXECUTION_KEYS.items():
        for key in keys:
            out.get(block, {}).pop(key, None)
    return out


def fingerprint(scene) -> str:
    """Identity of a resolved scene's physics and of the engine that runs it (a hash of the
    engine's sources and build options, not its git revision: a commit of the documentation
    leaves every checkpoint valid)."""
    text = json.dumps({"scene": physics(scene.config), "engine": _core.engine_identity, "format": FORMAT},
                      sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()


def save(path: str | Path, sim, runner_state: RunState) -> Path:
    """Writes the checkpoint of `sim` and the runner's state atomically."""
    arrays = {f"engine/{name}": np.array(getattr(sim.engine, name)) for name in ENGINE_FIELDS}
    arrays["engine/wall_position"] = np.array(sim.engine.wall_position)
    state, snapshots = runner_state.to_json(), runner_state.snapshots
    for k, snap in enumerate(snapshots):
        for name, value in snap.items():
            arrays[f"snapshot/{k}/{name}"] = np.asarray(value)
    meta = {"format": FORMAT, "fingerprint": fingerprint(sim.scene), "clock": list(sim.engine.clock()),
            "ledger": sim.engine.ledger(), "runner": state, "n_snapshots": len(snapshots),
            "snapshot_fields": list(snapshots[0]) if snapshots else []}
    arrays["meta"] = np.array(json.dumps(meta, default=float))
    with atomic_target(path) as (fd, _):
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)
            fh.flush()
            os.fsync(fh.fileno())
    return path


def peek(path: str | Path) -> dict | None:
    """Progress recorded in a checkpoint, without building a simulation: simulated time, steps,
    the wall time spent so far and the fingerprint; None when missing or unreadable."""
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
        t, _, _, steps = meta["clock"]
        return {"time": float(t), "steps": int(steps), "wall_time": float(meta["runner"].get("wall_time", 0.0)),
                "fingerprint": meta.get("fingerprint")}
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError):
        return None


def load(path: str | Path, sim) -> RunState | None:
    """Restores `sim` (freshly built from the same scene) from the checkpoint and returns the
    runner's state, or returns None (sim untouched) when there is no usable checkpoint: missing,
    unreadable, or from another scene or engine build (logged)."""
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            if meta.get("format") != FORMAT or meta.get("fingerprint") != fingerprint(sim.scene):
                log.warning("checkpoint %s is from another scene or engine build: not used", path)
                return None
            fields = {name: data[f"engine/{name}"] for name in ENGINE_FIELDS}
            fields["wall_position"] = data["engine/wall_position"]
            snapshots = [{name: (float(data[f"snapshot/{k}/{name}"]) if name == "time"
                                 else data[f"snapshot/{k}/{name}"]) for name in meta["snapshot_fields"]}
                         for k in range(meta["n_snapshots"])]
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as exc:
        log.warning("checkpoint %s is unreadable (%s): not used", path, exc)
        return None
    sim.engine.restore(fields)
    t, dt, dt_previous, steps = meta["clock"]
    sim.engine.set_clock(float(t), float(dt), float(dt_previous), int(steps))
    sim.engine.set_ledger(meta["ledger"])
    log.info("resumed from checkpoint %s at step %d, t = %.6g s", path, int(steps), float(t))
    return RunState.from_json(meta["runner"], snapshots)
