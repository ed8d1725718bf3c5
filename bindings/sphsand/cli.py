"""The sphsand command line: run a scene, check it, print a template, plot a record, see where a study stands.

    sphsand run SCENE.yaml --out run.nc
    sphsand check SCENE.yaml
    sphsand template column [--aspect-ratio 2] [--spacing 0.005] [--e0 0.85] [--custom]
    sphsand plot run.nc [--out run.png]
    sphsand export run.nc --vtk DIR
    sphsand status STUDY.yaml
"""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path


def _status(study_path: str, results: str | None, brief: bool = False) -> int:
    """Where a study's runs stand (sphsand.study.status); exit 1 when a point failed."""
    from .config import ConfigError
    from .study.spec import load_study
    from .study.status import results_folder, status, summary

    try:
        study = load_study(study_path)
    except ConfigError as exc:
        print(f"sphsand: invalid study: {exc}", file=sys.stderr)
        return 2
    folder = results_folder(study, study_path, results)
    if not folder.is_dir():
        print(f"sphsand: no results of study {study['name']} at {folder} (every point pending); "
              "pass --results DIR where they are", file=sys.stderr)
    rows = status(study, folder)
    for r in rows if not brief else []:
        if r["state"] in ("done", "failed"):
            detail = f"{r['steps']:>8} steps {r['wall_time']:>9.0f} s  "
            detail += (f"runout {r['runout']:.3f}  height {r['height']:.3f}  ({r['stop_reason']})"
                       if r["state"] == "done" else r["error"])
            if "cpu_time" in r:
                detail += (f"  cpu {r['cpu_time']:.0f} s of {r['piece_wall_time']:.0f} s"
                           f"{' (last piece)' if r['resumed'] else ''}")
        elif r["state"] in ("checkpointed", "running"):
            detail = (f"{r.get('steps', 0):>8} steps {r.get('wall_time', 0.0):>9.0f} s"
                      + (f"  at t = {r['time']:.3f} s" if "time" in r else "")
                      + f"  about {r['left']:.0f} s left (estimate)")
        else:
            detail = f"about {r['estimate']:.0f} s (estimate)"
        print(f"{r['point']:<28} {r['state']:<13} {detail}".rstrip())
    print(f"study {study['name']} ({folder}): {summary(rows)}")
    return 1 if any(r["state"] == "failed" for r in rows) else 0


def _cost_lines(scene, sim) -> str:
    """What `check` says a run will cost: particles, the first time step, the expected steps and
    wall time on one thread (sphsand.cost, with the range measured runs fell in)."""
    from . import cost, templates

    config = scene.config
    run = config["run"]
    lines = [f"# {sim.n_material} material particles ({scene.dimension}D), first time step {sim.dt:.3g} s, "
             f"t_end {run['t_end']:g} s"]
    if templates.of_scene(config) is not None:
        est = cost.estimate(config, float(config["numerics"]["cfl"]))
        low, high = cost.MEASURED_OVER_ESTIMATE
        threads = int(config["numerics"].get("threads", 0) or 1)
        wall = cost.wall_seconds(est["core_seconds"], threads)
        lines.append(f"# expected: about {est['steps']:,} steps to rest (measured runs: 0.82-1.15x), "
                     f"{wall:.0f} s of wall time on {threads} thread(s) ({low * wall:.0f}-{high * wall:.0f} s: "
                     "the range measured runs fell in; sphsand.cost)")
    else:
        lines.append(f"# at most about {run['t_end'] / sim.dt:,.0f} steps at the first time step "
                     "(a custom scene has no cost model; it stops earlier at rest)")
    return "\n".join(lines)


def _template(args) -> int:
    """Prints a template scene with every default it sets (or, --custom, the custom scene it
    expands into: bodies, walls, domain, initial stress and probe)."""
    import yaml

    from . import templates
    from .config import ConfigError
    from .resolve import resolve
    from .materials import resolve_material
    from .scenes import as_custom

    block = templates.get(args.kind).cli_block(args.aspect_ratio)
    raw = {"scene": args.kind, "spacing": args.spacing, args.kind: block,
           "material": {"model": "simsand", "set": "toyoura", "parameters": {"initial_void_ratio": args.e0}}}
    try:
        scene = resolve(raw)
        text = yaml.safe_dump(as_custom(raw) if args.custom else scene.config, sort_keys=False,
                              default_flow_style=None, width=110)
    except ConfigError as exc:
        print(f"sphsand: invalid option: {exc}", file=sys.stderr)
        return 2
    from .record import characteristic_time
    from .templates.layout import OUTPUT_INTERVAL_TC, REST_HOLD_TC, T_END_TC

    print(f"# sphsand {args.kind} template, every default filled in (tc = sqrt(hi/g) = {characteristic_time(scene):.4g} s): "
          f"run.t_end = {T_END_TC:g} tc, output every {OUTPUT_INTERVAL_TC:g} tc, rest hold {REST_HOLD_TC:g} tc;\n"
          f"# initial stress: the K0 state, K0 = {resolve_material(scene.config).at_rest_coefficient:.4g} (Jaky); the walls it builds: "
          + "; ".join(f"{w['name']} {w['condition']}" + (f" mu = {w['friction']:.4g}" if w["condition"] == "coulomb" else "")
                      for w in scene.derived["walls"]) + "\n" + text, end="")
    return 0


def _plot(args) -> int:
    """A quick look at one record: runout and height against t/tc, and the final deposit."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import plot_snapshot
    from .probes import PRIMARY_RUNOUT

    if not Path(args.record).is_file():
        print(f"sphsand: invalid option: {args.record} does not exist", file=sys.stderr)
        return 2
    out = Path(args.out or Path(args.record).with_suffix(".png"))
    from .io import open_record

    with open_record(args.record) as ds:
        if "runout" not in ds:
            print(f"sphsand: {args.record} has no runout series (a scene without a probe)", file=sys.stderr)
            return 2
        fig, (ax_t, ax_d) = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [1, 1.6]})
        ax_t.plot(ds.t, ds.runout, label=f"runout (d - di)/di ({PRIMARY_RUNOUT})")
        ax_t.plot(ds.t, ds.height, label="height h/di")
        ax_t.set(xlabel="t/tc", title=f"{ds.attrs['title']}: {ds.attrs['stop_reason']}")
        ax_t.legend()
        if "snapshot" in ds.dims:
            plot_snapshot(ds, -1, ax=ax_d)
        else:
            ax_d.set_axis_off()
        fig.tight_layout()
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=120)
        plt.close(fig)
    print(out)
    return 0


def _export(args) -> int:
    """A record's snapshots for ParaView: a VTU file per snapshot and a .pvd time series."""
    from .io import open_record
    from .plotting import export_vtk

    if not Path(args.record).is_file():
        print(f"sphsand: invalid option: {args.record} does not exist", file=sys.stderr)
        return 2
    ds = open_record(args.record)
    if "snapshot" not in ds.dims:
        print(f"sphsand: {args.record} has no snapshots (output.snapshots, output.final_snapshot or "
              "output.particles_interval write them)", file=sys.stderr)
        return 2
    try:
        print(export_vtk(ds, args.vtk, stem=Path(args.record).stem))
    except ImportError:
        print("sphsand: VTU files need meshio: install sphsand[vtk] (pip install meshio)", file=sys.stderr)
        return 2
    return 0


EXIT_CODES = """exit status:
  0    the run finished (at rest or at run.t_end; the record says which)
  1    a guard stopped the run (the record is written, marked failed, with the reason)
  2    invalid scene or option (nothing is written)
  130  stopped by Ctrl-C (SIGINT): a checkpoint is written; the same command resumes from it
  143  terminated by SIGTERM: a checkpoint is written; the same command resumes from it
A run killed outright (SIGKILL) resumes from its last periodic checkpoint."""


def _check_options(args) -> str | None:
    """Every option and the output path, before the first step: the problem, or None."""
    if args.threads is not None and args.threads < 1:
        return f"--threads {args.threads}: allowed a whole number >= 1"
    if args.checkpoint_interval is not None and not args.checkpoint_interval > 0:
        return f"--checkpoint-interval {args.checkpoint_interval}: allowed a number of seconds > 0"
    out = Path(args.out)
    if out.is_dir():
        return f"--out {args.out}: is a directory; allowed a file path"
    import os
    import tempfile

    folder = out.absolute().parent
    existing = folder
    while not existing.exists():  # the record's folders are created when it is written
        existing = existing.parent
    if not existing.is_dir():
        return f"--out {args.out}: {existing} is not a folder"
    try:  # the record is written as a temporary file and renamed: probe the folder it goes in
        with tempfile.NamedTemporaryFile(dir=existing, prefix=f".{out.name}.", suffix=".probe"):
            pass
    except OSError as exc:
        return f"--out {args.out}: cannot write in {existing} ({exc.strerror})"
    if out.exists() and not args.overwrite:
        return f"--out {args.out}: exists; allowed: a new path, or --overwrite to replace it"
    if out.exists() and not os.access(out, os.W_OK):
        return f"--out {args.out}: the existing file cannot be replaced"
    return None


def main(argv: list[str] | None = None) -> int:
    from . import templates
    from ._version import __version__

    parser = argparse.ArgumentParser(prog="sphsand", description=__doc__.splitlines()[0],
                                     epilog=EXIT_CODES, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"sphsand {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run a scene and write its NetCDF record", epilog=EXIT_CODES,
                           formatter_class=argparse.RawDescriptionHelpFormatter,
                           description="Run a scene and write its NetCDF record, checkpointing as it goes.")
    p_run.add_argument("scene", help="scene YAML file")
    p_run.add_argument("--out", required=True, help="NetCDF record to write (atomically; missing folders are created)")
    p_run.add_argument("--overwrite", action="store_true", help="replace an existing --out (refused without it)")
    p_run.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: scene / environment)")
    p_run.add_argument("--checkpoint", default=None,
                       help="checkpoint file (default: OUT.checkpoint.npz); resumed from when it matches the scene")
    p_run.add_argument("--checkpoint-interval", type=float, default=None,
                       help="wall-clock seconds between checkpoints (default: the scene's run.checkpoint_interval)")
    p_run.add_argument("--no-checkpoint", action="store_true", help="neither write nor resume a checkpoint")
    p_run.add_argument("--quiet", action="store_true", help="log warnings only (no progress lines)")
    p_check = sub.add_parser("check", help="validate a scene and print the resolved config")
    p_check.add_argument("scene")
    p_template = sub.add_parser("template", help="print a column or channel template with every default it sets",
                                description="Print the scene a template builds, with every default filled in, "
                                            "as YAML to start a scene of one's own from.")
    p_template.add_argument("kind", choices=list(templates.names()))
    p_template.add_argument("--aspect-ratio", type=float, default=1.0, help="a = hi/di (channel: height / 0.2 m)")
    p_template.add_argument("--spacing", type=float, default=0.005, help="particle spacing (m)")
    p_template.add_argument("--e0", type=float, default=0.95, help="SIMSAND initial void ratio")
    p_template.add_argument("--custom", action="store_true",
                            help="print the custom scene it expands into (bodies, walls, domain, initial stress, probe)")
    p_plot = sub.add_parser("plot", help="a quick look at a record: runout and height against t/tc, the final deposit")
    p_plot.add_argument("record", help="NetCDF record of a run")
    p_plot.add_argument("--out", default=None, help="figure to write (default: the record's name with .png)")
    p_export = sub.add_parser("export", help="a record's snapshots for ParaView (VTU files and a .pvd series)")
    p_export.add_argument("record", help="NetCDF record of a run (`sphsand run`'s or a study's)")
    p_export.add_argument("--vtk", required=True, help="folder to write (replaced whole if it exists)")
    p_status = sub.add_parser("status", help="where a study's runs stand: done, failed, running, checkpointed or pending")
    p_status.add_argument("study", help="study YAML file")
    p_status.add_argument("--results", default=None, help="the study's results folder (default: results/<name> "
                          "of the project the study file is in)")
    p_status.add_argument("--brief", action="store_true", help="the summary line only")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING if getattr(args, "quiet", False) else logging.INFO,
                        format="%(asctime)s %(levelname)s %(message)s", stream=sys.stderr)

    from . import runner
    from .config import ConfigError
    from .resolve import resolve
    from .simulation import Simulation

    if args.command == "status":
        return _status(args.study, args.results, args.brief)
    if args.command == "template":
        return _template(args)
    if args.command == "plot":
        return _plot(args)
    if args.command == "export":
        return _export(args)

    try:
        scene = resolve(args.scene)
        engine = Simulation(scene)  # every start-up check of a run, the engine's own included
    except ConfigError as exc:
        print(f"sphsand: invalid scene: {exc}", file=sys.stderr)
        return 2
    if args.command == "run":
        problem = _check_options(args)
        if problem:
            print(f"sphsand: invalid option: {problem}", file=sys.stderr)
            return 2
    if args.command == "check":
        import json

        print(json.dumps(scene.config, indent=2, sort_keys=True))
        print(_cost_lines(scene, engine), file=sys.stderr)
        return 0
    del engine
    checkpoint = None if args.no_checkpoint else (args.checkpoint or f"{args.out}.checkpoint.npz")
    runner.terminate_on_sigterm()
    try:
        outcome, _ = runner.run_and_record(scene, args.out, progress=runner.log_progress(5.0, scene=scene),
                                           threads=args.threads, checkpoint=checkpoint,
                                           checkpoint_interval=args.checkpoint_interval)
    except runner.Terminated as exc:
        print(f"sphsand: {exc}; run again to resume from {checkpoint}", file=sys.stderr)
        return 128 + exc.signum
    except ConfigError as exc:  # found when the engine is built (e.g. a fixed time step above the stable one)
        print(f"sphsand: invalid scene: {exc}", file=sys.stderr)
        return 2
    logging.getLogger("sphsand").info(
        "%s: %s after %d steps, %.1f s wall", args.out, outcome.stop_reason, outcome.sim.steps if outcome.sim else 0, outcome.wall_time)
    if outcome.failed:
        print(f"sphsand: run failed: {outcome.error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
