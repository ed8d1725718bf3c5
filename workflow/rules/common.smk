# Study loading: sphsand.study.load_study validates the study against the study schema and
# every grid point's scene against the scene schema, and names the key and what is allowed;
# an invalid study stops the workflow before any job runs or any file is written.
import os

from snakemake.exceptions import WorkflowError

import sphsand
from sphsand import ConfigError
from sphsand.study import grid_points, job_priorities, ladder, ladder_variant, load_study, point_paths, runtime_minutes

try:
    STUDY = load_study(config)  # the package's study schema, the one `sphsand status` uses
except ConfigError as exc:
    raise WorkflowError(f"invalid study: {exc}") from None
RESULTS = f"results/{STUDY['name']}"
POINTS = grid_points(STUDY)  # {label: (a, e0, variant or None)}
POINT_FILES = point_paths(RESULTS, "{point}")  # wildcard patterns: record, checkpoint, benchmark, log
RUNS = expand(POINT_FILES["record"], point=sorted(POINTS))
LADDER = ladder(STUDY)
VARIANTS = bool(STUDY.get("variants")) and not LADDER  # a ladder's rungs are variants of spacing only
# the runs the deposit figures draw: on a ladder, its finest rung
FIGURE_RUNS = expand(POINT_FILES["record"], point=sorted(
    p for p, (a, e0, v) in POINTS.items() if not LADDER or v == ladder_variant(LADDER[-1])))
PRIORITY = job_priorities(STUDY)  # coarse rungs first, then the longest runs first
# the engine's identity (a hash of its sources and build options): a new engine reruns the grid,
# a commit that touches no engine source does not
ENGINE = sphsand._core.engine_identity
