"""Where a deposit ends: the runout measures of a collapse (docs/outputs.md, *The runout measures*).

Every measure takes the material's coordinate along the flow axis from the probe's origin (the
back wall), s, its height above the base, z, the particle masses and the spacing dx, and
returns a front position d in metres (the record normalises it to (d - di)/di):

- `connected`: the end of the gap-free run of particles from the back wall (gaps of `gap` dx),
  plus dx/2. The farthest grain still in contact with the mass, as DEM studies measure the
  runout (Kumar 2015); in a continuum it is the tip of a toe one to three particles thick.
- `thickness`: the farthest s where the free surface stands at least h_c above the base: the
  front of the resolved deposit.
- `mass_quantile`: the s with a fraction q of the material's mass beyond it (each particle's
  mass spread over the width dx it stands for).
- `extrapolated`: the free surface between the thicknesses h_c and 2 h_c fitted by a line and
  continued to zero thickness: the end of the deposit the resolved surface points to.

The free surface (`surface_profile`) is taken in columns of width dx from the origin: in each,
the top of the gap-free stack standing on the base (its highest particle + dx/2; 0 where no
particle lies within `gap` dx of the base), so that a particle in flight is not the surface.
"""

from __future__ import annotations

import numpy as np

#: the gap (in spacings) of the connected front and of the surface's stacks, and the wider one
GAP = 3.0
WIDE_GAP = 6.0


def connected_extent(coord: np.ndarray, origin: float, spacing: float, gap_factor: float = GAP) -> float:
    """Distance from `origin` to the end of the gap-free run of `coord` that starts at the origin."""
    c = np.sort(np.asarray(coord) - origin)
    c = c[c >= -spacing]
    if c.size == 0:
        return 0.0
    jumps = np.nonzero(np.diff(c) > gap_factor * spacing)[0]
    end = c[jumps[0]] if jumps.size else c[-1]
    return float(end + 0.5 * spacing)


def surface_profile(s: np.ndarray, z: np.ndarray, dx: float, gap_factor: float = GAP) -> tuple[np.ndarray, np.ndarray]:
    """(centres, heights) of the free surface in columns of width dx from s = 0 to the farthest
    particle: the top of each column's stack on the base (0 for a column without one)."""
    s, z = np.asarray(s, float), np.asarray(z, float)
    ahead = s >= 0.0
    s, z = s[ahead], z[ahead]
    if s.size == 0:
        return np.zeros(0), np.zeros(0)
    column = np.floor(s / dx).astype(np.int64)
    order = np.lexsort((z, column))
    column, z = column[order], z[order]
    n_columns = int(column[-1]) + 1
    heights = np.zeros(n_columns)
    starts = np.flatnonzero(np.r_[True, np.diff(column) > 0])
    ends = np.r_[starts[1:], column.size]
    for first, last in zip(starts, ends):
        stack = z[first:last]
        if stack[0] > gap_factor * dx:  # nothing stands on the base here
            continue
        jumps = np.flatnonzero(np.diff(stack) > gap_factor * dx)
        top = stack[jumps[0]] if jumps.size else stack[-1]
        heights[column[first]] = top + 0.5 * dx
    return (np.arange(n_columns) + 0.5) * dx, heights


def _crossing(centres: np.ndarray, heights: np.ndarray, level: float) -> float:
    """The farthest s where the surface (linear between column centres, falling to 0 one column
    beyond the last) is at `level`: 0 when it never reaches it."""
    above = np.flatnonzero(heights >= level)
    if above.size == 0:
        return 0.0
    k = int(above[-1])
    h_next = heights[k + 1] if k + 1 < heights.size else 0.0
    step = centres[1] - centres[0] if centres.size > 1 else 2.0 * centres[0]
    share = (heights[k] - level) / (heights[k] - h_next) if heights[k] > h_next else 0.0
    return float(centres[k] + min(1.0, max(0.0, share)) * step)


def thickness_front(s, z, dx: float, thickness: float) -> float:
    """The farthest s where the free surface stands at least `thickness` above the base (m)."""
    centres, heights = surface_profile(s, z, dx)
    return _crossing(centres, heights, thickness) if centres.size else 0.0


def mass_quantile_front(s, mass, dx: float, beyond: float) -> float:
    """The s with the share `beyond` of the mass ahead of it, each particle's mass spread evenly
    over [s - dx/2, s + dx/2] (exact for a filled lattice)."""
    s, mass = np.asarray(s, float), np.broadcast_to(np.asarray(mass, float), np.shape(s))
    if s.size == 0:
        return 0.0
    total = float(mass.sum())

    def share_ahead(x: float) -> float:
        return float(np.sum(mass * np.clip((s + 0.5 * dx - x) / dx, 0.0, 1.0))) / total

    lo, hi = float(s.min()) - dx, float(s.max()) + dx
    for _ in range(64):  # bisection to round-off of the interval
        mid = 0.5 * (lo + hi)
        if share_ahead(mid) > beyond:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-12 * max(1.0, abs(hi)):
            break
    return 0.5 * (lo + hi)


def extrapolated_front(s, z, dx: float, thickness: float) -> float:
    """The free surface between `thickness` and twice it, fitted by a line (least squares over
    the two crossings and the columns between them) and continued to zero thickness (m). Where
    the surface does not fall between the two (a deposit thinner than twice `thickness`), the
    thickness front."""
    centres, heights = surface_profile(s, z, dx)
    if centres.size == 0:
        return 0.0
    x_low, x_high = _crossing(centres, heights, thickness), _crossing(centres, heights, 2.0 * thickness)
    if x_high <= 0.0 or x_low <= x_high:
        return x_low
    between = (centres > x_high) & (centres < x_low) & (heights >= thickness) & (heights <= 2.0 * thickness)
    xs = np.r_[x_high, centres[between], x_low]
    hs = np.r_[2.0 * thickness, heights[between], thickness]
    slope, intercept = np.polyfit(xs, hs, 1)
    if slope >= 0.0:
        return x_low
    return float(max(x_low, -intercept / slope))
