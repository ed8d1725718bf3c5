"""The Python face of the engine: a Simulation built from a scene, with NumPy views.

>>> sim = Simulation("studies/scenes/elastic_block.yaml")   # doctest: +SKIP
>>> sim.advance(0.01)                                        # doctest: +SKIP
>>> sim.position                                             # live (N, D) view, no copy

Views (`position`, `velocity`, `stress`, ...) are the engine's own storage in its current order
(material particles are re-sorted by cell); `id` maps each row to the engine's input index,
and :meth:`field` returns a copy in the original (lattice) order.
"""

from __future__ import annotations

import numpy as np

from . import _core
from .config import ConfigError
from .resolve import ResolvedScene, resolve

VIEWS = tuple(_core.particle_fields)  # the engine's list of its material fields


class Simulation:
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
            raise ConfigError(f"scene: the initial state is not admissible: {exc}") from None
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

    # ---- fields ---------------------------------------------------------------------------
    def __getattr__(self, name):
        if name in VIEWS:
            return getattr(self.engine, name)
        raise AttributeError(name)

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


def stress_invariants(stress: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p' and q in the soil-mechanics convention (compression positive) from engine stresses
    (N, 6; tension positive, Voigt xx yy zz xy yz zx)."""
    s = -np.asarray(stress)
    p = s[:, :3].mean(axis=1)
    dev = s[:, :3] - p[:, None]
    j2 = 0.5 * (dev**2).sum(axis=1) + (s[:, 3:] ** 2).sum(axis=1)
    return p, np.sqrt(3.0 * j2)
