"""The runner's own state during the release stage, and the rule that says when a run stops.

:class:`RunState` is everything :func:`sphsand.runner.run` keeps beside the engine: the series
recorded so far, the snapshots taken, how many output intervals are done, the rest timer, the
potential energy at the release, the geostatic stage's summary and the wall time spent. A
checkpoint stores it (:mod:`sphsand.checkpoint`) beside the engine's arrays, so that a resumed
run continues the same bookkeeping.

:func:`stop_reason` is the stop rule as a pure function of that state, the values probed at an
output time and the scene's ``run`` block (docs/scenes.md, ``run.rest``): the run stops
at ``max_steps``; at rest, once the kinetic energy has stayed below ``rest.fraction`` of the
potential energy released since t = 0 for ``rest.hold_time``; or at ``t_end``, whichever comes
first.
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: round-off allowance of the clock's comparisons (advance lands on an output time to round-off)
TIME_TOLERANCE = 1e-12


@dataclass
class Series:
    """Values probed at the output times: `t` (s) and one list per probed quantity."""

    t: list = field(default_factory=list)
    values: dict = field(default_factory=dict)

    def add(self, t: float, **vals) -> None:
        self.t.append(t)
        for k, v in vals.items():
            self.values.setdefault(k, []).append(v)


@dataclass
class RunState:
    """The runner's bookkeeping of one run's release stage (see the module's docstring)."""

    series: Series = field(default_factory=Series)
    snapshots: list = field(default_factory=list)  #: dicts of arrays, written apart by a checkpoint
    geostatic: dict = field(default_factory=dict)  #: the geostatic stage's summary (empty without one)
    outputs_done: int = 0  #: output intervals completed since the release
    quiet_since: float | None = None  #: when the kinetic energy last fell below the rest threshold (s)
    release_potential_energy: float | None = None  #: at t = 0 (J per m); None before the release
    wall_time: float = 0.0  #: spent by the runs this one resumes (s)
    stopped: str | None = None  #: the stop reason once the rule gave one

    def to_json(self) -> dict:
        """The state without its snapshots, as plain JSON values (a checkpoint's "runner" entry)."""
        return {"series_t": list(self.series.t), "series": {k: list(v) for k, v in self.series.values.items()},
                "geostatic": self.geostatic, "outputs_done": self.outputs_done, "quiet_since": self.quiet_since,
                "release_potential_energy": self.release_potential_energy, "wall_time": self.wall_time,
                "stopped": self.stopped}

    @classmethod
    def from_json(cls, data: dict, snapshots: list | None = None) -> "RunState":
        """The state a checkpoint's "runner" entry holds. Also reads the entry of the checkpoints
        sphsand 0.2.0 wrote (keys "k" and "release_pe", "stopped" absent while running)."""
        return cls(series=Series(list(data.get("series_t", [])), {k: list(v) for k, v in data.get("series", {}).items()}),
                   snapshots=list(snapshots or []), geostatic=dict(data.get("geostatic", {})),
                   outputs_done=int(data.get("outputs_done", data.get("k", 0))),
                   quiet_since=data.get("quiet_since"),
                   release_potential_energy=data.get("release_potential_energy", data.get("release_pe")),
                   wall_time=float(data.get("wall_time", 0.0)), stopped=data.get("stopped"))


def stop_reason(state: RunState, values: dict, run: dict) -> tuple[str | None, float | None]:
    """The stop rule at one output time. `values`: the probe's values there with the engine's
    "time" (s) and "steps"; `run`: the resolved scene's run block. Returns the stop reason
    ("max_steps", "rest", "t_end" or None to go on) and the rest timer's new start (None when the
    kinetic energy is above the threshold). Pure: `state` is read, not changed.

    The rest test needs energy released (the potential energy below its value at t = 0): a
    column that has not started to fall is not at rest however still it is."""
    time, quiet_since, reason = values["time"], state.quiet_since, None
    released = state.release_potential_energy - values["potential_energy"]
    rest = run.get("rest")
    if values["steps"] >= run["max_steps"]:
        reason = "max_steps"
    elif rest is not None and released > 0:
        if values["kinetic_energy"] < rest["fraction"] * released:
            quiet_since = time if quiet_since is None else quiet_since
            if time - quiet_since >= rest["hold_time"] - TIME_TOLERANCE:
                reason = "rest"
        else:
            quiet_since = None
    if reason is None and time >= run["t_end"] - TIME_TOLERANCE:
        reason = "t_end"
    return reason, quiet_since
