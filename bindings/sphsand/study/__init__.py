"""Studies: a grid of aspect ratio a x initial void ratio e0 over one scene template
(docs/studies.md), each concern a module:

- :mod:`.spec`: the study's specification (load and validate, grid, variants, ladder, ensemble,
  the scene of a grid point);
- :mod:`.schedule`: the cost of a point's job and the scheduler's priorities;
- :mod:`.execute`: one grid point run into its record; :mod:`.status`: where a study stands;
- :mod:`.collapse`: the records combined into collapse.nc, with :mod:`.ensemble` (the members'
  statistics) and the ladder's limits; :mod:`.landing`: the report's first page.

The names below are the ones the workflow, the analysis and the command line use.
"""

from .collapse import COMBINED_SERIES, combine, failed_points, failures, finest
from .execute import point_paths, point_record, record_point, remove_checkpoints, run_point
from .schedule import estimated_core_seconds, estimated_wall_seconds, job_priorities, runtime_minutes
from .spec import (GRID_AXES, GRID_DIMS, dotted_axes, ensemble_size, figure_points, grid_points, grid_scene,
                   ladder, ladder_variant, load_study, member_variant, members, point_label, reference_variant,
                   set_dotted, spacing_variants, study_schema, variant_names)

__all__ = ["COMBINED_SERIES", "GRID_AXES", "GRID_DIMS", "combine", "dotted_axes", "ensemble_size",
           "estimated_core_seconds", "estimated_wall_seconds", "failed_points", "failures", "figure_points",
           "finest", "grid_points", "grid_scene", "job_priorities", "ladder", "ladder_variant", "load_study",
           "member_variant", "members", "point_label", "point_paths", "point_record", "record_point",
           "reference_variant", "remove_checkpoints", "run_point", "runtime_minutes", "set_dotted",
           "spacing_variants", "study_schema", "variant_names"]
