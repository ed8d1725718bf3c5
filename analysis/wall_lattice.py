"""The columns of docs/validation.md, *Wall dummies on the lattice*: one run per aspect ratio of
the column template at one spacing (e0 = 0.95, cfl 0.8, one thread), its final runout by the
1 % front and by the connected front, and its height, as a Markdown table.

    python -m analysis.wall_lattice [--spacing 0.005] [--aspect-ratios 0.5 1 1.5 3 7] [--records DIR]

With --records the runs' records are written to DIR (a_<a>.nc), to compare with another engine's.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sphsand import run


def column(a: float, spacing: float) -> dict:
    return {"scene": "column", "spacing": spacing, "column": {"aspect_ratio": a}, "numerics": {"cfl": 0.8},
            "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": 0.95}}}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--spacing", type=float, default=0.005)
    parser.add_argument("--aspect-ratios", type=float, nargs="+", default=[0.5, 1.0, 1.5, 3.0, 7.0])
    parser.add_argument("--records", type=Path, default=None)
    args = parser.parse_args(argv)
    print("| a | runout_q99 | runout_connected | height | stop |")
    print("|---|---|---|---|---|")
    for a in args.aspect_ratios:
        out = args.records / f"a_{a:g}.nc" if args.records else None
        ds = run(column(a, args.spacing), out=out, threads=1)
        print(f"| {a:g} | {float(ds.runout_q99_final):.3f} | {float(ds.runout_connected_final):.3f} | "
              f"{float(ds.height_final):.3f} | {ds.attrs['stop_reason']} |", flush=True)


if __name__ == "__main__":
    main()
