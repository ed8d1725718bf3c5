"""The paper's collapse scenes end to end at coarse resolution (CI-sized)."""

import json

import numpy as np
import pytest

from sphsand import io, record, resolve, runner
from sphsand.plotting import export_vtk, plot_snapshot
from sphsand.probes import failure_line

pytestmark = pytest.mark.physics  # the tier (tests/conftest.py)


def column(a, spacing, material, **extra):
    return {"scene": "column", "spacing": spacing, "material": material, "column": {"aspect_ratio": a}, **extra}


def simsand(e0):
    return {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": e0}}


DP = {"model": "drucker_prager", "set": "bui2008_aluminium"}


DP_TC = np.sqrt(0.05 / 9.81)  # tc of the a = 0.5 column, hi = 0.05 m


@pytest.fixture(scope="module")
def dp_column():
    """Aluminium-bar column (Bui et al. 2008 material) on the fixed base, with a snapshot at
    0.75 tc, when the first failure line has formed."""
    out = runner.run(resolve(column(0.5, 0.005, DP, column={"aspect_ratio": 0.5, "base": {"condition": "no_slip"}},
                                    output={"snapshots": [0.75 * DP_TC]})))
    return out, record.build(out)


def sand_pair(spacing):
    runs = {}
    for e0 in (0.75, 1.05):
        out = runner.run(resolve(column(3.0, spacing, simsand(e0))))
        runs[e0] = (out, record.build(out))
    return runs


@pytest.fixture(scope="module")
def sand_columns():
    """a = 3 at 12.5 mm spacing (8 x 24 particles): coarse, CI-sized."""
    return sand_pair(0.0125)


def stop_time(ds, fraction=1e-4):
    """t/tc after which the kinetic energy stays below `fraction` of the released energy."""
    released = ds.potential_energy.values[0] - ds.potential_energy.values
    moving = ds.kinetic_energy.values >= fraction * np.maximum(released, 1e-30)
    return float(ds.t.values[np.nonzero(moving)[0][-1] + 1]) if moving.any() else 0.0


def line_fit(x0, eps, threshold=0.05):
    """The failure line (probes.failure_line) fitted by a straight line: angle from the
    horizontal (deg), R^2, and the line's x at its lowest and highest row."""
    xs, zs = failure_line(x0, eps, 0.005, threshold)
    fit, residual = np.polyfit(xs, zs, 1, full=True)[:2]
    r2 = 1.0 - residual[0] / np.sum((np.asarray(zs) - np.mean(zs)) ** 2)
    return float(np.degrees(np.arctan(-fit[0]))), float(r2), xs, zs


def test_dp_column_collapses_to_rest_with_undisturbed_top_and_failure_line(dp_column):
    """The first failure line is a straight shear band from the gate foot to the top at an angle
    between Roscoe's 45 deg (the band of a material that does not dilate, psi = 0) and Coulomb's
    45 + phi/2 = 54.9 deg (Vardoulakis 1980 puts non-associated bands between the two); measured
    47.6 deg at 0.75 tc with the 5 % contour of the plastic strain (42 deg with a 1 % contour).
    The surface flow then erodes the wedge behind it: at rest the boundary of the sheared (and of
    the displaced) material is a straight line at 31.7 deg, shallower than the first. Behind it the
    top is undisturbed: it keeps its height and the back corner did not move."""
    out, ds = dp_column
    a, dx_over_di = 0.5, 0.005 / 0.1
    assert ds.attrs["stop_reason"] == "rest"
    assert abs(float(ds.height_final) - a) <= dx_over_di  # the top stays at hi (within a particle)
    assert float(ds.runout_final) > 0.3
    x0 = np.asarray(out.sim.scene.engine["positions"])  # initial positions, original order
    early, final = ds.isel(snapshot=0), ds.isel(snapshot=-1)
    assert float(early.snapshot_t) == pytest.approx(0.75, rel=1e-9)
    top_back = (x0[:, 0] < 0.3 * 0.1) & (x0[:, -1] > 0.6 * 0.05)
    moved = np.linalg.norm(final.position.values - x0, axis=1)
    assert np.median(moved[top_back]) < 0.1 * 0.005
    eps = final.deviatoric_plastic_strain.values
    front_base = (x0[:, 0] > 0.8 * 0.1) & (x0[:, -1] < 0.3 * 0.05)
    assert np.median(eps[front_base]) > 0.2
    first, r2_first, xs_first, zs_first = line_fit(x0, early.deviatoric_plastic_strain.values)
    last, r2_last, xs, zs = line_fit(x0, eps)
    print(f"DP a=0.5: runout {float(ds.runout_final):.3f}, height {float(ds.height_final):.3f}, failure line "
          f"{first:.1f} deg at 0.75 tc (R^2 {r2_first:.3f}), {last:.1f} deg at rest (R^2 {r2_last:.3f}); "
          f"Roscoe 45, Coulomb 45 + phi/2 = 54.9")
    for x_line, z_line, r2 in ((xs_first, zs_first, r2_first), (xs, zs, r2_last)):
        assert len(z_line) == 10 and r2 > 0.95  # one straight line through every row
        assert x_line[0] > 0.7 * 0.1  # from near the gate foot
    assert 45.0 <= first <= 45.0 + 19.8 / 2
    assert last < first - 5.0
    assert xs[-1] < 0.5 * 0.1  # the line at rest reaches the top surface behind its middle


def test_denser_stands_higher(sand_columns):
    """Above a = 1.15 the denser column keeps the higher deposit (Yin et al. 2018, Fig. 11b).
    Measured at 12.5 mm: 1.384 (e0 = 0.75) vs 1.320 (1.05); at 5 mm: 1.357 vs 1.263."""
    dense, loose = sand_columns[0.75][1], sand_columns[1.05][1]
    print("a=3 height e0=0.75:", float(dense.height_final), " e0=1.05:", float(loose.height_final))
    assert float(dense.height_final) > float(loose.height_final)


def deposit_area_ratio(out):
    """Area of the deposit (sum of m / rho over the particles) over the column's di x hi."""
    sim = out.sim
    area = float(np.sum(sim.field("mass") / sim.field("density")))
    config = sim.scene.config
    di = config["column"]["base_length"]
    return area / (di * config["column"]["aspect_ratio"] * di)


def test_dense_dilates_and_loose_contracts_towards_the_critical_state(sand_columns):
    """Critical-state physics of the deposit (a = 3, 12.5 mm): the dense column (e0 = 0.75,
    e_c/e about 1.28 at the collapse's few kPa) dilates as it flows and the loose one (1.05,
    about 0.92) contracts, so the dense deposit takes more room than its column did and the
    loose one less, and the two end near the same void ratio (the critical state forgets the
    initial density). Elastic compression under the column's own weight is below 0.1 %.
    Measured on the fixed base: area 1.044 / 0.914 of the column's, mean void ratio 0.912 / 0.928."""
    (dense_out, _), (loose_out, _) = sand_columns[0.75], sand_columns[1.05]
    dense_area, loose_area = deposit_area_ratio(dense_out), deposit_area_ratio(loose_out)
    dense_e = float(np.mean(dense_out.sim.field("void_ratio")))
    loose_e = float(np.mean(loose_out.sim.field("void_ratio")))
    print(f"a=3, 12.5 mm: deposit area / column area {dense_area:.3f} (e0 = 0.75), {loose_area:.3f} "
          f"(1.05); mean void ratio {dense_e:.3f} / {loose_e:.3f}")
    assert dense_area > 1.0 > loose_area
    assert dense_e > 0.75 + 0.05 and loose_e < 1.05 - 0.05
    assert abs(dense_e - loose_e) < 0.1  # from 0.30 apart


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=(
    "the paper's ordering (Yin et al. 2018: above a = 1.15 the denser column runs out less) "
    "does not hold at 5 mm on the fixed base: the runouts are 4.722 / 4.435 / 4.350 for "
    "e0 = 0.75 / 0.95 / 1.05 (heights 1.488 / 1.420 / 1.404: the denser stands higher), the "
    "densest the longest (on the Coulomb floor of sphsand 0.1.0 too, 5.68-5.84 against "
    "5.27-5.46). docs/validation.md. strict: a change that restores the order at 5 mm must be "
    "looked at, not absorbed"))
def test_looser_runs_farther_at_5_mm():
    """The paper's claim at 5 mm (20 x 60 particles, 2-4 min a run): the looser column runs
    out farther, the denser stands higher."""
    runs = sand_pair(0.005)
    dense, loose = runs[0.75][1], runs[1.05][1]
    assert float(loose.runout_final) > float(dense.runout_final)
    assert float(dense.height_final) > float(loose.height_final)


def front_stop_time(ds, tolerance):
    """t/tc after which the flow front and the deposit height stay within `tolerance` (in di)
    of their final values: the end of the motion as Lube et al. (2005) measured it."""
    moving = ((np.abs(ds.runout.values - float(ds.runout_final)) > tolerance)
              | (np.abs(ds.height.values - float(ds.height_final)) > tolerance))
    return float(ds.t.values[np.nonzero(moving)[0][-1] + 1]) if moving.any() else 0.0


def test_motion_ends_by_about_3_to_4_tc(sand_columns, dp_column):
    """The front and the height stop (to one particle spacing) by 4.5 tc, and the run then comes
    to rest. The kinetic energy can take a little longer to fall below 1e-4 of the released
    energy: at 12.5 mm a one-particle sheet detached ahead of the front (not the front: the gap
    rule of probes.py) slides on until 4.6 tc (e0 = 0.75)."""
    for e0, (out, ds) in sand_columns.items():
        t_front = front_stop_time(ds, 0.0125 / 0.1)
        print(f"a=3 e0={e0}: front and height stop at {t_front:.2f} tc, kinetic energy below 1e-4 "
              f"of the released at {stop_time(ds):.2f} tc ({ds.attrs['stop_reason']})")
        assert ds.attrs["stop_reason"] == "rest"
        assert 2.0 <= t_front <= 4.5


def test_mass_conserved_exactly_and_energy_budget_closes(sand_columns, dp_column):
    for out, ds in [dp_column, *sand_columns.values()]:
        sim = out.sim
        n0 = sim.scene.derived["n_particles"]
        assert sim.n_material == n0 == ds.sizes["particle"]
        m0 = sim.scene.engine["density"] * sim.scene.config["spacing"] ** sim.scene.dimension
        assert np.all(np.asarray(sim.mass) == m0)
        released = ds.potential_energy.values[0] - ds.potential_energy.values[-1]
        budget = (ds.kinetic_energy + ds.potential_energy - ds.potential_energy[0] + ds.work_stress
                  + ds.work_viscous + ds.work_friction + ds.work_damping + ds.work_contact - ds.work_wall)
        print(f"{sim.engine.model_name}: energy budget residual {float(abs(budget).max()) / released:.2e} of released")
        assert float(abs(budget).max()) < 1e-3 * released


def test_record_round_trips_and_reruns(tmp_path, dp_column):
    out, ds = dp_column
    path = io.write_netcdf(ds, tmp_path / "dp.nc")
    back = io.open_record(path)
    scene = json.loads(back.attrs["scene"])
    again = resolve(scene)
    assert again.derived["n_particles"] == out.sim.n_material
    assert np.array_equal(again.engine["positions"], out.sim.scene.engine["positions"])
    for name in ("runout", "height", "kinetic_energy", "position", "deviatoric_plastic_strain"):
        assert name in back and back[name].attrs["units"] and back[name].attrs["long_name"]
    assert back.attrs["git_revision"] and back.attrs["stop_reason"] == "rest"
    assert float(back.runout_final) == float(ds.runout_final)


def test_snapshot_plot_and_vtk_export(tmp_path, dp_column):
    import matplotlib

    matplotlib.use("Agg")
    _, ds = dp_column
    ax = plot_snapshot(ds)
    ax.figure.savefig(tmp_path / "snap.png")
    pvd = export_vtk(ds, tmp_path / "vtk")
    import meshio

    mesh = meshio.read(tmp_path / "vtk" / "snapshot_0000.vtu")
    assert mesh.points.shape[0] == ds.sizes["particle"]
    assert "deviatoric_plastic_strain" in mesh.point_data
    assert pvd.read_text().count("<DataSet") == ds.sizes["snapshot"]


def test_channel_runs_to_rest_with_its_wall_moving_away():
    """The channel of Bui et al. (2008): 0.2 x 0.1 m, right wall leaving at 1 m/s (coarse 10 mm)."""
    scene = {"scene": "channel", "spacing": 0.01, "material": simsand(0.95),
             "output": {"snapshots": [0.0, 0.05]}}
    out = runner.run(resolve(scene))
    ds = record.build(out)
    assert ds.attrs["stop_reason"] == "rest"
    assert float(ds.runout_final) > 0.2 and abs(float(ds.height_final) - 0.5) < 0.05
    assert ds.sizes["snapshot"] == 3  # the two requested and the final one


def test_3d_slab_column_is_plane_strain():
    """The paper's 3D slab between free-slip symmetry planes, smoke-sized (2 particles thick):
    the particles stay in the slab, the energy budget closes, and the runout and height follow
    the 2D plane-strain column.
    Its geostatic stage comes to rest in 0.35 s (0.70 s with frictionless plates, 0.97 s with
    no-slip plates): the stage's max_time is 0.5 s here, not the template's 2 s."""
    scene = column(1.0, 0.02, simsand(0.95), dimension=3,
                   run={"t_end": 0.1, "output_interval": 0.02, "geostatic": {"max_time": 0.5}})
    scene["column"]["slab_thickness"] = 0.04
    out = runner.run(resolve(scene))
    ds = record.build(out)
    assert out.sim.scene.dimension == 3 and ds.sizes["component"] == 3 and not out.failed
    # the symmetry planes hold the particles in the slab: out-of-plane drift below dx/4
    y0, y1 = ds.position.isel(snapshot=0).values[:, 1], ds.position.isel(snapshot=-1).values[:, 1]
    assert np.abs(y1 - y0).max() < 0.25 * 0.02 and 0 < y1.min() and y1.max() < 0.04
    released = float(ds.potential_energy[0] - ds.potential_energy[-1])
    budget = (ds.kinetic_energy + ds.potential_energy - ds.potential_energy[0] + ds.work_stress + ds.work_viscous
              + ds.work_friction + ds.work_damping + ds.work_contact - ds.work_wall)
    assert float(abs(budget).max()) < 1e-3 * released
    # plane strain: the slab follows the 2D column (measured: runout 0.125 against 0.151 at
    # 1 tc, the slab two particles thick; its particles move out of plane by up to 9 % of the speed)
    plane = record.build(runner.run(resolve(column(1.0, 0.02, simsand(0.95),
                                                   run={"t_end": 0.1, "output_interval": 0.02, "geostatic": {"max_time": 0.5}}))))
    assert abs(float(ds.runout_final) / float(plane.runout_final) - 1) < 0.2
    assert abs(float(ds.height_final) / float(plane.height_final) - 1) < 0.02


def test_3d_slab_between_coulomb_side_walls_is_held_back_by_them():
    """column.side_walls: coulomb turns the slab's symmetry planes into the side walls of a
    quasi-2D experiment: the planes become Coulomb walls with the given friction, their friction
    does work, and the slab runs out less than between symmetry planes."""
    run = {"t_end": 0.1, "output_interval": 0.02, "geostatic": {"max_time": 0.5}}
    results = {}
    for condition in ("free_slip", "coulomb"):
        scene = column(1.0, 0.02, simsand(0.95), dimension=3, run=run)
        scene["column"]["slab_thickness"] = 0.04
        scene["column"]["side_walls"] = {"condition": condition, **({"friction": 0.5} if condition == "coulomb" else {})}
        resolved = resolve(scene)
        sides = [w for w in resolved.derived["walls"] if w["name"].startswith("symmetry")]
        assert [w["condition"] for w in sides] == [condition] * 2
        if condition == "coulomb":
            assert [w["friction"] for w in sides] == [0.5, 0.5]
        results[condition] = record.build(runner.run(resolved))
    assert float(results["coulomb"].work_friction[-1]) > 0.01 * float(results["free_slip"].kinetic_energy.max())
    assert float(results["coulomb"].runout_final) < float(results["free_slip"].runout_final)
