"""Snakemake job: deviation of the final runout and height from the Lube et al. (2005) laws."""
from sphsand import io
from sphsand.paper.deviation import deviation_table

deviation_table(io.open_record(snakemake.input[0])).to_csv(snakemake.output[0], index=False)  # noqa: F821
