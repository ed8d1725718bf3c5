"""What a run measures: energies, the flow front and deposit height, snapshots, energy guard.

The flow front d is measured in several ways (sphsand.fronts; docs/outputs.md, *The runout
measures*; the names and long names in sphsand.outputs), each recorded as a normalised runout (d - di)/di; `runout` and `front` are those of
the primary measure, PRIMARY_RUNOUT. The deposit height h is the connected extent upwards from
the base: the last height before the first gap wider than 3 dx with no particle in it, plus
dx/2 (a particle in flight is beyond a gap). At t = 0 a lattice-filled column gives d = di by
every measure but the mass quantiles (d = (1 - q) di: a runout of -q), and h = hi.
"""

from __future__ import annotations

import numpy as np

from . import fronts
from .outputs import PRIMARY_RUNOUT, RUNOUT_MEASURES  # noqa: F401 (the table's names, read here)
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


GAP, WIDE_GAP, connected_extent = fronts.GAP, fronts.WIDE_GAP, fronts.connected_extent

#: the deposit thickness h_c of the thickness and extrapolated fronts when output.front_thickness is not given (m)
FRONT_THICKNESS = 0.015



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
        self.front_thickness = float(scene.config.get("output", {}).get("front_thickness", FRONT_THICKNESS))

    def connected_runout(self, positions: np.ndarray, gap_factor: float = GAP) -> float:
        """(d - di)/di of the connected front with gaps of gap_factor dx."""
        along = self.sign * positions[:, self.axis] - self.origin_x
        return (connected_extent(along, 0.0, self.dx, gap_factor) - self.di) / self.di

    def fronts(self, positions: np.ndarray, mass) -> dict:
        """{measure: front d (m)} of material positions and masses."""
        along = self.sign * positions[:, self.axis] - self.origin_x
        up = positions[:, -1] - self.base_z
        dx, h_c = self.dx, self.front_thickness
        return {
            "runout_connected": connected_extent(along, 0.0, dx, GAP),
            "runout_connected_wide": connected_extent(along, 0.0, dx, WIDE_GAP),
            "runout_thickness": fronts.thickness_front(along, up, dx, h_c),
            "runout_q99": fronts.mass_quantile_front(along, mass, dx, 0.01),
            "runout_q995": fronts.mass_quantile_front(along, mass, dx, 0.005),
            "runout_extrapolated": fronts.extrapolated_front(along, up, dx, h_c),
        }

    def runouts(self, positions: np.ndarray, mass) -> dict:
        """{measure: (d - di)/di} of material positions and masses."""
        return {name: (d - self.di) / self.di for name, d in self.fronts(positions, mass).items()}

    def __call__(self, sim: Simulation) -> dict:
        out = super().__call__(sim)
        x = np.asarray(sim.position)
        d = self.fronts(x, np.asarray(sim.mass))
        h = connected_extent(x[:, -1], self.base_z, self.dx)
        out["front"] = d[PRIMARY_RUNOUT]
        out["top"] = h
        out["runout"] = (d[PRIMARY_RUNOUT] - self.di) / self.di
        out["height"] = h / self.di
        for name, front in d.items():
            out[name] = (front - self.di) / self.di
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
