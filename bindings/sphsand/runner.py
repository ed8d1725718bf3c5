"""Runs a scene through its stages and records it.

Stages (Yin et al. 2018, "Rectangular channel ..." section): an optional geostatic stage on
t in [-max_time, 0) with gravity on, gates closed and viscous damping, until the kinetic energy
falls below a tolerance (stresses and model state kept, velocities zeroed); then the release at
t = 0 (walls move or are removed at their times, measured from the release), recorded every
output interval until the material is at rest or t_end, whichever comes first.

The record is an xarray Dataset (see :mod:`sphsand.record`), written atomically by
:func:`sphsand.io.write_record`.
"""

from __future__ import annotations

import contextlib
import logging
import math
import time as wallclock
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import _core
from . import checkpoint as checkpoint_mod
from . import probes as probes_mod
from .config import ConfigError
from .resolve import ResolvedScene, resolve
from .run_state import RunState, Series, stop_reason as stop_rule
from .simulation import GeostaticError, InadmissibleStateError, Simulation

log = logging.getLogger("sphsand")


@dataclass
class RunOutcome:
    sim: Simulation | None  #: None when the engine refused the initial state (failed, with no step)
    series: Series
    snapshots: list
    stop_reason: str
    wall_time: float
    geostatic: dict
    failed: bool = False
    error: str = ""
    resumed: bool = False
    scene: ResolvedScene | None = None

    def __post_init__(self):
        if self.scene is None and self.sim is not None:
            self.scene = self.sim.scene


class Terminated(Exception):
    """Raised (from the SIGTERM and SIGINT handler, see :func:`terminate_on_sigterm`) to stop a
    run; the runner writes a checkpoint of the current step before letting it propagate.
    `signum`: the signal (a command exits with 128 + signum)."""

    def __init__(self, message: str, signum: int = 15):
        super().__init__(message)
        self.signum = signum


_deferral = {"depth": 0, "pending": None}  # a signal held back by sigterm_deferred (main thread only)


@contextlib.contextmanager
def sigterm_deferred():
    """Holds SIGTERM back while the run's bookkeeping (snapshots, series, output counter, rest
    test) changes, so that a checkpoint written on SIGTERM never holds half of it: a SIGTERM whose
    handler runs inside the block is remembered and raised as :class:`Terminated` when the block
    ends. The deferral is in the handler itself, not in the signal mask: Python runs a handler at
    some later bytecode of the main thread, so a signal that arrived just before a masked block
    could still raise inside it."""
    _deferral["depth"] += 1
    try:
        yield
    finally:
        _deferral["depth"] -= 1
    pending = _deferral["pending"]
    if pending is not None and _deferral["depth"] == 0:
        _deferral["pending"] = None
        raise Terminated(*pending)


def _taken(snapshots: list, t: float) -> bool:
    """Whether a snapshot at time t (s) is already in the list (advance lands on t to round-off)."""
    return any(abs(s["time"] - t) <= 1e-9 * max(1.0, abs(t)) for s in snapshots)


def terminate_on_sigterm() -> None:
    """Turns SIGTERM and SIGINT (Ctrl-C) into :class:`Terminated` (checked by the engine between
    steps; held back inside :func:`sigterm_deferred`): the run writes a checkpoint and stops."""
    import signal

    def handler(signum, frame):
        message = f"terminated by {signal.Signals(signum).name}"
        if _deferral["depth"] > 0:
            _deferral["pending"] = (message, signum)
            return
        raise Terminated(message, signum)

    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def log_progress(every_seconds: float = 60.0, label: str = "", scene=None):
    """Progress lines to the log (:class:`sphsand.progress.LogLines`)."""
    from .progress import LogLines

    return LogLines(every_seconds, label, scene)


def snapshot_times(config: dict) -> list[float]:
    """The snapshot times after the release (s, in (0, t_end]): output.snapshots, and every
    output.particles_interval when set."""
    t_end = config["run"]["t_end"]
    times = {float(t) for t in config["output"]["snapshots"] if 0.0 < t <= t_end}
    interval = config["output"].get("particles_interval")
    if interval:
        times |= {k * interval for k in range(1, int(math.floor(t_end / interval + 1e-9)) + 1)}
    return sorted(times)


def run(scene, progress=None, threads: int | None = None, checkpoint=None,
        checkpoint_interval: float | None = None) -> RunOutcome:
    """Runs a scene (path, mapping or ResolvedScene) to rest or t_end. Never raises for a
    numerical failure of the run: the outcome is marked failed with the reason.

    With `checkpoint` (a path), the release stage is checkpointed every `checkpoint_interval`
    seconds of wall time (default: the scene's run.checkpoint_interval) at output times, and
    on SIGTERM (see :func:`terminate_on_sigterm`) at the current step; a matching checkpoint
    found at start is resumed from, giving the same bits as an uninterrupted run. A run that
    stops (at rest, t_end or max_steps) writes its finished state to the checkpoint, so that
    the same call again builds the same outcome without a step. The checkpoint is left in
    place: the caller removes it once the record is safe."""
    start = wallclock.perf_counter()
    scene = scene if isinstance(scene, ResolvedScene) else resolve(scene)
    try:
        sim = Simulation(scene, threads=threads)
    except InadmissibleStateError as exc:  # refused before the first step: a failed run, recorded
        log.error("run failed: %s", exc)
        return RunOutcome(sim=None, scene=scene, series=Series(), snapshots=[], stop_reason="failed",
                          wall_time=wallclock.perf_counter() - start, geostatic={}, failed=True,
                          error=f"refused at start: {exc}")
    cfg = sim.scene.config
    run_cfg = cfg["run"]
    probe = probes_mod.for_scene(sim.scene)
    interval = run_cfg["checkpoint_interval"] if checkpoint_interval is None else checkpoint_interval
    state = checkpoint_mod.load(checkpoint, sim) if checkpoint else None
    resumed = state is not None
    stop_reason, failed, error = "t_end", False, ""
    state = state or RunState()
    series, snapshots = state.series, state.snapshots
    t_end, dt_out = run_cfg["t_end"], run_cfg["output_interval"]
    snap_times = snapshot_times(cfg)
    last_checkpoint = wallclock.perf_counter()
    earlier_wall_time = state.wall_time  # spent by the runs this one resumes

    def save_checkpoint() -> None:
        state.wall_time = earlier_wall_time + wallclock.perf_counter() - start
        checkpoint_mod.save(checkpoint, sim, state)

    try:
        if not resumed:
            if "geostatic" in run_cfg:
                geo = state.geostatic = sim.settle(progress)
                log.info("geostatic stage: %s", geo)
                if not geo["converged"]:
                    raise GeostaticError(
                        f"step {sim.steps}: the geostatic stage did not come to rest within run.geostatic.max_time = "
                        f"{run_cfg['geostatic']['max_time']:g} s (kinetic energy {geo['kinetic_energy']:.3g} J, "
                        f"tolerance {geo['tolerance']:.3g} J): the release would start out of equilibrium; "
                        "a time step above the stable one, or raise max_time / kinetic_tolerance")
            values = probe(sim)
            series.add(0.0, **values)
            if hasattr(progress, "sample"):
                progress.sample({"t": sim.time, **values})
            if 0.0 in cfg["output"]["snapshots"] or cfg["output"].get("particles_interval"):
                snapshots.append(probes_mod.snapshot(sim))
            state.release_potential_energy = series.values["potential_energy"][0]
        # the engine checks the energy every step from here (probes.energy_scale: m g H)
        sim.engine.arm_energy_guard(state.release_potential_energy, series.values["kinetic_energy"][0],
                                    run_cfg["energy_growth_limit"], probes_mod.energy_scale(sim))
        # SIGTERM raises Terminated inside advance (between steps) or as advance returns, where
        # the bookkeeping is whole; the bookkeeping itself runs with SIGTERM held back. A
        # snapshot time that advance reached without its snapshot is taken on resuming.
        while state.stopped is None:
            t_next = min((state.outputs_done + 1) * dt_out, t_end)
            for ts in [t for t in snap_times if t < t_next - 1e-12 and not _taken(snapshots, t)]:
                sim.advance(ts, progress=progress)
                with sigterm_deferred():
                    snapshots.append(probes_mod.snapshot(sim))
            sim.advance(t_next, progress=progress, max_steps=run_cfg["max_steps"] - sim.steps)
            with sigterm_deferred():
                if any(abs(t_next - ts) < 1e-12 for ts in snap_times) and not _taken(snapshots, t_next):
                    snapshots.append(probes_mod.snapshot(sim))
                state.outputs_done += 1
                values = probe(sim)
                series.add(sim.time, **values)
                if hasattr(progress, "sample"):
                    progress.sample({"t": sim.time, **values})
                state.stopped, state.quiet_since = stop_rule(state, {"time": sim.time, "steps": sim.steps, **values},
                                                             run_cfg)
                if checkpoint and (state.stopped is not None or (
                        interval > 0 and wallclock.perf_counter() - last_checkpoint >= interval)):
                    save_checkpoint()  # and the finished state, from which a lost record is rebuilt
                    last_checkpoint = wallclock.perf_counter()
        stop_reason = state.stopped
    except Terminated:
        if checkpoint and state.release_potential_energy is not None:
            save_checkpoint()
            log.warning("terminated at step %d, t = %.6g s: checkpoint %s written", sim.steps, sim.time, checkpoint)
        raise
    except Exception as exc:  # guard errors, anything numerical, any defect: recorded, not lost
        failed, stop_reason = True, "failed"
        if isinstance(exc, (_core.GuardError, GeostaticError, FloatingPointError)):
            error = str(exc)
            log.error("run failed: %s", exc)
        else:  # not a guard: a defect, recorded (with its traceback in the log) so the study goes on
            error = f"internal error {type(exc).__name__}: {exc}"
            log.exception("run failed with an internal error")
    if cfg["output"]["final_snapshot"] and not failed:
        snapshots.append(probes_mod.snapshot(sim))
    return RunOutcome(sim=sim, series=series, snapshots=snapshots, stop_reason=stop_reason,
                      wall_time=earlier_wall_time + wallclock.perf_counter() - start,
                      geostatic=state.geostatic, failed=failed, error=error, resumed=resumed)


def particles_folder(out) -> Path:
    """Where a run's particles for ParaView go: RUN_particles/ beside the record RUN.nc."""
    out = Path(out)
    return out.with_name(f"{out.stem}_particles")


def run_and_record(scene, out=None, progress=None, threads: int | None = None, checkpoint=None,
                   checkpoint_interval: float | None = None, decorate=None, keep_checkpoint: bool = False):
    """The one sequence from a scene to its record: run (resuming from a matching `checkpoint`),
    build the record, let `decorate(ds)` return it with what the caller adds (a study's grid
    coordinates), write it atomically to `out` when given, then remove the checkpoint, unless
    `keep_checkpoint`: a workflow job keeps it (holding the finished state) because its
    scheduler may still discard the record (a job that ends at its time limit counts as failed
    and loses its outputs); the workflow removes it once it has taken the record.
    Returns (outcome, record). A guard's failure is in the record; nothing else is written
    when the run raises (a terminated run keeps its checkpoint)."""
    from . import io, record

    scene = scene if isinstance(scene, ResolvedScene) else resolve(scene)
    if scene.config["output"].get("particles_interval") and out is not None:
        try:
            import meshio  # noqa: F401
        except ImportError:
            raise ConfigError("scene: output.particles_interval writes VTU files, which need meshio; allowed: "
                              "install sphsand[vtk] (pip install meshio), or no particles_interval") from None
    outcome = run(scene, progress=progress, threads=threads, checkpoint=checkpoint,
                  checkpoint_interval=checkpoint_interval)
    ds = record.build(outcome)
    if decorate is not None:
        ds = decorate(ds)
    if out is not None:
        io.write_netcdf(ds, out)
        if outcome.scene.config["output"].get("particles_interval") and "snapshot" in ds.dims:
            from .plotting import export_vtk

            export_vtk(ds, particles_folder(out), stem=Path(out).stem)
    if checkpoint is not None and not keep_checkpoint:
        io.remove_with_temporaries(checkpoint)  # with a temporary file a SIGKILL cut short
    return outcome, ds

