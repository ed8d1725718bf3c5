# Study loading: sphsand.study.load_study validates the study against the study schema and
# every grid point's scene against the scene schema, and names the key and what is allowed;
# an invalid study stops the workflow before any job runs or any file is written.
import os

from snakemake.exceptions import WorkflowError

import sphsand
from sphsand import ConfigError, templates
from sphsand.study import figure_points, grid_points, job_priorities, ladder, load_study, point_paths, runtime_minutes

try:
    STUDY = load_study(config)  # the package's study schema, the one `sphsand status` uses
except ConfigError as exc:
    raise WorkflowError(f"invalid study: {exc}") from None
RESULTS = f"results/{STUDY['name']}"
POINTS = grid_points(STUDY)  # {label: (a, e0, variant or None)}
POINT_FILES = point_paths(RESULTS, "{point}")  # wildcard patterns: record, checkpoint, benchmark, log
RUNS = expand(POINT_FILES["record"], point=sorted(POINTS))
LADDER = ladder(STUDY)
# a ladder's rungs and an ensemble's members are variants the study makes, not the user's
VARIANTS = bool(STUDY.get("variants")) and "resolution" not in STUDY
# the runs the deposit figures draw: on a ladder its finest rung, in an ensemble member 0
FIGURE_RUNS = expand(POINT_FILES["record"], point=figure_points(STUDY))
PRIORITY = job_priorities(STUDY)  # members in turn, coarse rungs first, then the longest runs first
# the engine's identity (a hash of its sources and build options): a new engine reruns the grid,
# a commit that touches no engine source does not
ENGINE = sphsand._core.engine_identity
