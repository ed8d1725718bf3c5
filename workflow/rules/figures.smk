# The paper's figures from the data (Yin et al. 2018, Figs. 10-14).
rule fig11:
    input:
        f"{RESULTS}/collapse.nc",
    output:
        report(f"{RESULTS}/figures/fig11_final_runout_height.png", category="Figures", subcategory="Final state", caption="../report/fig11.rst"),
    log:
        f"{RESULTS}/logs/fig11.log",
    script:
        "../scripts/figures.py"


rule fig13_14:
    input:
        f"{RESULTS}/collapse.nc",
    output:
        report(f"{RESULTS}/figures/fig13_14_time_series.png", category="Figures", subcategory="In time", caption="../report/fig13_14.rst"),
    log:
        f"{RESULTS}/logs/fig13_14.log",
    script:
        "../scripts/figures.py"


rule fig12:
    input:
        FIGURE_RUNS,
    output:
        report(f"{RESULTS}/figures/fig12_final_deposits.png", category="Figures", subcategory="Final state", caption="../report/fig12.rst"),
    log:
        f"{RESULTS}/logs/fig12.log",
    script:
        "../scripts/figures.py"


rule fig10:
    input:
        FIGURE_RUNS,
    output:
        report(f"{RESULTS}/figures/fig10_plastic_strain.png", category="Figures", subcategory="Final state", caption="../report/fig10.rst"),
    log:
        f"{RESULTS}/logs/fig10.log",
    script:
        "../scripts/figures.py"


rule fig5:
    input:
        FIGURE_RUNS,
    output:
        report(f"{RESULTS}/figures/fig5_channel.png", category="Figures", subcategory="Final state", caption="../report/fig5.rst"),
    log:
        f"{RESULTS}/logs/fig5.log",
    script:
        "../scripts/figures.py"
