"""Scene configuration: load, validate against the one schema, fill defaults.

Every key is typed and ranged in ``schemas/scene.schema.yaml``; this module is the only place
that reads user input. Errors are :class:`ConfigError` (a ``ValueError``) naming the key, the
value and what is allowed. Nothing downstream re-validates: the engine gets typed values.
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass
import re
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

import jsonschema
import yaml


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads 1e5 and 1.0e12 as floats (YAML 1.2), not strings as YAML 1.1 does."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def yaml_load(text: str):
    return yaml.load(text, Loader=_Loader)


class ConfigError(ValueError):
    """A scene or study configuration that cannot be run, with the key and what is allowed."""


@functools.cache
def model_schemas() -> dict:
    """{model name: the schema entry of its parameters}, one file a model in schemas/models/."""
    folder = resources.files("sphsand").joinpath("schemas/models")
    files = sorted((p for p in folder.iterdir() if p.name.endswith(".yaml")), key=lambda p: p.name)
    return {p.name[: -len(".yaml")]: yaml_load(p.read_text()) for p in files}


@functools.cache
def scene_schema() -> dict:
    """The scene schema with every model's entry: `material.model` takes the models' names and
    `material.parameters` is checked against the chosen model's entry ($defs.<name>)."""
    schema = yaml_load(resources.files("sphsand").joinpath("schemas/scene.schema.yaml").read_text())
    material = schema["$defs"]["material"]
    material["properties"]["model"]["enum"] = list(model_schemas())
    for name, entry in model_schemas().items():
        schema["$defs"][name] = entry
        material["allOf"].append({"if": {"properties": {"model": {"const": name}}},
                                  "then": {"properties": {"parameters": {"$ref": f"#/$defs/{name}"}}}})
    return schema


def read_yaml(path: str | Path, what: str = "scene") -> dict:
    """Reads a YAML mapping, turning every failure into a ConfigError that names the file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{what} file '{path}' does not exist")
    try:
        data = yaml_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{what} file '{path}' is not readable YAML: {exc}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{what} file '{path}' must hold a mapping of keys, got {type(data).__name__}")
    return data


def _key(path) -> str:
    parts = [f"[{p}]" if isinstance(p, int) else str(p) for p in path]
    out = ""
    for p in parts:
        out += p if p.startswith("[") or not out else "." + p
    return out or "<top level>"


def _allowed(error: jsonschema.ValidationError) -> str:
    s = error.schema if isinstance(error.schema, dict) else {}
    v = error.validator
    if v == "additionalProperties":
        return "keys " + ", ".join(sorted(s.get("properties", {})))
    if v == "enum":
        return "one of " + ", ".join(repr(x) for x in s["enum"])
    if v == "const":
        return repr(s["const"])
    bounds = []
    for k, sym in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="), ("exclusiveMaximum", "<")):
        if k in s:
            bounds.append(f"{sym} {s[k]}")
    kind = s.get("type")
    desc = s.get("description")
    text = " and ".join(bounds)
    if kind:
        text = f"{kind} {text}".strip()
    if v in ("minItems", "maxItems"):
        text = f"between {s.get('minItems', 0)} and {s.get('maxItems', 'any')} items"
    if v == "required":
        text = "required keys " + ", ".join(s.get("required", []))
    if desc:
        text = f"{text} ({desc})" if text else desc
    return text or "see the scene schema"


def _first_error(errors: list[jsonschema.ValidationError]) -> jsonschema.ValidationError:
    best = jsonschema.exceptions.best_match(errors)
    # descend into if/then and allOf wrappers to the concrete failing key
    while best.context:
        best = jsonschema.exceptions.best_match(best.context)
    return best


def validate(config: Mapping[str, Any], schema: dict | None = None, what: str = "scene") -> None:
    """Raises ConfigError for the first (most relevant) schema violation."""
    schema = schema or scene_schema()
    validator = jsonschema.Draft202012Validator(schema)
    errors = list(validator.iter_errors(config))
    if not errors:
        return
    err = _first_error(errors)
    key = _key(err.absolute_path)
    if err.validator == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        where = f" in {key}" if err.absolute_path else ""
        raise ConfigError(f"{what}: unknown key(s) {', '.join(map(repr, extra))}{where}; allowed: {_allowed(err)}")
    if err.validator == "required":
        raise ConfigError(f"{what}: {key}: {err.message}; allowed: {_allowed(err)}")
    raise ConfigError(f"{what}: {key} = {err.instance!r} is not allowed ({err.message}); allowed: {_allowed(err)}")


def _resolve_ref(schema: dict, node: dict) -> dict:
    while "$ref" in node:
        ref = node["$ref"]
        assert ref.startswith("#/$defs/"), ref
        node = schema["$defs"][ref.split("/")[-1]]
    return node


def fill_defaults(config: dict, schema: dict | None = None, node: dict | None = None) -> dict:
    """Returns a deep copy of config with the schema's defaults filled in, recursively."""
    schema = schema or scene_schema()
    node = _resolve_ref(schema, node if node is not None else schema)
    out = copy.deepcopy(config)
    for key, sub in node.get("properties", {}).items():
        sub = _resolve_ref(schema, sub)
        if key not in out and "default" in sub:
            out[key] = copy.deepcopy(sub["default"])
        if key in out and isinstance(out[key], dict) and sub.get("type") == "object":
            out[key] = fill_defaults(out[key], schema, sub)
        if key in out and isinstance(out[key], list) and isinstance(sub.get("items"), dict):
            item = _resolve_ref(schema, sub["items"])
            if item.get("type") == "object":
                out[key] = [fill_defaults(x, schema, item) if isinstance(x, dict) else x for x in out[key]]
    return out


@dataclass(frozen=True)
class WrittenScene:
    """A scene as written, valid against the schema: the first stage of its way to the engine
    (sphsand.resolve), what the checks, the material and the template read. Only a template's
    block is filled (`template_block`, for its expansion); `raw` is as written, for the checks
    of what was given."""

    raw: dict
    kind: str             #: `custom` or the template's name
    dimension: int
    template_block: dict  #: the template's block with the schema's defaults ({} for a custom scene)


def read_scene(source: str | Path | Mapping[str, Any]) -> WrittenScene:
    """A scene from a YAML path or a mapping (copied), checked against the schema."""
    raw = read_yaml(source) if isinstance(source, (str, Path)) else copy.deepcopy(dict(source))
    validate(raw)
    schema = scene_schema()
    kind = raw.get("scene", "custom")
    block = fill_defaults(raw.get(kind, {}), schema, schema["$defs"][kind]) if kind != "custom" else {}
    return WrittenScene(raw=raw, kind=kind, dimension=int(raw.get("dimension", schema["properties"]["dimension"]["default"])),
                        template_block=block)


def complete(config: dict, filled: str | None = None) -> dict:
    """The scene in custom form with every default of the schema, checked against it again (what
    a template wrote must be a valid scene too); the block `filled` (a template's, which the
    template stage filled and set) is kept as it is."""
    out = fill_defaults(config)
    if filled is not None:
        out[filled] = config[filled]
    validate(out)
    return out


def load(source: str | Path | Mapping[str, Any]) -> dict:
    """A scene from a YAML path or a mapping: validated, with defaults filled (not yet resolved)."""
    config = read_yaml(source) if isinstance(source, (str, Path)) else copy.deepcopy(dict(source))
    validate(config)
    return fill_defaults(config)
