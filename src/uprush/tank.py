"""Wave tank of Shadloo et al. (Fig. 1): piston, constant-depth section, plane beach.

Coordinates: x along the tank from the back wall (x = 0), z up from the floor,
y across (3-D only, 0 <= y <= W).  From left to right:

* back wall at x = 0 and the piston at rest at x = x_p = dx;
* the constant-depth section of length l1 from the piston to the beach toe x_t;
* the plane beach of slope beta rising from the toe to the tank height z_top,
  projected length l2 = z_top / tan(beta); the still-water shoreline is at
  x_s = x_t + D / tan(beta).

Rules for the sizes not given by the case:

* l1 = S + L/2 (rounded up to whole spacings): the paddle covers the stroke S and
  the solitary wave's rear tail, half the effective wave length
  L = 2 arccosh(sqrt(20)) / k behind the crest (where eta = H/20), has left the
  paddle by the time the crest reaches the toe, so the whole wave has formed.
* z_top = D + 1.5 R + 4 dx, with R from the run-up law (Eq. 18), so the run-up
  cannot overtop the beach.

Fluid particles sit on a square lattice of spacing dx, half a spacing from every
wall, with hydrostatic density; wall particles (Monaghan & Kajtar 2009) are laid
at spacing dx / beta_w along floor, beach, back wall, piston and, in 3-D, the two
side walls.
"""

from dataclasses import dataclass

import numpy as np

from . import eos
from .wavemaker import Goring


def runup_law(H_over_D: float, beta_deg: float) -> float:
    """Synolakis (1987) run-up law, Eq. 18: R/D = 2.831 sqrt(cot beta) (H/D)^(5/4)."""
    return 2.831 * np.sqrt(1.0 / np.tan(np.radians(beta_deg))) * H_over_D**1.25


def auto_l1(H: float, D: float, g: float = 9.81) -> float:
    """Constant-depth length S + L/2 (see module docstring)."""
    wave = Goring(H, D, g)
    return wave.stroke + np.arccosh(np.sqrt(20.0)) / wave.k


def auto_height(H: float, D: float, beta_deg: float, dx: float) -> float:
    """Tank height D + 1.5 R_law + 4 dx."""
    return D + 1.5 * runup_law(H / D, beta_deg) * D + 4.0 * dx


@dataclass
class Tank:
    """Geometry and initial particles of the tank."""

    dim: int
    dx: float
    D: float
    beta_deg: float
    width: float
    l1: float
    height: float
    x_piston: float
    fluid_pos: np.ndarray
    fluid_rho: np.ndarray
    wall_pos: np.ndarray
    wall_is_piston: np.ndarray

    @property
    def tan_beta(self) -> float:
        return float(np.tan(np.radians(self.beta_deg)))

    @property
    def x_toe(self) -> float:
        return self.x_piston + self.l1

    @property
    def x_end(self) -> float:
        return self.x_toe + self.height / self.tan_beta

    @property
    def x_shore(self) -> float:
        return self.x_toe + self.D / self.tan_beta

    @property
    def l2(self) -> float:
        return self.x_end - self.x_toe

    def bed(self, x):
        """Bed elevation z_b(x)."""
        return np.maximum(0.0, (np.asarray(x) - self.x_toe) * self.tan_beta)

    @property
    def bounds(self):
        """Box (lo, hi) that holds every particle the tank can have."""
        hi_y = self.width if self.dim == 3 else 0.0
        return np.array([0.0, 0.0, 0.0]), np.array([self.x_end, hi_y, self.height])


def _segment(a, b, ds):
    """Points from a to b (inclusive) at spacing <= ds, in the x-z plane."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / ds - 1e-9)))
    s = np.linspace(0.0, 1.0, n + 1)[:, None]
    return a + s * (b - a)


def _extrude(xz, dim, width, ds):
    """Lift x-z points to 3-D: y = 0 in 2-D, rows 0..W at spacing <= ds in 3-D."""
    if dim == 2:
        return np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]])
    ny = max(1, int(np.ceil(width / ds - 1e-9)))
    ys = np.linspace(0.0, width, ny + 1)
    out = np.empty((len(xz) * len(ys), 3))
    out[:, 0] = np.tile(xz[:, 0], len(ys))
    out[:, 1] = np.repeat(ys, len(xz))
    out[:, 2] = np.tile(xz[:, 1], len(ys))
    return out


def build_tank(
    *, dim, dx, D, H, beta_deg, width=0.4, l1=None, height=None, wall_ratio=1.0, rho0=1000.0, c0, g=9.81
) -> Tank:
    """Lay out walls and fluid for the case (see the module docstring for the rules)."""
    if l1 is None:
        l1 = auto_l1(H, D, g)
    l1 = np.ceil(l1 / dx) * dx
    if height is None:
        height = auto_height(H, D, beta_deg, dx)
    tb = np.tan(np.radians(beta_deg))
    xp = dx
    xt = xp + l1
    xe = xt + height / tb
    ds = dx / wall_ratio

    floor = _segment((0.0, 0.0), (xt, 0.0), ds)
    beach = _segment((xt, 0.0), (xe, height), ds)[1:]
    back = _segment((0.0, 0.0), (0.0, height), ds)[1:]
    piston = _segment((xp, 0.0), (xp, height), ds)[1:]
    fixed = [_extrude(np.vstack([floor, beach, back]), dim, width, ds)]
    if dim == 3:
        # side walls: a grid over the wetted x-z region, at y = 0 and y = W
        nxs = int(np.ceil(xe / ds))
        nzs = int(np.ceil(height / ds))
        gx, gz = np.meshgrid(np.linspace(0, xe, nxs + 1), np.linspace(0, height, nzs + 1)[1:], indexing="ij")
        gx, gz = gx.ravel(), gz.ravel()
        keep = gz > np.maximum(0.0, (gx - xt) * tb) + 0.5 * ds
        for y in (0.0, width):
            fixed.append(np.column_stack([gx[keep], np.full(keep.sum(), y), gz[keep]]))
    piston3 = _extrude(piston, dim, width, ds)
    wall_pos = np.vstack(fixed + [piston3])
    is_piston = np.zeros(len(wall_pos), dtype=bool)
    is_piston[-len(piston3):] = True

    # fluid lattice
    xs = xp + 0.5 * dx + dx * np.arange(int(np.ceil((xe - xp) / dx)))
    zs = 0.5 * dx + dx * np.arange(int(np.floor(D / dx)))
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    X, Z = X.ravel(), Z.ravel()
    cb, sb = np.cos(np.radians(beta_deg)), np.sin(np.radians(beta_deg))
    above_beach = (X <= xt) | (Z * cb - (X - xt) * sb >= 0.5 * dx - 1e-12)
    keep = above_beach & (Z < D)
    xz = np.column_stack([X[keep], Z[keep]])
    if dim == 2:
        fluid = np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]])
    else:
        ys = 0.5 * dx + dx * np.arange(int(np.floor(width / dx)))
        fluid = np.empty((len(xz) * len(ys), 3))
        fluid[:, 0] = np.tile(xz[:, 0], len(ys))
        fluid[:, 1] = np.repeat(ys, len(xz))
        fluid[:, 2] = np.tile(xz[:, 1], len(ys))
    b = eos.tait_b(rho0, c0)
    rho = eos.density(rho0 * g * (D - fluid[:, 2]), rho0, b)
    return Tank(dim, dx, D, beta_deg, width, float(l1), float(height), xp, fluid, rho, wall_pos, is_piston)
