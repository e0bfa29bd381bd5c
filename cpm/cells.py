"""Cell table: a structure of arrays indexed by cell id.

Row 0 is Medium (type 0, never alive, never read for parameters).  Three 2-D arrays
hold everything the kernels read or write, so one tuple ``(ci, cf, cp)`` carries the
whole table into numba code and growing the table never changes a kernel's type:

- ``ci`` int64  : integer state (type, cluster, volume, surface, raw coordinate and
  second-moment sums).  Exact accumulators: every write goes through the kernel's
  ``set_pixel``; recomputation from the lattice must give identical numbers.
- ``cf`` float64: CompuCell3D's centre-of-mass numerators ``xCM, yCM, zCM`` (exact
  integer sums on NoFlux axes, CompuCell3D's shifted floating sum on periodic axes,
  cc3d-semantics §5.2) and double-precision per-cell parameters (fluctAmpl, the
  LengthConstraint values, lambdaMotility and biasVecX/Y/Z).
- ``cp`` float32: the per-cell parameters CompuCell3D stores as ``float``
  (targetVolume, lambdaVolume, targetSurface, lambdaSurface, lambdaVecX/Y/Z).

Ids grow monotonically as in CompuCell3D; a destroyed cell keeps its row with
``ALIVE = 0``.
"""
from __future__ import annotations

import numpy as np

# ---- ci (int64) columns
TYPE, CLUSTER, ALIVE, VOLUME, SURFACE = 0, 1, 2, 3, 4
SX, SY, SZ = 5, 6, 7                  # raw coordinate sums (no periodic unwrapping)
SXX, SYY, SZZ, SXY, SXZ, SYZ = 8, 9, 10, 11, 12, 13   # raw second moments (MomentOfInertia)
CONN_ON = 14                          # ConnectivityGlobal per-cell switch
NI = 15

# ---- cf (float64) columns
XCM, YCM, ZCM = 0, 1, 2               # CompuCell3D xCM/yCM/zCM (sums); COM = xCM / volume
FLUCT = 3                             # fluctAmpl; < 0 means unset
LEN_LAMBDA, LEN_TARGET, LEN_MINOR = 4, 5, 6
LAMBDA_MOTILITY = 7                   # CellG lambdaMotility (ImplicitMotility by cell id)
BIAS_VEC_X, BIAS_VEC_Y, BIAS_VEC_Z = 8, 9, 10   # CellG biasVecX/Y/Z; a new cell has (1, 0, 0)
NF = 11

# ---- cp (float32) columns
TARGET_VOLUME, LAMBDA_VOLUME, TARGET_SURFACE, LAMBDA_SURFACE = 0, 1, 2, 3
LAMBDA_VEC_X, LAMBDA_VEC_Y, LAMBDA_VEC_Z = 4, 5, 6
NP = 7


class CellTable:
    """Owns the arrays; hands out ids.  Kernels only ever see ``arrays()``."""

    def __init__(self, capacity: int = 64):
        capacity = max(int(capacity), 2)
        self.ci = np.zeros((capacity, NI), dtype=np.int64)
        self.cf = np.zeros((capacity, NF), dtype=np.float64)
        self.cp = np.zeros((capacity, NP), dtype=np.float32)
        self.cf[:, FLUCT] = -1.0
        self.next_id = 1            # smallest id never used
        self.next_cluster = 1       # automatic cluster counter (PIF plain format, new cells)

    # ------------------------------------------------------------------ storage
    @property
    def capacity(self) -> int:
        return self.ci.shape[0]

    def arrays(self):
        return self.ci, self.cf, self.cp

    def _ensure(self, cell_id: int) -> None:
        cap = self.capacity
        if cell_id < cap:
            return
        new_cap = max(cap * 2, cell_id + 1)
        ci = np.zeros((new_cap, NI), dtype=np.int64)
        cf = np.zeros((new_cap, NF), dtype=np.float64)
        cp = np.zeros((new_cap, NP), dtype=np.float32)
        cf[:, FLUCT] = -1.0
        ci[:cap] = self.ci
        cf[:cap] = self.cf
        cp[:cap] = self.cp
        self.ci, self.cf, self.cp = ci, cf, cp

    # ------------------------------------------------------------------ ids
    def create(self, type_id: int, cell_id: int | None = None, cluster_id: int | None = None) -> int:
        """Create an empty (volume 0) cell.  ``cell_id`` None → next id.

        CompuCell3D's PIF rule (§6.5) is applied by the caller through ``pif_id``.
        """
        if cell_id is None:
            cell_id = self.next_id
        if cell_id <= 0:
            raise ValueError(f"cell id must be >= 1, got {cell_id}")
        self._ensure(cell_id)
        if self.ci[cell_id, ALIVE]:
            raise ValueError(f"cell id {cell_id} is already in use")
        self.ci[cell_id, :] = 0
        self.cf[cell_id, :] = 0.0
        self.cf[cell_id, FLUCT] = -1.0
        self.cf[cell_id, BIAS_VEC_X] = 1.0       # CompuCell3D's CellG() sets biasVecX = 1
        self.cp[cell_id, :] = 0.0
        self.ci[cell_id, TYPE] = type_id
        self.ci[cell_id, ALIVE] = 1
        if cluster_id is None:
            cluster_id = self.next_cluster
        self.ci[cell_id, CLUSTER] = cluster_id
        self.next_cluster = max(self.next_cluster, cluster_id + 1)
        self.next_id = max(self.next_id, cell_id + 1)
        return cell_id

    def pif_id(self, requested: int) -> int:
        """CompuCell3D's PIF id rule: the requested id if it is new or free, else the next free id."""
        if requested >= self.next_id:
            return requested
        if requested >= 1 and not self.ci[requested, ALIVE]:
            return requested
        return self.next_id

    def alive_ids(self) -> np.ndarray:
        n = self.next_id
        return np.nonzero(self.ci[:n, ALIVE])[0]

    def created_ids(self) -> np.ndarray:
        """Every id ever created, dead ones included (energy totals count a dead cell at V = 0)."""
        return np.arange(1, self.next_id)[self.ci[1:self.next_id, TYPE] >= 0]

    def is_alive(self, cell_id: int) -> bool:
        return 0 < cell_id < self.capacity and bool(self.ci[cell_id, ALIVE])

    def __len__(self) -> int:
        return int(self.ci[: self.next_id, ALIVE].sum())
