"""A study's final runout and height against the Lube et al. (2005) laws (sphsand.paper.lube):
the table the workflow writes as results/<study>/lube_deviation.csv."""

from __future__ import annotations

import pandas as pd

from ..richardson import FLAGS
from ..study.collapse import finest
from . import accuracy
from .lube import HEIGHT_RANGES, RUNOUT_RANGES, lube_height, lube_runout, regime


def deviation_table(full) -> pd.DataFrame:
    """Per grid point: the final runout and height (on a spacing ladder, of the finest rung)
    against Lube's laws; on a ladder also the limits at zero spacing, their deviation from Lube
    and that deviation's numerical error (the limit's error bar over Lube's value), with the
    convergence flag. A single-spacing study of the column template carries the error expected
    at its spacing from the project's convergence study (sphsand.paper.accuracy) and the converged
    value it implies, both estimates. Every runout measure is given beside the primary one; in
    an ensemble the values are the members' means, with their standard deviations."""
    ds = finest(full)
    rows = []
    for a in ds.aspect_ratio.values:
        for e0 in ds.e0.values:
            p = ds.sel(aspect_ratio=a, e0=e0)
            r, h = float(p.runout_final), float(p.height_final)
            extra = {}
            if "runout_limit" in full:
                q = full.sel(aspect_ratio=a, e0=e0)
                for what, law in (("runout", lube_runout(float(a))), ("height", lube_height(float(a)))):
                    extra.update({
                        f"{what}_limit": float(q[f"{what}_limit"]), f"{what}_error": float(q[f"{what}_error"]),
                        f"{what}_limit_deviation": float(q[f"{what}_limit"]) / law - 1.0,
                        f"{what}_limit_deviation_error": float(q[f"{what}_error"]) / law,
                        f"{what}_order": float(q.convergence_order.sel(quantity=what)),
                        f"{what}_flag": FLAGS[int(q.convergence_flag.sel(quantity=what))],
                    })
            if "members_used" in p:  # an ensemble: the means' spread over the members
                extra.update(members=int(p.members_used), runout_std=float(p.runout_final_std),
                             height_std=float(p.height_final_std))
            measures = [v[:-len("_final")] for v in p.data_vars if v.startswith("runout_") and v.endswith("_final")]
            for name in measures:  # every measure of the front beside the primary one
                extra[name] = float(p[f"{name}_final"])
                extra[f"{name}_deviation"] = float(p[f"{name}_final"]) / lube_runout(float(a)) - 1.0
            for what in accuracy.quantities():  # the measure the expected error is of, and the height
                if f"{what}_expected_error" in p and "runout_limit" not in full:
                    expected = float(p[f"{what}_expected_error"])
                    extra[f"{what}_expected_error"] = expected  # signed: (value - converged) / converged
                    extra[f"{what}_converged_estimate"] = float(p[f"{what}_final"]) / (1.0 + expected)
            rows.append({
                "aspect_ratio": float(a), "e0": float(e0),
                "runout": r, "runout_lube": lube_runout(float(a)),
                "runout_deviation": r / lube_runout(float(a)) - 1.0,
                "runout_regime": regime(float(a), RUNOUT_RANGES),
                "height": h, "height_lube": lube_height(float(a)),
                "height_deviation": h / lube_height(float(a)) - 1.0,
                "height_regime": regime(float(a), HEIGHT_RANGES),
                "stop_reason": str(p.stop_reason.values),
                "spacing_m": float(p.spacing), "particles": int(p.particles), "wall_time_s": float(p.wall_time),
                **extra,
            })
    return pd.DataFrame(rows)
