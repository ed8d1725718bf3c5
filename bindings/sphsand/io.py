"""Atomic NetCDF output: written to a temporary file beside the target and renamed, so a killed
job never leaves a corrupt or half-written file."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path

import xarray as xr


def _umask_mode() -> int:
    """0666 less the process umask: the mode an ordinary open() would give a new file
    (mkstemp's temporary files are 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


_TEMPORARY_SUFFIX = ".tmp"


def remove_with_temporaries(path: str | Path) -> None:
    """Removes `path` and any temporary file of atomic_target's beside it (a write cut by SIGKILL
    leaves its temporary file behind)."""
    path = Path(path)
    path.unlink(missing_ok=True)
    for stray in path.parent.glob(f".{path.name}.*{_TEMPORARY_SUFFIX}"):
        stray.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_target(path: str | Path):
    """Yields (file descriptor, temporary path) beside `path`; on success the temporary file gets
    the umask's permissions and is renamed onto `path`, on any error it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=_TEMPORARY_SUFFIX, dir=path.parent)
    try:
        yield fd, tmp
        os.chmod(tmp, _umask_mode())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_json(payload, path: str | Path) -> Path:
    """Writes `payload` as indented JSON, atomically (atomic_target)."""
    with atomic_target(path) as (fd, _):
        with os.fdopen(fd, "w") as fh:
            json.dump(payload, fh, indent=1)
    return Path(path)


def write_text(text: str, path: str | Path) -> Path:
    """Writes `text` to `path` atomically (UTF-8)."""
    with atomic_target(path) as (fd, _):
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
    return Path(path)


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    encoding = {}
    for name, var in ds.variables.items():
        if name in ds.coords:
            encoding[name] = {"_FillValue": None}
        elif var.dtype.kind == "f" and var.ndim > 0:
            encoding[name] = {"zlib": True, "complevel": 4, "shuffle": True}
    with atomic_target(path) as (fd, tmp):
        os.close(fd)
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return path


#: the grid dimensions a study's run record had before 0.2.0 (one element each)
GRID_DIMS = ("variant", "aspect_ratio", "e0")


def as_run_record(ds: xr.Dataset) -> xr.Dataset:
    """A run record in its one form: a study's run record written before 0.2.0 had one-element
    `variant`, `aspect_ratio` and `e0` dimensions; they become scalar coordinates, as a study's
    records carry them now. Any other dataset (a study's collapse.nc) is returned as it is."""
    if not str(ds.attrs.get("title", "")).startswith("sphsand run"):
        return ds
    return ds.squeeze([d for d in GRID_DIMS if d in ds.dims and ds.sizes[d] == 1])


def open_record(path: str | Path) -> xr.Dataset:
    """Opens a record fully loaded (the file is closed afterwards); a run record in its one form
    (:func:`as_run_record`), whether `sphsand run` or a study wrote it."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return as_run_record(ds.load())
