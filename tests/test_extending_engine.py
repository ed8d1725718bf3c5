"""docs/develop.md's recipes for the engine's two extensions, followed in a copy of this tree: a
constitutive model (one header and one schema entry) and a wall condition (one policy type, its
enumerator and its name in the schema's enums), then `python docs/make_scenes.py`. The copy is
built as a user builds it (pip, the wheel's own build) and must

- differ from this tree in exactly the files the recipes name (docs/develop.md is read for them),
- pass its own registry and schema tests (tests/test_models.py, tests/test_config_errors.py),
- run a scene with the new model and the new condition: each a twin of an existing one (linear
  elasticity, the no-slip wall) under a new name, so the run must give the same bits as the
  original's.

A full engine build (about four minutes on two cores): `make test-slow`."""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = [pytest.mark.unit, pytest.mark.slow]  # the tier (tests/conftest.py)

REPO = Path(__file__).resolve().parents[1]
MODEL = "twin_elastic"  # a copy of linear_elastic under its own name
CONDITION = "twin_no_slip"  # a copy of no_slip under its own name

MODEL_FILES = {f"core/include/sphsand/models/{MODEL}.hpp", f"bindings/sphsand/schemas/models/{MODEL}.yaml"}
CONDITION_FILES = {"core/include/sphsand/wall_conditions.hpp", "core/include/sphsand/walls.hpp",
                   "bindings/sphsand/schemas/scene.schema.yaml"}
GENERATED = {"docs/scenes.md"}  # python docs/make_scenes.py


def _tracked_copy(dest: Path) -> None:
    listed = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, check=True).stdout
    for name in listed.decode().split("\0"):
        if name and (REPO / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(REPO / name, dest / name)


def _digests(root: Path) -> dict:
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in root.rglob("*") if p.is_file()}


def _substitute(path: Path, pattern: str, replacement: str) -> None:
    text = path.read_text()
    changed, count = re.subn(pattern, replacement, text, count=1, flags=re.S)
    assert count == 1, f"{path.name}: the recipe's anchor {pattern!r} is gone (update this test and docs/develop.md)"
    path.write_text(changed)


def _add_model(src: Path) -> None:
    """One header (the class TwinElastic, its parameter struct) and one schema entry."""
    header = (src / "core/include/sphsand/models/linear_elastic.hpp").read_text()
    header = header.replace("LinearElastic", "TwinElastic").replace('"linear_elastic"', f'"{MODEL}"')
    (src / f"core/include/sphsand/models/{MODEL}.hpp").write_text(header)
    shutil.copy(src / "bindings/sphsand/schemas/models/linear_elastic.yaml",
                src / f"bindings/sphsand/schemas/models/{MODEL}.yaml")


def _add_condition(src: Path) -> None:
    """One policy type listed in WallConditionTypes, its enumerator, its name in the enums."""
    conditions = src / "core/include/sphsand/wall_conditions.hpp"
    policy = re.search(r"struct NoSlipWall \{.*?\n\};\n", conditions.read_text(), flags=re.S).group(0)
    twin = (policy.replace("NoSlipWall", "TwinNoSlipWall").replace("WallCondition::no_slip", f"WallCondition::{CONDITION}")
            .replace('"no_slip"', f'"{CONDITION}"'))
    _substitute(conditions, r"(struct NoSlipWall \{.*?\n\};\n)", lambda m: m.group(1) + "\n" + twin)
    _substitute(conditions, r"(using WallConditionTypes = std::tuple<[^>]*)>", r"\1, TwinNoSlipWall>")
    _substitute(src / "core/include/sphsand/walls.hpp", r"(enum class WallCondition \{[^}]*?)\s*\}",
                rf"\1, {CONDITION} = 3 }}")
    schema = src / "bindings/sphsand/schemas/scene.schema.yaml"
    text, count = re.subn(r"enum: \[([^\]]*\bno_slip\b[^\]]*)\]", rf"enum: [\1, {CONDITION}]", schema.read_text())
    assert count == 3, f"the schema's condition enums (wall, base, side_walls): {count} found"
    schema.write_text(text)


def _python_with(site: Path, *args: str) -> list:
    """This interpreter running a script (or `-m module`) with sphsand imported from `site`, an
    editable install's finder removed (it would hand out its own package first)."""
    code = ("import sys, runpy; "
            "sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in type(f).__module__]; "
            f"sys.path.insert(0, {str(site)!r}); ")
    if args[0] == "-m":
        code += f"sys.argv = {list(args[1:])!r}; runpy.run_module({args[1]!r}, run_name='__main__', alter_sys=True)"
    else:
        code += f"sys.argv = {list(args)!r}; runpy.run_path({args[0]!r}, run_name='__main__')"
    return [sys.executable, "-c", code]


RUN_TWINS = textwrap.dedent(f"""
    import numpy as np
    import sphsand
    from sphsand import Simulation, resolve, _core

    assert sphsand.__file__.startswith({{site!r}}), sphsand.__file__
    assert "{MODEL}" in _core.model_parameters() and "{CONDITION}" in _core.wall_conditions

    def scene(model, condition):
        return {{"spacing": 0.005, "gravity": [0.0, -9.81],
                "material": {{"model": model, "density": 1000.0,
                             "parameters": {{"youngs_modulus": 1.0e6, "poisson_ratio": 0.25}}}},
                "bodies": [{{"box": {{"lower": [0.0, 0.0], "upper": [0.1, 0.05]}}}}],
                "walls": [{{"name": "base", "normal": [0, 1], "span": [[-0.05, 0], [0.3, 0]], "condition": condition}},
                          {{"name": "back", "normal": [1, 0], "span": [[0, -0.05], [0, 0.2]], "condition": condition}}],
                "domain": {{"lower": [-0.1, -0.1], "upper": [0.4, 0.3]}}}}

    runs = {{}}
    for model, condition in (("linear_elastic", "no_slip"), ("{MODEL}", "{CONDITION}")):
        sim = Simulation(resolve(scene(model, condition)))
        sim.advance(0.05)
        runs[model] = (sim.steps, np.asarray(sim.position).tobytes(), np.asarray(sim.velocity).tobytes(),
                       np.asarray(sim.stress).tobytes())
        speed = float(np.abs(np.asarray(sim.velocity)).max())
        assert sim.steps > 100 and speed > 0, (sim.steps, speed)  # the block settles on the walls
    assert runs["linear_elastic"] == runs["{MODEL}"], "the twins differ"
    print("twins: the same bits after", runs["{MODEL}"][0], "steps")
""")


def _recipe_paragraph(develop: str, title: str) -> str:
    match = re.search(r"\*\*" + re.escape(title) + r"\*\*(.*?)(?=\n\*\*|\n## )", develop, flags=re.S)
    assert match, f"docs/develop.md has no recipe '{title}'"
    return " ".join(match.group(1).split())


def test_a_model_and_a_wall_condition_are_the_files_develop_md_names(tmp_path):
    if not (REPO / ".git").exists():
        pytest.skip("needs the git checkout (the copy is of its tracked files)")
    src, site = tmp_path / "src", tmp_path / "site"
    _tracked_copy(src)
    before = _digests(src)
    _add_model(src)
    _add_condition(src)
    env = {**os.environ, "CMAKE_BUILD_PARALLEL_LEVEL": str(os.cpu_count() or 2)}
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(site), str(src)],
                   check=True, env=env, cwd=tmp_path)
    # the recipes' last step, with the extended package
    subprocess.run(_python_with(site, str(src / "docs" / "make_scenes.py")), check=True, cwd=src)

    after = _digests(src)
    touched = {name for name in after if before.get(name) != after[name]}
    assert touched == MODEL_FILES | CONDITION_FILES | GENERATED

    develop = (REPO / "docs" / "develop.md").read_text()
    model_recipe = _recipe_paragraph(develop, "A constitutive model")
    condition_recipe = _recipe_paragraph(develop, "A wall condition")
    for path in MODEL_FILES:
        assert path.replace(MODEL, "<name>") in model_recipe, path
    for path in CONDITION_FILES:
        assert path in condition_recipe, path
    for recipe in (model_recipe, condition_recipe):
        assert "python docs/make_scenes.py" in recipe

    # the copy's own registry and schema tests, with its engine
    tests = subprocess.run(_python_with(site, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                                        "tests/test_models.py", "tests/test_config_errors.py"),
                           cwd=src, capture_output=True, text=True)
    assert tests.returncode == 0, tests.stdout[-3000:] + tests.stderr[-2000:]

    script = tmp_path / "twins.py"
    script.write_text(RUN_TWINS.replace("{site!r}", repr(str(site))))
    run = subprocess.run(_python_with(site, str(script)), cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    print(run.stdout)
