"""The scene templates expanded into the scene a custom one would write (bodies, walls, domain,
stages, initial stress, probe): the dispatch over sphsand.templates, one module a template
(column: Yin et al. 2018, Figs. 7-14, Lube et al. 2005; channel: Yin et al. 2018, Figs. 2-6,
Bui et al. 2008), and the common layout in sphsand.templates.layout.
"""

from __future__ import annotations

import copy


from . import materials, templates
from .checks import refuse_contradictions
from .config import ConfigError, WrittenScene, complete, read_scene
from .materials import Material
from .templates import layout

#: what a template sets where the schema's default would not do (docs/scenes.md lists it)
TEMPLATE_DEFAULTS = {
    **layout.DEFAULTS,
    **{key: value for template in templates.TEMPLATES.values() for key, value in template.DEFAULTS.items()},
    "geostatic_stress.k0": "1 - sin(phi_c) (Jaky)",
}


def expand(scene: WrittenScene, material: Material) -> dict:
    """The template stage of a scene's way to the engine (sphsand.resolve): the scene as written
    (checked) -> the scene as a custom one would write it. A template refuses what its block
    contradicts, takes its block as the first stage filled it, and builds bodies, walls, domain,
    geostatic_stress and probe with its run defaults (sphsand.templates.layout); a custom scene
    is taken as written. Either way a block of a template the scene is not is refused."""
    raw, kind = scene.raw, scene.kind
    for block in templates.names():
        if block in raw and kind != block:
            if kind == "custom":
                raise ConfigError(f"scene: {block} block given with scene = 'custom' (it would be ignored); allowed: "
                                  f"scene = {block!r} to use the template, or bodies, walls, geostatic_stress and probe")
            raise ConfigError(f"scene: {block} block given with scene = {kind!r}; allowed: {kind}")
    config = copy.deepcopy(raw)
    if kind == "custom":
        return config
    template = templates.get(kind)
    template.checks(raw)
    if "spacing" not in config:
        raise ConfigError(f"scene: spacing is missing; scene = {kind!r} needs the particle spacing (m)")
    dim = scene.dimension
    config["gravity"] = config.get("gravity", [0.0] * (dim - 1) + [-9.81])
    config[kind] = copy.deepcopy(scene.template_block)  # filled by the first stage (sphsand.config.read_scene)
    geometry = template.expand(config, material, dim)
    layout.build(config, geometry, kind, material, dim)
    return config


def as_custom(raw: dict) -> dict:
    """A template scene (as written) as the custom scene it expands into (bodies, walls, domain,
    geostatic_stress and probe given explicitly): the same run, a starting point for one's own."""
    scene = refuse_contradictions(read_scene(raw))
    material = materials.resolve_material(scene.raw)
    expanded = complete(expand(scene, material), filled=scene.kind)
    custom = {k: v for k, v in expanded.items() if k not in (*templates.names(), "scene")}
    custom["walls"] = [{k: v for k, v in w.items() if k != "friction" or w["condition"] == "coulomb"}
                       for w in expanded["walls"]]
    custom["scene"] = "custom"
    custom["material"] = {"model": material.name, "density": material.density, "parameters": material.parameters}
    return custom
