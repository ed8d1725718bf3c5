# Study loading: the study schema (snakemake's validate in the Snakefile) and then
# sphsand.study.load_study, which validates every grid point's scene with the scene schema.
import sphsand
from sphsand.study import load_study, point_label

STUDY = load_study(config)
RESULTS = f"results/{STUDY['name']}"
POINTS = {point_label(a, e): (a, e) for a in STUDY["grid"]["aspect_ratio"] for e in STUDY["grid"]["e0"]}
ENGINE = f"{sphsand._core.version}+{sphsand._core.git_revision}"
