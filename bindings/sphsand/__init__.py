"""sphsand: SPH simulation of granular collapse with the SIMSAND critical-state sand model.

The engine is C++ (`sphsand._core`); this package validates scenes (`config`, `resolve`),
builds the collapse experiments (`scenes`), runs them (`runner`) and records them (`record`,
`io`). The material-point driver is `sphsand.element`.
"""

from importlib.metadata import PackageNotFoundError, version

try:  # the version is written once, in pyproject.toml
    __version__ = version("sphsand")
except PackageNotFoundError:  # a source tree on sys.path without an install
    __version__ = "unknown"

from . import _core  # noqa: E402
from .config import ConfigError, load  # noqa: E402
from .resolve import resolve  # noqa: E402
from .simulation import Simulation  # noqa: E402


def run(scene, out=None, progress=None, threads=None, checkpoint=None):
    """Runs a scene to rest or t_end; returns the record (xarray Dataset), written atomically to
    `out` (NetCDF) when given. With `checkpoint` (a path) the run is checkpointed and resumed
    from a matching checkpoint (see :mod:`sphsand.checkpoint`), which is removed at the end."""
    from pathlib import Path

    from . import io, record, runner

    outcome = runner.run(scene, progress=progress, threads=threads, checkpoint=checkpoint)
    ds = record.build(outcome)
    if out is not None:
        io.write_netcdf(ds, out)
    if checkpoint is not None:
        Path(checkpoint).unlink(missing_ok=True)
    return ds


__all__ = ["ConfigError", "Simulation", "load", "resolve", "run", "__version__"]
