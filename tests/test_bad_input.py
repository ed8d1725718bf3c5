"""Bad input: bad column scenes and studies (wrong types, negative sizes,
e0 outside (0.3, 2), a outside (0, 20], a spacing larger than the column, unknown material, gate
or key names, contradictory options, missing and unreadable files) each raise a ConfigError
naming the key and what is allowed, before anything is written. (Custom-scene cases:
test_config_errors.py.)"""

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from sphsand import ConfigError, resolve
from sphsand.study import load_study

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]
COLUMN = {"scene": "column", "spacing": 0.01, "column": {"aspect_ratio": 2.0},
          "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.9}}}
STUDY = {"name": "bad", "scene": COLUMN, "grid": {"aspect_ratio": [1.0, 2.0], "e0": [0.8]}}


def changed(base, path, value):
    out = copy.deepcopy(base)
    node = out
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    return out


SCENES = [
    ("e0 below 0.3", ["material", "parameters", "initial_void_ratio"], 0.2, ["initial_void_ratio", "0.2", "> 0.3 and < 2"]),
    ("e0 above 2", ["material", "parameters", "initial_void_ratio"], 2.5, ["initial_void_ratio", "2.5", "> 0.3 and < 2"]),
    ("a = 0", ["column", "aspect_ratio"], 0.0, ["column.aspect_ratio", "> 0 and <= 20"]),
    ("a above 20", ["column", "aspect_ratio"], 25, ["column.aspect_ratio", "25", "<= 20"]),
    ("negative base length", ["column", "base_length"], -0.1, ["column.base_length", "-0.1", "> 0"]),
    ("spacing larger than the column", ["spacing"], 0.05, ["spacing = 0.05", "fewer than 4 particles", "spacing <= 0.025"]),
    ("spacing too fine for memory", ["spacing"], 2e-5, ["spacing = 2e-05", "50,000,000 particles", "numerics.max_particles"]),
    ("unknown material set", ["material", "set"], "ottawa", ["material.set", "ottawa", "toyoura"]),
    ("unknown gate mode", ["column", "gate"], {"mode": "fly"}, ["column.gate.mode", "fly", "remove", "lift", "slide"]),
    ("negative gate speed", ["column", "gate"], {"mode": "lift", "speed": -1}, ["column.gate.speed", "-1", "> 0"]),
    ("gate speed with removal", ["column", "gate"], {"speed": 2.0}, ["column.gate.speed", "contradicts", "'lift' or 'slide'"]),
    ("snapshot after t_end", ["output"], {"snapshots": [0.1, 9.0]}, ["output.snapshots", "9.0", "run.t_end"]),
    ("bodies with a template", ["bodies"], [{"box": {"lower": [0, 0], "upper": [0.1, 0.1]}}], ["bodies", "scene = 'column'", "custom"]),
    ("channel block in a column scene", ["channel"], {"length": 0.2}, ["channel", "allowed: column"]),
    ("wrong type of threads", ["numerics", "threads"], "two", ["numerics.threads", "two", "integer"]),
    ("unknown key in column", ["column", "width"], 0.1, ["width", "aspect_ratio", "base_length"]),
    ("dimension 4", ["dimension"], 4, ["dimension", "4", "one of 2, 3"]),
    ("negative t_end", ["run", "t_end"], -1.0, ["run.t_end", "-1.0", "> 0"]),
    ("column not a whole number of rows", ["column", "aspect_ratio"], 2.05,
     ["spacing = 0.01", "20.5 spacings", "whole rows", "0.21 m", "column.aspect_ratio = 2)", "column.aspect_ratio = 2.1)"]),
    ("base not a whole number of rows", ["column", "base_length"], 0.105,
     ["10.5 spacings", "column.base_length = 0.1)", "column.base_length = 0.11)"]),
]

STUDIES = [
    ("study a above 20", ["grid", "aspect_ratio"], [1.0, 25], ["grid.aspect_ratio[1]", "25", "<= 20"]),
    ("study e0 outside (0.3, 2)", ["grid", "e0"], [2.5], ["grid.e0[0]", "2.5", "> 0.3 and < 2"]),
    ("study e0 wrong type", ["grid", "e0"], ["dense"], ["grid.e0[0]", "dense", "number"]),
    ("study empty grid", ["grid", "aspect_ratio"], [], ["grid.aspect_ratio", "non-empty"]),
    ("study unknown key", ["cores"], 2, ["cores", "allowed", "threads"]),
    ("study name with a path", ["name"], "a/b", ["name", "a/b", "A-Za-z0-9_-"]),
    ("study point too coarse", ["scene", "spacing"], 0.03, ["grid point a = 1", "spacing = 0.03", "fewer than 4"]),
    ("study point not on the lattice", ["grid", "aspect_ratio"], [1.0, 2.05], ["grid point a = 2.05", "20.5 spacings"]),
    ("study scene unknown model", ["scene", "material"], {"model": "hypoplastic"}, ["material.model", "hypoplastic", "simsand"]),
]


@pytest.mark.parametrize("label,path,value,words", SCENES, ids=[c[0] for c in SCENES])
def test_bad_column_scene(label, path, value, words):
    with pytest.raises(ConfigError) as info:
        resolve(changed(COLUMN, path, value))
    for word in words:
        assert word in str(info.value), (word, str(info.value))


@pytest.mark.parametrize("label,path,value,words", STUDIES, ids=[c[0] for c in STUDIES])
def test_bad_study(label, path, value, words):
    with pytest.raises(ConfigError) as info:
        load_study(changed(STUDY, path, value))
    for word in words:
        assert word in str(info.value), (word, str(info.value))


@pytest.mark.parametrize("what", ["scene", "study"])
@pytest.mark.parametrize("content,words", [
    (None, ["does not exist"]),
    ("name: [unclosed\n  grid: {", ["not readable YAML"]),
    ("- a\n- list\n", ["must hold a mapping", "list"]),
], ids=["missing file", "unreadable YAML", "not a mapping"])
def test_bad_files(tmp_path, what, content, words):
    path = tmp_path / f"{what}.yaml"
    if content is not None:
        path.write_text(content)
    with pytest.raises(ConfigError) as info:
        (resolve if what == "scene" else load_study)(path)
    assert f"{what} file '{path}'" in str(info.value)
    for word in words:
        assert word in str(info.value)


def test_cli_refuses_bad_scene_and_writes_nothing(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(changed(COLUMN, ["column", "aspect_ratio"], 25)))
    r = subprocess.run([sys.executable, "-m", "sphsand", "run", str(scene), "--out", str(tmp_path / "out" / "run.nc")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "column.aspect_ratio = 25" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]


def test_workflow_refuses_bad_study_and_writes_nothing(tmp_path):
    study = tmp_path / "bad.yaml"
    study.write_text(yaml.safe_dump(changed(STUDY, ["grid", "e0"], [0.8, 2.5])))
    r = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(study),
                        "--directory", str(tmp_path), "--snakefile", str(ROOT / "Snakefile")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "grid.e0[1] = 2.5" in r.stdout + r.stderr
    assert not (tmp_path / "results").exists()


@pytest.mark.parametrize("options, words", [
    (["--threads", "0"], ["--threads 0", ">= 1"]),
    (["--checkpoint-interval", "-5"], ["--checkpoint-interval -5", "> 0"]),
    (["--out-unwritable"], ["cannot write in"]),
    (["--out-is-a-directory"], ["is a directory"]),
])
def test_cli_checks_its_options_and_the_output_path_before_the_first_step(tmp_path, options, words):
    """A run whose options or output path are wrong is refused at once (exit 2, nothing written),
    not after the simulation has run."""
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(COLUMN))
    out = tmp_path / "run.nc"
    if options == ["--out-unwritable"]:
        options, out = [], Path("/proc/sphsand-test/run.nc")
    elif options == ["--out-is-a-directory"]:
        options, out = [], tmp_path / "folder"
        out.mkdir()
    r = subprocess.run([sys.executable, "-m", "sphsand", "run", str(scene), "--out", str(out), *options],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stderr
    for word in words:
        assert word in r.stderr
    assert "step" not in r.stderr  # refused before the engine ran
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["scene.yaml"] + (["folder"] if out.name == "folder" else []))


def test_cli_version_and_exit_codes_in_help():
    from sphsand import __version__

    r = subprocess.run([sys.executable, "-m", "sphsand", "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and __version__ != "unknown"
    assert r.stdout.strip().splitlines()[-1] == f"sphsand {__version__}"
    h = subprocess.run([sys.executable, "-m", "sphsand", "run", "--help"], capture_output=True, text=True).stdout
    for code in ("0 ", "1 ", "2 ", "130", "143"):
        assert f"\n  {code}" in h
    assert "``" not in h


@pytest.mark.parametrize("scene, words", [
    ({k: v for k, v in COLUMN.items() if k != "scene"}, ["scene.scene = None", "'column' or 'channel'"]),
    ({**COLUMN, "scene": "custom"}, ["scene.scene = 'custom'", "custom scene has none"]),
    ({**COLUMN, "material": {"model": "drucker_prager", "set": "bui2008_aluminium"}},
     ["scene.material.model = 'drucker_prager'", "initial void ratio"]),
])
def test_a_study_refuses_what_it_would_silently_ignore(scene, words):
    """A study grids a and e0 over a SIMSAND template: a scene without a template would have
    become a column, a custom scene would have ignored a, another model would have ignored e0."""
    from sphsand import ConfigError
    from sphsand.study import load_study

    with pytest.raises(ConfigError) as info:
        load_study({**STUDY, "scene": scene})
    for word in words:
        assert word in str(info.value)


def test_check_applies_the_runs_start_up_checks_and_states_the_cost(tmp_path):
    """`sphsand check` refuses what `run` would refuse at start (a fixed time step above the
    stable one at the initial state: it used to pass check and fail in run), and for a scene it
    accepts prints the particles, the first time step and the expected steps and wall time."""
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({**COLUMN, "numerics": {"time_step": 0.001}}))
    r = subprocess.run([sys.executable, "-m", "sphsand", "check", str(scene)], capture_output=True, text=True)
    assert r.returncode == 2 and "not admissible" in r.stderr and "time_step" in r.stderr
    scene.write_text(yaml.safe_dump(COLUMN))
    r = subprocess.run([sys.executable, "-m", "sphsand", "check", str(scene)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "material particles" in r.stderr and "first time step" in r.stderr
    assert "steps to rest" in r.stderr and "s of wall time on 1 thread" in r.stderr


def test_a_template_takes_a_spacing_that_divides_its_sides_and_a_custom_box_is_told(caplog):
    """a = 7 at 4 mm is 175 rows and resolves; a = 1.5 at 4 mm would be 37.5 (filled as 38: the
    column of a = 1.52), refused above; a custom box of 37.5 spacings is filled to whole rows with
    a warning that says how high."""
    scene = resolve(changed(changed(COLUMN, ["column", "aspect_ratio"], 7.0), ["spacing"], 0.004))
    assert scene.derived["n_particles"] == 25 * 175
    box = {"scene": "custom", "spacing": 0.004, "bodies": [{"box": {"lower": [0.0, 0.0], "upper": [0.1, 0.15]}}],
           "material": {"model": "linear_elastic", "density": 2000.0,
                        "parameters": {"youngs_modulus": 1e6, "poisson_ratio": 0.3}},
           "domain": {"lower": [-0.1, -0.1], "upper": [0.3, 0.3]}}
    with caplog.at_level("WARNING", logger="sphsand"):
        resolve(box)
    assert "37.5" in caplog.text and "0.152" in caplog.text
