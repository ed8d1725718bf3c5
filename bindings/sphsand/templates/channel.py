"""The channel template (Yin et al. 2018, Figs. 2-6; Bui et al. 2008): a block `length` x
`height` of sand between a fixed left wall and a right wall that moves away horizontally at
`wall_speed` from the release, on the fixed base. Initial stress: the geostatic K0 state, then the
runner's damped geostatic stage."""

from __future__ import annotations

from ..materials import Material
from .layout import Layout, MovingWall, boundary

NAME = "channel"
GRID_KEY = "height"  #: the key of the block a study's a sets (height = a length)
FINAL_FIGURE = "fig5_channel"
DEFAULTS = {
    "channel.wall_friction": "tan(phi_c / 2)",
    "channel.base.friction": "tan(phi_c / 2) (condition coulomb)",
}
#: the block's length when a study gives only its aspect ratio (m; the schema's default)
DEFAULT_LENGTH = 0.2


def checks(raw: dict) -> None:
    """The channel block has no contradictions beyond the schema's."""


def expand(config: dict, material: Material, dim: int) -> Layout:
    """The channel's geometry from its block (filled by the template stage, set in place here)."""
    mu_default = material.plate_friction
    ch = config[NAME]
    length, height = float(ch["length"]), float(ch["height"])
    base = boundary(ch, "base", NAME, mu_default)
    mu_wall = ch.setdefault("wall_friction", mu_default)
    return Layout(length=length, height=height, reference_length=length, initial_height=height,
                  runout_room=float(ch["runout_room"]), base=base, sides={"condition": "free_slip"},
                  wall_friction=mu_wall, moving_wall=MovingWall("moving_wall", "slide_from_body", float(ch["wall_speed"])),
                  thickness=0.05 if dim == 3 else 0.0,
                  size_keys={"length": lambda size: f"channel.length = {size:.6g}",
                             "height": lambda size: f"channel.height = {size:.6g}",
                             "thickness": lambda size: "a 3D channel's slab is 0.05 m"})


def set_grid_point(scene: dict, a: float) -> None:
    """A study's a is the block's height over its length."""
    block = scene.setdefault(NAME, {})
    block["height"] = float(a) * float(block.get("length", DEFAULT_LENGTH))


def grid_point(scene: dict) -> float:
    return float(scene[NAME]["height"]) / float(scene[NAME]["length"])


def reference_length(block: dict) -> float:
    return float(block["length"])


def cost_shape(block: dict, dx: float, aspect: float | None = None) -> tuple[float, float, float]:
    """(material particles per layer, di, a) of the block as written at spacing dx."""
    length = float(block.get("length", DEFAULT_LENGTH))
    height = float(block.get("height", (aspect or 1.0) * length))
    return length * height / dx ** 2, length, height / length


def cli_block(a: float) -> dict:
    return {"height": a * DEFAULT_LENGTH}
