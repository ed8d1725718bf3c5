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
from dataclasses import dataclass, field

import numpy as np

from . import _core
from . import checkpoint as checkpoint_mod
from . import probes as probes_mod
from .simulation import Simulation

log = logging.getLogger("sphsand")


@dataclass
class Series:
    t: list = field(default_factory=list)
    values: dict = field(default_factory=dict)

    def add(self, t: float, **vals) -> None:
        self.t.append(t)
        for k, v in vals.items():
            self.values.setdefault(k, []).append(v)


@dataclass
class RunOutcome:
    sim: Simulation
    series: Series
    snapshots: list
    stop_reason: str
    wall_time: float
    geostatic: dict
    failed: bool = False
    error: str = ""
    resumed: bool = False


def _geostatic(sim: Simulation, spec: dict, progress) -> dict:
    """Damped gravity stage on negative times, ending at t = 0 with zero velocities."""
    z = sim.field("position")[:, -1]
    height = max(float(z.max() - z.min()), sim.scene.config["spacing"])
    c_mean = float(np.mean(sim.wave_speed))
    # c_d = 2 zeta omega_1, omega_1 = pi c / (2 H): the lowest mode of a column on a rigid base
    damping = 2.0 * spec["damping_ratio"] * math.pi * c_mean / (2.0 * height)
    mass = float(np.sum(sim.mass))
    g = float(np.linalg.norm(sim.scene.engine["gravity"]))
    tol = spec["kinetic_tolerance"] * mass * g * height
    period = 4.0 * height / max(c_mean, 1e-12)
    sim.engine.set_clock(-spec["max_time"], sim.dt, 0.0, sim.steps)
    sim.engine.set_damping(damping)
    converged, ke = False, float("inf")
    while sim.time < 0.0:
        target = min(0.0, sim.time + 0.5 * period)
        sim.advance(target, progress=progress, every=200)
        ke = sim.kinetic_energy()
        # at least two lowest-mode periods, then until the kinetic energy is small
        if sim.time > -spec["max_time"] + 2 * period and ke < tol:
            converged = True
            break
    elapsed = sim.time + spec["max_time"]
    sim.engine.set_damping(float(sim.scene.config["numerics"]["damping"]))
    sim.engine.zero_velocities()
    sim.engine.set_clock(0.0, sim.dt, 0.0, sim.steps)
    sim.engine.set_ledger({k: 0.0 for k in _core.ledger_terms})
    return {"converged": converged, "duration": elapsed, "kinetic_energy": ke, "damping": damping,
            "tolerance": tol, "steps": sim.steps}


class GeostaticError(RuntimeError):
    """The geostatic stage did not come to rest: the released state would not be in equilibrium."""


class Terminated(Exception):
    """Raised (from a SIGTERM handler, see :func:`terminate_on_sigterm`) to stop a run; the runner
    writes a checkpoint of the current step before letting it propagate."""


_deferral = {"depth": 0, "pending": None}  # SIGTERM held back by sigterm_deferred (main thread only)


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
        raise Terminated(pending)


def _taken(snapshots: list, t: float) -> bool:
    """Whether a snapshot at time t (s) is already in the list (advance lands on t to round-off)."""
    return any(abs(s["time"] - t) <= 1e-9 * max(1.0, abs(t)) for s in snapshots)


def terminate_on_sigterm() -> None:
    """Turns SIGTERM into :class:`Terminated` (checked by the engine between steps; held back
    inside :func:`sigterm_deferred`)."""
    import signal

    def handler(signum, frame):
        message = f"terminated by signal {signum}"
        if _deferral["depth"] > 0:
            _deferral["pending"] = message
            return
        raise Terminated(message)

    signal.signal(signal.SIGTERM, handler)


def log_progress(every_seconds: float = 60.0, label: str = "", scene=None):
    """Progress lines to the log (:class:`sphsand.progress.LogLines`)."""
    from .progress import LogLines

    return LogLines(every_seconds, label, scene)


def run(scene, progress=None, threads: int | None = None, checkpoint=None,
        checkpoint_interval: float | None = None) -> RunOutcome:
    """Runs a scene (path, mapping or ResolvedScene) to rest or t_end. Never raises for a
    numerical failure of the run: the outcome is marked failed with the reason.

    With `checkpoint` (a path), the release stage is checkpointed every `checkpoint_interval`
    seconds of wall time (default: the scene's run.checkpoint_interval) at output times, and
    on SIGTERM (see :func:`terminate_on_sigterm`) at the current step; a matching checkpoint
    found at start is resumed from, giving the same bits as an uninterrupted run. The
    checkpoint is left in place: the caller removes it once the record is written."""
    start = wallclock.perf_counter()
    sim = Simulation(scene, threads=threads)
    cfg = sim.scene.config
    run_cfg = cfg["run"]
    probe = probes_mod.for_scene(sim.scene)
    interval = run_cfg["checkpoint_interval"] if checkpoint_interval is None else checkpoint_interval
    state = checkpoint_mod.load(checkpoint, sim) if checkpoint else None
    resumed = state is not None
    stop_reason, failed, error = "t_end", False, ""
    if state is None:
        state = {"series_t": [], "series": {}, "snapshots": [], "geostatic": {}, "k": 0,
                 "quiet_since": None, "release_pe": None, "wall_time": 0.0}
    series = Series(state["series_t"], state["series"])
    snapshots = state["snapshots"]
    t_end, dt_out = run_cfg["t_end"], run_cfg["output_interval"]
    snap_times = sorted(t for t in cfg["output"]["snapshots"] if 0.0 < t <= t_end)
    rest = run_cfg.get("rest")
    last_checkpoint = wallclock.perf_counter()

    earlier_wall_time = state["wall_time"]  # spent by the runs this one resumes

    def save_checkpoint() -> None:
        checkpoint_mod.save(checkpoint, sim, {**state, "wall_time": earlier_wall_time + wallclock.perf_counter() - start})

    try:
        if not resumed:
            if "geostatic" in run_cfg:
                geo = state["geostatic"] = _geostatic(sim, run_cfg["geostatic"], progress)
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
            if 0.0 in cfg["output"]["snapshots"]:
                snapshots.append(probes_mod.snapshot(sim))
            state["release_pe"] = series.values["potential_energy"][0]
        release_pe = state["release_pe"]
        # the engine checks the energy every step from here (probes.energy_scale: m g H)
        sim.engine.arm_energy_guard(release_pe, series.values["kinetic_energy"][0],
                                    run_cfg["energy_growth_limit"], probes_mod.energy_scale(sim))
        # SIGTERM raises Terminated inside advance (between steps) or as advance returns, where
        # the bookkeeping is whole; the bookkeeping itself runs with SIGTERM held back. A
        # snapshot time that advance reached without its snapshot is taken on resuming.
        while "stopped" not in state:
            t_next = min((state["k"] + 1) * dt_out, t_end)
            for ts in [t for t in snap_times if t < t_next - 1e-12 and not _taken(snapshots, t)]:
                sim.advance(ts, progress=progress)
                with sigterm_deferred():
                    snapshots.append(probes_mod.snapshot(sim))
            sim.advance(t_next, progress=progress, max_steps=run_cfg["max_steps"] - sim.steps)
            with sigterm_deferred():
                if any(abs(t_next - ts) < 1e-12 for ts in snap_times) and not _taken(snapshots, t_next):
                    snapshots.append(probes_mod.snapshot(sim))
                state["k"] += 1
                values = probe(sim)
                series.add(sim.time, **values)
                if hasattr(progress, "sample"):
                    progress.sample({"t": sim.time, **values})
                released = release_pe - values["potential_energy"]
                if sim.steps >= run_cfg["max_steps"]:
                    state["stopped"] = "max_steps"
                elif rest is not None and released > 0 and values["kinetic_energy"] < rest["fraction"] * released:
                    if state["quiet_since"] is None:
                        state["quiet_since"] = sim.time
                    if sim.time - state["quiet_since"] >= rest["hold_time"] - 1e-12:
                        state["stopped"] = "rest"
                elif rest is not None and released > 0:
                    state["quiet_since"] = None
                if "stopped" not in state and sim.time >= t_end - 1e-12:
                    state["stopped"] = "t_end"
                if ("stopped" not in state and checkpoint and interval > 0
                        and wallclock.perf_counter() - last_checkpoint >= interval):
                    save_checkpoint()
                    last_checkpoint = wallclock.perf_counter()
        stop_reason = state["stopped"]
    except Terminated:
        if checkpoint and state["release_pe"] is not None:
            save_checkpoint()
            log.warning("terminated at step %d, t = %.6g s: checkpoint %s written", sim.steps, sim.time, checkpoint)
        raise
    except Exception as exc:  # guard errors and anything numerical: recorded, not lost
        from . import _core

        if isinstance(exc, (_core.GuardError, GeostaticError, FloatingPointError)):
            failed, error, stop_reason = True, str(exc), "failed"
            log.error("run failed: %s", exc)
        else:
            raise
    if cfg["output"]["final_snapshot"] and not failed:
        snapshots.append(probes_mod.snapshot(sim))
    return RunOutcome(sim=sim, series=series, snapshots=snapshots, stop_reason=stop_reason,
                      wall_time=earlier_wall_time + wallclock.perf_counter() - start,
                      geostatic=state["geostatic"], failed=failed, error=error, resumed=resumed)


def run_and_record(scene, out=None, progress=None, threads: int | None = None, checkpoint=None,
                   checkpoint_interval: float | None = None, decorate=None):
    """The one sequence from a scene to its record: run (resuming from a matching `checkpoint`),
    build the record, let `decorate(ds)` return it with what the caller adds (a study's grid
    coordinates), write it atomically to `out` when given, then remove the checkpoint.
    Returns (outcome, record). A guard's failure is in the record; nothing else is written
    when the run raises (a terminated run keeps its checkpoint)."""
    from . import io, record

    outcome = run(scene, progress=progress, threads=threads, checkpoint=checkpoint,
                  checkpoint_interval=checkpoint_interval)
    ds = record.build(outcome)
    if decorate is not None:
        ds = decorate(ds)
    if out is not None:
        io.write_netcdf(ds, out)
    if checkpoint is not None:
        io.remove_with_temporaries(checkpoint)  # with a temporary file a SIGKILL cut short
    return outcome, ds

