import json
import sphsand.study

# One job per grid point. The engine version is a param, so a new engine reruns the grid.
rule simulate:
    output:
        f"{RESULTS}/runs/{{point}}.nc",
    params:
        engine=ENGINE,
        checkpoint=lambda wc: f"{RESULTS}/checkpoints/{wc.point}.npz",
        scene=lambda wc: json.dumps(sphsand.study.grid_scene(STUDY, *POINTS[wc.point]), sort_keys=True),
    threads: STUDY["threads"]
    resources:
        mem_mb=STUDY["mem_mb"],
        runtime=STUDY["runtime"],
    benchmark:
        f"{RESULTS}/benchmarks/{{point}}.tsv"
    log:
        f"{RESULTS}/logs/{{point}}.log",
    script:
        "../scripts/simulate.py"
