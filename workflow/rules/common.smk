# Study loading: sphsand.study.load_study validates the study against the study schema and
# every grid point's scene against the scene schema, and names the key and what is allowed;
# an invalid study stops the workflow before any job runs or any file is written.
import os

from snakemake.exceptions import WorkflowError

import sphsand
from sphsand import ConfigError
from sphsand.study import load_study, point_label

try:
    STUDY = load_study(config, schema=os.path.join(workflow.basedir, "workflow/schemas/study.schema.yaml"))
except ConfigError as exc:
    raise WorkflowError(f"invalid study: {exc}") from None
RESULTS = f"results/{STUDY['name']}"
POINTS = {point_label(a, e): (a, e) for a in STUDY["grid"]["aspect_ratio"] for e in STUDY["grid"]["e0"]}
ENGINE = f"{sphsand._core.version}+{sphsand._core.git_revision}"
