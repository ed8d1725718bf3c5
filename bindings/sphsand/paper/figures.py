"""The paper's study figures from the data: Figs. 10-14 of Yin et al. (2018).

Each function takes the input files of its Snakemake rule and the output PNG path.
"""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import numpy as np

from .. import io
from ..plotting import free_surface
from ..probes import PRIMARY_RUNOUT, failure_line
from ..study.collapse import failed_points, finest
from . import accuracy
from .lube import lube_height, lube_runout

#: the runout axis names its measure (sphsand.probes.PRIMARY_RUNOUT)
RUNOUT_LABEL = f"(d - di)/di ({PRIMARY_RUNOUT})"


def _grid(paths):
    runs = [io.open_record(p) for p in paths]  # run records: the grid point as scalar coordinates
    return runs, sorted({float(r.aspect_ratio) for r in runs}), sorted({float(r.e0) for r in runs})


def _not_drawn(ds) -> list[str]:
    """The grid points a figure of collapse.nc leaves out: failed or missing (with members and
    rungs, each point once)."""
    return sorted({f"a = {p['a']:g}, e0 = {p['e0']:g}: {p['stop_reason']}" for p in failed_points(ds)})


def _save(fig, out, not_drawn: list[str]) -> None:
    """Lays the figure out, writes under it which points it leaves out and why, saves and closes it."""
    fig.tight_layout()
    if not_drawn:
        text = "not drawn: " + "; ".join(not_drawn[:8]) + (f"; and {len(not_drawn) - 8} more" if len(not_drawn) > 8 else "")
        fig.text(0.01, 0.005, text, fontsize=7, color="firebrick", ha="left", va="bottom", wrap=True)
        fig.subplots_adjust(bottom=0.16)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _failed_runs(runs) -> list[str]:
    return sorted(f"a = {float(r.aspect_ratio):g}, e0 = {float(r.e0):g}: failed" for r in runs if int(r.attrs.get("failed", 0)))


def fig11(paths, out):
    """Final runout and height against a, with Lube's laws. On a spacing ladder: the finest
    rung's values, and the limits at zero spacing with their error bars where the ladder gives
    one (convergence_flag 0, 3 or 6: asymptotic, two rungs, within the ensemble's spread). At one spacing: also the converged values
    the expected error of that spacing implies (sphsand.paper.accuracy), marked as estimates."""
    full = io.open_record(paths[0])
    ds = finest(full)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    a_fine = np.linspace(0.3, max(10.0, float(ds.aspect_ratio.max())), 200)
    dx_label = f" ({float(ds.spacing) * 1000:g} mm)" if "spacing" in full.dims else ""
    for e0 in ds.e0.values:
        p = ds.sel(e0=e0)
        (line,) = axes[0].plot(ds.aspect_ratio, p.runout_final, "o-", label=f"e0 = {e0:g}{dx_label}")
        axes[1].plot(ds.aspect_ratio, p.height_final, "o-", color=line.get_color(), label=f"e0 = {e0:g}{dx_label}")
        if "runout_limit" in full:
            for k, what in enumerate(("runout", "height")):
                ok = np.isin(full.convergence_flag.sel(quantity=what, e0=e0).values, (0, 3, 6))
                a_ok = full.aspect_ratio.values[ok]
                axes[k].errorbar(a_ok, full[f"{what}_limit"].sel(e0=e0).values[ok],
                                 yerr=full[f"{what}_error"].sel(e0=e0).values[ok], fmt="s", mfc="none",
                                 color=line.get_color(), capsize=3,
                                 label=f"e0 = {e0:g}, limit dx -> 0" if k == 0 else None)
        elif f"{accuracy.quantities()[0]}_expected_error" in ds:  # one spacing: the converged values implied
            for k, what in enumerate(accuracy.quantities()):  # (the runout of the measure the table is of)
                estimate = p[f"{what}_final"] / (1.0 + p[f"{what}_expected_error"])
                axes[k].plot(ds.aspect_ratio, estimate, "s:", mfc="none", color=line.get_color(),
                             label=f"e0 = {e0:g}, {what} converged (estimate)" if k == 0 else None)
    axes[0].plot(a_fine, [lube_runout(a) for a in a_fine], "k--", label="Lube et al. (2005)")
    axes[1].plot(a_fine, [lube_height(a) for a in a_fine], "k--", label="Lube et al. (2005)")
    axes[0].set(xlabel="aspect ratio a", ylabel=RUNOUT_LABEL, title="(a) final runout")
    axes[1].set(xlabel="aspect ratio a", ylabel="h/di", title="(b) final height")
    for ax in axes:
        ax.legend(frameon=False)
        ax.grid(alpha=0.3)
    _save(fig, out, _not_drawn(full))


#: at most this many aspect ratios in the time series figure (evenly picked from the grid's)
TIME_SERIES_PANELS = 4


def fig13_14(paths, out):
    """Runout and height against t/tc (Yin et al. 2018, Figs. 13-14) for the study's own aspect
    ratios (at most TIME_SERIES_PANELS of them, evenly picked, the extremes included)."""
    full = io.open_record(paths[0])
    ds = finest(full)
    a_vals = [float(a) for a in ds.aspect_ratio.values]
    picks = np.unique(np.round(np.linspace(0, len(a_vals) - 1, min(len(a_vals), TIME_SERIES_PANELS))).astype(int))
    shown = [a_vals[k] for k in picks]
    fig, axes = plt.subplots(2, len(shown), figsize=(4.2 * len(shown), 6.5), squeeze=False)
    for k, a in enumerate(shown):
        for e0 in ds.e0.values:
            p = ds.sel(aspect_ratio=a, e0=e0)
            axes[0, k].plot(ds.t, p.runout, label=f"e0 = {e0:g}")
            axes[1, k].plot(ds.t, p.height, label=f"e0 = {e0:g}")
        axes[0, k].set(title=f"a = {a:g}", xlabel="t/tc", ylabel=RUNOUT_LABEL)
        axes[1, k].set(xlabel="t/tc", ylabel="h/di")
        for ax in axes[:, k]:
            ax.grid(alpha=0.3)
            ax.legend(frameon=False, fontsize=8)
    _save(fig, out, _not_drawn(full))


def fig12(paths, out):
    runs, a_vals, e_vals = _grid(paths)
    fig, axes = plt.subplots(len(a_vals), 1, figsize=(9, 2.0 * len(a_vals)), squeeze=False)
    for r in runs:
        a, e0 = float(r.aspect_ratio), float(r.e0)
        ax = axes[a_vals.index(a), 0]
        if "position" not in r or int(r.attrs.get("failed", 0)):
            continue
        pos = r.position.isel(snapshot=-1).values
        di = float(json.loads(r.attrs["scene"]).get("probe", {}).get("reference_length", 0.1))
        xs, zs = free_surface(pos[:, 0], pos[:, -1], json.loads(r.attrs["scene"])["spacing"])
        ax.plot(xs / di, zs / di, label=f"e0 = {e0:g}")
        ax.set(title=f"a = {a:g}", ylabel="z/di")
        ax.legend(frameon=False, fontsize=8)
    axes[-1, 0].set_xlabel("x/di")
    _save(fig, out, _failed_runs(runs))


def fig10(paths, out):
    runs, a_vals, e_vals = _grid(paths)
    e_show = min(e_vals, key=lambda e: abs(e - 0.95))
    fig, axes = plt.subplots(len(a_vals), 1, figsize=(9, 2.2 * len(a_vals)), squeeze=False)
    for r in runs:
        a, e0 = float(r.aspect_ratio), float(r.e0)
        if e0 != e_show or "position" not in r or int(r.attrs.get("failed", 0)):
            continue
        ax = axes[a_vals.index(a), 0]
        pos = r.position.isel(snapshot=-1).values
        eps = 100 * r.deviatoric_plastic_strain.isel(snapshot=-1).values
        sc = ax.scatter(pos[:, 0], pos[:, -1], c=eps, s=3, cmap="magma", vmin=0, vmax=np.percentile(eps, 95))
        ax.set_aspect("equal")
        ax.set(title=f"a = {a:g}, e0 = {e_show:g}", ylabel="z (m)")
        fig.colorbar(sc, ax=ax, label="eps_d^p (%)", shrink=0.8)
    axes[-1, 0].set_xlabel("x (m)")
    _save(fig, out, _failed_runs(runs))


def fig5(paths, out):
    """Yin et al. (2018) Fig. 5a: channel, final free surface and failure line per e0. The
    failure line is the boundary of the sheared zone: per height, the first particle from the
    fixed wall whose deviatoric plastic strain exceeds 5 %, in the initial configuration."""
    runs, _, e_vals = _grid(paths)
    fig, ax = plt.subplots(figsize=(9, 3.8))
    for r in sorted(runs, key=lambda r: float(r.e0)):
        e0 = float(r.e0)
        if "position" not in r or int(r.attrs.get("failed", 0)):
            continue
        scene = json.loads(r.attrs["scene"])
        spacing = scene["spacing"]
        first = r.position.isel(snapshot=0).values
        final = r.position.isel(snapshot=-1).values
        eps = r.deviatoric_plastic_strain.isel(snapshot=-1).values
        xs, zs = free_surface(final[:, 0], final[:, -1], spacing)
        (line,) = ax.plot(xs, zs, label=f"e0 = {e0:g}: free surface")
        fronts, heights = failure_line(first, eps, spacing, 0.05)
        ax.plot(fronts, heights, "--", color=line.get_color(), label=f"e0 = {e0:g}: failure line")
    ax.set_aspect("equal")
    ax.set(xlabel="x (m)", ylabel="z (m)", title="channel: final free surfaces and failure lines")
    ax.legend(frameon=False, fontsize=7, ncol=2)
    _save(fig, out, _failed_runs(runs))
