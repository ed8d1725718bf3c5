"""Progress of a run, reported through one callback protocol.

A `progress` argument of :func:`sphsand.runner.run` (and :func:`sphsand.run`) is any callable
`progress(steps, t)`, called every hundred or so steps with the step count and the simulated
time (negative during the geostatic stage). When it also has a `sample(values)` method, the
runner hands it every recorded sample as it is taken (t in s, runout, height, energies).

LogLines: log lines every few seconds of wall time (the CLI, every 5 s; a workflow job, every
  minute): t/tc, the share of run.t_end, the current runout and height, steps per second and
  the wall time left to t_end at that pace (an upper bound: a run stops earlier at rest).
Bar: a tqdm progress bar over the simulated time, for notebooks and terminals.
"""

from __future__ import annotations

import logging
import os
import time as wallclock


def _times(scene):
    if scene is None:
        return None, None
    from .record import characteristic_time

    return characteristic_time(scene), float(scene.config["run"]["t_end"])


def _collapse(values: dict) -> str:
    if "runout" not in values:
        return ""
    return f", runout {values['runout']:.3f}, height {values['height']:.3f}"


class LogLines:
    """Progress lines to the "sphsand" logger (INFO). SPHSAND_PROGRESS_SECONDS overrides the
    interval."""

    def __init__(self, every_seconds: float = 60.0, label: str = "", scene=None):
        self.every = float(os.environ.get("SPHSAND_PROGRESS_SECONDS", every_seconds))
        self.log = logging.getLogger("sphsand")
        self.prefix = f"{label}: " if label else ""
        self.tc, self.t_end = _times(scene)
        self.latest: dict = {}
        self.last = {"wall": wallclock.monotonic(), "steps": None, "t": 0.0}

    def sample(self, values: dict) -> None:
        self.latest = values

    def __call__(self, steps: int, t: float) -> None:
        now, last = wallclock.monotonic(), self.last
        if last["steps"] is None or (last["t"] < 0 <= t):  # the pace's origin: the first call, the release
            last.update(wall=now, steps=steps, t=t)
            return
        if now - last["wall"] < self.every:
            return
        rate = (steps - last["steps"]) / (now - last["wall"])
        pace = (t - last["t"]) / (now - last["wall"])
        last.update(wall=now, steps=steps, t=t)
        if t < 0:  # the geostatic stage runs before the release, at negative times
            self.log.info(f"{self.prefix}step {steps}, geostatic stage (t = {t:.4f} s), {rate:.0f} steps/s")
            return
        text = f"{self.prefix}step {steps}, t = {t:.4f} s"
        if self.tc:
            text += f" (t/tc = {t / self.tc:.2f}, {100 * t / self.t_end:.0f} % of t_end)"
        text += _collapse(self.latest) + f", {rate:.0f} steps/s"
        if self.t_end and pace > 0 and t < self.t_end:
            text += f", at most {(self.t_end - t) / pace:.0f} s left"
        self.log.info(text)


class Bar:
    """A tqdm bar over the simulated time to run.t_end (the geostatic stage shown as such),
    with the step count and the latest runout and height. `close()` it after the run (or use it
    as a context manager)."""

    def __init__(self, scene, **tqdm_options):
        from tqdm.auto import tqdm

        self.tc, self.t_end = _times(scene)
        options = {"total": round(self.t_end / self.tc, 2), "unit": "tc", "bar_format":
                   "{l_bar}{bar}| {n:.2f}/{total:.2f} tc [{elapsed}<{remaining}{postfix}]", **tqdm_options}
        self.bar = tqdm(**options)
        self.postfix: dict = {}
        self.steps = 0

    def sample(self, values: dict) -> None:
        if "runout" in values:
            self.postfix.update(runout=f"{values['runout']:.3f}", height=f"{values['height']:.3f}")
        self(self.steps, values["t"])

    def __call__(self, steps: int, t: float) -> None:
        self.steps = steps
        if t < 0:
            self.bar.set_description("geostatic stage", refresh=False)
        else:
            self.bar.set_description("collapse", refresh=False)
            self.bar.update(min(t / self.tc, self.bar.total) - self.bar.n)
        self.bar.set_postfix(steps=steps, **self.postfix, refresh=False)

    def close(self) -> None:
        self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
