# Study loading: sphsand.study.load_study validates the study against the study schema and
# every grid point's scene against the scene schema, and names the key and what is allowed;
# an invalid study stops the workflow before any job runs or any file is written.
import os

from snakemake.exceptions import WorkflowError

import sphsand
from sphsand import ConfigError
from sphsand.study import grid_points, load_study, point_paths

try:
    STUDY = load_study(config, schema=os.path.join(workflow.basedir, "workflow/schemas/study.schema.yaml"))
except ConfigError as exc:
    raise WorkflowError(f"invalid study: {exc}") from None
RESULTS = f"results/{STUDY['name']}"
POINTS = grid_points(STUDY)  # {label: (a, e0, variant or None)}
POINT_FILES = point_paths(RESULTS, "{point}")  # wildcard patterns: record, checkpoint, benchmark, log
RUNS = expand(POINT_FILES["record"], point=sorted(POINTS))
VARIANTS = bool(STUDY.get("variants"))
ENGINE = f"{sphsand._core.version}+{sphsand._core.git_revision}"
