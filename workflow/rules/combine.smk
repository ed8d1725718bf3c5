# All grid points into results/<study>/collapse.nc (aspect_ratio, e0, t = t/tc), with the
# per-run metadata and the Lube et al. (2005) predictions; failed points are listed, not dropped.
# The points' checkpoints (their finished states, kept by the jobs) go once the records are taken.
rule combine:
    input:
        RUNS,
    params:
        results=RESULTS,
    output:
        report(f"{RESULTS}/collapse.nc", category="Data", subcategory="The grid", caption="../report/collapse.rst"),
        landing=f"{RESULTS}/landing.rst",
    log:
        f"{RESULTS}/logs/combine.log",
    script:
        "../scripts/combine.py"


rule lube_table:
    input:
        f"{RESULTS}/collapse.nc",
    output:
        report(f"{RESULTS}/lube_deviation.csv", category="Tables", subcategory="Against Lube et al. (2005)", caption="../report/lube_table.rst"),
    log:
        f"{RESULTS}/logs/lube_table.log",
    script:
        "../scripts/lube_table.py"


# Studies with variants (studies/convergence.yaml): each variant's final runout and height against
# the reference variant's, with the wall time; the Pareto plot of deviation against wall time.
rule convergence:
    input:
        f"{RESULTS}/collapse.nc",
    output:
        table=report(f"{RESULTS}/convergence.csv", category="Tables", subcategory="Speed and accuracy", caption="../report/convergence.rst"),
        figure=report(f"{RESULTS}/figures/pareto.png", category="Figures", subcategory="Speed and accuracy", caption="../report/pareto.rst"),
    log:
        f"{RESULTS}/logs/convergence.log",
    script:
        "../scripts/convergence.py"


# The qualitative claims of Yin et al. (2018) about their grid, one by one (sphsand.paper.claims):
# what each says, the criterion it is judged on, what the study measured, how many slices meet it.
rule paper_claims:
    input:
        f"{RESULTS}/collapse.nc",
    output:
        claims=report(f"{RESULTS}/paper_claims.csv", category="Tables", subcategory="The paper's claims", caption="../report/paper_claims.rst"),
        measures=report(f"{RESULTS}/column_measures.csv", category="Tables", subcategory="The paper's claims", caption="../report/column_measures.rst"),
    log:
        f"{RESULTS}/logs/paper_claims.log",
    script:
        "../scripts/paper_claims.py"
