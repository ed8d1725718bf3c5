"""Material-point driver: any constitutive model of the engine along a homogeneous path.

>>> ds = drained_triaxial(material="toyoura", e0=0.75, p0=100e3, axial_strain=1.0)  # doctest: +SKIP

Each function returns an ``xarray.Dataset`` over the axial strain ``eps_a`` with ``eps_v``
(compression positive), ``p`` and ``q`` (Pa, q = sigma'_a - sigma'_r), ``eta`` = q/p, ``e``
(void ratio, for SIMSAND) and the model's state variables. The loop runs in C++
(``sphsand._core.element_path``): drained triaxial compression holds the cell pressure by
mixed control (the lateral strain of each increment is solved for), undrained triaxial is
isochoric, isotropic compression applies equal strains in every direction. Strains are
small-strain measures summed over increments (as in a material-point test).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from . import _core
from .config import fill_defaults, validate
from .materials import parameter_names, resolve_material


def model(material="toyoura", e0: float | None = None, parameters: dict | None = None):
    """An engine model from a set name or a material block (validated like a scene's)."""
    block = {"set": material} if isinstance(material, str) else dict(material)
    if isinstance(material, str):
        from .materials import named_set

        block["model"] = named_set(material)["model"]
    params = dict(block.get("parameters", {}))
    params.update(parameters or {})
    if e0 is not None:
        params["initial_void_ratio"] = float(e0)
    block["parameters"] = params
    if "initial_void_ratio" not in parameter_names(block["model"]):  # no density from G_s and e0
        block.setdefault("density", 2000.0)
    config = {"material": block}
    validate(config, what="material")
    resolved = resolve_material(fill_defaults(config))
    return _core.Model({"name": resolved.name, **resolved.parameters})


def _path(kind, material, e0, p0, axial_strain, increment, record_every, parameters):
    mdl = model(material, e0, parameters)
    if record_every is None:
        record_every = max(1, int(round(axial_strain / increment / 2000)))
    r = _core.element_path(mdl, kind, float(p0), float(axial_strain), float(increment), int(record_every))
    eps_a = np.asarray(r["eps_a"])
    p, q = np.asarray(r["p"]), np.asarray(r["q"])
    ds = xr.Dataset(
        {
            "eps_v": ("eps_a", np.asarray(r["eps_v"]), {"units": "1", "long_name": "volumetric strain (compression positive)"}),
            "p": ("eps_a", p, {"units": "Pa", "long_name": "mean effective stress p'"}),
            "q": ("eps_a", q, {"units": "Pa", "long_name": "deviatoric stress q = sigma'_a - sigma'_r"}),
            "eta": ("eps_a", q / np.maximum(p, 1e-300), {"units": "1", "long_name": "stress ratio q/p'"}),
        },
        coords={"eps_a": ("eps_a", eps_a, {"units": "1", "long_name": "axial strain (compression positive)"})},
    )
    state = np.asarray(r["state"])
    for k, name in enumerate(mdl.state_names):
        ds[name] = ("eps_a", state[:, k], {"units": "1", "long_name": name.replace("_", " ")})
    if "void_ratio" in ds:
        ds["e"] = ds["void_ratio"].assign_attrs(long_name="void ratio e")
    ds.attrs.update({"test": kind, "p0": float(p0), "increment": float(increment), "model": mdl.name,
                     "e0": float(e0) if e0 is not None else np.nan})
    return ds


def drained_triaxial(material="toyoura", e0=None, p0=100e3, axial_strain=0.4, increment=1e-5,
                     record_every=None, parameters=None) -> xr.Dataset:
    """Drained triaxial compression at constant cell pressure p0 (Pa)."""
    return _path("drained_triaxial", material, e0, p0, axial_strain, increment, record_every, parameters)


def undrained_triaxial(material="toyoura", e0=None, p0=100e3, axial_strain=0.2, increment=1e-5,
                       record_every=None, parameters=None) -> xr.Dataset:
    """Undrained (isochoric) triaxial compression from the isotropic state p0 (Pa)."""
    return _path("undrained_triaxial", material, e0, p0, axial_strain, increment, record_every, parameters)


def isotropic_compression(material="toyoura", e0=None, p0=100e3, axial_strain=0.01, increment=1e-5,
                          record_every=None, parameters=None) -> xr.Dataset:
    """Isotropic compression from p0 (Pa): equal strain increments in every direction
    (`axial_strain` is the strain of each direction; eps_v = 3 eps_a)."""
    return _path("isotropic", material, e0, p0, axial_strain, increment, record_every, parameters)
