"""SIMSAND at a material point (Yin et al. 2018, Tables 1-2)."""

import numpy as np
import pytest

from sphsand import element
from sphsand._core import testing

pytestmark = pytest.mark.unit  # the tier (tests/conftest.py)

PHI_C = np.radians(31.5)
M_C = 6 * np.sin(PHI_C) / (3 - np.sin(PHI_C))
P_AT = 101.3e3
# a low-pressure state (compression positive), an increment of about ten sub-steps (engine
# convention) and the state variables whose Newton return fails at the increment's own
# sub-steps (found by a random search: 10 of 20,000 random admissible increments)
FAILING_RETURN = (np.array([2118.01298619129, 2330.2403411838945, 1510.7731718456066,
                            -69.72354962151364, -28.994021254916532, -107.89130065420103]),
                  np.array([0.00089803409980611, 0.00020904641326948445, -0.00016452891687297072,
                            0.0006364064915544518, 0.00018709600512556651, -0.0009326063876005557]),
                  np.array([0.9416615390019338, 0.2548480415816153, 0.0, 0.0]))


def e_crit(p):
    return 0.977 - 0.0596 * (p / P_AT) ** 0.365


@pytest.fixture(scope="module")
def toyoura():
    return element.model("toyoura", e0=0.9)


@pytest.fixture(scope="module")
def triaxial_runs():
    return {(e0, p0): element.drained_triaxial(e0=e0, p0=p0, axial_strain=1.0, increment=1e-5)
            for e0 in (0.75, 0.85, 0.95, 1.05) for p0 in (100e3, 5e3)}


@pytest.mark.parametrize("p0", [100e3, 5e3])
@pytest.mark.parametrize("e0", [0.75, 0.85, 0.95, 1.05])
def test_drained_triaxial_ends_on_critical_state(triaxial_runs, e0, p0):
    end = triaxial_runs[(e0, p0)].isel(eps_a=-1)
    p = float(end.p)
    assert float(end.eta) == pytest.approx(M_C, rel=0.01)
    assert float(end.e) == pytest.approx(e_crit(p), rel=0.01)
    assert p == pytest.approx(p0 / (1 - M_C / 3), rel=0.01)  # the drained stress path, q = 3 (p - p0)


@pytest.mark.parametrize("p0", [100e3, 5e3])
def test_dense_peaks_softens_and_dilates(triaxial_runs, p0):
    ds = triaxial_runs[(0.75, p0)]
    eta, ev = ds.eta.values, ds.eps_v.values
    k = int(eta.argmax())
    assert eta[k] > 1.05 * M_C and 0 < k < len(eta) - 1
    assert eta[-1] < 0.85 * eta[k]  # softening after the peak
    assert ev[: k].max() > 0  # initial contraction
    assert ev[-1] < -0.02  # then dilation


@pytest.mark.parametrize("p0", [100e3, 5e3])
def test_loose_hardens_monotonically_and_contracts(triaxial_runs, p0):
    """q rises monotonically; the sample contracts monotonically as long as it is looser than
    critical (e > e_c(p')). Near the critical state the drained path keeps raising p', so the
    elastic compression dp'/K carries e a hair below e_c(p') and the (then dense) sample dilates
    back: that wobble is a genuine model response and stays below 0.5 % of the contraction
    (measured 0.14 % at 100 kPa, 0.43 % at 5 kPa); the sample never dilates past its initial
    volume."""
    ds = triaxial_runs[(1.05, p0)]
    q, ev, e, p = ds.q.values, ds.eps_v.values, ds.e.values, ds.p.values
    assert np.all(np.diff(q) >= -1e-9 * q.max())
    loose = e > e_crit(p)
    first_critical = int(np.argmin(loose))
    assert first_critical > 0 and not loose[first_critical]
    assert np.all(np.diff(ev[: first_critical + 1]) >= 0)
    assert ev.max() - ev[-1] < 5e-3 * ev.max()
    assert ev.min() >= 0 and ev[-1] > 0.02


def test_isotropic_compression_is_elastic_with_k_of_the_formula():
    ds = element.isotropic_compression(e0=0.9, p0=50e3, axial_strain=0.002, increment=1e-6, record_every=1)
    assert np.abs(ds.q.values).max() < 1e-6 * ds.p.values.max()
    assert np.abs(ds.deviatoric_plastic_strain.values).max() == 0.0
    p, ev, e = ds.p.values, ds.eps_v.values, ds.e.values
    k_numeric = np.diff(p) / np.diff(ev)
    p_start, e_start = p[:-1], e[:-1]  # the update uses explicit moduli at the start of the increment
    k_formula = 130 * P_AT * (2.97 - e_start) ** 2 / (1 + e_start) * (p_start / P_AT) ** 0.5
    assert np.allclose(k_numeric, k_formula, rtol=1e-6)


def lode_state(kind, p, q):
    if kind == "txc":
        return np.array([p + 2 * q / 3, p - q / 3, p - q / 3, 0, 0, 0])
    return np.array([p + q / 3, p + q / 3, p - 2 * q / 3, 0, 0, 0])


@pytest.mark.parametrize("e", [0.7, 0.9, 1.05])
def test_extension_to_compression_strength_ratio_is_the_lode_function(toyoura, e):
    """At fixed p', e and eps_d the TXE yield q is c q_TXC with c = (3 - sin phi_p)/(3 + sin phi_p):
    extension follows Mohr-Coulomb, M_TXE = 6 sin phi_p / (3 + sin phi_p)."""
    p, eps_d = 20e3, 0.02
    txc = testing.simsand_evaluate(toyoura, lode_state("txc", p, 1.0), e, eps_d)
    txe = testing.simsand_evaluate(toyoura, lode_state("txe", p, 1.0), e, eps_d)
    assert txc["s3"] == pytest.approx(1.0) and txe["s3"] == pytest.approx(-1.0)
    tan_phi_p = (txc["e_c"] / e) ** 2.4 * np.tan(PHI_C)
    s = np.sin(np.arctan(tan_phi_p))
    assert txe["hardening"] / txc["hardening"] == pytest.approx((3 - s) / (3 + s), rel=1e-10)
    chi = eps_d / (0.0044 + eps_d)
    assert txe["hardening"] == pytest.approx(6 * s / (3 + s) * chi, rel=1e-10)


def random_stress(rng, p_lo=2e3, p_hi=300e3):
    p = rng.uniform(p_lo, p_hi)
    dev = rng.normal(size=6)
    dev[:3] -= dev[:3].mean()
    q = np.sqrt(1.5 * (np.sum(dev[:3] ** 2) + 2 * np.sum(dev[3:] ** 2)))
    return dev * (rng.uniform(0.05, 1.4) * p / q) + p * np.array([1, 1, 1, 0, 0, 0])


def test_analytic_derivatives_match_finite_differences(toyoura, rng):
    for _ in range(200):
        sig = random_stress(rng)
        e, eps_d = rng.uniform(0.65, 1.1), rng.uniform(1e-4, 0.2)
        n = np.asarray(testing.simsand_yield_gradient(toyoura, sig, e, eps_d))
        h = 1e-6 * sig[:3].mean()
        fd = np.zeros(6)
        for k in range(6):
            d = np.zeros(6)
            d[k] = h
            fp = testing.simsand_evaluate(toyoura, sig + d, e, eps_d)["f"]
            fm = testing.simsand_evaluate(toyoura, sig - d, e, eps_d)["f"]
            fd[k] = (fp - fm) / (2 * h) / (1.0 if k < 3 else 2.0)  # a Voigt shear entry is sigma_ij and sigma_ji
        assert np.allclose(n, fd, rtol=1e-5, atol=1e-7), (sig, n, fd)
        # hardening modulus dH/d eps_d
        de = 1e-7 * eps_d
        hp = testing.simsand_evaluate(toyoura, sig, e, eps_d + de)["hardening"]
        hm = testing.simsand_evaluate(toyoura, sig, e, eps_d - de)["hardening"]
        assert testing.simsand_hardening_modulus(toyoura, sig, e, eps_d) == pytest.approx((hp - hm) / (2 * de), rel=1e-6)


@pytest.mark.parametrize("e0", [0.75, 1.05])
def test_halving_the_increment_changes_the_curves_by_less_than_1_percent(e0):
    kw = dict(e0=e0, p0=5e3, axial_strain=0.4)
    # increments below the model's sub-step size (max_substep_strain = 1e-4), so that the
    # comparison is between two integrations of one scheme, not between sub-step counts
    a = element.drained_triaxial(increment=5e-5, record_every=10, **kw)
    b = element.drained_triaxial(increment=2.5e-5, record_every=20, **kw)
    assert np.allclose(a.eps_a, b.eps_a)
    assert np.max(np.abs(a.q - b.q)) < 0.01 * float(np.abs(b.q).max())
    assert np.max(np.abs(a.eps_v - b.eps_v)) < 0.01 * float(np.abs(b.eps_v).max())
    assert np.max(np.abs(a.e - b.e)) < 0.01 * float(np.abs(b.e - e0).max())


@pytest.mark.physics  # thousands of updates: the longest of the module, kept out of the unit tier
def test_random_increments_from_random_admissible_states(toyoura, rng):
    """100,000 random strain increments (up to 1e-3 per component, any direction, including
    strong extension that unloads to the apex) from random admissible states: no NaN, and
    the returned stress satisfies the yield condition q <= H p' (to the tolerance)."""
    bad = 0
    for _ in range(100_000):
        e = rng.uniform(0.6, 1.15)
        eps_d = rng.uniform(0.0, 0.3)
        sig = random_stress(rng, p_lo=10.0, p_hi=400e3)
        pt = testing.simsand_evaluate(toyoura, sig, e, eps_d)
        if pt["f"] > 0:  # make it admissible: scale the deviator onto the surface
            p = sig[:3].mean()
            dev = sig - p * np.array([1, 1, 1, 0, 0, 0])
            sig = p * np.array([1, 1, 1, 0, 0, 0]) + dev * (0.999 * pt["hardening"] * p / pt["q"])
        de = rng.uniform(-1e-3, 1e-3, size=6) * rng.choice([1e-3, 1e-2, 0.1, 1.0])
        stress, state = toyoura.update(-sig, de, [e, eps_d, 0.0, 0.0])
        stress = np.asarray(stress)
        if not (np.all(np.isfinite(stress)) and np.all(np.isfinite(state))):
            bad += 1
            continue
        out = testing.simsand_evaluate(toyoura, -stress, state[0], state[1])
        assert out["f"] <= 1e-8 * max(out["p"], 100.0), (sig, de, out)
        assert out["p"] >= -1e-9
        assert 0.3 <= state[0] <= 1.6
    assert bad == 0


def test_return_solves_the_backward_euler_equations(toyoura, rng):
    """One sub-step from admissible states, loaded plastically: the returned stress is the
    backward-Euler point of simsand.hpp's header: the deviator is the trial deviator scaled by
    q/q_trial, q = q_trial - 3G dlambda, p' = p'_trial - dlambda K A_d (M_pt - q/p') with M_pt
    at the returned stress, and f = 0; K, G are those of the start state, dlambda the increment
    of eps_d."""
    unit = np.array([1.0, 1, 1, 0, 0, 0])
    dilatancy = 0.7  # A_d of Toyoura sand (Yin et al. 2018, Table 2)

    def dev(v):
        return v - v[:3].mean() * unit

    def von_mises(v):
        s = dev(v)
        return np.sqrt(1.5 * (np.sum(s[:3] ** 2) + 2 * np.sum(s[3:] ** 2)))

    checked = 0
    for _ in range(6000):
        e, eps_d = rng.uniform(0.65, 1.1), rng.uniform(1e-4, 0.1)
        sig = random_stress(rng, p_lo=1e3, p_hi=300e3)
        start = testing.simsand_evaluate(toyoura, sig, e, eps_d)
        if start["f"] > 0:
            sig = start["p"] * unit + dev(sig) * (0.999 * start["hardening"] * start["p"] / start["q"])
            start = testing.simsand_evaluate(toyoura, sig, e, eps_d)
        de = rng.uniform(-1e-4, 1e-4, size=6)  # one sub-step (max_substep_strain = 1e-4)
        stress, state = toyoura.update(-sig, de, [e, eps_d, 0.0, 0.0])
        out = -np.asarray(stress)
        dlambda = state[1] - eps_d
        p_out = out[:3].mean()
        if dlambda <= 0 or p_out <= 0:  # elastic, or the apex
            continue
        K, G = start["bulk"], start["shear"]
        deps = -de
        p_trial = start["p"] + K * deps[:3].sum()
        s_trial = dev(sig) + 2 * G * dev(deps)
        q_trial = von_mises(s_trial)
        q_out = von_mises(out)
        scale = max(p_out, 100.0)
        assert np.allclose(dev(out), s_trial * (q_out / q_trial), rtol=0, atol=1e-8 * scale)
        assert q_out == pytest.approx(q_trial - 3 * G * dlambda, abs=1e-8 * scale)
        end = testing.simsand_evaluate(toyoura, out, state[0], state[1])
        expected_p = p_trial - dlambda * K * dilatancy * (end["m_pt"] - q_out / scale)
        assert p_out == pytest.approx(expected_p, abs=1e-8 * scale)
        assert abs(end["f"]) <= 1e-8 * scale
        checked += 1
    assert checked > 1000


def test_block_update_is_the_point_update_to_the_last_bit(toyoura, rng):
    """The engine's stress step updates SIMSAND points a block at a time, their Newton returns
    interleaved (core/src/simsand_block.cpp). Each point must come out exactly as update()
    gives it: elastic, plastic, apex (trial in tension), the Newton iterate heading into
    tension, increments large enough to be sub-stepped (in the block's lanes, up to 64
    sub-steps, and beyond that by the point update), near-zero pressure, and returns that fail
    at the increment's own sub-steps (taken again four times finer: in the lanes up to 64
    sub-steps, beyond by the point update)."""
    n = 3000
    stress, de, state = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 4))
    for i in range(n):
        e, eps_d = rng.uniform(0.6, 1.15), rng.choice([0.0, rng.uniform(0.0, 0.3)])
        p_hi = rng.choice([300.0, 6e3, 300e3])
        sig = random_stress(rng, p_lo=min(rng.choice([1.0, 200.0, 5e3]), 0.5 * p_hi), p_hi=p_hi)
        pt = testing.simsand_evaluate(toyoura, sig, e, eps_d)
        if pt["f"] > 0:
            p = sig[:3].mean()
            dev = sig - p * np.array([1, 1, 1, 0, 0, 0])
            sig = p * np.array([1, 1, 1, 0, 0, 0]) + dev * (0.999 * pt["hardening"] * p / pt["q"])
        stress[i] = -sig
        de[i] = rng.uniform(-1e-4, 1e-4, size=6) * rng.choice([1e-3, 0.1, 1.0, 1.0, 5.0, 30.0, 100.0])
        state[i, :2] = e, eps_d
    # the failing return of test_every_integration_path_is_reached..., its increment scaled to
    # 10 and 15 sub-steps (40 and 60 finer: the lanes) and 19 and 47 (finer: the point update)
    for row, scale in zip((5, 700, 1401, 2999), (1.0, 1.6, 2.0, 5.0)):
        stress[row], de[row], state[row] = -FAILING_RETURN[0], FAILING_RETURN[1] * scale, FAILING_RETURN[2]
        assert testing.simsand_update_path(toyoura, stress[row], de[row], list(state[row]))[2] == "sub_stepped"
    block_stress, block_state = toyoura.update_many(stress, de, state)  # 3000 rows, 24 blocks
    kinds = {"elastic": 0, "plastic": 0, "apex": 0}
    for i in range(n):
        s, st = toyoura.update(stress[i], de[i], list(state[i]))
        assert np.array_equal(block_stress[i], np.asarray(s)), i
        assert np.array_equal(block_state[i], np.asarray(st)), i
        if np.all(np.asarray(s)[:3] == 0) and np.all(np.asarray(s)[3:] == 0):
            kinds["apex"] += 1
        elif st[1] > state[i, 1]:
            kinds["plastic"] += 1
        else:
            kinds["elastic"] += 1
    assert min(kinds.values()) > 100, kinds


def test_every_integration_path_is_reached_and_ends_on_the_yield_surface():
    """update_point's three paths: the increment's own sub-steps; finer sub-steps after a
    failed return; and, when no return converges even 64 times finer, the projection onto the
    yield surface at fixed p' (reached here with a tolerance no return can meet and one
    cutting-plane iteration). Each ends admissible (f <= 0 to round-off)."""
    normal = element.model("toyoura", e0=0.9)
    strict = element.model("toyoura", e0=0.9, parameters={"yield_tolerance": 1e-300, "max_iterations": 1})
    p = 50e3
    sig = np.array([p, p, p, 0.0, 0.0, 0.0])  # compression positive; isotropic, eps_d = 0: any shear yields
    de = np.array([-2e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0])  # engine convention: axial compression
    paths = {}
    for name, mdl in (("normal", normal), ("strict", strict)):
        stress, state, path = testing.simsand_update_path(mdl, -sig, de, [0.9, 0.0, 0.0, 0.0])
        out = testing.simsand_evaluate(mdl, -np.asarray(stress), state[0], state[1])
        assert abs(out["f"]) <= 1e-12 * out["p"], (name, out)
        assert np.all(np.isfinite(stress)) and state[1] > 0
        stress_plain, state_plain = mdl.update(-sig, de, [0.9, 0.0, 0.0, 0.0])  # the same as update()
        assert np.array_equal(stress, stress_plain) and list(state) == list(state_plain)
        paths[name] = path
    assert paths == {"normal": "direct", "strict": "last_resort"}
    # a low-pressure state whose return fails at the increment's own sub-steps is sub-stepped finer
    sig, de, (e, eps_d, _, _) = FAILING_RETURN
    assert testing.simsand_evaluate(normal, sig, e, eps_d)["f"] <= 0
    stress, state, path = testing.simsand_update_path(normal, -sig, de, [e, eps_d, 0.0, 0.0])
    assert path == "sub_stepped"
    out = testing.simsand_evaluate(normal, -np.asarray(stress), state[0], state[1])
    assert out["f"] <= 1e-8 * max(out["p"], 100.0)
