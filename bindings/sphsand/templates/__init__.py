"""The scene templates, one module each: the paper's experiments as scenes a user sets with a few
keys (docs/scenes.md). A template module gives

- ``NAME``, its `scene:` value and the name of its block of keys, and ``GRID_KEY``, the key of
  that block a study's aspect ratio sets;
- ``expand(config, material, dim) -> Layout``: its block filled (in place) and the geometry it
  builds (sphsand.templates.layout turns that into bodies, walls, domain and probe);
- ``checks(raw)``: the contradictions of its block it refuses (beside the schema's);
- ``set_grid_point(scene, a)`` and ``grid_point(scene)``: a study's aspect ratio into its
  block, and read back from a scene;
- ``reference_length(block)``: di, the length the runout is normalised by, of its block filled;
- ``cost_shape(block, aspect)``: (particles per layer at 1 m spacing, di, a) for sphsand.cost;
- ``cli_block(a)``: the block `sphsand template NAME -a A` starts from;
- ``FINAL_FIGURE``: the figure of the reference study that shows its final values;
- ``DEFAULTS``: what it sets where the schema's default would not do (docs/scenes.md).

A new template is one module here, its entry in TEMPLATES and its block in the scene schema.
"""

from __future__ import annotations

from . import channel, column

TEMPLATES = {column.NAME: column, channel.NAME: channel}


def names() -> tuple[str, ...]:
    return tuple(TEMPLATES)


def get(name: str):
    """The template module of a scene kind; KeyError for a custom scene."""
    return TEMPLATES[name]


def of_scene(scene: dict):
    """The template module of a scene (as written or resolved), or None for a custom scene."""
    return TEMPLATES.get(scene.get("scene", "custom"))
