"""Cell division: CompuCell3D's MitosisSteppable (C++) and MitosisSteppableBase (Python).

A division splits a cell's pixels by a plane through its centre of mass: with unit
normal n and centre c, a pixel p goes to the child when n·p − n·c ≤ 0 (or > 0,
depending on the parent/child position flag: negative → child where > 0, positive →
child where ≤ 0, 0 → a coin toss per division).  The child is a new cell (the next id,
its own cluster, type 0 until ``update_attributes`` runs — whose default copies the
parent's type, targetVolume and lambdaVolume, as CompuCell3D's).  The plane's normal:

* ``divide_cell_orientation_vector_based(cell, nx, ny, nz)``: the given vector;
* ``divide_cell_random_orientation``: cosθ = 2u₁ − 1, sinφ = 2u₂ − 1 (u from the
  division generator, below), n = (sinθ cosφ, sinθ sinφ, cosθ); (1, 1, 1) when cosθ is
  exactly 1 or 0 — CompuCell3D's rule;
* ``divide_cell_along_major_axis`` / ``_minor_axis``: the eigenvectors of the cell's
  inertia tensor (2D lattices: the 2×2 tensor of the lattice plane; 3D: the 3×3 tensor,
  eigenvectors normalised with y = 1 as CompuCell3D does, axes sorted by length); the
  cleavage plane contains the named axis.  CompuCell3D's quirks are kept: in 2D a
  diagonal tensor (an axis-aligned cell) takes its special branch, whose vector is the
  long axis itself, so such a cell is cut across instead; in 3D a tensor with zero
  xz and yz products (a cell symmetric about a z plane) gives 0/0 components and the
  cell is not divided (the call returns False).

On periodic axes the pixels are first shifted so the cell's first pixel (in x, y, z
order) sits at the lattice centre, unwrapped, and shifted back after the split, so a
cell straddling the boundary divides through its real centre.

Random numbers: a generator of the run's kind seeded with the run's seed, separate
from the Metropolis stream (CompuCell3D's ``generateRandomNumberGenerator(seed)``); on
the boundary sampler's fast generator the seed is derived so the streams differ.

Clusters (compartmental cells, MitosisSteppableClustersBase ``divide_cluster_*``):
steppables/cluster_mitosis.py.
"""
from __future__ import annotations

import numpy as np

from cpm import rng as rngmod
from cpm.io.division import orientation

from .base import SteppableBasePy
from .cells import cell_id_of

_FAST_SALT = 0x4D49544F53495321      # "MITOSIS!": the division stream on the fast generator


class OrientationVectors:
    """CompuCell3D's SteppableOrientationVectorsMitosis: semiminor/semimajor vectors."""
    __slots__ = ("semiminorVec", "semimajorVec")

    def __init__(self, minor=(0.0, 0.0, 0.0), major=(0.0, 0.0, 0.0)):
        self.semiminorVec = np.array(minor, dtype=np.float64)
        self.semimajorVec = np.array(major, dtype=np.float64)


def _division_rng(sim):
    """(state, ratio function) of the division generator for this run."""
    kind = sim.rng_kind
    if kind == "mt":
        return rngmod.mt_new(sim.semantics.mt_seed(sim.seed)), rngmod.mt_ratio
    if kind == "fast":
        return rngmod.fast_new(rngmod.derive_seed(sim.seed, _FAST_SALT)), rngmod.fast_ratio
    return rngmod.knuth_new(sim.seed), rngmod.knuth_ratio


class MitosisSteppable:
    """The engine side: ``doDirectionalMitosis*`` return True when a child cell was made."""

    def __init__(self, session):
        self._session = session
        sim = session.sim
        self._sim = sim
        self._rng, self._ratio = _division_rng(sim)
        self.parentChildPositionFlag = 0
        self.parentCell = None
        self.childCell = None
        dims = tuple(int(d) for d in sim.lattice.dims)
        self._dims = np.array(dims, dtype=np.int64)
        self._periodic = np.array([bool(p) for p in sim.lattice.periodic_arr], dtype=bool)
        # 2D: the lattice plane (0: xy, 1: xz, 2: yz), chosen by the first flat axis in x, y, z order
        self._plane = 2 if dims[0] == 1 else 1 if dims[1] == 1 else 0 if dims[2] == 1 else None

    # ------------------------------------------------------------------ CompuCell3D API
    def init(self, simulator=None):
        """CompuCell3D's MitosisSteppable.init(simulator); done at construction here."""

    def setParentChildPositionFlag(self, flag):
        self.parentChildPositionFlag = int(flag)

    def getParentChildPositionFlag(self):
        return self.parentChildPositionFlag

    def getOrientationVectorsMitosis(self, cell) -> OrientationVectors:
        return self._orientation(self._unwrapped(self._pixels(cell))[0])

    def doDirectionalMitosisRandomOrientation(self, cell) -> bool:
        cos_t = -1.0 + self._ratio(self._rng) * 2.0
        sin_t = np.sqrt(1.0 - cos_t * cos_t)
        sin_p = -1.0 + self._ratio(self._rng) * 2.0
        cos_p = np.sqrt(1.0 - sin_p * sin_p)
        if cos_t == 1.0 or cos_t == 0.0:
            return self.doDirectionalMitosisOrientationVectorBased(cell, 1.0, 1.0, 1.0)
        return self.doDirectionalMitosisOrientationVectorBased(cell, sin_t * cos_p, sin_t * sin_p, cos_t)

    def doDirectionalMitosisAlongMajorAxis(self, cell) -> bool:
        v = self.getOrientationVectorsMitosis(cell).semiminorVec
        return self.doDirectionalMitosisOrientationVectorBased(cell, *v)

    def doDirectionalMitosisAlongMinorAxis(self, cell) -> bool:
        v = self.getOrientationVectorsMitosis(cell).semimajorVec
        return self.doDirectionalMitosisOrientationVectorBased(cell, *v)

    def doDirectionalMitosisOrientationVectorBased(self, cell, nx, ny, nz) -> bool:
        self.parentCell = None
        self.childCell = None
        if not nx and not ny and not nz:
            return False
        with np.errstate(all="ignore"):
            n = np.array([nx, ny, nz], dtype=np.float64)
            n = n / np.sqrt(n @ n)
        xyz = self._pixels(cell)
        self.parentCell = cell
        if len(xyz) == 0:
            return False
        work, shift = self._unwrapped(xyz)
        if self._periodic.any():
            com = work.sum(axis=0) * (1.0 / len(work))
        else:
            # CompuCell3D: xCM / (float) volume (exact integer sums here on a NoFlux lattice)
            com = work.sum(axis=0) / float(np.float32(len(work)))
        d = -(com @ n)
        with np.errstate(invalid="ignore"):
            side = work @ n + d
            flag = self.parentChildPositionFlag
            less_than = False if flag < 0 else (self._ratio(self._rng) < 0.5) if flag == 0 else True
            to_child = side <= 0.0 if less_than else side > 0.0
        child = work[to_child]
        if len(child) == 0:
            return False
        if shift is not None:
            child = (child + shift) % self._dims
        child = child[np.lexsort((child[:, 2], child[:, 1], child[:, 0]))]     # CompuCell3D's pixel-set order
        self.childCell = self._create_child(child)
        return self.childCell is not None

    # compartments (clusters): steppables/cluster_mitosis.py
    def _cluster_pixels(self, cluster_id) -> np.ndarray:
        from cpm.trackers.pixel import cell_pixels
        sim = self._sim
        ids = sim.cells.alive_ids()
        ids = ids[sim.cells.ci[ids, 1] == int(cluster_id)] if len(ids) else ids
        parts = [np.asarray(cell_pixels(sim, int(c)), dtype=np.int64).reshape(-1, 3) for c in ids]
        xyz = np.concatenate(parts) if parts else np.zeros((0, 3), dtype=np.int64)
        return xyz[np.lexsort((xyz[:, 2], xyz[:, 1], xyz[:, 0]))]

    def getOrientationVectorsMitosisCompartments(self, cluster_id) -> OrientationVectors:
        return self._orientation(self._unwrapped(self._cluster_pixels(cluster_id))[0])

    def doDirectionalMitosisRandomOrientationCompartments(self, cluster_id) -> bool:
        # CompuCell3D draws as for one cell, without the single-cell (1, 1, 1) special case
        cos_t = -1.0 + self._ratio(self._rng) * 2.0
        sin_t = np.sqrt(1.0 - cos_t * cos_t)
        sin_p = -1.0 + self._ratio(self._rng) * 2.0
        cos_p = np.sqrt(1.0 - sin_p * sin_p)
        return self.doDirectionalMitosisOrientationVectorBasedCompartments(cluster_id, sin_t * cos_p,
                                                                           sin_t * sin_p, cos_t)

    def doDirectionalMitosisAlongMajorAxisCompartments(self, cluster_id) -> bool:
        v = self.getOrientationVectorsMitosisCompartments(cluster_id).semiminorVec
        return self.doDirectionalMitosisOrientationVectorBasedCompartments(cluster_id, *v)

    def doDirectionalMitosisAlongMinorAxisCompartments(self, cluster_id) -> bool:
        v = self.getOrientationVectorsMitosisCompartments(cluster_id).semimajorVec
        return self.doDirectionalMitosisOrientationVectorBasedCompartments(cluster_id, *v)

    def doDirectionalMitosisOrientationVectorBasedCompartments(self, cluster_id, nx, ny, nz) -> bool:
        from .cluster_mitosis import divide_cluster
        if not isinstance(cluster_id, (int, np.integer)):
            cluster_id = cluster_id.clusterId                   # CompuCell3D's overload taking a cell
        with np.errstate(all="ignore"):
            return divide_cluster(self, int(cluster_id), float(nx), float(ny), float(nz))

    # ------------------------------------------------------------------ internals
    def _pixels(self, cell) -> np.ndarray:
        """(n, 3) int64 pixel coordinates of ``cell`` in x, y, z order."""
        from cpm.trackers.pixel import cell_pixels
        cid = cell_id_of(cell, "mitosis")
        if cid == 0:
            raise ValueError("mitosis: Medium cannot divide")
        return np.asarray(cell_pixels(self._sim, cid), dtype=np.int64).reshape(-1, 3)

    def _unwrapped(self, xyz):
        """Pixels shifted so the first one sits at the lattice centre on periodic axes, and the shift."""
        if not self._periodic.any() or len(xyz) == 0:
            return xyz.astype(np.float64), None
        shift = (xyz[0] - self._dims // 2) * self._periodic
        work = (xyz - shift) % self._dims
        work = work[np.lexsort((work[:, 2], work[:, 1], work[:, 0]))]
        return work.astype(np.float64), shift

    def _orientation(self, p: np.ndarray) -> OrientationVectors:
        if len(p) == 0:
            return OrientationVectors()
        o = orientation(p, self._plane)            # None: CompuCell3D divides nothing (a NaN component)
        return OrientationVectors() if o is None else OrientationVectors(*o)

    def _create_child(self, child_xyz):
        s = self._session
        sim = self._sim
        cid = sim.create_cell(0)
        s.inventory.created(cid)
        nx, ny, _ = (int(d) for d in sim.lattice.dims)
        idx = child_xyz[:, 0] + nx * (child_xyz[:, 1] + ny * child_xyz[:, 2])
        s.cell_field.set_indices(idx.astype(np.int64), cid)
        return s.inventory.view(cid)


class MitosisSteppableBase(SteppableBasePy):
    """CompuCell3D's MitosisSteppableBase: ``divide_cell_*`` then ``update_attributes()``."""

    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)
        self.mitosisSteppable = None
        self.parent_cell = None
        self.child_cell = None
        self.parentCell = None
        self.childCell = None
        self._parent_child_position_flag = None

    def core_init(self, reinitialize_cell_types=True):
        SteppableBasePy.core_init(self, reinitialize_cell_types=reinitialize_cell_types)
        self.mitosisSteppable = MitosisSteppable(self._session)
        if self._parent_child_position_flag is not None:
            self.set_parent_child_position_flag(self._parent_child_position_flag)

    def _need_mitosis(self, what):
        if self.mitosisSteppable is None:
            raise RuntimeError(f"{what}: the mitosis steppable is not initialised yet (call it from start/step)")
        return self.mitosisSteppable

    def set_parent_child_position_flag(self, flag):
        """0: random side per division; negative: parent on the 'left'; positive: on the 'right'."""
        if self.mitosisSteppable is not None:
            self.mitosisSteppable.setParentChildPositionFlag(int(flag))
        else:
            self._parent_child_position_flag = int(flag)

    setParentChildPositionFlag = set_parent_child_position_flag

    def get_parent_child_position_flag(self):
        return self._need_mitosis("get_parent_child_position_flag").getParentChildPositionFlag()

    def getParentChildPositionFlag(self, _flag=None):
        return self.get_parent_child_position_flag()

    def clone_parent_2_child(self):
        self.clone_attributes(source_cell=self.parent_cell, target_cell=self.child_cell, no_clone_key_dict_list=[])

    cloneParent2Child = clone_parent_2_child

    def update_attributes(self):
        """Called right after a successful division; override it (the default copies type and volume)."""
        self.child_cell.targetVolume = self.parent_cell.targetVolume
        self.child_cell.lambdaVolume = self.parent_cell.lambdaVolume
        self.child_cell.type = self.parent_cell.type

    def init_parent_and_child_cells(self):
        m = self._need_mitosis("init_parent_and_child_cells")
        self.parent_cell = self.parentCell = m.parentCell
        self.child_cell = self.childCell = m.childCell

    initParentAndChildCells = init_parent_and_child_cells

    def handle_mitosis_update_attributes(self, mitosis_done):
        if mitosis_done:
            self.init_parent_and_child_cells()
            legacy = getattr(self, "updateAttributes", None)
            if callable(legacy):
                legacy()
            else:
                self.update_attributes()

    def _divide(self, method, *args):
        done = bool(getattr(self._need_mitosis(method), method)(*args))
        self.handle_mitosis_update_attributes(done)
        return done

    def divide_cell_random_orientation(self, cell):
        return self._divide("doDirectionalMitosisRandomOrientation", cell)

    def divide_cell_orientation_vector_based(self, cell, nx, ny, nz):
        return self._divide("doDirectionalMitosisOrientationVectorBased", cell, nx, ny, nz)

    def divide_cell_along_major_axis(self, cell):
        return self._divide("doDirectionalMitosisAlongMajorAxis", cell)

    def divide_cell_along_minor_axis(self, cell):
        return self._divide("doDirectionalMitosisAlongMinorAxis", cell)

    divideCellRandomOrientation = divide_cell_random_orientation
    divideCellOrientationVectorBased = divide_cell_orientation_vector_based
    divideCellAlongMajorAxis = divide_cell_along_major_axis
    divideCellAlongMinorAxis = divide_cell_along_minor_axis


class MitosisSteppableClustersBase(MitosisSteppableBase):
    """CompuCell3D's MitosisSteppableClustersBase: ``divide_cluster_*(cluster_id)`` then
    ``update_attributes()``, whose default copies each parent compartment's type to the child
    compartment of the same index (compartments listed by cell id in both clusters)."""

    def clone_cluster_attributes(self, source_cell_cluster, target_cell_cluster, no_clone_key_dict_list=None):
        for src, dst in zip(list(source_cell_cluster), list(target_cell_cluster)):
            self.clone_attributes(source_cell=src, target_cell=dst, no_clone_key_dict_list=no_clone_key_dict_list or [])

    cloneClusterAttributes = clone_cluster_attributes

    def clone_parent_cluster_2_child_cluster(self):
        self.clone_cluster_attributes(self.get_cluster_cells(self.parent_cell.clusterId),
                                      self.get_cluster_cells(self.child_cell.clusterId), [])

    cloneParentCluster2ChildCluster = clone_parent_cluster_2_child_cluster

    def update_attributes(self):
        parent = list(self.get_cluster_cells(self.mitosisSteppable.parentCell.clusterId))
        child = list(self.get_cluster_cells(self.mitosisSteppable.childCell.clusterId))
        for i in range(len(child)):
            child[i].type = parent[i].type

    def divide_cluster_random_orientation(self, cluster_id):
        return self._divide("doDirectionalMitosisRandomOrientationCompartments", cluster_id)

    def divide_cluster_orientation_vector_based(self, cluster_id, nx, ny, nz):
        return self._divide("doDirectionalMitosisOrientationVectorBasedCompartments", cluster_id, nx, ny, nz)

    def divide_cluster_along_major_axis(self, cluster_id):
        return self._divide("doDirectionalMitosisAlongMajorAxisCompartments", cluster_id)

    def divide_cluster_along_minor_axis(self, cluster_id):
        return self._divide("doDirectionalMitosisAlongMinorAxisCompartments", cluster_id)

    divideClusterRandomOrientation = divide_cluster_random_orientation
    divideClusterOrientationVectorBased = divide_cluster_orientation_vector_based
    divideClusterAlongMajorAxis = divide_cluster_along_major_axis
    divideClusterAlongMinorAxis = divide_cluster_along_minor_axis
