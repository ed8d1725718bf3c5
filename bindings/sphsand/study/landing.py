"""The report's landing page: what a study is, at what spacing, how far its numbers are from the
converged ones, and which of its points failed, written from the study and its collapse.nc as
reStructuredText (Snakemake's report shows it first).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .. import probes
from .._version import __version__


def _spacings_mm(ds: xr.Dataset) -> str:
    values = sorted({float(s) * 1000 for s in np.asarray(ds["spacing"].values).ravel() if np.isfinite(s)})
    return ", ".join(f"{v:g}" for v in values) + " mm" if values else "none (no point ran)"


def _expected_errors(ds: xr.Dataset) -> list[str]:
    """One line per aspect ratio: the expected errors of the height and the connected runout at
    the study's spacing (the table of docs/validation.md), where the records carry them."""
    lines = []
    names = [n for n in ("height_expected_error", "runout_connected_expected_error") if n in ds]
    if not names:
        return lines
    for a in ds.aspect_ratio.values:
        parts = []
        for name in names:
            values = np.asarray(ds[name].sel(aspect_ratio=a).values, dtype=float).ravel()
            values = values[np.isfinite(values)]
            if values.size:
                what = name.replace("_expected_error", "").replace("_", " ")
                parts.append(f"{what} {100 * values.min():+.1f} to {100 * values.max():+.1f} %")
        if parts:
            lines.append(f"- a = {a:g}: " + "; ".join(parts))
    return lines


def text(study: dict, ds: xr.Dataset, failures: list[str]) -> str:
    """The landing page of study `study` from its collapse.nc `ds` and the failure lines of
    sphsand.study.failures."""
    grid = study["grid"]
    title = f"sphsand study {study['name']}"
    lines = [title, "=" * len(title), "", study.get("description", ""), "",
             f"- grid: a = {', '.join(f'{a:g}' for a in grid['aspect_ratio'])} by "
             f"e0 = {', '.join(f'{e:g}' for e in grid['e0'])}"
             + (f", {len(study['variants'])} variants" if study.get("variants") else ""),
             f"- spacing: {_spacings_mm(ds)}",
             f"- the runout: {probes.PRIMARY_RUNOUT} (the front with 1 % of the mass beyond it); the height: "
             "the deposit's top",
             f"- written by sphsand {__version__}", ""]
    expected = _expected_errors(ds)
    if expected:
        lines += ["Expected error at this spacing", "-" * 30, "",
                  "Signed relative error against the converged value, from the convergence study "
                  "(an estimate; docs/validation.md of sphsand):", "", *expected, ""]
    lines += ["Failed and missing points", "-" * 25, ""]
    lines += [f"- {line}" for line in failures] if failures else ["None: every point ran to rest or t_end."]
    lines += ["", "Figures leave failed points out and say which under the figure; collapse.nc holds them as "
              "missing values with their stop reason and error.", ""]
    return "\n".join(lines)
