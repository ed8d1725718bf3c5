"""The paper's fixed base (Yin et al. 2018: "the bottom surface was set as a fixed boundary"):
the column template's default floor, against the Coulomb plate it replaced; the thin-front
failure the fixed base first showed, at the smallest size that reproduced it; and a pin of one
CI-sized column's final runout and height, so that an unintended physics change fails here."""

import math
from pathlib import Path

import numpy as np
import pytest

from sphsand import record, resolve, runner

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)

MU_PLATE = math.tan(math.radians(31.5) / 2)  # tan(phi_c / 2) of Toyoura sand, the paper's wall friction


def sand_column(a, spacing, e0=0.95, **column):
    return {"scene": "column", "spacing": spacing, "column": {"aspect_ratio": a, **column},
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}}}


def toe_slope_deg(positions, spacing):
    """Mean slope of the deposit's toe: the free surface (top particle of each dx-wide column of
    the deposit) from the front back to where it reaches half the deposit's height."""
    x, z = positions[:, 0], positions[:, -1]
    bins = np.floor(x / spacing).astype(int)
    tops = {b: z[bins == b].max() + 0.5 * spacing for b in np.unique(bins)}
    xs = np.array(sorted(tops)) * spacing + 0.5 * spacing
    zs = np.array([tops[b] for b in sorted(tops)])
    front = xs.max() + 0.5 * spacing
    half = 0.5 * zs.max()
    x_half = xs[zs >= half].max()
    return math.degrees(math.atan(half / (front - x_half)))


@pytest.fixture(scope="module")
def bases():
    """a = 1.5 at 10 mm (10 x 15 particles), e0 = 0.95, on the fixed base and on a Coulomb base
    with the paper's wall friction tan(phi_c / 2) = 0.282."""
    runs = {}
    for name, base in (("fixed", {}), ("coulomb", {"condition": "coulomb"})):
        out = runner.run(resolve(sand_column(1.5, 0.01, base=base)))
        runs[name] = (out, record.build(out))
    return runs


def test_fixed_base_is_the_default_and_the_plates_keep_coulomb_friction():
    config = resolve(sand_column(1.5, 0.01)).engine["walls"]
    walls = {w["name"]: w for w in config}
    assert walls["base"]["condition"] == "no_slip"
    for name in ("back", "gate"):
        assert walls[name]["condition"] == "coulomb"
        assert walls[name]["friction"] == pytest.approx(MU_PLATE, rel=1e-12)


def test_fixed_base_runs_shorter_and_stands_steeper_than_a_coulomb_base(bases):
    """On a Coulomb base the deposit slides until its toe is near atan(mu) = 15.6 deg; the fixed
    base holds the sand, whose own strength sets a steeper toe (Lube et al. 2005 found the spread
    independent of the floor's roughness)."""
    slopes, runouts = {}, {}
    for name, (out, ds) in bases.items():
        assert ds.attrs["stop_reason"] == "rest", out.error
        runouts[name] = float(ds.runout_final)
        slopes[name] = toe_slope_deg(out.sim.field("position"), 0.01)
    print(f"\na = 1.5, 10 mm: runout fixed {runouts['fixed']:.3f} / coulomb {runouts['coulomb']:.3f}; "
          f"toe slope {slopes['fixed']:.1f} / {slopes['coulomb']:.1f} deg (atan {MU_PLATE:.3f} = {math.degrees(math.atan(MU_PLATE)):.1f})")
    assert runouts["fixed"] < runouts["coulomb"]
    assert slopes["fixed"] > math.degrees(math.atan(MU_PLATE))


# recorded with the Coulomb law at the plane for the plates and the wall dummies on the scene's
# lattice (a = 1.5, 10 mm, e0 = 0.95, 1 thread or 2: the result does not depend on the thread
# count): the connected front, the front with 1 % of the mass beyond it (the record's runout)
# and the height
PINNED_CONNECTED, PINNED_RUNOUT, PINNED_HEIGHT = 1.6183, 1.5683, 1.1191


def test_regression_pin_of_a_ci_sized_column(bases):
    """An unintended change of the physics moves this column's final runout or height by more
    than 1 %. Its storage-order spread is 1e-12 (re-sorting every 0, 10, 20, 50 or 100 steps
    gives the same runout to 12 digits), so a pure refactor stays far inside the band."""
    _, ds = bases["fixed"]
    print(f"\npinned column: runout {float(ds.runout_final):.5f}, height {float(ds.height_final):.5f}")
    assert float(ds.runout_connected_final) == pytest.approx(PINNED_CONNECTED, rel=0.01)
    assert float(ds.runout_final) == pytest.approx(PINNED_RUNOUT, rel=0.01)
    assert float(ds.height_final) == pytest.approx(PINNED_HEIGHT, rel=0.01)


def test_thin_front_on_the_fixed_base_runs_to_rest():
    """The smallest run that failed on the fixed base (a = 9 at 10 mm, e0 = 0.95: "density is
    not finite" at the front, 2 spacings above the base, t = 0.656 s). The corrected divergence
    of a thin layer's front carried the basal shear into the density, which fell to zero; the
    density now follows the SPH continuity equation (docs/method.md, "Density"). The run comes
    to rest, every density stays above the bound of its kernel sum (a particle keeps at least
    its own share m W(0), a quarter of rho_0 here), and the energy budget closes."""
    out = runner.run(resolve(sand_column(9.0, 0.01)))
    assert not out.failed, out.error
    assert out.stop_reason == "rest"
    rho = out.sim.field("density")
    rho0 = out.sim.scene.engine["density"]
    print(f"\na = 9, 10 mm: t/tc = {out.series.t[-1] / math.sqrt(0.9 / 9.81):.2f}, density "
          f"{rho.min() / rho0:.3f}-{rho.max() / rho0:.3f} of rho_0")
    assert rho.min() > 0.2 * rho0
    v = {k: np.array(x) for k, x in out.series.values.items()}
    released = v["potential_energy"][0] - v["potential_energy"]
    dissipated = sum(v[f"work_{k}"] for k in ("stress", "viscous", "friction", "damping", "contact"))
    residual = v["kinetic_energy"] + v["potential_energy"] + dissipated - v["work_wall"] - (
        v["kinetic_energy"][0] + v["potential_energy"][0])
    assert np.max(np.abs(residual)) < 1e-3 * released.max()


def test_a_study_variant_sets_the_base_and_the_gate():
    """Study variants merge their `column` keys into the template's, key by key: the
    convergence study's Coulomb-floor and gate-lift variants (studies/convergence.yaml)."""
    from sphsand import study

    spec = study.load_study(Path(__file__).resolve().parent.parent / "studies" / "convergence.yaml")
    walls = {w["name"]: w for w in resolve(study.grid_scene(spec, 1.5, 0.95, "dx5_coulomb_base")).engine["walls"]}
    assert walls["base"]["condition"] == "coulomb"
    assert walls["base"]["friction"] == pytest.approx(MU_PLATE, rel=1e-12)
    lifted = resolve(study.grid_scene(spec, 1.5, 0.95, "dx5_gate_lift"))
    gate = {w["name"]: w for w in lifted.engine["walls"]}["gate"]
    assert gate["velocity"] == [0.0, 1.0]
    assert {w["name"]: w for w in lifted.engine["walls"]}["base"]["condition"] == "no_slip"
    assert lifted.config["column"]["aspect_ratio"] == 1.5


def test_a_friction_on_a_base_without_friction_law_is_refused():
    from sphsand import ConfigError

    with pytest.raises(ConfigError) as info:
        resolve(sand_column(1.5, 0.01, base={"friction": 0.5}))
    message = str(info.value)
    assert "column.base.friction = 0.5" in message and "'no_slip'" in message and "'coulomb'" in message
    with pytest.raises(ConfigError) as info:
        resolve(sand_column(1.5, 0.01, base_friction=0.36))
    assert "base_friction" in str(info.value)
