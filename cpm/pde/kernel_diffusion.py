"""KernelDiffusionSolver: CompuCell3D's diffusion by convolution with a Gaussian kernel.

What CompuCell3D 4.8's ``KernelDiffusionSolver.cpp`` does, in float32 as there:

* Per field, with ``K = <Kernel>`` (a neighbour order), ``g = <CoarseGrainFactor>`` (default 1)
  and the offsets of CompuCell3D's neighbour shells 1..K (its order): weights
  ``w_0 = 1``, ``w_n = exp(−(|offset_n|·g)² / (4·ld²))`` with ``ld = sqrtf(D)`` (the exponential in
  double, stored as float), normalised by their float sum, then multiplied by ``exp(−k)`` when the
  decay constant k > 0.  The convolution therefore conserves mass on a periodic lattice when
  k = 0 (CompuCell3D's own requirement: "works only with full periodic boundary conditions").
* One step per MCS (after the secretion, which is FlexibleDiffusionSolverFE's, unscaled): on the
  coarse lattice of ``dims // g`` points, each coarse point P (lattice site P·g) gets
  ``c(P·g)·w_0 + Σ_n c((P + offset_n)·g)·w_n`` over the neighbours that exist (wrapped on
  periodic Potts axes, dropped beyond NoFlux ones: mass leaves there), and the value is written
  to every site of its g × g (× g) block.  A field with D = k = 0 is left alone.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from cpm.kernels.jit import OPTIONS as OPT
from cpm.neighbors import neighbor_index, offsets as neighbor_offsets
from cpm.pde.flexible_fe import FlexibleDiffusionSolverFE


@njit(**OPT)
def convolve(c, out, off, w, g, per, nx, ny, nz):
    NX = nx + 2
    NY = ny + 2
    cx = max(nx // g, 1)
    cy = max(ny // g, 1)
    cz = max(nz // g, 1)
    gx = g if nx > 1 else 1
    gy = g if ny > 1 else 1
    gz = g if nz > 1 else 1
    for z in range(cz):
        for y in range(cy):
            for x in range(cx):
                px = x * g
                py = y * g
                pz = z * g
                v = c[(px + 1) + NX * ((py + 1) + NY * (pz + 1))] * w[0]
                for m in range(off.shape[0]):
                    q = neighbor_index(x, y, z, off[m, 0], off[m, 1], off[m, 2], cx, cy, cz, per[0], per[1], per[2])
                    if q < 0:
                        continue
                    qx = q % cx
                    qy = (q // cx) % cy
                    qz = q // (cx * cy)
                    v += c[(qx * g + 1) + NX * ((qy * g + 1) + NY * (qz * g + 1))] * w[m + 1]
                for bz in range(pz, pz + gz):
                    for by in range(py, py + gy):
                        for bx in range(px, px + gx):
                            out[(bx + 1) + NX * ((by + 1) + NY * (bz + 1))] = v
    for z in range(nz):
        for y in range(ny):
            for x in range(nx):
                p = (x + 1) + NX * ((y + 1) + NY * (z + 1))
                c[p] = out[p]


def kernel_weights(order: int, g: int, D: float, k: float, dims, periodic) -> tuple[np.ndarray, np.ndarray]:
    """(offsets int64[n, 3], float32[n + 1] weights: centre first) as CompuCell3D normalises them."""
    off = np.ascontiguousarray(neighbor_offsets(order, dims, periodic))
    f32 = np.float32
    ld = f32(math.sqrt(f32(D))) if D > 0 else f32(0.0)
    w = np.zeros(len(off) + 1, dtype=np.float32)
    total = f32(0.0)
    for n, o in enumerate(off):
        dist = math.sqrt(float(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]))
        t = f32(math.exp(-1.0 * (dist * g) ** 2 / (4.0 * float(ld) * float(ld)))) if ld > 0 else f32(0.0)
        total = f32(total + t)
        w[n + 1] = t
    w[0] = f32(1.0)
    total = f32(total + f32(1.0))
    w = (w / total).astype(np.float32)
    if k > 0:
        w = (w.astype(np.float64) * math.exp(-float(f32(k)))).astype(np.float32)   # float · double
    return off, w


class KernelDiffusionSolver(FlexibleDiffusionSolverFE):
    """``<Steppable Type="KernelDiffusionSolver">``."""
    name = "KernelDiffusionSolver"
    thresholds_apply = False
    avoid_applies = False

    def __init__(self, spec, sim):
        super().__init__(spec, sim)
        per = tuple(bool(v) for v in self.potts_periodic)
        self.kernels = []
        for f in self.fields:
            g = int(f.data.coarse_grain)
            # the shells as CompuCell3D lists them for the full lattice, walked on the coarse one
            off, w = kernel_weights(int(f.data.kernel), g, f.spec.diffusion_constant, f.spec.decay_constant,
                                    self.dims, per)
            self.kernels.append((off, w, g))
        self.out = np.zeros(sim.fields.n_padded, dtype=np.float32)

    def diffuse_all(self):
        nx, ny, nz = self.dims
        for f, (off, w, g) in zip(self.fields, self.kernels):
            if not f.active:
                continue
            convolve(self.row(f), self.out, off, w, g, self.potts_periodic, nx, ny, nz)

    def info(self) -> dict:
        return {f.name: {"kernel_points": len(w), "coarse_grain": g, "weights_sum": float(w.sum())}
                for f, (_, w, g) in zip(self.fields, self.kernels)}
