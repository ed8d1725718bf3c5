"""Snakemake job: one of the paper's figures, chosen by the rule name."""
import matplotlib

matplotlib.use("Agg")
from sphsand.paper import figures  # noqa: E402

getattr(figures, snakemake.rule)(list(snakemake.input), snakemake.output[0])  # noqa: F821
