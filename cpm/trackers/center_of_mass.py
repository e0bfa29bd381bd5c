"""CenterOfMass tracker: CompuCell3D's xCM/yCM/zCM numerators (cc3d-semantics §5.2).

On a NoFlux axis the numerator is the exact sum of pixel coordinates (integers held
exactly in float64 below 2**53).  On a periodic axis CompuCell3D translates the pixel
to the image nearest the current centre before adding or removing it, then keeps the
centre inside [0, N]; that shifted floating-point sum is reproduced here, not an
unwrapped integer sum.  ``V`` is always the volume *after* the change (VolumeTracker
runs first).
"""
from numba import njit

from cpm.kernels.jit import hot


@hot
def _wrap(pp, n):
    if pp < 0.0:
        return pp + n
    if pp > n - 1:
        return pp - n
    return pp


@hot
def _keep_in_box(v, V, n):
    if v / V < 0.0:
        return v + n * V
    if v / V > n:
        return v - n * V
    return v


@hot
def com_gain(cf, c, col, p, V, n, periodic):
    if periodic == 0:
        cf[c, col] += p
        return
    vb = V - 1
    s = 0.0
    if vb > 0:
        s = cf[c, col] / vb - ((n - 1) // 2)
    pp = _wrap(p - s, n)
    cf[c, col] = _keep_in_box((cf[c, col] - s * vb) + pp + s * V, V, n)


@hot
def com_lose(cf, c, col, p, V, n, periodic):
    if periodic == 0:
        cf[c, col] -= p
        return
    if V == 0:
        cf[c, col] = 0.0
        return
    vb = V + 1
    s = cf[c, col] / vb - ((n - 1) // 2)
    pp = _wrap(p - s, n)
    cf[c, col] = _keep_in_box((cf[c, col] - s * vb) - pp + s * V, V, n)
