"""The checks of a scene as written that its schema cannot express (sphsand.config validates the
schema): contradictions between keys and keys that would be ignored. The second stage of a
scene's way to the engine (sphsand.resolve): once, on the scene as written, before the material
is resolved, a template is expanded and the defaults are filled. What concerns one part has its
checks there: the material's in sphsand.materials, a template block's in its template
(sphsand.scenes.expand)."""

from __future__ import annotations

from .config import ConfigError, WrittenScene, scene_schema

#: what a template builds itself: a template scene may not give these
BUILT = ("bodies", "walls", "domain", "geostatic_stress", "probe")


def set_away(block: dict, key: str, schema_block: str) -> bool:
    """Whether `block` gives `key` a value other than the scene schema's default for it (a block of
    keys: compared with the defaults of its keys filled in)."""
    schema = scene_schema()
    prop = schema["$defs"][schema_block]["properties"][key]
    if "$ref" in prop:
        prop = schema["$defs"][prop["$ref"].rsplit("/", 1)[-1]]
    default = prop["default"]
    value = block.get(key, default)
    if isinstance(default, dict) and isinstance(value, dict):
        key_defaults = {k: v["default"] for k, v in prop.get("properties", {}).items() if "default" in v}
        return {**key_defaults, **default, **value} != {**key_defaults, **default}
    return value != default


def refuse_contradictions(scene: WrittenScene) -> WrittenScene:
    """The checks of a scene as written that the schema cannot express (only the scene as written
    tells what was given): keys that contradict each other, and keys set away from their default
    where they would change nothing (refused, not ignored). Returns the scene, checked."""
    raw, kind = scene.raw, scene.kind
    if kind != "custom":
        for key in BUILT:
            if key in raw:
                raise ConfigError(f"scene: {key} cannot be given with scene = {kind!r} (the template builds it); "
                                  "allowed: use scene = 'custom' to give bodies, walls, domain, geostatic_stress and probe")
    numerics = raw.get("numerics", {})
    if numerics.get("time_step") is not None:
        clash = [k for k in ("cfl", "force_factor", "max_dt") if k in numerics]
        if clash:
            raise ConfigError(f"scene: numerics.time_step = {numerics['time_step']} (a fixed step) contradicts "
                              f"numerics.{clash[0]} = {numerics[clash[0]]} (a control of the adaptive step); "
                              "allowed: one of the two")
    for key, switch, on in (("artificial_stress_epsilon", "artificial_stress", False),
                            ("artificial_stress_exponent", "artificial_stress", False),
                            ("correction_floor", "gradient_correction", True)):
        if set_away(numerics, key, "numerics") and not numerics.get(switch, on):
            raise ConfigError(f"scene: numerics.{key} = {numerics[key]} is given with numerics.{switch} = false (it "
                              f"would be ignored); allowed: {key} with {switch}: true")
    for k, wall in enumerate(raw.get("walls", [])):
        if set_away(wall, "friction", "wall") and wall.get("condition", "coulomb") != "coulomb":
            raise ConfigError(f"scene: walls[{k}].friction = {wall['friction']} with condition = {wall['condition']!r} "
                              "(no friction law on that wall: it would be ignored); allowed: friction with condition "
                              "'coulomb'")
    return scene
