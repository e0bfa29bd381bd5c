"""``SteppableBasePy`` and friends: CompuCell3D's steppable API over the engine.

Life cycle (cc3d-semantics §7.1, §3): ``__init__`` (frequency as CompuCell3D resolves
it), ``core_init()`` when the run is set up (cell field, cell lists, type constants,
plugin handles, the shared dict), then ``start()``, ``step(mcs)`` every ``frequency``
MCS, and ``finish()`` — or ``on_stop()`` after ``stop_simulation()``.

What CompuCell3D's class offers and this engine does not yet support raises
NotImplementedError naming the feature; plot windows, message windows and the steering
panel are headless no-ops that say so once per run.
"""
from __future__ import annotations

import itertools
import math
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from . import compucellsetup as _setup
from .cells import CellG, NotSupportedYet, cell_id_of, not_supported_property
from .field import Dim3D, Point3D
from .iterators import (AnchorFocalPointPlasticityDataList, CellBoundaryPixelList, CellList, CellListByType,
                        CellNeighborListFlex, CellPixelList, ClusterCellList, ClusterList, Clusters,
                        FocalPointPlasticityAnchorList, FocalPointPlasticityDataList,
                        FocalPointPlasticityInternalLinkList, FocalPointPlasticityLinkList,
                        InternalFocalPointPlasticityDataList)
from .plugins import PLUGIN_ATTRIBUTES, plugin_object
from .sbml import GlobalSBMLFetcher, SBMLSolverHelper

_IDENT_OK = __import__("re").compile(r"^\w+$")


def _validate_type_name(name):
    # CompuCell3D's validate_cc3d_entity_identifier
    if name.isspace() or not name.strip():
        raise AttributeError(f'cell type "{name}" contains whitespaces')
    if not name[0].isalpha():
        raise AttributeError(f'Invalid cell type "{name}" . cell type must start with a letter')
    if not _IDENT_OK.match(name):
        raise AttributeError(f'Invalid character detected in a cell type "{name}" . cell type must consist of '
                             f'alphanumeric characters and (optionally) an underscore')


class CellTypeFetcher:
    """``self.cell_type.<TypeName>`` -> type id (exact names)."""

    def __init__(self, id_to_name):
        self.__dict__["_by_name"] = {v: k for k, v in id_to_name.items()}

    def __getattr__(self, item):
        try:
            return self.__dict__["_by_name"][item]
        except KeyError:
            raise KeyError(f"The requested cell type {item} does not exist") from None

    def get_data(self) -> dict:
        return dict(self._by_name)


class PlotWindowDummy:
    """Absorbs every call (CompuCell3D's PlotWindowDummy when no Player is attached)."""

    def __getattr__(self, attr):
        if attr.startswith("__"):
            raise AttributeError(attr)
        return self._ignore

    def _ignore(self, *args, **kwargs):
        return None


class SteppablePy:
    def __init__(self):
        self.runBeforeMCS = 0

    def core_init(self):
        pass

    def start(self):
        pass

    def step(self, mcs):
        pass
    step.__cpm_noop__ = True        # the run loop may skip a step no subclass overrides

    def finish(self):
        pass

    def on_stop(self):
        pass

    def cleanup(self):
        pass


def _resolve_frequency(args, kwds):
    # CompuCell3D's rule: args[1] (legacy (simulator, frequency)), kwds['frequency'], kwds['_frequency'],
    # args[0] (must be an int), else 1
    if len(args) > 1:
        return args[1]
    if "frequency" in kwds:
        return kwds["frequency"]
    if "_frequency" in kwds:
        return kwds["_frequency"]
    if args:
        if not isinstance(args[0], int):
            raise TypeError("frequency must must be integer. The correct SPI for SteppableBasePy is e.g. "
                            "SteppableBasePy(frequency=10)")
        return args[0]
    return 1


class SteppableBasePy(SteppablePy, SBMLSolverHelper):      # SBML methods: steppables/sbml/helper.py
    CC3D_FORMAT = 0
    TUPLE_FORMAT = 1

    def __init__(self, *args, **kwds):
        frequency = _resolve_frequency(args, kwds)
        SteppablePy.__init__(self)
        self.frequency = frequency
        self._session = None
        self.cell_type = None
        self.cell_field = None
        self.cellField = None
        self.cell_list = None
        self.cellList = None
        self.cellListByType = None
        self.cluster_list = None
        self.clusterList = None
        self.clusters = None
        self.mcs = -1
        self.plot_dict = {}
        self.msg_dict = {}
        self.shared_steppable_vars = {}
        self.plugin_init_dict, self.steppable_init_dict = {}, {}
        self.tracking_field_vis_dict, self.tracking_plot_dict = {}, {}
        for attr in _PLUGIN_ATTRS:
            setattr(self, attr, None)
        self.clonable_attribute_names = ["lambdaVolume", "targetVolume", "targetSurface", "lambdaSurface", "type",
                                         "lambdaVecX", "lambdaVecY", "lambdaVecZ", "fluctAmpl"]

    # ------------------------------------------------------------------ set-up
    def core_init(self, reinitialize_cell_types=True):
        session = _setup.current_session()
        self._session = session
        self.cell_field = session.cell_field
        self.cellField = self.cell_field
        self.cell_list = CellList(session.inventory)
        self.cellList = self.cell_list
        self.cellListByType = self.cell_list_by_type
        self.cluster_list = ClusterList(session.inventory)
        self.clusterList = self.cluster_list
        self.clusters = Clusters(session.inventory)
        id_to_name = dict(sorted(session.sim.type_names.items()))
        self.cell_type = CellTypeFetcher(id_to_name)
        if reinitialize_cell_types:
            for type_id, type_name in id_to_name.items():
                self.typename_to_attribute(type_name, type_id)
        self.fetch_loaded_plugins()
        self.fetch_loaded_steppables()
        self.shared_steppable_vars = _setup.persistent_globals.shared_steppable_vars

    def typename_to_attribute(self, cell_type_name: str, type_id: int) -> None:
        _validate_type_name(cell_type_name)
        for attr in (cell_type_name.upper(), f"t_{cell_type_name}"):
            try:
                getattr(self, attr)
                exists = True
            except (AttributeError, NotImplementedError):
                exists = False
            if exists:
                raise AttributeError(f"Could not convert cell type {cell_type_name} to steppable attribute. "
                                     f"Attribute {attr} already exists . Please change your cell type name")
            setattr(self, attr, type_id)

    def fetch_loaded_plugins(self) -> None:
        for name, attrs in PLUGIN_ATTRIBUTES.items():
            obj = plugin_object(self._session, name)
            for a in attrs:
                setattr(self, a, obj)

    def fetch_loaded_steppables(self) -> None:
        """CompuCell3D's steppable_init_dict: a loaded C++ steppable with a Python object (a
        STEPPABLE descriptor with ``attributes`` and a ``facade``) as its attributes."""
        from cpm.model import plugins as descriptors_
        for d in descriptors_.descriptors():
            if d.kind != descriptors_.STEPPABLE or not d.attributes or not d.facade:
                continue
            solver = next((s for s in self._session.sim.solvers if getattr(s, "name", None) == d.name), None)
            if solver is not None:
                obj = descriptors_.resolve(d.facade)(self._session, solver)
                for a in d.attributes:
                    setattr(self, a, obj)

    def init(self, _simulator):
        pass

    # ------------------------------------------------------------------ engine handles
    def _need_session(self, what):
        if self._session is None:
            raise RuntimeError(f"self.{what} is available from start() on (after core_init), not in __init__")
        return self._session

    @property
    def simulator(self):
        return self._need_session("simulator").simulator

    @simulator.setter
    def simulator(self, value):
        pass    # CompuCell3D's registry assigns a weakref here; the session provides the facade

    @property
    def potts(self):
        return self.simulator.getPotts()

    @property
    def inventory(self):
        return self._need_session("inventory").inventory_facade

    @property
    def clusterInventory(self):
        return self.inventory.getClusterInventory()

    @property
    def dim(self) -> Dim3D:
        return Dim3D(*self._need_session("dim").sim.lattice.dims)

    @property
    def output_dir(self):
        return _setup.persistent_globals.output_directory

    @staticmethod
    def set_output_dir(output_dir: str, abs_path: bool = False) -> None:
        _setup.set_output_dir(output_dir=output_dir, abs_path=abs_path)

    @property
    def shared_steppable_dict(self):
        return self.shared_steppable_vars

    @property
    def external_input(self):
        return _setup.persistent_globals.input_object

    @property
    def external_output(self):
        return _setup.persistent_globals.return_object

    @external_output.setter
    def external_output(self, value):
        _setup.persistent_globals.return_object = value

    @property
    def param_scan_iteration(self):
        return _setup.persistent_globals.parameter_scan_iteration

    # ------------------------------------------------------------------ cells
    def cell_list_by_type(self, *types):
        return CellListByType(self._need_session("cell_list_by_type").inventory, *types)

    def new_cell(self, cell_type=0):
        session = self._need_session("new_cell")
        sim = session.sim
        t = int(cell_type)
        if t not in sim.type_names:
            raise ValueError(f"new_cell({cell_type!r}): not a cell type of this model")
        cid = sim.create_cell(t)
        session.inventory.created(cid)
        return session.inventory.view(cid)

    newCell = new_cell

    def delete_cell(self, cell):
        """The cell's pixels become Medium, one by one in CompuCell3D's pixel order (x, y, z)."""
        from cpm.trackers.pixel import cell_pixels
        session = self._need_session("delete_cell")
        cid = cell_id_of(cell, "delete_cell")
        if cid == 0 or not session.sim.cells.is_alive(cid):
            return
        sim = session.sim
        xyz = cell_pixels(sim, cid)
        if len(xyz):
            nx, ny, _ = sim.lattice.dims
            idx = xyz[:, 0] + nx * (xyz[:, 1] + ny * xyz[:, 2])
            session.cell_field.set_indices(idx.astype(np.int64), 0)

    deleteCell = delete_cell

    def fetch_cell_by_id(self, cell_id: int):
        return self._need_session("fetch_cell_by_id").inventory.fetch(cell_id)

    attemptFetchingCellById = fetch_cell_by_id

    def reassign_cluster_id(self, cell, cluster_id):
        self.inventory.reassignClusterId(cell, cluster_id)

    reassignClusterId = reassign_cluster_id

    def get_cluster_cells(self, cluster_id):
        inv = self._need_session("get_cluster_cells").inventory
        ids = inv.alive_ids()
        ids = ids[inv.sim.cells.ci[ids, 1] == int(cluster_id)]
        return ClusterCellList(inv, ids.tolist(), int(cluster_id))

    getClusterCells = get_cluster_cells

    @staticmethod
    def get_type_name_by_cell(cell):
        session = _setup.current_session()
        t = 0 if cell is None else cell.type
        return session.sim.type_names[t]

    def clone_attributes(self, source_cell, target_cell, no_clone_key_dict_list=None):
        import copy
        skip = set(no_clone_key_dict_list or [])
        for a in self.clonable_attribute_names:
            setattr(target_cell, a, getattr(source_cell, a))
        for k, v in source_cell.dict.items():
            if k in skip:
                continue
            if k == "SBMLSolver":       # the cell's SBML simulators: copied with their state (CompuCell3D)
                self.copy_sbml_simulators(from_cell=source_cell, to_cell=target_cell)
            else:
                target_cell.dict[k] = copy.deepcopy(v)
        # plugin data CompuCell3D copies too (PySteppables.clone_attributes)
        af = getattr(self, "adhesionFlexPlugin", None)
        if af is not None and hasattr(af, "assignNewAdhesionMoleculeDensityVector"):
            af.assignNewAdhesionMoleculeDensityVector(target_cell, af.getAdhesionMoleculeDensityVector(source_cell))
        clp = getattr(self, "contactLocalProductPlugin", None)
        if clp is not None and hasattr(clp, "setCadherinConcentrationVec"):
            clp.setCadherinConcentrationVec(target_cell, clp.getCadherinConcentrationVec(source_cell))

    cloneAttributes = clone_attributes

    def are_cells_different(self, cell1, cell2):
        return cell_id_of(cell1) != cell_id_of(cell2)

    areCellsDifferent = are_cells_different

    # ------------------------------------------------------------------ lattice
    def every_pixel(self, step_x=1, step_y=1, step_z=1):
        d = self.dim
        if step_x == 1 and step_y == 1 and step_z == 1:
            return itertools.product(range(d.x), range(d.y), range(d.z))
        return self.every_pixel_with_steps(step_x, step_y, step_z)

    everyPixel = every_pixel

    def every_pixel_with_steps(self, step_x, step_y, step_z):
        d = self.dim
        for x in range(0, d.x, step_x):
            for y in range(0, d.y, step_y):
                for z in range(0, d.z, step_z):
                    yield x, y, z

    everyPixelWithSteps = every_pixel_with_steps

    def check_if_in_the_lattice(self, pt):
        d = self.dim
        return 0 <= pt.x < d.x and 0 <= pt.y < d.y and 0 <= pt.z < d.z

    checkIfInTheLattice = check_if_in_the_lattice

    def get_box_coordinates(self):
        return Point3D(0, 0, 0), Point3D(*(v - 1 for v in self.dim))

    # ------------------------------------------------------------------ distances
    def _periodic(self):
        return [bool(p) for p in self._need_session("distance").sim.lattice.periodic_arr]

    @staticmethod
    def distance_vector(p1, p2):
        return np.array([float(p2[0] - p1[0]), float(p2[1] - p1[1]), float(p2[2] - p1[2])])

    distanceVector = distance_vector

    def distance(self, p1, p2):
        return self.vector_norm(self.distance_vector(p1, p2))

    def invariant_distance_vector(self, p1, p2):
        v = self.distance_vector(p1, p2)
        for i, (per, n) in enumerate(zip(self._periodic(), self.dim)):
            if per:
                v[i] = v[i] - n * round(v[i] / n)
        return v

    invariantDistanceVector = invariant_distance_vector

    def invariant_distance(self, p1, p2):
        return self.vector_norm(self.invariant_distance_vector(p1, p2))

    invariantDistance = invariant_distance

    def invariant_distance_vector_integer(self, p1, p2):
        return np.rint(self.invariant_distance_vector(p1, p2)).astype(int)

    @staticmethod
    def vector_norm(vec):
        return float(math.sqrt(sum(float(v) ** 2 for v in vec)))

    vectorNorm = vector_norm

    @staticmethod
    def _com(cell):
        return (cell.xCOM, cell.yCOM, cell.zCOM)

    def distance_vector_between_cells(self, cell1, cell2):
        return self.distance_vector(self._com(cell1), self._com(cell2))

    def invariant_distance_vector_between_cells(self, cell1, cell2):
        return self.invariant_distance_vector(self._com(cell1), self._com(cell2))

    def distance_between_cells(self, cell1, cell2):
        return self.vector_norm(self.distance_vector_between_cells(cell1, cell2))

    def invariant_distance_between_cells(self, cell1, cell2):
        return self.vector_norm(self.invariant_distance_vector_between_cells(cell1, cell2))

    distanceVectorBetweenCells = distance_vector_between_cells
    invariantDistanceVectorBetweenCells = invariant_distance_vector_between_cells
    distanceBetweenCells = distance_between_cells
    invariantDistanceBetweenCells = invariant_distance_between_cells

    invariantDistanceVectorInteger = invariant_distance_vector_integer

    def unconditional_invariant_distance_vector(self, p1, p2):
        """As invariant_distance_vector, taking every axis as periodic (CompuCell3D's 'unconditional')."""
        v = self.distance_vector(p1, p2)
        for i, n in enumerate(self.dim):
            v[i] = v[i] - n * round(v[i] / n)
        return v

    unconditionalInvariantDistanceVector = unconditional_invariant_distance_vector

    def unconditional_invariant_distance_vector_integer(self, p1, p2):
        return np.rint(self.unconditional_invariant_distance_vector(p1, p2)).astype(float)

    unconditionalInvariantDistanceVectorInteger = unconditional_invariant_distance_vector_integer

    @staticmethod
    def point3d_to_tuple(pt):
        return pt.x, pt.y, pt.z

    @staticmethod
    def numpy_to_point_3d(array):
        return Point3D(array[0], array[1], array[2])

    numpyToPoint3D = numpy_to_point_3d

    @staticmethod
    def point_3d_to_numpy(pt):
        return np.array([float(pt.x), float(pt.y), float(pt.z)])

    point3DToNumpy = point_3d_to_numpy

    @staticmethod
    def fetch_attribute(cell, attrib_name):
        try:
            return cell.dict[attrib_name]
        except KeyError:
            try:
                return getattr(cell, attrib_name)
            except AttributeError:
                raise KeyError(f"Could not locate attribute: {attrib_name} in a cell object") from None

    # ------------------------------------------------------------------ parameter scans
    def parameter_scan_main_output_folder(self):
        """None outside a parameter scan (as CompuCell3D).  A ParameterScan project runs its first
        parameter set as iteration 0 (steppables/param_scan.py); CompuCell3D would write that
        iteration in MAIN/scan_iteration_0/<project> and answer MAIN here: cpm's one-iteration scan
        has one folder, the run's output folder, so it is MAIN too."""
        if _setup.persistent_globals.parameter_scan_iteration is None or self.output_dir is None:
            return None
        return Path(self.output_dir)

    def open_file_in_parameter_scan_main_output_folder(self, file_name, mode="w", **kwds):
        folder = self.parameter_scan_main_output_folder()
        if folder is None:
            return None, None
        return self.open_file(folder.joinpath(file_name), mode=mode)

    def initialize_automatic_tasks(self):
        pass

    def perform_automatic_tasks(self):
        pass

    # ------------------------------------------------------------------ fields cpm does not have
    @property
    def field(self):
        """The chemical fields by name (``self.field.FGF``: a numpy view, see steppables.chemfields)."""
        over = self.__dict__.get("_field_override")
        if over is not None:
            return over
        from .chemfields import FieldFetcher
        return FieldFetcher(self._need_session("field"))

    @field.setter
    def field(self, value):
        # CompuCell3D's self.field is a plain attribute a steppable may replace (SecretionSteadyState's
        # self.field = CompuCell.getConcentrationField(...))
        self.__dict__["_field_override"] = value

    raw_field = field

    @property
    def sbml(self):
        """The free-floating SBML models by name (``self.sbml.m['S1']``; ``self.sbml._rr_m``: the simulator)."""
        return GlobalSBMLFetcher()

    @property
    def specs(self):
        """The registered ``cc3d.core.PyCoreSpecs`` specs by name (``self.specs.volume``; None when absent)."""
        from .corespecs import CoreSpecsAccessor
        return CoreSpecsAccessor()

    # ------------------------------------------------------------------ trackers and plugins
    def get_cell_neighbor_data_list(self, cell):
        if not self.neighbor_tracker_plugin:
            raise AttributeError("Could not find NeighborTrackerPlugin")
        return CellNeighborListFlex(self.neighbor_tracker_plugin, cell)

    getCellNeighborDataList = get_cell_neighbor_data_list

    def get_cell_pixel_list(self, cell):
        if self.pixel_tracker_plugin:
            return CellPixelList(self.pixel_tracker_plugin, cell)
        return None

    getCellPixelList = get_cell_pixel_list

    def get_cell_boundary_pixel_list(self, cell, neighbor_order=-1):
        if self.boundary_pixel_tracker_plugin:
            return CellBoundaryPixelList(self.boundary_pixel_tracker_plugin, cell, neighbor_order)
        return None

    getCellBoundaryPixelList = get_cell_boundary_pixel_list

    def get_copy_of_cell_pixels(self, cell, format=CC3D_FORMAT):
        """The cell's pixels (CompuCell3D's order: x, then y, then z), as Point3D or tuples."""
        from cpm.trackers.pixel import cell_pixels
        sim = self._need_session("get_copy_of_cell_pixels").sim
        xyz = cell_pixels(sim, cell_id_of(cell)).tolist()
        if format == self.TUPLE_FORMAT:
            return [tuple(p) for p in xyz]
        return [Point3D(*p) for p in xyz]

    getCopyOfCellPixels = get_copy_of_cell_pixels

    def get_focal_point_plasticity_data_list(self, cell):
        if self.focal_point_plasticity_plugin:
            return FocalPointPlasticityDataList(self.focal_point_plasticity_plugin, cell)
        return None

    getFocalPointPlasticityDataList = get_focal_point_plasticity_data_list

    def get_internal_focal_point_plasticity_data_list(self, cell):
        if self.focal_point_plasticity_plugin:
            return InternalFocalPointPlasticityDataList(self.focal_point_plasticity_plugin, cell)
        return None

    getInternalFocalPointPlasticityDataList = get_internal_focal_point_plasticity_data_list

    def get_anchor_focal_point_plasticity_data_list(self, cell):
        if self.focal_point_plasticity_plugin:
            return AnchorFocalPointPlasticityDataList(self.focal_point_plasticity_plugin, cell)
        return None

    getAnchorFocalPointPlasticityDataList = get_anchor_focal_point_plasticity_data_list

    def get_elasticity_data_list(self, cell):
        """The cell's ElasticityTracker entries (live ElasticityTrackerData views), None without the tracker."""
        if self.elasticity_tracker_plugin:
            from .facades.elasticity import ElasticityDataList
            return ElasticityDataList(self.elasticity_tracker_plugin, cell)
        return None

    getElasticityDataList = get_elasticity_data_list

    def get_plasticity_data_list(self, cell):
        """The cell's PlasticityTracker entries (live PlasticityTrackerData views), None without the tracker."""
        if self.plasticity_tracker_plugin:
            from .facades.plasticity import PlasticityDataList
            return PlasticityDataList(self.plasticity_tracker_plugin, cell)
        return None

    getPlasticityDataList = get_plasticity_data_list

    def get_focal_point_plasticity_neighbor_list(self, cell):
        lst = self.get_focal_point_plasticity_data_list(cell)
        return [] if lst is None else [d.neighborAddress for d in lst]

    def get_focal_point_plasticity_num_neighbors(self, cell):
        return len(self.get_focal_point_plasticity_neighbor_list(cell))

    def get_focal_point_plasticity_is_linked(self, cell1, cell2):
        return cell2 in self.get_focal_point_plasticity_neighbor_list(cell1)

    def get_focal_point_plasticity_initiator(self, cell1, cell2):
        if not self.get_focal_point_plasticity_is_linked(cell1, cell2):
            return None
        link = self.get_fpp_link_by_cells(cell1, cell2)
        return None if link is None else link.getObj0()

    def get_focal_point_plasticity_internal_neighbor_list(self, cell):
        if not self.focal_point_plasticity_plugin:
            return []
        return list(self.get_fpp_internal_linked_cells(cell))

    def get_focal_point_plasticity_num_internal_neighbors(self, cell):
        return len(self.get_fpp_internal_linked_cells(cell))

    def get_focal_point_plasticity_is_internally_linked(self, cell1, cell2):
        if not self.focal_point_plasticity_plugin:
            return False
        return self.get_fpp_internal_link_by_cells(cell1, cell2) is not None

    def get_focal_point_plasticity_internal_initiator(self, cell1, cell2):
        # CompuCell3D tests the regular link first here too
        if not self.get_focal_point_plasticity_is_linked(cell1, cell2):
            return None
        link = self.get_fpp_internal_link_by_cells(cell1, cell2)
        return None if link is None else link.getObj0()

    # FPP link API of CompuCell3D 4.x (links as objects), over the plugin's link inventories
    def _fpp(self):
        p = self.focal_point_plasticity_plugin
        if not p:
            raise AttributeError("FocalPointPlasticity plugin is not loaded (add <Plugin Name=\"FocalPointPlasticity\">)")
        return p

    @property
    def fpp_link_inventory(self):
        return self._fpp().getLinkInventory()

    @property
    def fpp_internal_link_inventory(self):
        return self._fpp().getInternalLinkInventory()

    @property
    def fpp_anchor_inventory(self):
        return self._fpp().getAnchorInventory()

    def get_focal_point_plasticity_link_list(self):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityLinkList(p) if p else None

    def get_focal_point_plasticity_internal_link_list(self):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityInternalLinkList(p) if p else None

    def get_focal_point_plasticity_anchor_list(self):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityAnchorList(p) if p else None

    def get_fpp_links_by_cell(self, _cell):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityLinkList(p, _cell) if p else None

    def get_fpp_internal_links_by_cell(self, _cell):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityInternalLinkList(p, _cell) if p else None

    def get_fpp_anchors_by_cell(self, _cell):
        p = self.focal_point_plasticity_plugin
        return FocalPointPlasticityAnchorList(p, _cell) if p else None

    def new_fpp_link(self, initiator, initiated, lambda_distance, target_distance=0.0, max_distance=0.0):
        p = self.focal_point_plasticity_plugin
        if not p:
            return None
        p.createFocalPointPlasticityLink(initiator, initiated, lambda_distance, target_distance, max_distance)
        return p.getLinkInventory().getLinkByCells(initiator, initiated)

    def new_fpp_internal_link(self, initiator, initiated, lambda_distance, target_distance=0.0, max_distance=0.0):
        p = self.focal_point_plasticity_plugin
        if not p:
            return None
        p.createInternalFocalPointPlasticityLink(initiator, initiated, lambda_distance, target_distance,
                                                 max_distance)
        return p.getInternalLinkInventory().getLinkByCells(initiator, initiated)

    def new_fpp_anchor(self, cell, lambda_distance, target_distance=0.0, max_distance=0.0, x=0.0, y=0.0, z=0.0,
                       pt=None):
        p = self.focal_point_plasticity_plugin
        if not p:
            return None
        if pt is not None:
            x, y, z = pt.x, pt.y, pt.z
        anchor_id = int(p.createAnchor(cell, lambda_distance, target_distance, max_distance, x, y, z))
        return p.getAnchorInventory().getAnchor(cell, anchor_id)

    def delete_fpp_link(self, _link):
        p = self._fpp()
        obj0 = _link.getObj0()
        if p.getAnchorInventory().getAnchor(obj0, _link.getAnchorId()) == _link:
            p.deleteAnchor(obj0, _link.getAnchorId())
        elif p.getInternalLinkInventory().getLinkByCells(obj0, _link.getObj1()) == _link:
            p.deleteInternalFocalPointPlasticityLink(obj0, _link.getObj1())
        else:
            p.deleteFocalPointPlasticityLink(obj0, _link.getObj1())

    def remove_all_cell_fpp_links(self, _cell, links=False, internal_links=False, anchors=False):
        self._fpp()
        if not any([links, internal_links, anchors]):
            links, internal_links, anchors = True, True, True
        if links:
            self.fpp_link_inventory.removeCellLinks(_cell)
        if internal_links:
            self.fpp_internal_link_inventory.removeCellLinks(_cell)
        if anchors:
            self.fpp_anchor_inventory.removeCellLinks(_cell)

    def get_number_of_fpp_links(self):
        return int(self.fpp_link_inventory.getLinkInventorySize())

    def get_number_of_fpp_internal_links(self):
        return int(self.fpp_internal_link_inventory.getLinkInventorySize())

    def get_number_of_fpp_anchors(self):
        return int(self.fpp_anchor_inventory.getLinkInventorySize())

    def get_fpp_link_by_cells(self, cell1, cell2):
        return self.fpp_link_inventory.getLinkByCells(cell1, cell2)

    def get_fpp_internal_link_by_cells(self, cell1, cell2):
        return self.fpp_internal_link_inventory.getLinkByCells(cell1, cell2)

    def get_fpp_anchor_by_cell_and_id(self, cell, anchor_id):
        return self.fpp_anchor_inventory.getAnchor(cell, anchor_id)

    def get_fpp_linked_cells(self, _cell):
        return self.fpp_link_inventory.getLinkedCells(_cell)

    def get_fpp_internal_linked_cells(self, _cell):
        return self.fpp_internal_link_inventory.getLinkedCells(_cell)

    def get_number_of_fpp_junctions_by_type(self, _cell, _type):
        return int(self.fpp_link_inventory.getNumberOfJunctionsByType(_cell, _type))

    def get_number_of_fpp_internal_junctions_by_type(self, _cell, _type):
        return int(self.fpp_internal_link_inventory.getNumberOfJunctionsByType(_cell, _type))

    def set_focal_point_plasticity_parameters(self, cell, n_cell=None, lambda_distance=None,
                                              target_distance=None, max_distance=None):
        """CompuCell3D 4.8's method: parameters given as None stay unchanged; no plugin: nothing.

        With ``n_cell`` the link (cell, n_cell) gets them.  Without it CompuCell3D iterates
        ``get_fpp_linked_cells(cell)``, which are the linked *cells*, and calls the link setters
        on them: with any link and any parameter given that is an AttributeError there (a
        CellG has no ``setTargetDistance``), and so it is here; a cell without links is a no-op.
        """
        if not self.focal_point_plasticity_plugin:
            return
        targets = self.get_fpp_linked_cells(cell) if n_cell is None else [self.get_fpp_link_by_cells(cell, n_cell)]
        for link in targets:
            for setter, value in (("setLambdaDistance", lambda_distance), ("setTargetDistance", target_distance),
                                  ("setMaxDistance", max_distance)):
                if value is not None:
                    getattr(link, setter)(value)

    # ------------------------------------------------------------------ XML and steering
    def get_xml_element(self, tag: str):
        loc = _setup.persistent_globals.xml_id_locator
        if loc is None:
            return None
        return loc.get_xml_element(tag)

    def stop_simulation(self):
        _setup.stop_simulation()

    stopSimulation = stop_simulation

    def set_max_mcs(self, max_mcs):
        self.simulator.setNumSteps(max_mcs)

    setMaxMCS = set_max_mcs

    def add_steering_panel(self):
        pass

    def process_steering_panel_data(self):
        pass

    def process_steering_panel_data_wrapper(self):
        pass

    def add_steering_param(self, name, val, min_val=None, max_val=None, decimal_precision=3, enum=None,
                           widget_name=None):
        _setup.warn_once("steering_panel", "the steering panel needs CompuCell3D's Player; running headless, "
                                           "steering parameters keep their initial values")
        pg = _setup.persistent_globals
        if name in pg.steering_param_dict:
            raise RuntimeError(f"Steering parameter named {name} has already been added. Its value is "
                               f"{pg.steering_param_dict[name]}")
        pg.steering_param_dict[name] = val

    @staticmethod
    def get_steering_param(name):
        try:
            return _setup.persistent_globals.steering_param_dict[name]
        except KeyError:
            raise RuntimeError(f"Could not find steering_parameter named {name}") from None

    def steering_param_dirty(self, name=None):
        return False

    def set_steering_param_dirty(self, name=None, flag=True):
        pass

    # ------------------------------------------------------------------ headless windows
    def add_new_plot_window(self, title="", x_axis_title="", y_axis_title="", x_scale_type="linear",
                            y_scale_type="linear", grid=True, config_options=None):
        if title in self.plot_dict:
            raise RuntimeError(f"PLOT WINDOW: {title} already exists. Please choose a different name")
        _setup.warn_once("plot_window", "add_new_plot_window: plot windows need CompuCell3D's Player; running "
                                        "headless, calls on plot windows are ignored")
        w = PlotWindowDummy()
        self.plot_dict[title] = w
        return w

    addNewPlotWindow = add_new_plot_window

    def add_new_message_window(self, title=""):
        if title in self.msg_dict:
            raise RuntimeError(f"Message window: {title} already exists. Please choose a different name")
        _setup.warn_once("message_window", "add_new_message_window: message windows need CompuCell3D's Player; "
                                           "running headless, calls on them are ignored")
        w = PlotWindowDummy()
        self.msg_dict[title] = w
        return w

    def update_all_plots_windows(self):
        pass

    @staticmethod
    def request_screenshot(mcs, screenshot_label):
        _setup.warn_once("screenshot", "request_screenshot: screenshots need CompuCell3D's renderer; ignored "
                                       "(cpm run --png-every N writes field PNGs)")

    # ------------------------------------------------------------------ files
    def open_file(self, abs_path, mode="w", **kwds):
        p = Path(abs_path)
        p.parent.mkdir(parents=True, exist_ok=True)
        try:
            fh = open(p, mode)
        except OSError:
            print(f"Could not open file: {abs_path} for writing")
            return None, None
        return fh, p

    def open_file_in_simulation_output_folder(self, file_name, mode="w", **kwds):
        if self.output_dir is not None:
            return self.open_file(Path(self.output_dir).joinpath(file_name), mode=mode, **kwds)
        return None, None

    @contextmanager
    def open_in_output_folder(self, file_name, mode="w", **kwds):
        fh, p = self.open_file_in_simulation_output_folder(file_name, mode=mode, **kwds)
        try:
            yield fh, p
        finally:
            if fh is not None:
                fh.close()

    def __repr__(self):
        return f"<{type(self).__name__} frequency={self.frequency}>"


_PLUGIN_ATTRS = tuple(a for names in PLUGIN_ATTRIBUTES.values() for a in names)

# CompuCell3D steppable methods this engine does not provide yet: each raises NotImplementedError
_NOT_SUPPORTED = {
    "track_cell_level_scalar_attribute": "attribute tracking fields",
    "track_cell_level_vector_attribute": "attribute tracking fields",
    "histogram_scalar_attribute": "attribute histograms",
    "resize_and_shift_lattice": "resizing the lattice", "resizeAndShiftLattice": "resizing the lattice",
    "change_number_of_work_nodes": "parallel work nodes",
    "changeNumberOfWorkNodes": "parallel work nodes",
    "merge_cells": "merge_cells",
    "cell_velocity": "cell velocities",
    "get_copy_of_cell_boundary_pixels": "boundary pixel copies",
    "getCopyOfCellBoundaryPixels": "boundary pixel copies",
    "hex2Cartesian": "hexagonal lattices", "cartesian2Hex": "hexagonal lattices",
    "hex2CartesianPython": "hexagonal lattices", "hex_2_cartesian_python": "hexagonal lattices",
    "copy_cell_attribute_field_values_to": "extra visualisation fields",
    "copy_legacy_concentration_field": "chemical fields",
    "get_screenshot_data": "screenshots", "set_screenshot_data": "screenshots",
    "save_screenshot_data": "screenshots", "load_screenshot_data": "screenshots",
    "initialize_tracking_fields": "attribute tracking fields", "update_tracking_fields": "attribute tracking fields",
    "initialize_tracking_plots": "attribute tracking plots", "update_tracking_plots": "attribute tracking plots",
    "update_tracking_histogram": "attribute histograms",
    "hex_2_cartesian": "hexagonal lattices", "cartesian_2_hex": "hexagonal lattices",
    "add_maboss_to_cell": "MaBoSS models",
    "request_movie": "movies", "get_unit_conversion_factors": "unit conversion factors",
}


def _unsupported(method, feature):
    def f(self, *args, **kwargs):
        raise NotImplementedError(f"self.{method}(): {feature} is not supported yet by cpm's CompuCell3D layer")
    f.__name__ = method
    return f


for _m, _feat in _NOT_SUPPORTED.items():
    setattr(SteppableBasePy, _m, _unsupported(_m, _feat))
del _m, _feat

# per-attempt energy records (steppables/energy_records.py)
from .energy_records import get_energy_calculations as _gec  # noqa: E402
SteppableBasePy.get_energy_calculations = _gec
del _gec

# whole-region edits of the cell field (steppables/lattice_edit.py)
from .lattice_edit import METHODS as _EDITS  # noqa: E402
for _m, _f in _EDITS.items():
    setattr(SteppableBasePy, _m, _f)
del _m, _f

# the Secretion plugin's FieldSecretor (steppables/field_secretor.py)
from .field_secretor import get_field_secretor as _gfs  # noqa: E402
SteppableBasePy.get_field_secretor = SteppableBasePy.getFieldSecretor = _gfs
del _gfs

# extra visualisation fields (steppables/extra_fields.py)
from .extra_fields import ExtraFieldMethods  # noqa: E402
for _m, _f in vars(ExtraFieldMethods).items():
    if _m.startswith("create"):
        setattr(SteppableBasePy, _m, _f)
del _m, _f

# a pixel's neighbours up to a neighbour order (steppables/pixel_neighbors.py)
from .pixel_neighbors import get_pixel_neighbors_based_on_neighbor_order as _gpn  # noqa: E402
SteppableBasePy.get_pixel_neighbors_based_on_neighbor_order = SteppableBasePy.getPixelNeighborsBasedOnNeighborOrder = _gpn
del _gpn


class RunBeforeMCSSteppableBasePy(SteppableBasePy):
    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)
        self.runBeforeMCS = 1


class SecretionBasePy(SteppableBasePy):
    """Runs before each MCS (``self.field`` and ``self.get_field_secretor`` work)."""

    def __init__(self, frequency=1):
        SteppableBasePy.__init__(self, frequency)
        self.runBeforeMCS = 1


# cell division lives in its own module (it needs SteppableBasePy, defined above)
from .mitosis import MitosisSteppableBase, MitosisSteppableClustersBase  # noqa: E402
