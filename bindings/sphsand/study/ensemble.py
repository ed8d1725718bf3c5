"""Round-off ensembles in a study's combined record (docs/studies.md, *Round-off ensembles*).

A study with `resolution.ensemble: n` runs every grid point (and ladder rung) n times, member k
with numerics.order_seed = k (member 0 in the lattice order): the same physics, another order of
every floating-point sum. In collapse.nc the members are a `member` dimension of every per-run
variable, and each final value F gets its ensemble statistics over the members that did not
fail: F_mean, F_std (the sample standard deviation, ddof = 1), F_min, F_max, with
`members_used` the count. A failed or missing member is NaN in the member dimension and left out
of the statistics.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr

#: the statistics each final value gets, with their long names
STATISTICS = {"mean": "ensemble mean", "std": "ensemble standard deviation (ddof = 1)",
              "min": "ensemble minimum", "max": "ensemble maximum"}


def with_member_dimension(ds: xr.Dataset, rungs: list, n_members: int, member_variant) -> xr.Dataset:
    """A combined record whose `variant` axis holds every (rung, member) pair (`member_variant
    (rung, k)` names them; rungs [None] without a ladder) as a `variant` axis of the rungs (absent
    without a ladder) and a `member` axis, with each final value's statistics added."""
    parts = []
    for rung in rungs:
        names = [member_variant(rung, k) for k in range(n_members)]
        part = ds.sel(variant=names).rename({"variant": "member"})
        part = part.assign_coords(member=("member", np.arange(n_members), {"units": "1", "long_name":
                                  "round-off ensemble member (k > 0: numerics.order_seed = k)"}))
        parts.append(part.expand_dims(variant=[rung or ""]))
    out = xr.concat(parts, dim="variant", data_vars="all", coords="minimal", compat="override", join="override")
    order = [d for d in ("variant", "aspect_ratio", "e0", "member", "t") if d in out.dims]
    out = out.transpose(*order)
    if rungs == [None]:
        out = out.isel(variant=0, drop=True)
    for name in [v for v in out.data_vars if v.endswith("_final")]:
        out = add_statistics(out, name)
    used = (out["failed"] == 0) & (out["stop_reason"] != "missing") & (out["stop_reason"] != "not_in_study")
    out["members_used"] = used.sum("member").astype(np.int32)
    out["members_used"].attrs = {"units": "1", "long_name": "ensemble members in the statistics (records not failed)"}
    return out


def add_statistics(ds: xr.Dataset, name: str) -> xr.Dataset:
    """ds with name_mean, name_std, name_min and name_max over `member` (NaN members skipped)."""
    values = ds[name]
    long_name = values.attrs.get("long_name", name)
    with warnings.catch_warnings():  # all-NaN points (every member failed) stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        stats = {"mean": values.mean("member", skipna=True), "std": values.std("member", ddof=1, skipna=True),
                 "min": values.min("member", skipna=True), "max": values.max("member", skipna=True)}
    for key, stat in stats.items():
        ds[f"{name}_{key}"] = stat
        ds[f"{name}_{key}"].attrs = {"units": values.attrs.get("units", "1"),
                                      "long_name": f"{STATISTICS[key]} of the {long_name}"}
    return ds


def standard_error(ds: xr.Dataset, name: str) -> xr.DataArray:
    """The standard error of name_mean: name_std / sqrt(members_used)."""
    return ds[f"{name}_std"] / np.sqrt(ds["members_used"].where(ds["members_used"] > 0))


def reduce_members(ds: xr.Dataset) -> xr.Dataset:
    """A combined record without its member dimension, for what reads one value per point: every
    floating-point variable the mean of its members (NaN skipped), every other member 0's."""
    if "member" not in ds.dims:
        return ds
    out = ds.isel(member=0, drop=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for name, var in ds.data_vars.items():
            if "member" in var.dims and np.issubdtype(var.dtype, np.floating):
                out[name] = var.mean("member", skipna=True).assign_attrs(var.attrs)
    return out
