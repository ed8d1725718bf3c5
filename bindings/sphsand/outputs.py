"""The output variables of a run record and of a study's collapse.nc, in one table.

Each :class:`Variable` says its name, units and long name (the record's CF attributes), its
kind (a time series on `t`, a final value, a per-run scalar, a per-particle snapshot field) and
how a study carries it: on collapse.nc's common t axis, onto the grid (a final value, with an
ensemble's statistics and a ladder's limit), or not at all. The probes compute the values, the
record (:mod:`sphsand.record`) and the combination (:mod:`sphsand.study.collapse`) read their
names and attributes here, and docs/outputs.md's table of the run record is written from it
(``python -m sphsand.outputs``; a test keeps the two the same).

A new output is one entry here and the probe that computes it.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import _core
from .fronts import GAP, WIDE_GAP


@dataclass(frozen=True)
class Variable:
    name: str
    units: str
    long_name: str
    kind: str  #: "series" (dims t), "final" (at rest), "scalar" (per run), "snapshot" (per particle)
    study: str = "none"  #: in collapse.nc: "t_axis" (the common t axis), "grid" (per grid point) or "none"
    what: str = ""  #: the docs' description where the long name does not say it all
    vector: bool = False  #: a snapshot field with a component per coordinate

    @property
    def dims(self) -> str:
        dims = {"series": "t", "final": "", "scalar": "", "snapshot": "snapshot, particle"}[self.kind]
        return dims + (", component" if self.vector else "")


#: {name: long name} of the runout measures, each (d - di)/di of its front d (docs/outputs.md)
RUNOUT_MEASURES = {
    "runout_connected": f"normalized runout of the connected front (gaps of {GAP:g} spacings)",
    "runout_connected_wide": f"normalized runout of the connected front (gaps of {WIDE_GAP:g} spacings)",
    "runout_thickness": "normalized runout of the front at the deposit thickness h_c",
    "runout_q99": "normalized runout of the front with 1 % of the mass beyond it",
    "runout_q995": "normalized runout of the front with 0.5 % of the mass beyond it",
    "runout_extrapolated": "normalized runout of the free surface between h_c and 2 h_c extrapolated to zero thickness",
}
#: the measure recorded as `runout` (and `front`): the one that converges in the spacing and holds
#: against round-off (docs/validation.md, *The runout: which measure converges*)
PRIMARY_RUNOUT = "runout_q99"

_COLLAPSE = "templates, or a custom scene with `probe`"
_SERIES = [
    Variable("runout", "1", f"normalized runout (d - di)/di of the primary front ({PRIMARY_RUNOUT})", "series",
             "t_axis", f"(d - di)/di of the primary front ({_COLLAPSE})"),
    Variable("height", "1", "normalized deposit height h/di", "series", "t_axis", f"h/di ({_COLLAPSE})"),
    *(Variable(name, "1", long_name, "series", "t_axis") for name, long_name in RUNOUT_MEASURES.items()),
    Variable("front", "m", "flow front position d from the back wall (the primary front)", "series"),
    Variable("top", "m", "deposit height h above the base", "series"),
    Variable("kinetic_energy", "J", "kinetic energy of the material (per metre of thickness in 2D)", "series", "t_axis"),
    Variable("potential_energy", "J", "gravitational potential energy -sum m g.x", "series",
             what="gravitational potential energy -sum m g.x (per metre of thickness in 2D)"),
    *(Variable(f"work_{term}", "J", description, "series") for term, description in _core.ledger_terms.items()),
]
#: the series whose last value the record keeps as `<name>_final`, onto the grid of a study
FINAL_OF = ("runout", "height", *RUNOUT_MEASURES)
_BY_NAME = {v.name: v for v in _SERIES}
_FINALS = [Variable(f"{name}_final", "1", f"final {_BY_NAME[name].long_name}", "final", "grid")
           for name in FINAL_OF]
_SCALARS = [Variable("tc", "s", "characteristic time sqrt(hi/g)", "scalar", "grid")]
_SNAPSHOTS = [
    Variable("position", "m", "particle position", "snapshot", vector=True),
    Variable("velocity", "m s-1", "particle velocity", "snapshot", vector=True),
    Variable("p", "Pa", "mean effective stress p' (compression positive)", "snapshot"),
    Variable("q", "Pa", "deviatoric stress q", "snapshot"),
    Variable("void_ratio", "1", "void ratio e", "snapshot", what="void ratio e (SIMSAND)"),
    Variable("deviatoric_plastic_strain", "1", "deviatoric plastic strain eps_d^p", "snapshot",
             what="deviatoric plastic strain eps_d^p (SIMSAND, Drucker-Prager)"),
]
VARIABLES = {v.name: v for v in (*_SERIES, *_FINALS, *_SCALARS, *_SNAPSHOTS)}


def of_kind(kind: str) -> list[Variable]:
    return [v for v in VARIABLES.values() if v.kind == kind]


def attrs(name: str) -> dict:
    """The CF attributes of a variable; a name the table does not hold (a model's own state
    variable in a snapshot) gets its name as long name and units 1."""
    v = VARIABLES.get(name)
    return {"units": v.units, "long_name": v.long_name} if v else {"units": "1", "long_name": name}


def on_t_axis() -> tuple[str, ...]:
    """The series collapse.nc carries on its common t axis."""
    return tuple(v.name for v in of_kind("series") if v.study == "t_axis")


def finals() -> tuple[str, ...]:
    """The final values a record keeps and a study puts onto its grid (each with an ensemble's
    mean, std, min and max and a ladder's limit)."""
    return tuple(v.name for v in of_kind("final"))


def markdown() -> str:
    """docs/outputs.md's table of the run record's variables."""
    rows = ["| variable | dims | units | what | in collapse.nc |", "|---|---|---|---|---|"]
    where = {"t_axis": "on the common t axis", "grid": "per grid point", "none": ""}
    for v in VARIABLES.values():
        rows.append(f"| `{v.name}` | {v.dims} | {v.units} | {v.what or v.long_name} | {where[v.study]} |")
    return "\n".join(rows) + "\n"


BEGIN = "<!-- the table below is written by `python -m sphsand.outputs docs/outputs.md` -->"
END = "<!-- end of the written table -->"


def write_docs(path) -> None:
    """Replaces the table between BEGIN and END in `path` with :func:`markdown`."""
    from pathlib import Path

    text = Path(path).read_text()
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    Path(path).write_text(f"{head}{BEGIN}\n{markdown()}{END}{tail}")


if __name__ == "__main__":
    import sys

    if len(sys.argv) > 1:
        write_docs(sys.argv[1])
    else:
        print(markdown(), end="")
