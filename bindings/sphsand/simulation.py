"""The Python face of the engine: a Simulation built from a scene, with NumPy views.

>>> sim = Simulation("studies/scenes/elastic_block.yaml")   # doctest: +SKIP
>>> sim.advance(0.01)                                        # doctest: +SKIP
>>> sim.position                                             # live (N, D) view, no copy

Views (`position`, `velocity`, `stress`, ...) are the engine's own storage in its current
order: the material particles are re-sorted by cell as they move, so row k of `sim.position`
is not particle k after a step (`id` maps each row to the engine's input index). For the
particles in their original (lattice) order, one call: ``sim.field("position")`` (a copy; any
view name, a model state name, "p" or "q").

`sphsand.run` runs a scene's stages (the geostatic stage, the release, the stop at rest);
with a Simulation, :meth:`settle` is the geostatic stage, so that ``sim.settle()`` then
``sim.advance(t)`` is what `run` does up to t (without its outputs).
"""

from __future__ import annotations

import math

import numpy as np

from . import _core
from .config import ConfigError
from .resolve import ResolvedScene, resolve

VIEWS = tuple(_core.particle_fields)  # the engine's list of its material fields


class InadmissibleStateError(ConfigError):
    """The engine refuses the scene's initial state (a guard fails before the first step: a fixed
    time step above the stable one, a stress or density that is not finite)."""


class GeostaticError(RuntimeError):
    """The geostatic stage did not come to rest: the released state would not be in equilibrium."""


class Simulation:
    """One scene's engine (see the module's docstring): time, the particle views (`position`,
    `velocity`, `stress`, ... in the engine's current order), :meth:`field` (a copy in the
    original order), :meth:`settle`, :meth:`advance`, :meth:`step` and the energies."""

    def __init__(self, scene, threads: int | None = None):
        self.scene: ResolvedScene = scene if isinstance(scene, ResolvedScene) else resolve(scene)
        threads = threads if threads is not None else self.scene.config["numerics"].get("threads", 0)
        if threads:
            _core.set_num_threads(int(threads))
        self.threads = _core.max_threads()
        engine_class = _core.Simulation2D if self.scene.dimension == 2 else _core.Simulation3D
        try:
            self.engine = engine_class(self.scene.engine)
        except _core.GuardError as exc:  # the initial state fails a guard: the input is at fault
            raise InadmissibleStateError(f"scene: the initial state is not admissible: {exc}") from None
        self.initial_kinetic_energy = self.engine.kinetic_energy()

    # ---- time -----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.engine.time

    @property
    def dt(self) -> float:
        return self.engine.dt

    @property
    def steps(self) -> int:
        return self.engine.steps

    def advance(self, t_target: float, progress=None, every: int = 100, max_steps: int = 10**12) -> int:
        """Steps to t_target exactly. `progress(steps, time)` is called every `every` steps; the
        GIL is released meanwhile and Ctrl-C stops the run with KeyboardInterrupt."""
        return self.engine.advance(float(t_target), int(max_steps), progress, int(every))

    def step(self) -> None:
        self.engine.step()

    def settle(self, progress=None) -> dict:
        """The scene's geostatic stage (run.geostatic; Yin et al. 2018, "Rectangular channel"
        section), as `sphsand.run` does it: gravity on, gates closed, viscous damping at
        damping_ratio of the column's lowest mode, on t in [-max_time, 0), for at least two of
        that mode's periods and until the kinetic energy is below kinetic_tolerance m g H; then
        the velocities are zeroed, the clock set to t = 0 and the energy ledger to zero, the
        stresses and model state kept. Returns what the record keeps in `geostatic`
        (converged, duration, kinetic_energy, damping, tolerance, steps). A scene without a
        geostatic stage: KeyError."""
        spec = self.scene.config["run"]["geostatic"]
        z = self.field("position")[:, -1]
        height = max(float(z.max() - z.min()), self.scene.config["spacing"])
        c_mean = float(np.mean(self.engine.wave_speed))
        # c_d = 2 zeta omega_1, omega_1 = pi c / (2 H): the lowest mode of a column on a rigid base
        damping = 2.0 * spec["damping_ratio"] * math.pi * c_mean / (2.0 * height)
        mass = float(np.sum(self.engine.mass))
        g = float(np.linalg.norm(self.scene.engine["gravity"]))
        tol = spec["kinetic_tolerance"] * mass * g * height
        period = 4.0 * height / max(c_mean, 1e-12)
        self.engine.set_clock(-spec["max_time"], self.dt, 0.0, self.steps)
        self.engine.set_damping(damping)
        converged, ke = False, float("inf")
        while self.time < 0.0:
            target = min(0.0, self.time + 0.5 * period)
            self.advance(target, progress=progress, every=200)
            ke = self.kinetic_energy()
            # at least two lowest-mode periods, then until the kinetic energy is small
            if self.time > -spec["max_time"] + 2 * period and ke < tol:
                converged = True
                break
        elapsed = self.time + spec["max_time"]
        self.engine.set_damping(float(self.scene.config["numerics"]["damping"]))
        self.engine.zero_velocities()
        self.engine.set_clock(0.0, self.dt, 0.0, self.steps)
        self.engine.set_ledger({k: 0.0 for k in _core.ledger_terms})
        return {"converged": converged, "duration": elapsed, "kinetic_energy": ke, "damping": damping,
                "tolerance": tol, "steps": self.steps}

    # ---- fields: one property per engine view (below the class), visible to dir() and help()

    @property
    def n_material(self) -> int:
        return self.engine.n_material

    @property
    def state_names(self) -> list[str]:
        return list(self.engine.state_names)

    def field(self, name: str) -> np.ndarray:
        """A copy of a field (a view name, a state name, 'p', 'q') in the original particle order
        (the lattice order, also when numerics.order_seed permuted the engine's input)."""
        order = np.argsort(self.engine.id, kind="stable")
        seeded = self.scene.extras.get("storage_order")
        if seeded is not None:  # input row k is lattice particle seeded[k]
            order = order[np.argsort(seeded, kind="stable")]
        if name in VIEWS:
            return np.array(getattr(self.engine, name))[order]
        if name in self.state_names:
            return np.array(self.engine.state[:, self.state_names.index(name)])[order]
        if name in ("p", "q"):
            p, q = stress_invariants(self.engine.stress)
            return (p if name == "p" else q)[order]
        raise KeyError(f"unknown field {name!r}; available: {', '.join(VIEWS + tuple(self.state_names))}, p, q")

    def kinetic_energy(self) -> float:
        return self.engine.kinetic_energy()

    def potential_energy(self) -> float:
        return self.engine.potential_energy()

    def ledger(self) -> dict:
        return dict(self.engine.ledger())

    def velocity_gradient(self) -> np.ndarray:
        """(N, D, D) velocity gradient L_ab = dv_a/dx_b from the current velocities (engine order)."""
        d = self.scene.dimension
        return np.asarray(self.engine.velocity_gradient()).reshape(-1, d, d)


def _view(name: str) -> property:
    return property(lambda self: getattr(self.engine, name),
                    doc=f"live view of the engine's `{name}` (no copy; the engine's current particle order: "
                        f"sim.field({name!r}) is a copy in the original order)")


for _name in VIEWS:
    setattr(Simulation, _name, _view(_name))


def stress_invariants(stress: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p' and q in the soil-mechanics convention (compression positive) from engine stresses
    (N, 6; tension positive, Voigt xx yy zz xy yz zx)."""
    s = -np.asarray(stress)
    p = s[:, :3].mean(axis=1)
    dev = s[:, :3] - p[:, None]
    j2 = 0.5 * (dev**2).sum(axis=1) + (s[:, 3:] ** 2).sum(axis=1)
    return p, np.sqrt(3.0 * j2)
