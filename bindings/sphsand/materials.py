"""Named parameter sets of the constitutive models, and their defaults.

toyoura: SIMSAND parameters of Toyoura sand, Yin, Jin, Kotronis & Wu (2018), Table 2
(p_at = 101.3 kPa as in the note of their Table 1). The numerical safeguards (min_pressure,
tension_cutoff, void-ratio bounds, tolerances) are ours, documented in docs/method.md, "SIMSAND at low pressure".

bui2008_aluminium: the aluminium-bar material of Bui, Fukagawa, Sako & Ohno (2008) as quoted by
Yin et al. (2018) and the issue: phi = 19.8 deg, c = 0, psi = 0, E = 5.84 MPa, nu = 0.3,
rho = 2650 kg/m^3.
"""

from __future__ import annotations

SIMSAND_NUMERICS = {
    "min_pressure": 100.0,
    "tension_cutoff": 0.0,
    "void_ratio_lower": 0.3,
    "void_ratio_upper": 1.6,
    "yield_tolerance": 1e-9,
    "max_substep_strain": 1e-4,
    "max_iterations": 50,
    "atmospheric_pressure": 101.3e3,
}

SETS = {
    "toyoura": {
        "model": "simsand",
        "parameters": {
            "bulk_modulus_ref": 130.0,
            "poisson_ratio": 0.2,
            "elastic_exponent": 0.5,
            "friction_angle_cs": 31.5,
            "void_ratio_ref": 0.977,
            "csl_lambda": 0.0596,
            "csl_xi": 0.365,
            "dilatancy_constant": 0.7,
            "hardening_constant": 0.0044,
            "interlocking_peak": 2.4,
            "interlocking_pt": 2.9,
            **SIMSAND_NUMERICS,
        },
    },
    "bui2008_aluminium": {
        "model": "drucker_prager",
        "density": 2650.0,
        "parameters": {
            "youngs_modulus": 5.84e6,
            "poisson_ratio": 0.3,
            "friction_angle": 19.8,
            "dilatancy_angle": 0.0,
            "cohesion": 0.0,
        },
    },
}

#: parameters each model needs in the end (after set and defaults)
REQUIRED = {
    "linear_elastic": ["youngs_modulus", "poisson_ratio"],
    "drucker_prager": ["youngs_modulus", "poisson_ratio", "friction_angle", "dilatancy_angle", "cohesion"],
    "simsand": list(SETS["toyoura"]["parameters"]) + ["initial_void_ratio"],
}

#: defaults applied when a parameter is neither given nor in the chosen set
DEFAULTS = {
    "linear_elastic": {},
    "drucker_prager": {"dilatancy_angle": 0.0, "cohesion": 0.0},
    "simsand": dict(SIMSAND_NUMERICS),
}


def critical_friction_angle(model: dict) -> float:
    """The friction angle (deg) that sets the default wall friction tan(phi/2)."""
    params = model["parameters"]
    if model["name"] == "simsand":
        return params["friction_angle_cs"]
    if model["name"] == "drucker_prager":
        return params["friction_angle"]
    return 0.0
