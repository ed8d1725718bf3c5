"""Snakemake job: the paper's qualitative claims measured on the study, and the per-column measures."""
from sphsand import io
from sphsand.paper.claims import claims, column_measures

ds = io.open_record(snakemake.input[0])  # noqa: F821
claims(ds).to_csv(snakemake.output.claims, index=False)  # noqa: F821
column_measures(ds).to_csv(snakemake.output.measures, index=False)  # noqa: F821
