"""The Lube et al. (2005, Phys. Rev. E 72:041301) collapse laws with their stated ranges (the
deviation of a study from them: :mod:`sphsand.paper.deviation`).

runout (d - di)/di = 1.2 a for a < 1.8 and 1.9 a^(2/3) for a > 2.8 (transition in between);
height h/di = a for a < 1.15 (summit undisturbed) and a^(2/5) above.
"""

from __future__ import annotations

import numpy as np


def lube_runout(a: float) -> float:
    """Lube et al. (2005): (d - di)/di = 1.2 a (a < 1.8), 1.9 a^(2/3) (a > 2.8), linear between."""
    if a <= 1.8:
        return 1.2 * a
    if a >= 2.8:
        return 1.9 * a ** (2 / 3)
    lo, hi = 1.2 * 1.8, 1.9 * 2.8 ** (2 / 3)
    return lo + (hi - lo) * (a - 1.8) / 1.0


def lube_height(a: float) -> float:
    """Lube et al. (2005): h/di = a (a < 1.15), a^(2/5) (a > 1.15)."""
    return a if a <= 1.15 else a ** 0.4


RUNOUT_RANGES = {"linear": (0.0, 1.8), "transition": (1.8, 2.8), "power": (2.8, np.inf)}
HEIGHT_RANGES = {"linear": (0.0, 1.15), "power": (1.15, np.inf)}


def regime(a: float, ranges: dict) -> str:
    return next(k for k, (lo, hi) in ranges.items() if lo <= a < hi)
