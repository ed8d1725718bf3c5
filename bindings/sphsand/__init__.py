"""sphsand: SPH simulation of granular collapse with the SIMSAND critical-state sand model.

The engine is C++ (`sphsand._core`); this package validates scenes (`config`, `resolve`),
builds the collapse experiments (`scenes`), runs them (`runner`) and records them (`record`,
`io`). The material-point driver is `sphsand.element`.
"""

from . import _core
from ._version import __version__
from .config import ConfigError, load
from .resolve import resolve
from .simulation import Simulation


def run(scene, out=None, progress=None, threads=None, checkpoint=None):
    """Runs a scene to rest or t_end; returns the record (xarray Dataset), written atomically to
    `out` (NetCDF) when given. With `checkpoint` (a path) the run is checkpointed and resumed
    from a matching checkpoint (see :mod:`sphsand.checkpoint`), which is removed at the end.
    `progress`: a callback (:mod:`sphsand.progress`), or True for a progress bar (tqdm)."""
    from . import progress as progress_mod, runner
    from .resolve import ResolvedScene

    if progress is True:
        scene = scene if isinstance(scene, ResolvedScene) else resolve(scene)
        with progress_mod.Bar(scene) as bar:
            return run(scene, out, bar, threads, checkpoint)
    return runner.run_and_record(scene, out, progress=progress, threads=threads, checkpoint=checkpoint)[1]


__all__ = ["ConfigError", "Simulation", "load", "resolve", "run", "__version__"]
