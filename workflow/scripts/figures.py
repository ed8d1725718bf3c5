"""Snakemake job: one of the paper's figures, chosen by the rule name."""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository: analysis/
from analysis import figures  # noqa: E402

getattr(figures, snakemake.rule)(list(snakemake.input), snakemake.output[0])  # noqa: F821
