"""Yin et al. (2018) Fig. 4: SIMSAND drained triaxial compression of Toyoura sand at p0 = 5 kPa
for e0 = 0.75, 0.9, 1.05: (a) q against axial strain, (b) e against axial strain, (c) e against
log p' with the critical-state line.

    python analysis/fig4_simsand_triaxial.py [--out results/figures/fig4_simsand_triaxial.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sphsand import element  # noqa: E402
from sphsand.materials import model_defaults, named_set  # noqa: E402


def csl(p):
    par = {**model_defaults("simsand"), **named_set("toyoura")["parameters"]}
    return par["void_ratio_ref"] - par["csl_lambda"] * (p / par["atmospheric_pressure"]) ** par["csl_xi"]


def figure(p0=5e3, void_ratios=(0.75, 0.9, 1.05), axial_strain=0.3):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    p_all = []
    for e0, style in zip(void_ratios, ("-", "--", ":")):
        ds = element.drained_triaxial(e0=e0, p0=p0, axial_strain=axial_strain, increment=1e-5)
        label = f"e0 = {e0}"
        axes[0].plot(100 * ds.eps_a, ds.q / 1e3, style, color="k", label=label)
        axes[1].plot(100 * ds.eps_a, ds.e, style, color="k", label=label)
        axes[2].semilogx(ds.p / 1e3, ds.e, style, color="k", label=label)
        p_all.append(ds.p.values)
    p = np.geomspace(1e3, 30e3, 100)
    axes[2].semilogx(p / 1e3, csl(p), color="tab:red", label="CSL")
    axes[0].set(xlabel="axial strain (%)", ylabel="q (kPa)", title=f"(a) p0 = {p0 / 1e3:g} kPa")
    axes[1].set(xlabel="axial strain (%)", ylabel="void ratio e", title="(b)")
    axes[2].set(xlabel="p' (kPa)", ylabel="void ratio e", title="(c)")
    for ax in axes:
        ax.legend(frameon=False)
        ax.grid(alpha=0.3)
    fig.suptitle("SIMSAND, Toyoura sand (Yin et al. 2018, Table 2): drained triaxial compression")
    fig.tight_layout()
    return fig


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="results/figures/fig4_simsand_triaxial.png")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig = figure()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"written {out}")


if __name__ == "__main__":
    main()
