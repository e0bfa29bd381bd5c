"""The Python plugin objects of AdhesionFlex, ContactLocalProduct and ContactMultiCad:
CompuCell3D's method names and semantics (vector sizes, Medium, error values, float32
storage), the data accessors reached with ``cell.extraAttribPtr``, writes seen by the kernel
without recompiling, and the handles steppables get."""
import numpy as np
import pytest

from cpm.simulation import Simulation
from steppables.facades import of
from tests.energy.test_molecule_contact_delta import adhesion, local_product, multi_cad
from tests.helpers import fill_random_cells, make_model

f32 = lambda v: [float(np.float32(x)) for x in v]


def _sim(plugin, n_cells=6):
    sim = Simulation(make_model((14, 13, 1), plugins=[plugin], neighbor_order=2), sampler="exact", seed=3)
    fill_random_cells(sim, n_cells=n_cells, seed=4, block=3)
    return sim


def test_adhesion_flex_plugin_methods():
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    af = of(sim.terms[0])
    c = int(sim.cells.alive_ids()[0])
    assert af.getAdhesionMoleculeNameVec() == ["NCad", "NCam", "Int"]
    # before the first energy evaluation: a cell's vector is [0]; Medium's one zero per molecule
    assert af.getAdhesionMoleculeDensityVector(c) == [0.0]
    assert af.getMediumAdhesionMoleculeDensityVector() == [0.0, 0.0, 0.0]
    af.setAdhesionMoleculeDensityVector(c, [1, 2, 3])            # sizes differ: not assigned
    assert af.getAdhesionMoleculeDensityVector(c) == [0.0]
    sim.terms[0].before_sweep(sim)                               # the deferred initialisation
    t = int(sim.cells.ci[c, 0])
    assert af.getAdhesionMoleculeDensityVector(c) == f32({1: [2.0, 1.5, 0.1], 2: [0.3, 3.0, 1.0]}[t])
    assert af.getMediumAdhesionMoleculeDensityVector() == [0.5, 0.0, 1.25]
    af.setAdhesionMoleculeDensityVector(c, [1.1, 2, 3])          # same size: assigned (float32)
    assert af.getAdhesionMoleculeDensityVector(c) == f32([1.1, 2, 3])
    af.setAdhesionMoleculeDensity(c, "Int", 7.25)
    af.setAdhesionMoleculeDensity(c, "NoSuch", 9.0)              # unknown name: ignored
    af.setAdhesionMoleculeDensityByIndex(c, 5, 9.0)              # outside the vector: ignored
    assert af.getAdhesionMoleculeDensity(c, "Int") == 7.25
    assert af.getAdhesionMoleculeDensityByIndex(c, 5) == -1000000.0
    assert af.getAdhesionMoleculeDensity(c, "NoSuch") == -1000000.0
    assert af.getAdhesionMoleculeDensity(None, "Int") == -1000000.0
    assert af.getAdhesionMoleculeDensityVector(None) == [-1000000.0]
    af.setAdhesionMoleculeDensity(None, "Int", 3.0)              # Medium through the cell setters: no-op
    af.setMediumAdhesionMoleculeDensity("NCam", 2.8)
    af.setMediumAdhesionMoleculeDensityByIndex(0, 16.8)
    assert af.getMediumAdhesionMoleculeDensityVector() == f32([16.8, 2.8, 1.25])
    assert af.getMediumAdhesionMoleculeDensity("NCam") == f32([2.8])[0]
    assert af.getMediumAdhesionMoleculeDensityByIndex(3) == -1000000.0
    # a longer vector widens the storage; the kernel reads only the declared molecules
    af.assignNewAdhesionMoleculeDensityVector(c, [1, 2, 3, 4, 5])
    assert af.getAdhesionMoleculeDensityVector(c) == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert sim.TP[0][0].shape[1] == 5 and sim.TP[0][0] is sim.terms[0].vec.values
    # binding parameters
    af.setBindingParameterDirect("NCad", "Int", 4.5)
    assert af.getBindingParameterArray()[2][0] == af.getBindingParameterArray()[0][2] == 4.5
    with pytest.raises(ValueError, match="molecule name:Nope not found"):
        af.setBindingParameterDirect("Nope", "Int", 1.0)
    # the accessor
    d = af.getAdhesionFlexDataAccessorPtr().get(c)
    assert d.adhesionMoleculeDensityVec == [1.0, 2.0, 3.0, 4.0, 5.0]
    d.assignValue(6, 0.5)
    assert d.getValue(6) == 0.5 and d.getValue(5) == 0.0 and d.getValue(9) == 0.0
    assert len(af.getAdhesionMoleculeDensityVector(c)) == 7


def test_adhesion_flex_writes_reach_the_kernel():
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    af = of(sim.terms[0])
    ci, field = sim.cells.ci, sim.lattice.field
    tgt = next(i for i in range(field.size) if field[i] != 0)    # a pixel of a cell, copied over by Medium
    c = int(field[tgt])
    d0, _ = sim.delta_energy(tgt, 0)
    af.setAdhesionMoleculeDensity(c, "NCad", 0.01)             # below every density it meets: min() changes
    d1, _ = sim.delta_energy(tgt, 0)
    assert d1 != d0
    assert len(sim.K.evaluate.signatures) == 1                   # no recompilation


def test_adhesion_flex_override_keeps_python_densities():
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    af = of(sim.terms[0])
    c = int(sim.cells.alive_ids()[0])
    af.assignNewAdhesionMoleculeDensityVector(c, [9, 9, 9])
    af.overrideInitialization()
    sim.terms[0].before_sweep(sim)
    assert af.getAdhesionMoleculeDensityVector(c) == [9.0, 9.0, 9.0]


def test_contact_local_product_plugin_methods():
    sim = _sim(local_product())
    clp = of(sim.terms[0])
    c = int(sim.cells.alive_ids()[0])
    assert clp.getCadherinConcentrationVec(c) == [0.0, 0.0]      # CompuCell3D's default jVec
    clp.setJVecValue(c, 0, 2.1)
    clp.setCadherinConcentration(c, 1, 3.5)
    assert clp.getJVecValue(c, 0) == f32([2.1])[0] and clp.getCadherinConcentration(c, 1) == 3.5
    with pytest.raises(IndexError, match="index 2 is outside it"):
        clp.setJVecValue(c, 2, 1.0)
    with pytest.raises(TypeError, match="Medium"):
        clp.setJVecValue(None, 0, 1.0)
    clp.setCadherinConcentrationVec(c, [1, 2, 3])
    assert clp.getContactProductDataAccessorPtr().get(c).jVec == [1.0, 2.0, 3.0]
    clp.setContactEnergy("T1", "T2", -7.5)
    assert sim.terms[0].K[1, 2] == sim.terms[0].K[2, 1] == -7.5
    with pytest.raises(ValueError, match="unknown cell type 'T9'"):
        clp.setContactEnergy("T9", "T2", 1.0)


def test_contact_multi_cad_plugin_methods():
    sim = _sim(multi_cad())
    cmc = of(sim.terms[0])
    c = int(sim.cells.alive_ids()[0])
    d = cmc.getContactMultiCadDataAccessorPtr().get(c)
    assert d.jVec == [0.0]                                       # CompuCell3D's default jVec
    d.assignValue(2, 1.5)                                        # grows with zeros
    assert d.jVec == [0.0, 0.0, 1.5] and d.getValue(7) == 0.0
    cmc.setContactEnergy("T1", "Medium", 3.0)
    assert sim.terms[0].E[1, 0] == sim.terms[0].E[0, 1] == 3.0
    assert cmc.getCadherinNames() == ["A", "B", "C"]


def test_steppable_handles_extra_attrib_ptr_and_clone():
    from steppables import SteppableBasePy, run_steppables
    seen = {}

    class Probe(SteppableBasePy):
        def start(self):
            from cc3d.cpp import CompuCell
            af = self.adhesionFlexPlugin
            seen["same"] = af is self.adhesion_flex_plugin is CompuCell.getAdhesionFlexPlugin()
            seen["others"] = (self.contactLocalProductPlugin, self.contactMultiCadPlugin)
            cells = list(self.cell_list)
            a, b = cells[0], cells[1]
            acc = af.getAdhesionFlexDataAccessorPtr()
            acc.get(a.extraAttribPtr).assignAdhesionMoleculeDensityVector([1.5, 2.5, 3.5])
            self.clone_attributes(a, b)
            seen["clone"] = af.getAdhesionMoleculeDensityVector(b)
            af.overrideInitialization()

        def step(self, mcs):
            seen["step"] = self.adhesionFlexPlugin.getAdhesionMoleculeDensityVector(list(self.cell_list)[1])

    from steppables.compat import aliases
    sim = _sim(adhesion("min(Molecule1,Molecule2)"))
    with aliases():
        res = run_steppables(sim, [Probe(frequency=1)], steps=2)
    assert seen["same"] and seen["others"] == (None, None)
    assert res.sweeps >= 1                        # the copied densities survived a sweep (override)
    assert seen["clone"] == seen["step"] == [1.5, 2.5, 3.5]


def test_scenes_without_these_plugins_do_not_compile_them(specialised_kernels):
    """DESIGN property 2: the kernel of a scene that does not declare them has none of their code."""
    from pathlib import Path
    from tests.helpers import contact, volume
    modules = ("cpm.energy.adhesion_flex", "cpm.energy.contact_local_product", "cpm.energy.contact_multi_cad")
    plain = Simulation(make_model((12, 12, 1), plugins=[volume(), contact()]), sampler="exact", seed=1)
    src = Path(plain.K.__file__).read_text()
    assert not any(m in src for m in modules)
    for plugin, m in zip((adhesion("min(Molecule1,Molecule2)"), local_product(), multi_cad()), modules):
        src = Path(_sim(plugin).K.__file__).read_text()
        assert m in src and [x for x in modules if x in src] == [m]
