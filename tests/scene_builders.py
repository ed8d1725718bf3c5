"""Small scene builders shared by the tests (plain dicts, validated like any user scene)."""

ELASTIC = {"model": "linear_elastic", "density": 1000.0,
           "parameters": {"youngs_modulus": 1.0e6, "poisson_ratio": 0.25}}


def block(lower, upper, spacing, material=ELASTIC, walls=(), gravity=None, numerics=None, domain=None, **body):
    dim = len(lower)
    scene = {
        "dimension": dim, "spacing": spacing, "material": material,
        "bodies": [{"box": {"lower": list(lower), "upper": list(upper)}, **body}],
        "walls": list(walls),
        "gravity": gravity if gravity is not None else [0.0] * dim,
        "numerics": numerics or {},
    }
    if domain is not None:
        scene["domain"] = domain
    return scene


def wall(name, normal, a, b, condition="no_slip", **kw):
    return {"name": name, "normal": list(normal), "span": [list(a), list(b)], "condition": condition, **kw}
