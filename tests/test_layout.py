"""The package's layering: no import cycle (imports inside functions included), and the generic
path of a run (scene to record) does not reach the study or the reference study's code."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import sphsand

pytestmark = pytest.mark.unit

ROOT = Path(sphsand.__file__).resolve().parent
#: a run from a scene to its record; it may use the Lube laws (the column template sizes its domain
#: by Lube's runout) but nothing else of sphsand.paper, and nothing of sphsand.study
GENERIC = ("config", "resolve", "scenes", "checks", "materials", "scene_extras", "simulation", "runner",
           "run_state", "checkpoint", "probes", "fronts", "outputs", "record", "io", "progress", "plotting",
           "templates", "templates.layout", "templates.column", "templates.channel")
ALLOWED_PAPER = {"sphsand.paper", "sphsand.paper.lube"}


def modules() -> dict:
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = ("sphsand",) + path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def import_graph() -> dict:
    """{module: the package's modules it imports anywhere in its text}."""
    mods = modules()
    known = set(mods) | {"sphsand._core"}
    graph = {}
    for name, path in mods.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")[:len(package.split(".")) - node.level + 1]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module or ""
                for alias in node.names:
                    sub = f"{source}.{alias.name}"
                    targets.add(sub if sub in known else source)
                    if sub in known and source != "sphsand" and not node.module:
                        # `from . import x` in a subpackage runs the subpackage's __init__ first
                        targets.add(source)
            elif isinstance(node, ast.Import):
                targets.update(alias.name for alias in node.names)
        graph[name] = {t for t in targets if t in known and t != name}
    return graph


def reachable(graph: dict, start: str) -> set:
    seen, todo = set(), [start]
    while todo:
        for nxt in graph.get(todo.pop(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def test_the_graph_is_read_from_the_sources():
    graph = import_graph()
    assert "sphsand.study.collapse" in graph["sphsand.study"]
    assert "sphsand.runner" in reachable(graph, "sphsand.study.execute")
    assert "sphsand.paper.lube" in graph["sphsand.templates.column"]


def test_no_module_imports_itself_through_others():
    graph = import_graph()
    cycles = sorted(m for m in graph if m in reachable(graph, m))
    assert not cycles, f"modules on an import cycle: {cycles}"


def test_the_generic_path_does_not_reach_the_study_or_the_paper():
    graph = import_graph()
    for name in GENERIC:
        reached = reachable(graph, f"sphsand.{name}")
        wrong = sorted(m for m in reached if m.startswith("sphsand.study")
                       or (m.startswith("sphsand.paper") and m not in ALLOWED_PAPER))
        assert not wrong, f"sphsand.{name} reaches {wrong}"


def test_a_run_loads_neither_the_study_nor_the_paper():
    code = ("import sys, sphsand.runner, sphsand.record, sphsand.cli; "
            "print(sorted(m for m in sys.modules if m.startswith(('sphsand.study', 'sphsand.paper.'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "['sphsand.paper.lube']"


def test_a_template_is_named_only_in_its_module_and_the_schema():
    """The package asks sphsand.templates, not `if kind == "column"`: a template's name appears as
    a string only in its own module (and the scene schema, which is not Python)."""
    from sphsand import templates

    for path in ROOT.rglob("*.py"):
        if path.parent.name == "templates":
            continue
        text = path.read_text()
        for name in templates.names():
            for quoted in (f'"{name}"', f"'{name}'"):
                assert quoted not in text, f"{path.relative_to(ROOT)} spells the template {quoted}"


def _module_stops(scene) -> list[str]:
    """The modules of sphsand a scene's resolution enters, in order (a call from another module
    is a stop; calls inside a module are not)."""
    import importlib

    resolve = importlib.import_module("sphsand.resolve").resolve
    resolve(scene)  # the schemas and sets cached: the trace is of the scene's way alone
    stops: list[str] = []

    def profile(frame, event, arg):
        if event != "call":
            return
        module = frame.f_globals.get("__name__", "")
        caller = frame.f_back.f_globals.get("__name__", "") if frame.f_back else ""
        name = module.removeprefix("sphsand.")
        if module.startswith("sphsand.") and module != caller and (not stops or stops[-1] != name):
            stops.append(name)

    sys.setprofile(profile)
    try:
        resolve(scene)
    finally:
        sys.setprofile(None)
    return stops


def test_a_scene_reaches_the_engine_in_one_pass():
    """The stages of sphsand.resolve in order, each module entered once but sphsand.config, which
    opens the way (the scene as written) and closes it (the defaults after the template), and
    sphsand.checks, which a template's checks ask whether a key is set away from its default: a
    stage that calls back into an earlier one (a default filled twice, the material asked again,
    a callback into the template) fails here."""
    material = {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}
    column = {"scene": "column", "spacing": 0.01, "material": material, "column": {"aspect_ratio": 1.5}}
    assert _module_stops(column) == [
        "resolve", "config", "checks", "materials", "scenes", "templates", "templates.column", "checks",
        "templates.column", "paper.lube", "templates.layout", "config", "scene_extras"]
    custom = {"spacing": 0.01, "material": material, "bodies": [{"box": {"lower": [0, 0], "upper": [0.1, 0.1]}}],
              "walls": [{"name": "base", "normal": [0, 1], "span": [[-0.05, 0], [0.15, 0]]}]}
    assert _module_stops(custom) == ["resolve", "config", "checks", "materials", "scenes", "templates", "config",
                                     "scene_extras"]
