"""A study's specification: its schema, its grid (aspect ratio a x initial void ratio e0, and the
dotted axes), its variants, the spacing ladder and the round-off ensemble a `resolution` block
makes, and the scene of each grid point (docs/studies.md). `load_study` validates a study once
and builds every point's engine, so that a point the engine would refuse stops the study before
any job runs."""

from __future__ import annotations

import copy
import itertools
from pathlib import Path

import yaml

from .. import io, templates
from ..config import ConfigError, fill_defaults, model_schemas, read_yaml, validate
from ..materials import parameter_names
from ..resolve import resolve
from ..simulation import Simulation


def study_schema(path: str | Path | None = None) -> dict:
    """The study schema: the package's (schemas/study.schema.yaml, the one the workflow uses
    too), or the file given."""
    source = Path(path) if path else Path(__file__).resolve().parent.parent / "schemas" / "study.schema.yaml"
    if not source.is_file():
        raise ConfigError(f"study schema {source} not found")
    return yaml.safe_load(source.read_text())


def point_label(a: float, e0: float, variant: str | None = None) -> str:
    return f"a{a:g}_e{e0:g}" + (f"_{variant}" if variant else "")


def variant_names(study: dict) -> list:
    """The study's variants, or [None] when it has none."""
    return [v["name"] for v in study.get("variants", [])] or [None]


def grid_points(study: dict) -> dict:
    """{label: (a, e0, variant)} of every run of the study (variant None without variants)."""
    points = {}
    for variant in study.get("variants", [None]):
        name = variant["name"] if variant else None
        aspect = variant.get("aspect_ratio", study["grid"]["aspect_ratio"]) if variant else study["grid"]["aspect_ratio"]
        for a in aspect:
            for e0 in study["grid"]["e0"]:
                points[point_label(a, e0, name)] = (float(a), float(e0), name)
    return points


# the grid's own axes: a dotted key may not set them
GRID_AXES = (*(f"{t.NAME}.{t.GRID_KEY}" for t in templates.TEMPLATES.values()),
             "material.parameters.initial_void_ratio")
# the dimensions of a study's combined record; a grid point's own record carries each with one element
GRID_DIMS = io.GRID_DIMS


def set_dotted(scene: dict, path: str, value) -> None:
    """scene[a][b][c] = value for path 'a.b.c', creating the blocks on the way."""
    *blocks, last = path.split(".")
    node = scene
    for i, key in enumerate(blocks):
        node = node.setdefault(key, {})
        if not isinstance(node, dict):
            raise ConfigError(f"study: {path}: {'.'.join(blocks[:i + 1])} is not a block of keys")
    node[last] = copy.deepcopy(value)


def dotted_axes(study: dict) -> dict:
    """{dotted path: values} of the grid's axes beyond aspect_ratio and e0."""
    return {k: v for k, v in study["grid"].items() if "." in k}


def _dotted_variants(study: dict) -> list:
    """Every combination of the dotted axes' values as a variant with `set`."""
    axes = dotted_axes(study)
    out = []
    for values in itertools.product(*axes.values()):
        pairs = dict(zip(axes, values))
        name = "_".join(f"{k}-{v:g}" if isinstance(v, (int, float)) and not isinstance(v, bool) else f"{k}-{v}"
                        for k, v in pairs.items())
        out.append({"name": name, "set": pairs})
    return out


def grid_scene(study: dict, a: float, e0: float, variant: str | None = None) -> dict:
    scene = copy.deepcopy(study["scene"])
    scene.setdefault("name", f"{study['name']}_{point_label(a, e0, variant)}")
    if variant is not None:
        v = next(x for x in study["variants"] if x["name"] == variant)
        for key in ("spacing", "dimension"):
            if key in v:
                scene[key] = v[key]
        if "numerics" in v:
            scene["numerics"] = {**scene.get("numerics", {}), **v["numerics"]}
        for block in templates.names():  # the template's block, key by key (base, gate, walls)
            if block in v:
                scene[block] = {**scene.get(block, {}), **copy.deepcopy(v[block])}
        for path, value in v.get("set", {}).items():
            set_dotted(scene, path, value)
    template = templates.of_scene(scene)
    if template is not None:  # the grid's a, as the template reads it
        template.set_grid_point(scene, a)
    mat = scene.setdefault("material", {})
    if "initial_void_ratio" in parameter_names(mat.get("model", "")):
        mat.setdefault("parameters", {})["initial_void_ratio"] = float(e0)
    return scene


def spacing_variants(study: dict, a: float | None = None) -> list:
    """The variants that change only the spacing (and run at aspect ratio a, when given)."""
    return [v for v in study.get("variants", []) if set(v) <= {"name", "description", "spacing", "aspect_ratio"}
            and (a is None or a in v.get("aspect_ratio", study["grid"]["aspect_ratio"]))]


def reference_variant(study: dict, a: float | None = None) -> str | None:
    """The variant the others are compared with at aspect ratio a: reference_variant if given,
    else the finest spacing among the variants that run at a and change only the spacing."""
    if not study.get("variants"):
        return None
    if "reference_variant" in study:
        return study["reference_variant"]
    plain = spacing_variants(study, a) or study["variants"]
    return min(plain, key=lambda v: v.get("spacing", study["scene"].get("spacing", 1.0)))["name"]


def ladder(study: dict) -> list:
    """The study's spacing ladder, coarse to fine, or [] without one."""
    return sorted((float(dx) for dx in study.get("resolution", {}).get("ladder", [])), reverse=True)


def ensemble_size(study: dict) -> int:
    """The members of the study's round-off ensemble (resolution.ensemble), 1 without one."""
    return int(study.get("resolution", {}).get("ensemble", 1))


def ladder_variant(dx: float) -> str:
    return f"dx{dx * 1000:g}mm"


def member_variant(rung: str | None, member: int) -> str:
    """The variant of an ensemble's member at a ladder's rung (None without a ladder)."""
    return f"{rung}_m{member}" if rung else f"m{member}"


def members(study: dict) -> list:
    """[(rung variant or None, member index or None, variant name)] of every variant a
    `resolution` block makes, in the study's order: the ladder's rungs coarse first (None
    without a ladder), and per rung its ensemble's members (None without an ensemble)."""
    rungs = [ladder_variant(dx) for dx in ladder(study)] or [None]
    n = ensemble_size(study)
    return [(r, k if n > 1 else None, member_variant(r, k) if n > 1 else r) for r in rungs for k in range(n)]


def _resolution_variants(study: dict) -> list:
    """The variants a `resolution` block makes (`members`): a rung sets the spacing; member 0
    runs in the lattice order, member k > 0 with numerics.order_seed = k: the same physics,
    another order of every floating-point sum."""
    spacing = {ladder_variant(dx): dx for dx in ladder(study)}
    out = []
    for rung, k, name in members(study):
        v = {"name": name, **({"spacing": spacing[rung]} if rung else {})}
        if k:
            v["numerics"] = {"order_seed": k}
        out.append(v)
    return out


def figure_points(study: dict) -> list:
    """The grid points whose records the deposit figures draw: every point without a ladder or
    an ensemble; on a ladder its finest rung; in an ensemble its member 0."""
    points = grid_points(study)
    if "resolution" not in study:
        return sorted(points)
    finest = members(study)
    keep = {name for rung, k, name in finest if (not ladder(study) or rung == ladder_variant(ladder(study)[-1]))
            and not k}
    return sorted(p for p, (a, e0, v) in points.items() if v in keep)


def load_study(source, schema: str | Path | None = None) -> dict:
    """Validates a study (path or mapping) and every grid point's scene; returns it with defaults
    filled. `schema`: the study schema file (default: the package's). Every point is resolved and
    its engine built, so a point the engine would refuse at start stops the study here, before
    any job runs."""
    study = read_yaml(source, what="study") if isinstance(source, (str, Path)) else copy.deepcopy(dict(source))
    schema = study_schema(schema)
    validate(study, schema=schema, what="study")
    study = fill_defaults(study, schema)
    template = study["scene"].get("scene")
    if template not in templates.names():
        allowed = " or ".join(map(repr, templates.names()))
        raise ConfigError(f"study: scene.scene = {template!r}; allowed: {allowed} (a study varies "
                          "the template's aspect ratio; a custom scene has none)")
    model = study["scene"].get("material", {}).get("model")
    if "initial_void_ratio" not in parameter_names(model or ""):
        sands = [m for m in model_schemas() if "initial_void_ratio" in parameter_names(m)]
        raise ConfigError(f"study: scene.material.model = {model!r} with grid.e0 = {study['grid']['e0']}; allowed: "
                          + ", ".join(map(repr, sands)) + " (the grid's e0 is a model's initial void ratio, "
                          f"initial_void_ratio; {model!r} has none)")
    if "resolution" in study:  # the ladder's rungs (and members) become the study's variants, coarse first
        generated = _resolution_variants(study)
        if study.get("variants", generated) != generated:
            raise ConfigError(f"study: resolution.{' and resolution.'.join(sorted(study['resolution']))} and variants "
                              "together; allowed: one of the two (a ladder runs every grid point at every spacing, "
                              "an ensemble every grid point n times)")
        study["variants"] = generated
    if dotted_axes(study):  # the dotted axes' combinations become the study's variants
        if "variants" in study or "resolution" in study:
            raise ConfigError(f"study: grid keys {', '.join(dotted_axes(study))} together with "
                              f"{'variants' if 'variants' in study else 'resolution.ladder'}; allowed: one of the two "
                              "(each makes the study's variant axis)")
        study["variants"] = _dotted_variants(study)
    for v in study.get("variants", []):
        for path in v.get("set", {}):
            if path in GRID_AXES or path.split(".")[0] == "scene":
                raise ConfigError(f"study: {path} set by variant {v['name']!r} or the grid; allowed: any scene key "
                                  f"but the template and the grid's own axes ({', '.join(GRID_AXES)})")
    names = [v["name"] for v in study.get("variants", [])]
    if len(set(names)) != len(names):
        raise ConfigError(f"study: variants have repeated names {names}; allowed: unique names")
    if "reference_variant" in study and study["reference_variant"] not in names:
        raise ConfigError(f"study: reference_variant = {study['reference_variant']!r} is not a variant; "
                          f"allowed: {', '.join(names) or 'none (the study has no variants)'}")
    for v in study.get("variants", []):
        extra = [a for a in v.get("aspect_ratio", []) if a not in study["grid"]["aspect_ratio"]]
        if extra:
            raise ConfigError(f"study: variants[{v['name']}].aspect_ratio {extra} not in grid.aspect_ratio; "
                              f"allowed: {study['grid']['aspect_ratio']}")
    for label, (a, e0, variant) in grid_points(study).items():
        try:  # every start-up check a run applies, the engine's own included (refused: an error now)
            Simulation(resolve(grid_scene(study, a, e0, variant)))
        except ConfigError as exc:
            where = f"a = {a:g}, e0 = {e0:g}" + (f", variant {variant}" if variant else "")
            raise ConfigError(f"study {study['name']}: grid point {where}: {exc}") from None
    return study
