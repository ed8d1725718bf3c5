"""Analysis scripts run and write their figures."""

import pytest
import importlib.util
from pathlib import Path

pytestmark = pytest.mark.workflow  # the tier (tests/conftest.py)

ROOT = Path(__file__).resolve().parents[1]


def load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analysis" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_fig4_writes_png(tmp_path):
    out = tmp_path / "fig4.png"
    load("fig4_simsand_triaxial").main(["--out", str(out)])
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_causes_writes_both_fronts_and_the_energy_shares(tmp_path):
    import json

    out = tmp_path / "causes.json"
    load("causes").main(["--study", str(ROOT / "studies/convergence.yaml"), "--aspect-ratio", "0.5",
                         "--variants", "dx10", "--out", str(out)])
    (run,) = json.loads(out.read_text())["runs"]
    assert run["stop_reason"] == "rest" and run["runout_gap3"] == run["runout_connected"]
    assert run["runout_connected"] <= run["runout_gap6"] <= run["runout_gap12"]
    assert 0 < run["share_viscous"] < 1 and 0 < run["share_stress"] < 1
