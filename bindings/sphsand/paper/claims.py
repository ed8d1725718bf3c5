"""The qualitative claims of Yin et al. (2018, Int. J. Geomech. 18(11)) about their grid,
measured on a study's collapse.nc (dims aspect_ratio, e0, t = t/tc).

The paper's claims, in its words where they are short:
  - the runout curves are "S-shaped ... with two successive stages": an acceleration, then a
    deceleration "starting close to 1.5tc-2.0tc"; "the collapse ceased at approximately 3.5tc";
  - for the same e0, a higher aspect ratio gives a larger normalized runout and height;
  - for a > 1.15 "the denser granular material caused a shorter runout distance and higher
    final deposited height";
  - for a < 1.15 "the runout distance increased with the increase of the initial void ratio"
    and the undisturbed zone at the top kept its height;
  - "the normalized deposit height initially increases when the right boundary plate is
    lifted ... A denser soil leads to a more important uplift" (their Fig. 14);
  - the channel (their Fig. 5): "the higher the initial density ... the longer the runout".

column_measures() gives per column what the claims are judged on; claims() one row per claim
with the measured range, the criterion and the number of slices that meet it; for the claims on
the runout also how many meet it with the front taken by gaps twice as wide
(`runout_final_wide`, sphsand.probes): an order that holds by one gap and not by the other
turns on a thin tongue of the deposit, not on its body. The criteria are
the paper's words made measurable, written out in each row. A difference between densities
that is smaller than the round-off spread decides nothing: in a study with a round-off ensemble
each order claim also gets a `significance` (holds / reversed / not resolved), every
neighbouring pair of means judged decided only where it differs by more than twice the pair's
combined standard error, and `pairs` counts them.
"""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import xarray as xr

from .. import templates
from ..config import fill_defaults
from ..study.collapse import finest
from ..study.ensemble import standard_error


#: |runout - final| within this share of the final runout from then on: the collapse has ceased
SETTLED = 0.01
#: the front speed at the start and at rest, against its peak, below this: an S-shaped curve
SLOW = 0.25
#: the early window (t/tc) in which an uplift of the height is looked for
UPLIFT_WINDOW = 1.0
#: the front speed is a centred mean over this window (t/tc): the front measure (the connected
#: extent, sphsand.probes) jumps when a thin tongue parts from the deposit or joins it again
SMOOTHING = 0.25


def reference_length(ds: xr.Dataset) -> float:
    """di of the study's scene (m): the column's base length, the channel's length, or a custom
    scene's probe reference length."""
    scene = dict(json.loads(ds.attrs.get("study", "{}")).get("scene", {"scene": templates.column.NAME}))
    template = templates.of_scene(scene)
    if template is None:
        return float(scene["probe"]["reference_length"])
    scene.setdefault(template.NAME, {})  # the template's block with its defaults filled
    return template.reference_length(fill_defaults(scene)[template.NAME])


def _ok(ds: xr.Dataset, a: float, e0: float) -> bool:
    return str(ds.stop_reason.sel(aspect_ratio=a, e0=e0).values) not in ("failed", "missing")


def settle_time(t: np.ndarray, series: np.ndarray, final: float, share: float = SETTLED) -> float:
    """The first t from which the series stays within `share` of `final` (of |final|, at least
    one hundredth)."""
    off = np.abs(series - final) > share * max(abs(final), 0.01)
    if not off.any():
        return float(t[0])
    last_off = int(np.flatnonzero(off)[-1])
    return float(t[min(last_off + 1, len(t) - 1)])


def smoothed_speed(t: np.ndarray, series: np.ndarray, window: float = SMOOTHING) -> np.ndarray:
    """d series / dt, averaged over a centred window of `window` (the samples' spacing or more)."""
    speed = np.gradient(series, t)
    width = max(1, int(round(window / float(np.median(np.diff(t)))))) if len(t) > 1 else 1
    if width <= 1:
        return speed
    kernel = np.ones(width) / width
    padded = np.pad(speed, (width // 2, width - 1 - width // 2), mode="edge")
    return np.convolve(padded, kernel, mode="valid")


def column_measures(ds: xr.Dataset) -> pd.DataFrame:
    """Per column: the final runout and height, the time of the peak front speed, the front
    speed at the start and at rest against the peak, the time the runout settles, the early
    uplift of the height and the height lost at the top, in particle spacings (from the height
    at t = 0, after the geostatic stage). On a spacing ladder, of its finest rung. The time
    measures read the runout's series (the connected front's for a record written before the
    runout measures, which has no other); a column without a series is left out."""

    ds = finest(ds)
    di = reference_length(ds)
    t = ds.t.values
    rows = []
    for a in ds.aspect_ratio.values:
        for e0 in ds.e0.values:
            if not _ok(ds, a, e0):
                continue
            p = ds.sel(aspect_ratio=a, e0=e0)
            series = "runout"
            if not np.isfinite(p.runout.values).any() and "runout_connected" in p:
                series = "runout_connected"  # a record written before the runout measures has only this series
            runout, height = p[series].values, p.height.values
            keep = np.isfinite(runout) & np.isfinite(height)
            if not keep.any():
                continue
            tt, runout, height = t[keep], runout[keep], height[keep]
            final = float(p[f"{series}_final"])
            rest = settle_time(tt, runout, final)
            speed = smoothed_speed(tt, runout)
            moving = tt <= rest
            peak = int(np.argmax(np.where(moving, speed, -np.inf)))
            spacing_over_di = float(p.spacing) / di
            early = tt <= UPLIFT_WINDOW
            initial = float(height[0])  # after the geostatic stage, at the gate's removal
            rows.append({
                "aspect_ratio": float(a), "e0": float(e0),
                "runout_final": final, "height_final": float(p.height_final),
                "runout_final_wide": (float(p.runout_connected_wide_final) if "runout_connected_wide_final" in p
                                      else float(p.runout_final_wide) if "runout_final_wide" in p else np.nan),
                "runout_final_se": _standard_error(p, "runout_final"),
                "height_final_se": _standard_error(p, "height_final"),
                "t_peak_speed": float(tt[peak]),
                "start_speed_share": float(speed[0] / speed[peak]) if speed[peak] > 0 else np.nan,
                "rest_speed_share": float(abs(speed[moving][-1]) / speed[peak]) if speed[peak] > 0 else np.nan,
                "t_rest": rest,
                "uplift_spacings": float((height[early].max() - initial) / spacing_over_di),
                "top_loss_spacings": float((initial - float(p.height_final)) / spacing_over_di),
            })
    return pd.DataFrame(rows)


def _standard_error(p: xr.Dataset, name: str) -> float:
    """The standard error of an ensemble's mean final value (NaN without an ensemble, or of one
    member)."""

    if f"{name}_std" not in p or "members_used" not in p:
        return np.nan
    return float(standard_error(p, name))


#: a difference between two ensemble means decides an order only beyond this many combined standard errors
SIGNIFICANCE = 2.0


def pair_verdicts(values: np.ndarray, errors: np.ndarray, increasing: bool) -> list[str]:
    """Per neighbouring pair of a slice: 'holds' or 'reversed' where the difference of the two
    means exceeds SIGNIFICANCE times their combined standard error, else 'not resolved'."""
    out = []
    for k in range(len(values) - 1):
        step = values[k + 1] - values[k]
        se = float(np.hypot(errors[k], errors[k + 1]))
        if not np.isfinite(se) or abs(step) <= SIGNIFICANCE * se:
            out.append("not resolved")
        else:
            out.append("holds" if (step > 0) == increasing else "reversed")
    return out


def significance(verdicts: list[str], ensemble: bool) -> str:
    """A row's verdict from its pairs': holds (every pair significant as claimed), reversed
    (every pair significant the other way), not resolved; 'no ensemble' without standard errors,
    'no slice' where the grid has none the claim applies to."""
    if not ensemble:
        return "no ensemble"
    if not verdicts:
        return "no slice"
    if verdicts and all(v == "holds" for v in verdicts):
        return "holds"
    if verdicts and all(v == "reversed" for v in verdicts):
        return "reversed"
    return "not resolved"


def _ordered(values: np.ndarray, increasing: bool) -> bool:
    step = np.diff(values)
    return bool(np.all(step > 0) if increasing else np.all(step < 0))


def _orders(m: pd.DataFrame, by: str, along: str, what: str, increasing: bool, where) -> tuple[int, int, str, list]:
    """How many slices (fixed `by`, over `along`) order `what` as claimed; the slices that do not;
    the verdict of each neighbouring pair by the ensemble's standard errors (pair_verdicts)."""
    met, total, misses, verdicts = 0, 0, [], []
    se = f"{what}_se"
    for key, s in m[where(m[by])].groupby(by):
        s = s.sort_values(along)
        if len(s) < 2:
            continue
        total += 1
        if _ordered(s[what].values, increasing):
            met += 1
        else:
            misses.append(f"{by} = {key:g}: " + " / ".join(f"{v:.3f}" for v in s[what].values))
        errors = s[se].values if se in s else np.full(len(s), np.nan)
        verdicts += pair_verdicts(s[what].values, errors, increasing)
    return met, total, "; ".join(misses), verdicts


def _range(values: pd.Series, unit: str = "") -> str:
    return f"{values.min():.2f}-{values.max():.2f}{unit} (median {values.median():.2f}{unit})"


def claims(ds: xr.Dataset) -> pd.DataFrame:
    """One row per claim: what the paper says, the criterion, what was measured, and how many
    of the slices it applies to meet it."""
    study = json.loads(ds.attrs.get("study", "{}"))
    channel = study.get("scene", {}).get("scene") == templates.channel.NAME  # the paper's Fig. 5
    m = column_measures(ds)  # of the finest rung on a ladder
    rows = []

    ensemble = not m.empty and bool(m.runout_final_se.notna().any())  # a point of one member: not resolved

    def add(claim, criterion, measured, met, total, misses="", met_wide=np.nan, verdicts=None):
        rows.append({"claim": claim, "criterion": criterion, "measured": measured,
                     "met": met, "of": total, "holds": bool(total) and met == total, "exceptions": misses,
                     "met_wide_gap": met_wide,
                     "significance": significance(verdicts, ensemble) if verdicts is not None else "",
                     "pairs": ", ".join(f"{verdicts.count(v)} {v}" for v in ("holds", "reversed", "not resolved")
                                        if verdicts.count(v)) if verdicts is not None and ensemble else ""})

    wide = bool(m.get("runout_final_wide", pd.Series(dtype=float)).notna().all()) and not m.empty

    def orders(by, along, what, increasing, where):
        """_orders, and for the runout the count with the front by the wider gap too."""
        met, total, misses, verdicts = _orders(m, by, along, what, increasing, where)
        met_wide = (_orders(m, by, along, "runout_final_wide", increasing, where)[0]
                    if what == "runout_final" and wide else np.nan)
        return met, total, misses, met_wide, verdicts

    if m.empty:
        return pd.DataFrame(rows, columns=["claim", "criterion", "measured", "met", "of", "holds", "exceptions",
                                           "met_wide_gap", "significance", "pairs"])
    if channel:
        met, total, misses, met_wide, verdicts = orders("aspect_ratio", "e0", "runout_final", False, lambda s: s > -np.inf)
        add("channel: the denser sand runs out farther (Fig. 5)", "final runout falls as e0 grows",
            " / ".join(f"{v:.3f}" for v in m.sort_values("e0").runout_final), met, total, misses, met_wide, verdicts)
        return pd.DataFrame(rows)
    n = len(m)
    column = templates.column.NAME
    gate = fill_defaults({**study.get("scene", {}), column: study.get("scene", {}).get(column, {})})[column].get("gate", {})
    gate_note = {"lift": f"gate lifted at {gate.get('speed')} m/s",
                 "slide": f"gate slid away at {gate.get('speed')} m/s (the paper lifted its plate)"}.get(
                     gate.get("mode"), "gate removed at once (the paper lifted its plate)")
    s_shaped = (m.start_speed_share < SLOW) & (m.rest_speed_share < SLOW)
    add("S-shaped runout curve: an acceleration, then a deceleration",
        f"front speed at the start and at rest below {SLOW:g} of its peak",
        f"start {_range(m.start_speed_share)}, at rest {_range(m.rest_speed_share)} of the peak",
        int(s_shaped.sum()), n, "; ".join(f"a = {r.aspect_ratio:g}, e0 = {r.e0:g}" for r in m[~s_shaped].itertuples()))
    decel = m.t_peak_speed.between(1.5, 2.0)
    add("the deceleration starts close to 1.5-2.0 tc", "peak front speed at 1.5-2.0 tc",
        "peak at " + _range(m.t_peak_speed, " tc"), int(decel.sum()), n,
        "; ".join(f"a = {r.aspect_ratio:g}, e0 = {r.e0:g}: {r.t_peak_speed:.2f}" for r in m[~decel].itertuples()))
    ceased = m.t_rest.between(3.0, 4.0)
    add("the collapse ceases at about 3.5 tc",
        f"runout within {SETTLED:.0%} of its final value from 3.0-4.0 tc on",
        "settled at " + _range(m.t_rest, " tc"), int(ceased.sum()), n,
        "; ".join(f"a = {r.aspect_ratio:g}, e0 = {r.e0:g}: {r.t_rest:.2f}" for r in m[~ceased].itertuples()))
    everywhere = lambda s: s > -np.inf  # noqa: E731
    for what in ("runout_final", "height_final"):
        met, total, misses, met_wide, verdicts = orders("e0", "aspect_ratio", what, True, everywhere)
        add(f"same e0: the {what.split('_')[0]} grows with a", f"final {what.split('_')[0]} rises with a at every e0",
            f"{total} values of e0", met, total, misses, met_wide, verdicts)
    tall, low = (lambda s: s > 1.15), (lambda s: s < 1.15)
    met, total, misses, met_wide, verdicts = orders("aspect_ratio", "e0", "runout_final", True, tall)
    add("a > 1.15: the denser column runs out less", "final runout rises with e0 at every a > 1.15",
        f"{total} aspect ratios", met, total, misses, met_wide, verdicts)
    met, total, misses, verdicts = _orders(m, "aspect_ratio", "e0", "height_final", False, tall)
    add("a > 1.15: the denser column stands higher", "final height falls as e0 grows at every a > 1.15",
        f"{total} aspect ratios", met, total, misses, verdicts=verdicts)
    met, total, misses, met_wide, verdicts = orders("aspect_ratio", "e0", "runout_final", True, low)
    add("a < 1.15: the runout grows with e0", "final runout rises with e0 at every a < 1.15",
        f"{total} aspect ratios", met, total, misses, met_wide, verdicts)
    short = m[m.aspect_ratio < 1.15]
    kept = short.top_loss_spacings <= 1.0
    add("a < 1.15: the top stays at its initial height", "final height within one particle spacing of hi",
        "height lost " + _range(short.top_loss_spacings, " spacings") if len(short) else "no a < 1.15",
        int(kept.sum()), len(short),
        "; ".join(f"a = {r.aspect_ratio:g}, e0 = {r.e0:g}: {r.top_loss_spacings:.1f}" for r in short[~kept].itertuples()))
    densest = m[m.e0 == m.e0.min()]
    lifted = densest.uplift_spacings >= 0.5
    add("the densest column's height rises first (Fig. 14)",
        f"height above hi by at least half a spacing before {UPLIFT_WINDOW:g} tc, at the smallest e0",
        f"{gate_note}: uplift " + _range(densest.uplift_spacings, " spacings"), int(lifted.sum()), len(densest),
        "; ".join(f"a = {r.aspect_ratio:g}: {r.uplift_spacings:.2f}" for r in densest[~lifted].itertuples()))
    met, total, misses, _ = _orders(m, "aspect_ratio", "e0", "uplift_spacings", False, everywhere)
    add("a denser column rises more (Fig. 14)", "the early uplift falls as e0 grows at every a",
        f"{gate_note}: {total} aspect ratios", met, total, misses)
    return pd.DataFrame(rows)
