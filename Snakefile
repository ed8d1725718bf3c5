# sphsand study pipeline. Select a study with --configfile studies/<name>.yaml (make study
# STUDY=<name>); the default is studies/quick.yaml.
from snakemake.utils import min_version

min_version("9.0")


if not config:  # no --configfile: the default study (a default configfile would leak its keys)

    configfile: "studies/quick.yaml"


include: "workflow/rules/common.smk"


# the report's landing page: the study, its spacing, its expected error and its failures
# (written with collapse.nc by the combine step, sphsand.study.landing)
report: os.path.abspath(f"{RESULTS}/landing.rst")


include: "workflow/rules/simulate.smk"
include: "workflow/rules/combine.smk"
include: "workflow/rules/figures.smk"


rule all:
    input:
        [f"{RESULTS}/collapse.nc", f"{RESULTS}/convergence.csv", f"{RESULTS}/figures/pareto.png"]
        if VARIANTS
        else [
            f"{RESULTS}/collapse.nc",
            f"{RESULTS}/lube_deviation.csv",
            f"{RESULTS}/paper_claims.csv",
            f"{RESULTS}/figures/fig13_14_time_series.png",
            f"{RESULTS}/figures/fig12_final_deposits.png",
            f"{RESULTS}/figures/fig10_plastic_strain.png",
            # the paper's figure of the template's final values (Fig. 11 of the column, Fig. 5 of the channel)
            f"{RESULTS}/figures/{templates.get(STUDY['scene']['scene']).FINAL_FIGURE}.png",
        ],
