"""The column template (Yin et al. 2018, Figs. 7-14; Lube et al. 2005): a column of basal length
di and height hi = a di against a back wall at x = 0 on the fixed base z = 0, held by a gate at
x = di that is removed at the release (or lifted, or slid away). 2D plane strain by default;
`dimension: 3` gives the paper's slab of thickness `slab_thickness` between two free-slip
symmetry planes. Initial stress: the geostatic K0 state with Jaky's K0 = 1 - sin(phi_c), then the
runner's damped geostatic stage."""

from __future__ import annotations

from ..checks import set_away
from ..config import ConfigError, scene_schema
from ..materials import Material
from ..paper.lube import lube_runout  # the domain's length: room for Lube's runout
from .layout import Layout, MovingWall, boundary

NAME = "column"
GRID_KEY = "aspect_ratio"  #: the key of the block a study's a sets
FINAL_FIGURE = "fig11_final_runout_height"
DEFAULTS = {
    "column.runout_room": "max(2, 2.5 (d - di)/di of Lube et al. 2005 at a, + 1)",
    "column.wall_friction": "tan(phi_c / 2)",
    "column.base.friction": "tan(phi_c / 2) (condition coulomb)",
}


def checks(raw: dict) -> None:
    """Refuses what the column block gives that would change nothing or contradicts itself."""
    block = raw.get(NAME, {})
    gate = block.get("gate", {})
    if "speed" in gate and gate.get("mode", scene_schema()["$defs"]["gate"]["properties"]["mode"]["default"]) == "remove":
        raise ConfigError(f"scene: column.gate.speed = {gate['speed']} contradicts column.gate.mode = "
                          "'remove' (the gate is removed at once); allowed: speed with mode 'lift' or 'slide'")
    if int(raw.get("dimension", 2)) != 3:
        if set_away(block, "side_walls", NAME):
            raise ConfigError(f"scene: column.side_walls = {block['side_walls']} in 2D (plane strain has no side "
                              "walls: it would be ignored); allowed: side_walls with dimension: 3")
        if set_away(block, "slab_thickness", NAME):
            raise ConfigError(f"scene: column.slab_thickness = {block['slab_thickness']} in 2D (it would be "
                              "ignored); allowed: slab_thickness with dimension: 3")


def expand(config: dict, material: Material, dim: int) -> Layout:
    """The column's geometry from its block (filled by the template stage, set in place here)."""
    col = config[NAME]
    if "aspect_ratio" not in col:
        raise ConfigError("scene: column.aspect_ratio is missing; scene = 'column' needs the column's "
                          "aspect ratio a = hi / di (0 < a <= 20)")
    mu_default = material.plate_friction
    a, di = float(col["aspect_ratio"]), float(col["base_length"])
    hi = a * di
    room = col.setdefault("runout_room", max(2.0, 2.5 * lube_runout(a) + 1.0))
    base = boundary(col, "base", NAME, mu_default)
    sides = boundary(col, "side_walls", NAME, mu_default)
    if dim != 3:
        col.pop("side_walls")  # plane strain has none
    mu_wall = col.setdefault("wall_friction", mu_default)
    gate = col["gate"]
    col["gate"] = {"mode": "remove"} if gate["mode"] == "remove" else gate
    thickness = float(col.get("slab_thickness", 0.05)) if dim == 3 else 0.0
    return Layout(length=di, height=hi, reference_length=di, initial_height=hi, runout_room=room, base=base,
                  sides=sides, wall_friction=mu_wall, thickness=thickness,
                  moving_wall=MovingWall("gate", gate["mode"], float(gate.get("speed", 0.0))),
                  size_keys={"length": lambda size: f"column.base_length = {size:.6g}",
                             "height": lambda size: f"column.aspect_ratio = {size / di:.6g}",
                             "thickness": lambda size: f"column.slab_thickness = {size:.6g}"})


def set_grid_point(scene: dict, a: float) -> None:
    scene.setdefault(NAME, {})["aspect_ratio"] = float(a)


def grid_point(scene: dict) -> float:
    return float(scene[NAME]["aspect_ratio"])


def reference_length(block: dict) -> float:
    return float(block["base_length"])


def cost_shape(block: dict, dx: float, aspect: float | None = None) -> tuple[float, float, float]:
    """(material particles per layer, di, a) of the block as written at spacing dx."""
    di = float(block.get("base_length", 0.1))
    aspect = float(block.get("aspect_ratio", aspect or 1.0))
    return aspect * (di / dx) ** 2, di, aspect


def cli_block(a: float) -> dict:
    return {"aspect_ratio": a}
