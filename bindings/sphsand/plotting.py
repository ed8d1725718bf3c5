"""Figures and ParaView export of run records.

plot_snapshot: particles of a snapshot coloured by the deviatoric plastic strain (as in Yin et
al. 2018, Figs. 6 and 10), with the free surface (the upper envelope of the particles).
export_vtk: one VTK XML UnstructuredGrid (.vtu) point cloud per snapshot, written by meshio,
plus a ParaView collection (.pvd) that indexes them in time.
"""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree

import numpy as np


def free_surface(x: np.ndarray, z: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Upper envelope: the highest particle (plus dx/2) in each column of width dx."""
    bins = np.floor((x - x.min()) / spacing).astype(int)
    top = np.full(bins.max() + 1, -np.inf)
    np.maximum.at(top, bins, z)
    xs = x.min() + (np.arange(top.size) + 0.5) * spacing
    keep = np.isfinite(top)
    return xs[keep], top[keep] + 0.5 * spacing


def plot_snapshot(ds, index: int = -1, ax=None, field: str = "deviatoric_plastic_strain", vmax=None):
    """Draws snapshot `index` of any run record (`sphsand run`'s or a study's), coloured by `field`."""
    import json

    import matplotlib.pyplot as plt

    from .io import as_run_record

    ds = as_run_record(ds)

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3.5))
    spacing = json.loads(ds.attrs["scene"])["spacing"]
    pos = ds["position"].isel(snapshot=index).values
    x, z = pos[:, 0], pos[:, -1]
    values = ds[field].isel(snapshot=index).values if field in ds else np.zeros(len(x))
    scale = 100.0 if field == "deviatoric_plastic_strain" else 1.0
    size = 4.0
    sc = ax.scatter(x, z, c=scale * values, s=size, cmap="viridis", vmin=0,
                    vmax=vmax if vmax is not None else np.percentile(scale * values, 98) or 1.0, linewidths=0)
    xs, zs = free_surface(x, z, spacing)
    ax.plot(xs, zs, color="k", lw=0.8, label="free surface")
    ax.set_aspect("equal")
    ax.set(xlabel="x (m)", ylabel="z (m)", title=f"t/tc = {float(ds['snapshot_t'].isel(snapshot=index)):.2f}")
    label = "deviatoric plastic strain (%)" if field == "deviatoric_plastic_strain" else field
    ax.figure.colorbar(sc, ax=ax, label=label, shrink=0.8)
    return ax


def export_vtk(ds, directory: str | Path, stem: str = "snapshot") -> Path:
    """Writes <stem>_<k>.vtu per snapshot and <stem>.pvd (a ParaView time series) of any run
    record (`sphsand run`'s or a study's) into `directory`, which appears whole or not at all
    (written beside it and renamed; an existing one is replaced); returns the .pvd path. Point
    data: velocity, p, q, void_ratio, deviatoric_plastic_strain (those the record has)."""
    import shutil
    import tempfile

    import meshio

    from .io import as_run_record

    ds = as_run_record(ds)
    target = Path(directory)
    target.parent.mkdir(parents=True, exist_ok=True)
    directory = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        pvd = _write_vtu_series(ds, directory, stem, meshio)
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
            target.rename(old / target.name)
            directory.rename(target)
            shutil.rmtree(old)
        else:
            directory.rename(target)
    except BaseException:
        shutil.rmtree(directory, ignore_errors=True)
        raise
    return target / pvd.name


def _write_vtu_series(ds, directory: Path, stem: str, meshio) -> Path:
    collection = ElementTree.Element("VTKFile", type="Collection", version="0.1")
    files = ElementTree.SubElement(collection, "Collection")
    tc = float(ds["tc"])
    for k in range(ds.sizes["snapshot"]):
        snap = ds.isel(snapshot=k)
        pos = snap["position"].values
        points = np.zeros((pos.shape[0], 3))
        points[:, : pos.shape[1]] = pos
        data = {}
        for name in ("velocity", "p", "q", "void_ratio", "deviatoric_plastic_strain"):
            if name in snap:
                v = snap[name].values
                if v.ndim == 2:
                    full = np.zeros((v.shape[0], 3))
                    full[:, : v.shape[1]] = v
                    v = full
                data[name] = v
        mesh = meshio.Mesh(points, [("vertex", np.arange(len(points)).reshape(-1, 1))], point_data=data)
        name = f"{stem}_{k:04d}.vtu"
        meshio.write(directory / name, mesh, file_format="vtu")
        ElementTree.SubElement(files, "DataSet", timestep=f"{float(snap['snapshot_t']) * tc:.9g}", part="0", file=name)
    pvd = directory / f"{stem}.pvd"
    ElementTree.ElementTree(collection).write(pvd, xml_declaration=True, encoding="utf-8")
    return pvd
