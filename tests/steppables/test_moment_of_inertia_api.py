"""MomentOfInertia seen from Python (PluginDemos/MomentOfInertia): cell.ecc, cell.lX/lY/lZ and
``momentOfInertiaPlugin.getSemiaxes(cell)`` as CompuCell3D's plugin defines them, checked against
the eigen-decomposition of the cell's pixel coordinates (numpy), not against the code's own formula."""
import math

import numpy as np
import pytest

from steppables import SteppableBasePy, run_steppables
from tests.steppables.stp_helpers import small_sim, tracked_plugins


class Ellipse(SteppableBasePy):
    """Draws one elliptic cell (semi-axes a along x, b along y) in start() and records what Python sees."""

    def __init__(self, a, b):
        SteppableBasePy.__init__(self, frequency=1)
        self.a, self.b, self.seen = a, b, {}

    def start(self):
        self.cell_field[:, :, 0] = None
        cell = self.new_cell(1)
        cx, cy = self.dim.x / 2.0, self.dim.y / 2.0
        for x in range(self.dim.x):
            for y in range(self.dim.y):
                if (x - cx) ** 2 / self.a ** 2 + (y - cy) ** 2 / self.b ** 2 < 1:
                    self.cell_field[x, y, 0] = cell
        self.seen = dict(ecc=cell.ecc, lX=cell.lX, lY=cell.lY, lZ=cell.lZ, V=cell.volume,
                         axes=None if self.momentOfInertiaPlugin is None else self.momentOfInertiaPlugin.getSemiaxes(cell),
                         xy=np.argwhere(self.cell_field_ids() == cell.id))

    def cell_field_ids(self):
        return self._session.sim.lattice.field.reshape(self.dim.z, self.dim.y, self.dim.x)[0].T


def _plane_eigen(xy):
    """CompuCell3D's 2D tensor (Ixx = Σ(y−ȳ)², Iyy = Σ(x−x̄)², Ixy = −Σ(x−x̄)(y−ȳ)) and its eigenvalues."""
    d = xy - xy.mean(axis=0)
    ixx, iyy, ixy = (d[:, 1] ** 2).sum(), (d[:, 0] ** 2).sum(), -(d[:, 0] * d[:, 1]).sum()
    lmin, lmax = np.linalg.eigvalsh(np.array([[ixx, ixy], [ixy, iyy]]))
    return ixx, iyy, ixy, lmin, lmax


@pytest.mark.parametrize("a, b", [(9.0, 4.0), (4.0, 8.5)])
def test_eccentricity_orientation_and_semiaxes_follow_the_plane_tensor(a, b):
    s = Ellipse(a, b)
    run_steppables(small_sim(dims=(24, 24, 1), n_cells=0, **tracked_plugins()), [s], steps=0)
    ixx, iyy, ixy, lmin, lmax = _plane_eigen(s.seen["xy"].astype(float))
    V = s.seen["V"]
    assert V == len(s.seen["xy"]) > 20
    f32 = lambda v: float(np.float32(v))                        # noqa: E731  CellG's float members
    assert s.seen["ecc"] == pytest.approx(f32(math.sqrt(1 - lmin / lmax)), rel=1e-6)
    # the orientation vector (Ixy, λmax − Ixx) is an eigenvector of λmax
    vec = np.array([s.seen["lX"], s.seen["lY"]])
    assert vec == pytest.approx([f32(ixy), f32(lmax - ixx)], rel=1e-5, abs=1e-3)
    tensor = np.array([[ixx, ixy], [ixy, iyy]])
    assert tensor @ vec == pytest.approx(lmax * vec, rel=1e-4, abs=1e-2)
    assert s.seen["lZ"] == 0.0
    minor, zero, major = s.seen["axes"]
    assert zero == 0.0
    assert (minor, major) == pytest.approx((2 * math.sqrt(lmin / V), 2 * math.sqrt(lmax / V)), rel=1e-9)
    # an ellipse of semi-axes a, b: 2·sqrt(λ/V) recovers them up to pixelation
    assert major == pytest.approx(max(a, b), rel=0.08) and minor == pytest.approx(min(a, b), rel=0.08)


def test_without_the_plugin_orientation_stays_zero_as_in_compucell3d():
    s = Ellipse(9.0, 4.0)
    run_steppables(small_sim(dims=(24, 24, 1), n_cells=0), [s], steps=0)
    assert s.seen["axes"] is None                               # momentOfInertiaPlugin is None
    assert (s.seen["ecc"], s.seen["lX"], s.seen["lY"], s.seen["lZ"]) == (0.0, 0.0, 0.0, 0.0)
