"""The limit of a result as the particle spacing goes to zero, from a spacing ladder.

Richardson extrapolation with the grid convergence index of Roache (1994, J. Fluids Eng.
116:405; 1998, *Verification and Validation in Computational Science and Engineering*): the
result is modelled as f(dx) = f_0 + C dx^p over the three finest rungs dx_1 > dx_2 > dx_3. The
observed order p solves

    (f_1 - f_2) / (f_2 - f_3) = (dx_1^p - dx_2^p) / (dx_2^p - dx_3^p)

(for a constant refinement ratio r it is ln((f_1 - f_2)/(f_2 - f_3)) / ln r), the limit is
f_0 = f_3 + (f_3 - f_2) / (r_23^p - 1) with r_23 = dx_2 / dx_3, and the error of the finest run
is the grid convergence index F_s |f_3 - f_2| / (r_23^p - 1), F_s = 1.25. The estimate means
something only in the asymptotic range: the ladder must converge monotonically (f_1 - f_2 and
f_2 - f_3 of one sign) and the observed order must be plausible for the
scheme (ORDER_RANGE). Otherwise no limit is given and the flag says why. With two rungs the
order is assumed (first, the order of SPH's boundary and free-surface errors) and the safety
factor is 3, as Roache prescribes for two grids; the flag says so.

Rungs that are ensemble means (sphsand.study.ensemble) come with standard errors. Where both
differences of the three finest means are within RESOLVED standard errors of the difference,
the ladder cannot see the discretisation error under the round-off: no order is observed, and
the limit is the finest mean with the error max(|f_3 - f_2|, RESOLVED se_23) (se_23 the standard
error of f_3 - f_2), flag within_ensemble_spread: converged as far as the ensemble can tell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SAFETY_FACTOR = 1.25  # three or more rungs (Roache)
SAFETY_FACTOR_TWO_RUNGS = 3.0
ASSUMED_ORDER = 1.0
ORDER_RANGE = (0.5, 4.0)  # observed orders outside this band are not taken as asymptotic

FLAGS = {0: "asymptotic", 1: "non_monotone", 2: "order_out_of_range", 3: "two_rungs_assumed_order",
         4: "missing_run", 5: "converged_to_round_off", 6: "within_ensemble_spread"}
#: rungs whose means differ by at most this many standard errors of the difference are not told apart
RESOLVED = 2.0


@dataclass(frozen=True)
class Estimate:
    limit: float
    error: float
    order: float
    flag: int

    @property
    def meaning(self) -> str:
        return FLAGS[self.flag]


def _order(dx: np.ndarray, f: np.ndarray) -> float:
    """The observed order p of three rungs (dx decreasing) with monotone differences."""
    ratio = (f[0] - f[1]) / (f[1] - f[2])
    r12, r23 = dx[0] / dx[1], dx[1] / dx[2]
    if math.isclose(r12, r23, rel_tol=1e-12):
        return math.log(ratio) / math.log(r23)

    def residual(p: float) -> float:  # (dx1^p - dx2^p) / (dx2^p - dx3^p) - ratio, scaled by dx3^p
        return (r12 ** p * r23 ** p - r23 ** p) / (r23 ** p - 1.0) - ratio

    lo, hi = 1e-6, 20.0
    if residual(lo) * residual(hi) > 0:
        return float("nan")
    for _ in range(200):  # bisection: the left side grows monotonically with p
        mid = 0.5 * (lo + hi)
        if residual(lo) * residual(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def extrapolate(spacings, values, standard_errors=None) -> Estimate:
    """The limit, error and observed order of `values` over `spacings` (any order; the three
    finest rungs are used), with a flag (FLAGS). `standard_errors`: of each value, when the
    values are ensemble means (NaN or None where not known)."""
    dx = np.asarray(spacings, dtype=float)
    f = np.asarray(values, dtype=float)
    se = np.full(f.shape, np.nan) if standard_errors is None else np.asarray(standard_errors, dtype=float)
    order = np.argsort(-dx)
    dx, f, se = dx[order], f[order], se[order]
    if dx.size < 2 or not np.all(np.isfinite(f)):
        return Estimate(float("nan"), float("nan"), float("nan"), 4)
    if np.any(np.diff(dx) >= 0):
        raise ValueError(f"spacings {list(spacings)}: allowed distinct positive spacings")
    if dx.size == 2:
        r = dx[0] / dx[1]
        denom = r ** ASSUMED_ORDER - 1.0
        return Estimate(float(f[1] + (f[1] - f[0]) / denom),
                        float(SAFETY_FACTOR_TWO_RUNGS * abs(f[1] - f[0]) / denom), ASSUMED_ORDER, 3)
    dx, f, se = dx[-3:], f[-3:], se[-3:]
    d12, d23 = f[0] - f[1], f[1] - f[2]
    se12, se23 = math.hypot(se[0], se[1]), math.hypot(se[1], se[2])
    if np.isfinite(se12) and np.isfinite(se23) and abs(d12) <= RESOLVED * se12 and abs(d23) <= RESOLVED * se23:
        return Estimate(float(f[2]), float(max(abs(d23), RESOLVED * se23)), float("nan"), 6)
    scale = max(abs(f[2]), 1e-300)
    if abs(d23) <= 1e-12 * scale and abs(d12) <= 1e-12 * scale:
        return Estimate(float(f[2]), 0.0, float("nan"), 5)
    if d12 * d23 <= 0:  # the ladder turns back: not converging monotonically
        return Estimate(float("nan"), float("nan"), float("nan"), 1)
    p = _order(dx, f)
    if not (ORDER_RANGE[0] <= p <= ORDER_RANGE[1]):  # nan too: no order fits the three rungs
        return Estimate(float("nan"), float("nan"), float(p), 2)
    denom = (dx[1] / dx[2]) ** p - 1.0
    return Estimate(float(f[2] + (f[2] - f[1]) / denom), float(SAFETY_FACTOR * abs(f[2] - f[1]) / denom),
                    float(p), 0)
