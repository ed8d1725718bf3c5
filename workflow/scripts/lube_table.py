"""Snakemake job: deviation of the final runout and height from the Lube et al. (2005) laws."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository: analysis/
from analysis.lube import deviation_table  # noqa: E402
from sphsand import io  # noqa: E402

deviation_table(io.open_record(snakemake.input[0])).to_csv(snakemake.output[0], index=False)  # noqa: F821
