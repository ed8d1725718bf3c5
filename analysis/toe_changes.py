"""Two changes aimed at the toe, against the default: the primary runout, the connected front and
the height per rung (docs/validation.md, *The toe, diagnosed*).

    make study STUDY=runout_convergence && make study STUDY=runout_toe
    python -m analysis.toe_changes studies/runout_toe.yaml studies/runout_convergence.yaml

The changes are the variants of studies/runout_toe.yaml, named `dx<mm>_<change>_m<member>`;
the control is the ensemble of studies/runout_convergence.yaml at the same aspect ratio and
spacing. Every value is taken from the record's final snapshot (sphsand.fronts), the toe's
share from analysis.toe_diagnosis at h_c = 15 mm.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from sphsand.study import load_study

from .runout_convergence import measures, records_at_rest
from .toe_diagnosis import diagnose

THICKNESS = 0.015


def rows_of(study: dict, label_of) -> dict:
    """{(a, spacing in mm, change): [values of each member at rest]}"""
    results = Path(f"results/{study['name']}")
    spacing = {v["name"]: float(v["spacing"]) for v in study["variants"]}
    out: dict = {}
    for a, variant, ds in records_at_rest(study, results):
        m = measures(ds, [THICKNESS])
        toe = diagnose(ds, THICKNESS)
        key = (a, round(spacing[variant] * 1000, 3), label_of(variant))
        out.setdefault(key, []).append({"q99": m["q99"], "connected": m["connected"], "height": m["height"],
                                        "toe_share": toe["toe_share"], "toe_below_p_min": toe["toe_below_p_min"]})
    return out


def cell(values) -> str:
    v = np.asarray(values)
    return f"{v.mean():.3f}" if v.size == 1 else f"{v.mean():.3f} ± {v.std(ddof=1):.3f} ({v.size})"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("changes", help="studies/runout_toe.yaml")
    ap.add_argument("control", help="studies/runout_convergence.yaml")
    args = ap.parse_args(argv)
    changes = rows_of(load_study(args.changes), lambda v: v.split("_", 1)[1].rsplit("_m", 1)[0])
    control = rows_of(load_study(args.control), lambda v: "default (p_min 100 Pa)")
    keys = sorted(set(changes) | {k for k in control if (k[0], k[1]) in {(a, dx) for a, dx, _ in changes}},
                  key=lambda k: (k[0], -k[1], k[2]))
    print("| a | spacing (mm) | change | runout (q99) | connected front | height | toe share | toe below p_min |")
    print("|---|---|---|---|---|---|---|---|")
    for key in keys:
        runs = changes.get(key) or control.get(key)
        print(f"| {key[0]:g} | {key[1]:g} | {key[2]} | " + " | ".join(cell([r[k] for r in runs]) for k in (
            "q99", "connected", "height", "toe_share", "toe_below_p_min")) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
