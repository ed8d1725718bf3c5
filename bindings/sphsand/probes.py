"""What a run measures: energies, the flow front and deposit height, snapshots, energy guard.

Flow front d and deposit height h (documented definition, robust to flying particles):
  along the flow axis (x), particle coordinates are sorted from the back wall; d is the last
  coordinate before the first gap wider than `gap` (default 3 dx) with no particle in it, plus
  dx/2 (the particle's half width). An isolated particle thrown ahead of the front is thus beyond
  a gap and does not count. h is defined the same way along the vertical axis, from the base.
  At t = 0 this gives exactly d = di and h = hi for a lattice-filled column.
  A front that thins to a line of particles parts at gaps near `gap`, so the record also keeps
  the final runout by a gap twice as wide (`runout_final_wide`): where the two differ, the
  runout of that run is only known to within their difference (a deposit's tongue, not its body).
"""

from __future__ import annotations

import numpy as np

from .simulation import Simulation, stress_invariants


def failure_line(initial: np.ndarray, eps_d: np.ndarray, spacing: float, threshold: float = 0.05) -> tuple[list, list]:
    """The boundary of the sheared zone, in the initial configuration: for each initial lattice
    row (heights binned by the spacing), the position of the first particle from the back wall
    whose deviatoric plastic strain exceeds `threshold`. Returns (x, z) lists; rows without such
    a particle are left out."""
    xs, zs = [], []
    rows = np.floor(initial[:, -1] / spacing).astype(int)
    for k in np.unique(rows):
        row = rows == k
        z = float(np.mean(initial[row, -1]))
        order = np.argsort(initial[row, 0])
        crossed = np.nonzero(eps_d[row][order] > threshold)[0]
        if crossed.size:
            zs.append(z)
            xs.append(float(initial[row][order][crossed[0], 0]))
    return xs, zs


#: the gap (in spacings) of the record's runout and height, and the wider one of runout_final_wide
GAP = 3.0
WIDE_GAP = 6.0


def connected_extent(coord: np.ndarray, origin: float, spacing: float, gap_factor: float = GAP) -> float:
    """Distance from `origin` to the end of the gap-free run of `coord` that starts at the origin."""
    c = np.sort(np.asarray(coord) - origin)
    c = c[c >= -spacing]
    if c.size == 0:
        return 0.0
    jumps = np.nonzero(np.diff(c) > gap_factor * spacing)[0]
    end = c[jumps[0]] if jumps.size else c[-1]
    return float(end + 0.5 * spacing)


class BaseProbe:
    """Energies and the energy ledger; every scene records these."""

    def __init__(self, scene):
        self.scene = scene

    def __call__(self, sim: Simulation) -> dict:
        out = {"kinetic_energy": sim.kinetic_energy(), "potential_energy": sim.potential_energy()}
        for k, v in sim.ledger().items():
            out[f"work_{k}"] = v
        return out


class CollapseProbe(BaseProbe):
    """Adds the normalised runout (d - di)/di and height h/di of a column or channel (or of a
    custom scene with a `probe`: d along its flow axis from its origin, di its reference length)."""

    def __init__(self, scene):
        super().__init__(scene)
        geo = scene.extras["geometry"]
        self.origin_x = geo["back_x"]
        self.base_z = geo["base_z"]
        self.di = geo["di"]
        self.axis, self.sign = geo.get("axis", 0), geo.get("sign", 1.0)  # the flow axis (a custom scene's probe)
        self.dx = scene.config["spacing"]

    def runout(self, positions: np.ndarray, gap_factor: float = GAP) -> float:
        """(d - di)/di of material positions, d the connected extent with gaps of gap_factor dx."""
        return (connected_extent(self.sign * positions[:, self.axis], self.origin_x, self.dx, gap_factor) - self.di) / self.di

    def __call__(self, sim: Simulation) -> dict:
        out = super().__call__(sim)
        x = sim.position
        d = connected_extent(self.sign * x[:, self.axis], self.origin_x, self.dx)
        h = connected_extent(x[:, -1], self.base_z, self.dx)
        out["front"] = d
        out["top"] = h
        out["runout"] = (d - self.di) / self.di
        out["height"] = h / self.di
        return out


def for_scene(scene):
    return CollapseProbe(scene) if "geometry" in scene.extras else BaseProbe(scene)


def snapshot(sim: Simulation) -> dict:
    """Fields at the current time, in the original particle order."""
    snap = {"time": sim.time, "position": sim.field("position"), "velocity": sim.field("velocity")}
    p, q = stress_invariants(sim.field("stress"))
    snap["p"], snap["q"] = p, q
    for name in sim.state_names:
        snap[name] = sim.field(name)
    return snap


def energy_scale(sim: Simulation) -> float:
    """m g H of the material at its current state (the slack of the engine's energy guard)."""
    g = np.linalg.norm(sim.scene.engine["gravity"])
    z = sim.position[:, -1]
    return max(float(np.sum(sim.mass)) * g * float(z.max() - z.min() + sim.scene.config["spacing"]), 1e-30)
