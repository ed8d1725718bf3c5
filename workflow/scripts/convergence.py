"""Snakemake job: the convergence table and the Pareto plot of a study with variants."""
import logging
from pathlib import Path

import matplotlib
import xarray as xr

matplotlib.use("Agg")
from sphsand.paper.convergence import pareto_plot, table  # noqa: E402
from sphsand.study import load_study, reference_variant  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,  # noqa: F821
                    format="%(asctime)s %(levelname)s %(message)s")
study = load_study(snakemake.config)  # noqa: F821
ds = xr.open_dataset(snakemake.input[0]).load()  # noqa: F821
df = table(ds, lambda a: reference_variant(study, a))
tmp = Path(snakemake.output.table + ".tmp")  # noqa: F821
df.to_csv(tmp, index=False, float_format="%.5g")
tmp.replace(snakemake.output.table)  # noqa: F821
pareto_plot(df, snakemake.output.figure)  # noqa: F821
logging.info("convergence table:\n%s", df.to_string())
