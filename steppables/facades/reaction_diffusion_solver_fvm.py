"""``self.reaction_diffusion_solver_fvm``: CompuCell3D's ReactionDiffusionSolverFVM methods over
the engine's solver (cpm/pde/fvm.py).

Points are ``Point3D`` (or ``[x, y, z]``); physical points (lists of floats, in DeltaX units)
are mapped as CompuCell3D maps them (``int(x / DeltaX)`` per axis).  Surface names are
CompuCell3D's ``MinX``, ``MaxX``, ``MinY``, ``MaxY``, ``MinZ``, ``MaxZ``.  Cell coefficients
set before the solver's first step are overwritten by that step (CompuCell3D loads every
cell's coefficients from its type then).
"""
from __future__ import annotations

import numpy as np

from cpm.model.fvm import MODE_BY_TYPE, MODE_CONSTANT, MODE_FIELD_EVERYWHERE, MODE_FIELD_IN_MEDIUM
from cpm.pde.fvm import K_DIFFUSIVE, K_FLUX, K_PERMEABLE, K_VALUE
from cpm.cells import TYPE
from ..cells import cell_id_of


class ReactionDiffusionSolverFVMSteppable:
    def __init__(self, session, solver):
        self._session = session
        self._s = solver

    def __repr__(self):
        return f"<ReactionDiffusionSolverFVM fields {', '.join(self._s.names)}>"

    # ------------------------------------------------------------ helpers
    def _site(self, pt):
        s = self._s
        if isinstance(pt, (list, tuple)) and pt and isinstance(pt[0], float):
            pt = [int(v / s.lengths[a]) for a, v in enumerate(pt)]
        x, y, z = (pt.x, pt.y, pt.z) if hasattr(pt, "x") else pt
        return s.site(x, y, z)

    def _f(self, field_name):
        return self._s.field_index(field_name)

    # ------------------------------------------------------------ boundary and surface conditions
    def useFixedConcentration(self, field_name, surface_name, val, pt):
        self._s.set_surface(self._f(field_name), self._site(pt), self._s.surface(surface_name), K_VALUE,
                            float(np.float32(val)))

    def useFixedFluxSurface(self, field_name, surface_name, outward_flux_val, pt):
        self._s.set_surface(self._f(field_name), self._site(pt), self._s.surface(surface_name), K_FLUX,
                            float(np.float32(outward_flux_val)))

    def useFixedFVConcentration(self, field_name, val, pt):
        self._s.fix_volume(self._f(field_name), self._site(pt), float(np.float32(val)))

    def useDiffusiveSurface(self, field_name, surface_name, pt):
        self._s.set_surface(self._f(field_name), self._site(pt), self._s.surface(surface_name), K_DIFFUSIVE)

    def useDiffusiveSurfaces(self, field_name, pt=None):
        i = self._f(field_name)
        if pt is None:
            self._s.kind[i, :, :] = K_DIFFUSIVE
        else:
            self._s.kind[i, self._site(pt), :] = K_DIFFUSIVE

    def usePermeableSurface(self, field_name, surface_name, pt):
        self._s.set_surface(self._f(field_name), self._site(pt), self._s.surface(surface_name), K_PERMEABLE)

    def usePermeableSurfaces(self, field_name, activate=True):
        i = self._f(field_name)
        self._s.kind[i, :, :] = K_PERMEABLE if activate else K_DIFFUSIVE
        self._s.fields[i].simple_permeable = bool(activate)

    # ------------------------------------------------------------ diffusivity modes and fields
    def _mode(self, field_name, mode, d=None):
        i = self._f(field_name)
        f = self._s.fields[i]
        if mode in (MODE_FIELD_IN_MEDIUM, MODE_FIELD_EVERYWHERE) and f.name + "Diff" not in self._s.sim.fields:
            raise NotImplementedError(f"ReactionDiffusionSolverFVM: a diffusivity field for {field_name} that the "
                                      "XML did not declare is not supported yet (declare "
                                      "<DiffusivityFieldInMedium/> or <DiffusivityFieldEverywhere/>)")
        self._s.mode[i] = mode
        if d is not None:
            self._s.constant_d[i] = float(d)

    def useConstantDiffusivity(self, field_name, diffusivity_coefficient=None):
        self._mode(field_name, MODE_CONSTANT, diffusivity_coefficient)

    def useConstantDiffusivityByType(self, field_name, diffusivity_coefficient=None):
        self._mode(field_name, MODE_BY_TYPE, diffusivity_coefficient)

    def useFieldDiffusivityInMedium(self, field_name):
        self._mode(field_name, MODE_FIELD_IN_MEDIUM)

    def useFieldDiffusivityEverywhere(self, field_name):
        self._mode(field_name, MODE_FIELD_EVERYWHERE)

    def setDiffusivityFieldPtVal(self, field_name, pt, val):
        x, y, z = (pt.x, pt.y, pt.z) if hasattr(pt, "x") else pt
        self._s.sim.fields.view(field_name + "Diff")[x, y, z] = np.float32(val)

    # ------------------------------------------------------------ concentrations
    def getConcentrationFieldPtVal(self, field_name, pt):
        return self._s.get_concentration(self._f(field_name), self._site(pt))

    def setConcentrationFieldPtVal(self, field_name, pt, val):
        self._s.set_concentration(self._f(field_name), self._site(pt), val)

    # ------------------------------------------------------------ cells
    def _cell(self, cell, what):
        cid = cell_id_of(cell, what)
        if cid == 0:
            raise ValueError(f"ReactionDiffusionSolverFVM.{what}: Inappropriate call to medium coefficient")
        return self._s.cell_arrays(cid)

    def getCellDiffusivityCoefficient(self, cell, field_name):
        return float(self._s.cell_d[self._f(field_name)][self._cell(cell, "getCellDiffusivityCoefficient")])

    def setCellDiffusivityCoefficient(self, cell, field_name, diffusivity_coefficient=None):
        i, cid = self._f(field_name), self._cell(cell, "setCellDiffusivityCoefficient")
        if diffusivity_coefficient is None:
            t = int(self._s.sim.cells.ci[cid, TYPE])
            diffusivity_coefficient = self._s.type_d[i, t]
        self._s.cell_d[i][cid] = float(diffusivity_coefficient)

    def setCellPermeationCoefficient(self, cell, n_cell_type_id, field_name, permeation_coefficient=None):
        i, cid = self._f(field_name), self._cell(cell, "setCellPermeationCoefficient")
        if permeation_coefficient is None:
            permeation_coefficient = self._s.perm_tab[i, int(self._s.sim.cells.ci[cid, TYPE]), n_cell_type_id]
        self._s.cell_perm[i][cid, int(n_cell_type_id)] = float(permeation_coefficient)

    def setCellPermeableBiasCoefficient(self, cell, n_cell_type_id, field_name, bias=None):
        i, cid = self._f(field_name), self._cell(cell, "setCellPermeableBiasCoefficient")
        if bias is None:
            bias = self._s.bias_tab[i, int(self._s.sim.cells.ci[cid, TYPE]), n_cell_type_id]
        self._s.cell_bias[i][cid, int(n_cell_type_id)] = float(bias)

    def getCellOutwardFlux(self, cell, field_name):
        return float(self._s.cell_out[self._f(field_name)][self._cell(cell, "getCellOutwardFlux")])

    def setCellOutwardFlux(self, cell, field_name, outward_flux):
        self._s.set_cell_outward_flux(self._f(field_name), self._cell(cell, "setCellOutwardFlux"), outward_flux)

    # ------------------------------------------------------------ reactions, time, lengths
    def setFieldExpressionMultiplier(self, field_name, expr):
        self._s.set_expression(self._f(field_name), multiplier=expr)

    def setFieldExpressionIndependent(self, field_name, expr):
        self._s.set_expression(self._f(field_name), independent=expr)

    loadFieldExpressionMultiplier = setFieldExpressionMultiplier
    loadFieldExpressionIndependent = setFieldExpressionIndependent

    def getFieldSymbol(self, field_name):
        return self._s.symbols[self._f(field_name)]

    def getPhysicalTime(self):
        return self._s.phys_time

    def getTimeStep(self):
        return self._s.inc_time

    def getIntegrationTimeStep(self):
        return self._s.integration_time_step

    def getUnitsTime(self):
        return self._s.spec.unit

    def getLength(self, dim_index):
        return self._s.lengths[dim_index]

    def getLengths(self):
        return list(self._s.lengths)

    def getSurfaceIndexByName(self, surface_name):
        return self._s.surface(surface_name)

    def getFieldIndexByName(self, field_name):
        return self._f(field_name)

    def updateFluctuationCompensator(self):
        pass                                   # no compensator: <FluctuationCompensator/> is refused


def facade(session, solver):
    return ReactionDiffusionSolverFVMSteppable(session, solver)
