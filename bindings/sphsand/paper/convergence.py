"""The speed-accuracy trade of a study with variants (studies/convergence.yaml): each variant's
final runout and height against the reference variant's (the finest spacing), and wall time."""

from __future__ import annotations

import numpy as np
import pandas as pd


def table(ds, reference) -> pd.DataFrame:
    """One row per (variant, a, e0) that ran: finals, deviations from the reference variant
    (`reference`: a name, or a function of the aspect ratio giving it), cost."""
    rows = []
    for v in ds.variant.values:
        for a in ds.aspect_ratio.values:
            ref_name = reference(float(a)) if callable(reference) else reference
            for e0 in ds.e0.values:
                p = ds.sel(variant=v, aspect_ratio=a, e0=e0)
                if str(p.stop_reason.values) == "not_in_study":
                    continue
                ref = ds.sel(variant=ref_name, aspect_ratio=a, e0=e0)
                r, h = float(p.runout_final), float(p.height_final)
                r_ref, h_ref = float(ref.runout_final), float(ref.height_final)
                rows.append({
                    "variant": str(v), "aspect_ratio": float(a), "e0": float(e0),
                    "spacing_mm": 1e3 * float(p.spacing), "dimension": int(p.dimension),
                    "particles": int(p.particles), "steps": int(p.steps), "threads": int(p.threads),
                    "wall_time_s": float(p.wall_time), "stop_reason": str(p.stop_reason.values),
                    "runout_final": r, "height_final": h,
                    "runout_deviation": (r - r_ref) / r_ref if np.isfinite(r_ref) else np.nan,
                    "height_deviation": (h - h_ref) / h_ref if np.isfinite(h_ref) else np.nan,
                    "reference": ref_name,
                    "engine_revision": str(p.engine_revision.values) if "engine_revision" in p else "",
                })
    df = pd.DataFrame(rows)
    df["deviation"] = np.maximum(df["runout_deviation"].abs(), df["height_deviation"].abs())
    return df


def pareto_plot(df: pd.DataFrame, out: str) -> None:
    import matplotlib.pyplot as plt

    aspects = sorted(df["aspect_ratio"].unique())
    fig, axes = plt.subplots(1, len(aspects), figsize=(5.5 * len(aspects), 4.2), squeeze=False)
    for ax, a in zip(axes[0], aspects):
        sub = df[(df["aspect_ratio"] == a) & (df["variant"] != df["reference"])]
        sub = sub[np.isfinite(sub["deviation"])]
        ax.scatter(sub["wall_time_s"], 100 * sub["deviation"], color="C0")
        for _, row in sub.iterrows():
            ax.annotate(row["variant"], (row["wall_time_s"], 100 * row["deviation"]), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        front = sub.sort_values("wall_time_s")
        best, xs, ys = np.inf, [], []
        for _, row in front.iterrows():
            if row["deviation"] < best:
                best = row["deviation"]
                xs.append(row["wall_time_s"])
                ys.append(100 * best)
        ax.step(xs, ys, where="post", color="C1", lw=1, label="Pareto front")
        ax.set_xscale("log")
        ax.set_xlabel("wall time of the run (s)")
        ax.set_ylabel("max |deviation| of final runout, height from the reference (%)")
        ref = df[df["aspect_ratio"] == a]["reference"].iloc[0]
        ax.set_title(f"a = {a:g} (reference: {ref})")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    """`python -m sphsand.paper.convergence studies/convergence.yaml`: the table and the Pareto plot
    from the runs that exist so far (a study's finest runs take hours; the workflow's rule
    `convergence` needs them all)."""
    import argparse
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    from sphsand.study import combine, load_study, spacing_variants

    ap = argparse.ArgumentParser(description=main.__doc__.splitlines()[0])
    ap.add_argument("study")
    args = ap.parse_args(argv)
    study = load_study(args.study)
    results = Path("results") / study["name"]
    runs = sorted((results / "runs").glob("*.nc"))
    ds = combine(runs, results / "collapse_partial.nc", study)

    def finest_run(a: float) -> str:
        """The finest spacing-only variant that has run at a (the study's reference may not)."""
        plain = spacing_variants(study, a)
        ran = [v for v in plain if str(ds.sel(variant=v["name"], aspect_ratio=a).stop_reason.values[0]) == "rest"]
        return min(ran or plain, key=lambda v: v.get("spacing", study["scene"]["spacing"]))["name"]

    df = table(ds, finest_run)
    df = df[df["stop_reason"] != "missing"]
    df.to_csv(results / "convergence_partial.csv", index=False, float_format="%.5g")
    (results / "figures").mkdir(parents=True, exist_ok=True)
    pareto_plot(df, str(results / "figures" / "pareto_partial.png"))
    print(df.to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
