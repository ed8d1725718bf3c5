"""Command line: ``python -m sphsand run SCENE.yaml --out run.nc``; ``python -m sphsand status
STUDY.yaml`` for where a study's runs stand.

Exit status: 0 run finished, 1 the run failed a guard (the record is written, marked failed),
2 the scene is invalid (nothing is written), 143 terminated by SIGTERM (a checkpoint is written;
the same command resumes from it). A run killed outright (SIGKILL) resumes from its last
periodic checkpoint.
"""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path


def _progress(every_seconds: float = 5.0):
    log = logging.getLogger("sphsand")
    last = [0.0]

    def report(steps: int, t: float) -> None:
        now = time.monotonic()
        if now - last[0] >= every_seconds:
            last[0] = now
            log.info("step %d, t = %.4f s", steps, t)

    return report


def _status(study_path: str, results: str | None) -> int:
    from . import ConfigError
    from .study import load_study, status

    try:
        study = load_study(study_path)
    except ConfigError as exc:
        print(f"sphsand: invalid study: {exc}", file=sys.stderr)
        return 2
    rows = status(study, results or f"results/{study['name']}")
    for r in rows:
        if r["state"] == "done":
            detail = (f"{r['steps']:>8} steps {r['wall_time']:>9.0f} s  runout {r['runout']:.3f}  "
                      f"height {r['height']:.3f}  ({r['stop_reason']})")
            if "cpu_time" in r:
                detail += (f"  cpu {r['cpu_time']:.0f} s of {r['piece_wall_time']:.0f} s"
                           f"{' (last piece)' if r['resumed'] else ''}")
        elif r["state"] == "checkpointed":
            detail = f"{r['steps']:>8} steps {r['wall_time']:>9.0f} s  at t = {r['time']:.3f} s"
        else:
            detail = ""
        print(f"{r['point']:<28} {r['state']:<13} {detail}".rstrip())
    done = [r for r in rows if r["state"] == "done"]
    started = [r for r in rows if r["state"] == "checkpointed"]
    print(f"{len(done)} of {len(rows)} done ({sum(r['wall_time'] for r in done):.0f} s of run wall time), "
          f"{len(started)} checkpointed ({sum(r['wall_time'] for r in started):.0f} s so far)")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="sphsand", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run a scene and write its NetCDF record")
    p_run.add_argument("scene", help="scene YAML file")
    p_run.add_argument("--out", required=True, help="NetCDF record to write (atomically)")
    p_run.add_argument("--threads", type=int, default=None, help="OpenMP threads (default: scene / environment)")
    p_run.add_argument("--checkpoint", default=None,
                       help="checkpoint file (default: OUT.checkpoint.npz); resumed from when it matches the scene")
    p_run.add_argument("--checkpoint-interval", type=float, default=None,
                       help="wall-clock seconds between checkpoints (default: the scene's run.checkpoint_interval)")
    p_run.add_argument("--no-checkpoint", action="store_true", help="neither write nor resume a checkpoint")
    p_run.add_argument("--quiet", action="store_true")
    p_check = sub.add_parser("check", help="validate a scene and print the resolved config")
    p_check.add_argument("scene")
    p_status = sub.add_parser("status", help="where a study's runs stand: done, checkpointed or pending")
    p_status.add_argument("study", help="study YAML file")
    p_status.add_argument("--results", default=None, help="the study's results folder (default: results/<name>)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING if getattr(args, "quiet", False) else logging.INFO,
                        format="%(asctime)s %(levelname)s %(message)s", stream=sys.stderr)

    from . import ConfigError, io, record, resolve, runner

    if args.command == "status":
        return _status(args.study, args.results)

    try:
        scene = resolve(args.scene)
    except ConfigError as exc:
        print(f"sphsand: invalid scene: {exc}", file=sys.stderr)
        return 2
    if args.command == "check":
        import json

        print(json.dumps(scene.config, indent=2, sort_keys=True))
        return 0
    checkpoint = None if args.no_checkpoint else (args.checkpoint or f"{args.out}.checkpoint.npz")
    runner.terminate_on_sigterm()
    try:
        outcome = runner.run(scene, progress=_progress(), threads=args.threads, checkpoint=checkpoint,
                             checkpoint_interval=args.checkpoint_interval)
    except runner.Terminated as exc:
        print(f"sphsand: {exc}; run again to resume from {checkpoint}", file=sys.stderr)
        return 143
    except ConfigError as exc:  # found when the engine is built (e.g. a fixed time step above the stable one)
        print(f"sphsand: invalid scene: {exc}", file=sys.stderr)
        return 2
    io.write_netcdf(record.build(outcome), args.out)
    if checkpoint:
        Path(checkpoint).unlink(missing_ok=True)
    logging.getLogger("sphsand").info(
        "%s: %s after %d steps, %.1f s wall", args.out, outcome.stop_reason, outcome.sim.steps, outcome.wall_time)
    if outcome.failed:
        print(f"sphsand: run failed: {outcome.error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
