"""What a scene adds to its bodies beyond positions and velocities: the geostatic initial stress
(`geostatic_stress`, the K0 state) and the geometry of the runout/height probe (`probe`). A
template writes both blocks itself (sphsand.scenes); a custom scene asks for them.

The K0 state under a free surface at height z_s: vertical stress -rho g (z_s - z), horizontal
and out-of-plane stresses K0 times it (tension positive), K0 by default Jaky's 1 - sin(phi_c)
for a frictional model and nu / (1 - nu) for a linear elastic one.
"""

from __future__ import annotations

import numpy as np

from .config import ConfigError
from .materials import Material

#: probe.flow_axis -> (coordinate index, sign)
AXES = {"x": (0, 1.0), "-x": (0, -1.0), "y": (1, 1.0), "-y": (1, -1.0)}


def geostatic_stress(positions: np.ndarray, surface: float, rho: float, g: float, k0: float) -> np.ndarray:
    """The K0 state under a free surface at height `surface` (tension positive, six components)."""
    depth = surface - positions[:, -1]
    sv = -rho * g * depth
    stress = np.zeros((len(positions), 6))
    stress[:, :3] = (k0 * sv)[:, None]
    stress[:, positions.shape[1] - 1] = sv  # the vertical axis is the last coordinate
    return stress


def build(config: dict, positions: np.ndarray, material: Material, gravity: list) -> dict:
    """{"stresses": (n, 6) array, "geometry": probe geometry} as the scene asks for them."""
    extras: dict = {}
    dx, dim = float(config["spacing"]), positions.shape[1]
    top = float(positions[:, -1].max()) + 0.5 * dx
    if "geostatic_stress" in config:
        spec = config["geostatic_stress"]
        g = float(np.linalg.norm(gravity))
        if g == 0 or any(abs(c) > 1e-12 * g for c in gravity[:-1]):
            raise ConfigError(f"scene: geostatic_stress with gravity = {gravity}; allowed: gravity along the last "
                              "(vertical) axis, non-zero")
        k0 = float(spec["k0"]) if "k0" in spec else material.at_rest_coefficient
        surface = float(spec.get("surface", top))
        if surface < top - 0.5 * dx - 1e-12:
            raise ConfigError(f"scene: geostatic_stress.surface = {surface} lies below the top of the bodies "
                              f"({top:g} m); allowed: surface >= {top:g}")
        extras["stresses"] = geostatic_stress(positions, surface, material.density, g, k0)
    if "probe" in config:
        spec = config["probe"]
        axis, sign = AXES[spec["flow_axis"]]
        if axis == 1 and dim == 2:
            raise ConfigError(f"scene: probe.flow_axis = {spec['flow_axis']!r} in 2D; allowed: 'x' or '-x'")
        origin = spec.get("origin")
        if origin is not None and len(origin) != dim:
            raise ConfigError(f"scene: probe.origin = {origin} must have {dim} components (dimension = {dim})")
        along = sign * float(origin[axis]) if origin is not None else float((sign * positions[:, axis]).min()) - 0.5 * dx
        base = float(origin[-1]) if origin is not None else float(positions[:, -1].min()) - 0.5 * dx
        extras["geometry"] = {"back_x": along, "base_z": base, "di": float(spec["reference_length"]),
                              "hi": float(spec.get("initial_height", top - base)),
                              "kind": config.get("scene", "custom"), "axis": axis, "sign": sign}
    return extras
