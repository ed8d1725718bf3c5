"""Snakemake job: combine the per-run records; report failed grid points with their reason;
write the report's landing page; remove the points' checkpoints, now that their records are taken."""
import logging

from sphsand import io
from sphsand.study import landing
from sphsand.study import combine, failures, load_study, remove_checkpoints

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(message)s")
study = load_study(snakemake.config)  # noqa: F821
ds = combine(snakemake.input, snakemake.output[0], study)  # noqa: F821
for line in failures(ds):
    logging.error("failed grid point: %s", line)
    print(f"sphsand study {study['name']}: failed grid point {line}")
io.write_text(landing.text(study, ds, failures(ds)), snakemake.output.landing)  # noqa: F821
remove_checkpoints(snakemake.params.results, snakemake.input)  # noqa: F821
