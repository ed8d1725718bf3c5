import json
import sphsand.study

# One job per grid point. The engine's identity is a param, so a new engine reruns the grid.
rule simulate:
    output:
        POINT_FILES["record"],
    params:
        engine=ENGINE,
        checkpoint=lambda wc: point_paths(RESULTS, wc.point)["checkpoint"],
        scene=lambda wc: json.dumps(sphsand.study.grid_scene(STUDY, *POINTS[wc.point]), sort_keys=True),
    threads: STUDY["threads"]
    priority: lambda wc: PRIORITY[wc.point]
    resources:
        mem_mb=STUDY["mem_mb"],
        runtime=lambda wc: runtime_minutes(STUDY, *POINTS[wc.point]),
    benchmark:
        POINT_FILES["benchmark"]
    log:
        POINT_FILES["log"],
    script:
        "../scripts/simulate.py"
