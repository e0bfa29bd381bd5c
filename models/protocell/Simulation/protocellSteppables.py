"""Steppables of the protocell project, written against CompuCell3D's Python API.

Model: Uppington et al., J. Micro-Bio Robotics (2023); every number below is in
shared/paper/PROTOCELL-MODEL.md.  Four steppables, registered in this order:

* ConstraintInitializerSteppable (start only): every ProtocellPassive / ActiveA / ActiveB
  cell gets targetVolume = floor(π r²) = 78, lambdaVolume 20, targetSurface 8 r = 40,
  lambdaSurface 2, LengthConstraint (λ 20, target = minor target = 2 r = 10), its phenotype in
  ``cell.dict['Phenotype']`` (Passive, Active1 = early, Active2 = late) and type Protocell.
* ActuationSteppable (every 10 MCS): stage = floor(mcs / 100) mod 4; Active1 cells expand in
  stages 1-2, Active2 cells in stages 2-3, otherwise contract: targetVolume ± 7.8 clamped to
  [78, 156]; then LengthConstraint target (major and minor) = d = 2 √(V_T / π), targetSurface
  = 4 d, lambdaVolume = lambdaSurface = 10.  Passive cells never change.
* LinkUpdaterSteppable (every 10 MCS): each FPP link between Protocells gets target distance
  (targetLength₁ + targetLength₂)/2 + 1, λ unchanged, max distance 100.
* RecordSteppable (every 100 MCS): the morphology's position (mean of its cells' centres of
  mass) at MCS 100 (the first call with 100 ≤ mcs < 100 + frequency) and at the end; the
  trajectory every 400 MCS; per replicate zone when several zones share the lattice.  The
  return object (CC3DCaller) holds per-cell 'initial data' / 'final data' as the authors'
  script did, plus the per-zone positions and trajectories.

Parameters come from PARAMETERS, updated by the CC3DCaller input (``sim_input``) or the
constructors' ``params``: e.g. ``{"cycles": 50}`` sets Steps = ((2 + 2)·T + 1)·100.

Each steppable has two implementations of the same arithmetic: the CompuCell3D one (a loop
over cells through the documented API; what runs in CompuCell3D) and, when the engine is
cpm, a vectorised one over cpm's cell and link arrays (``cpm.protocell.fastpath``).  They
give bit-identical simulations (tests/protocell/test_protocell_physics.py); set
``params["vectorised"] = False`` to force the per-cell loops.
"""
from cc3d.core.PySteppables import *
from cc3d import CompuCellSetup

import numpy as np

try:                                          # cpm's vectorised helpers; absent in CompuCell3D
    from cpm.protocell import fastpath as _fast
except ImportError:                           # pragma: no cover - CompuCell3D
    _fast = None

PARAMETERS = {
    "cell_diameter": 10.0,            # µm (= px): an unstimulated cell is 10 µm wide
    "actuate_period": 100,            # MCS per actuation stage; a cycle is (2 + 2) stages = 400 MCS
    "actuate_scale": 2.0,             # the volume doubles when fully expanded
    "num_active_types": 2,            # early (Active1) and late (Active2)
    "lambda_volume": 20.0,            # at start
    "lambda_surface": 2.0,            # at start
    "lambda_length": 20.0,
    "lambda_volume_actuated": 10.0,   # set on every actuation call (active cells)
    "lambda_surface_actuated": 10.0,
    "link_gap": 1.0,                  # FPP target = (L₁ + L₂)/2 + link_gap
    "link_max_distance": 100.0,
    "cycles": None,                   # T: None keeps the XML's Steps
    "zone": None,                     # side of a replicate's zone (px); None = the lattice's x size
    "vectorised": True,               # use cpm's arrays when the engine is cpm
    "connectivity_check_every": 0,    # >0: count cells that are not 4-connected every N MCS (diagnostic)
}


def vol2diam(vol):
    return 2 * (vol / np.pi) ** 0.5


def saturate(val, min_bound, max_bound):
    return min(max(val, min_bound), max_bound)


def steps_for_cycles(cycles, period=100, num_active_types=2):
    return int(((num_active_types + 2) * int(cycles) + 1) * period)


class _ProtocellSteppable(SteppableBasePy):
    def __init__(self, frequency=1, params=None):
        SteppableBasePy.__init__(self, frequency)
        self._own_params = dict(params or {})
        self.params = dict(PARAMETERS)

    def read_params(self):
        p = dict(PARAMETERS)
        ext = getattr(self, "external_input", None)       # CC3DCaller's sim_input
        if isinstance(ext, dict):
            p.update({k: v for k, v in ext.items() if k in PARAMETERS})
        p.update(self._own_params)
        self.params = p
        r = p["cell_diameter"] / 2
        self.neutral_volume = int(np.floor(np.pi * r ** 2))
        self.neutral_surface = 8 * r
        return p

    def engine(self):
        """cpm's Simulation when the fast path may be used, else None."""
        if _fast is None or not self.params.get("vectorised", True):
            return None
        return _fast.engine()


class ConstraintInitializerSteppable(_ProtocellSteppable):
    def __init__(self, frequency=1, params=None):
        _ProtocellSteppable.__init__(self, frequency, params)
        self.my_cell_radius = None

    def cell_setup(self, cell):
        cell.targetVolume = self.neutral_volume
        cell.lambdaVolume = self.params["lambda_volume"]
        self.lengthConstraintPlugin.setLengthConstraintData(cell, self.params["lambda_length"],
                                                            2 * self.my_cell_radius, 2 * self.my_cell_radius)
        cell.targetSurface = self.neutral_surface
        cell.lambdaSurface = self.params["lambda_surface"]

    def start(self):
        p = self.read_params()
        self.my_cell_radius = p["cell_diameter"] / 2
        self.shared_steppable_vars["neutral volume"] = self.neutral_volume
        self.shared_steppable_vars["neutral surface"] = self.neutral_surface
        if p.get("cycles") is not None:
            self.set_max_mcs(steps_for_cycles(p["cycles"], p["actuate_period"], p["num_active_types"]))
        for type_id, phenotype in ((self.PROTOCELLPASSIVE, "Passive"), (self.PROTOCELLACTIVEA, "Active1"),
                                   (self.PROTOCELLACTIVEB, "Active2")):
            for cell in self.cell_list_by_type(type_id):
                self.cell_setup(cell)
                cell.dict["Phenotype"] = phenotype
                cell.type = self.PROTOCELL


class ActuationSteppable(_ProtocellSteppable):
    def __init__(self, frequency=10, params=None):
        _ProtocellSteppable.__init__(self, frequency, params)
        self.my_period = None
        self.my_scale = None
        self.my_rate_per_vol = None
        self.my_max_vol = None
        self.my_num_act = None
        self._fast = None

    def start(self):
        p = self.read_params()
        self.my_period = p["actuate_period"]
        self.my_scale = p["actuate_scale"]
        self.my_rate_per_vol = (self.my_scale - 1) / (self.my_period / self.frequency)
        self.my_max_vol = self.neutral_volume * self.my_scale
        self.my_num_act = p["num_active_types"]
        sim = self.engine()
        if sim is not None:
            self._fast = _fast.Actuation(sim, self, self.cell_list_by_type(self.PROTOCELL))

    def stage(self, mcs):
        return int(np.mod(np.floor(mcs / self.my_period), self.my_num_act + 2))

    def step(self, mcs):
        if self._fast is not None:
            self._fast.step(mcs)
            return
        act_stage = self.stage(mcs)
        step = self.my_rate_per_vol * self.neutral_volume
        lam_v = self.params["lambda_volume_actuated"]
        lam_s = self.params["lambda_surface_actuated"]
        for cell in self.cell_list_by_type(self.PROTOCELL):
            phenotype = cell.dict["Phenotype"]
            if "Active" not in phenotype:
                continue
            active_type = int(phenotype[-1])
            switch = active_type <= act_stage <= active_type + self.my_num_act - 1
            coeff = 1.0 if switch else -1.0
            new_vol = saturate(cell.targetVolume + coeff * step, self.neutral_volume, self.my_max_vol)
            cell.targetVolume = new_vol
            new_diam = vol2diam(new_vol)
            lambda_len = self.lengthConstraintPlugin.getLambdaLength(cell)
            self.lengthConstraintPlugin.setLengthConstraintData(cell, lambda_len, new_diam, new_diam)
            cell.targetSurface = 4 * new_diam
            cell.lambdaVolume = lam_v
            cell.lambdaSurface = lam_s


class LinkUpdaterSteppable(_ProtocellSteppable):
    def __init__(self, frequency=10, params=None):
        _ProtocellSteppable.__init__(self, frequency, params)
        self.FPPplugin = None
        self._fast = None

    def start(self):
        self.read_params()
        self.FPPplugin = CompuCell.getFocalPointPlasticityPlugin()
        sim = self.engine()
        if sim is not None:
            self._fast = _fast.LinkUpdater(sim, self.PROTOCELL, self.params)

    def step(self, mcs):
        if self._fast is not None:
            self._fast.step(mcs)
            return
        gap = self.params["link_gap"]
        max_d = self.params["link_max_distance"]
        lc = self.lengthConstraintPlugin
        for cell in self.cell_list_by_type(self.PROTOCELL):
            length1 = lc.getTargetLength(cell)
            for fppd in FocalPointPlasticityDataList(self.FPPplugin, cell):
                other = fppd.neighborAddress
                if other.type == self.PROTOCELL:
                    dist = (length1 + lc.getTargetLength(other)) / 2 + gap
                    self.FPPplugin.setFocalPointPlasticityParameters(cell, other, fppd.lambdaDistance, dist, max_d)


class RecordSteppable(_ProtocellSteppable):
    """Positions of each replicate's morphology: mean of its cells' centres of mass."""

    def __init__(self, frequency=100, params=None):
        _ProtocellSteppable.__init__(self, frequency, params)
        self.my_trackX = []                # mean over all Protocells (the authors' trackX/Y)
        self.my_trackY = []
        self.track_mcs = []
        self.zone_of = {}                  # cell id -> zone index (from the initial position)
        self.n_zones = 1
        self.zone_tracks = []              # per sample: array (n_zones, 2)
        self.initial = None                # (n_zones, 2) at the initial record
        self.final = None
        self.initial_mcs = None
        self.final_mcs = None
        self.disconnected = []             # (mcs, number of Protocells not 4-connected) when checked
        self._fast = None

    def start(self):
        p = self.read_params()
        dim = self.dim
        self.zone = int(p["zone"] or dim.x)
        self.grid = max(1, dim.x // self.zone)
        self.n_zones = self.grid * max(1, dim.y // self.zone)
        self.start_time = p["actuate_period"]
        self.cycle = (p["num_active_types"] + 2) * p["actuate_period"]
        sim = self.engine()
        if sim is not None:
            self._fast = _fast.Recorder(sim, self.PROTOCELL, self.zone, self.grid, self.n_zones)

    # ---- the CompuCell3D implementation
    def _zone_index(self, x, y):
        zx = min(int(x // self.zone), self.grid - 1)
        zy = min(int(y // self.zone), self.grid - 1)
        return zx * self.grid + zy

    def positions(self):
        """(n_zones, 2) mean centre of mass of each zone's cells (NaN where a zone has none)."""
        if self._fast is not None:
            return self._fast.positions(self.zone_of or None)
        sums = np.zeros((self.n_zones, 2))
        counts = np.zeros(self.n_zones)
        for cell in self.cell_list_by_type(self.PROTOCELL):
            z = self.zone_of.get(cell.id)
            if z is None:
                z = self._zone_index(cell.xCOM, cell.yCOM)
            sums[z, 0] += cell.xCOM
            sums[z, 1] += cell.yCOM
            counts[z] += 1
        with np.errstate(invalid="ignore", divide="ignore"):
            return sums / counts[:, None]

    def step(self, mcs):
        if self.initial is None and self.start_time <= mcs < self.start_time + self.frequency:
            if self._fast is not None:
                self.zone_of = self._fast.assign_zones()
            else:
                self.zone_of = {cell.id: self._zone_index(cell.xCOM, cell.yCOM)
                                for cell in self.cell_list_by_type(self.PROTOCELL)}
            for cell in self.cell_list_by_type(self.PROTOCELL):
                cell.dict["initial data"] = np.array([cell.xCOM, cell.yCOM, cell.zCOM])
            self.initial = self.positions()
            self.initial_mcs = mcs
        if mcs % self.cycle == 0:
            pos = self.positions()
            self.zone_tracks.append(pos)
            self.track_mcs.append(mcs)
            cells = self.cell_list_by_type(self.PROTOCELL)
            n = max(len(cells), 1)
            self.my_trackX.append(sum(c.xCOM for c in cells) / n)
            self.my_trackY.append(sum(c.yCOM for c in cells) / n)
        every = self.params.get("connectivity_check_every") or 0
        if every and mcs % every == 0 and _fast is not None:
            self.disconnected.append((mcs, _fast.count_disconnected(_fast.engine(), self.PROTOCELL)))

    def finish(self):
        cells = self.cell_list_by_type(self.PROTOCELL)
        for cell in cells:
            cell.dict["final data"] = np.array([cell.xCOM, cell.yCOM, cell.zCOM])
        self.final = self.positions()
        self.final_mcs = self.mcs
        result = {}
        for label in ("initial data", "final data"):
            arr = np.zeros((len(cells), 2))
            for i, cell in enumerate(cells):
                if label in cell.dict:
                    arr[i, :] = cell.dict[label][:2]
            result[label] = arr
        result["trackX"] = self.my_trackX
        result["trackY"] = self.my_trackY
        result["track_mcs"] = self.track_mcs
        result["zone_initial"] = None if self.initial is None else self.initial.tolist()
        result["zone_final"] = self.final.tolist()
        result["zone_tracks"] = [t.tolist() for t in self.zone_tracks]
        result["zone_displacements"] = (None if self.initial is None else (self.final - self.initial).tolist())
        CompuCellSetup.persistent_globals.return_object = result
