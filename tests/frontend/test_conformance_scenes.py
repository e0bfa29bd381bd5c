"""Every conformance scene loads, or fails only with the not-implemented items listed here."""
from __future__ import annotations

import pytest

from cc3dml import ModelErrors, load_model
from fe_helpers import CONFORMANCE

# scene folder -> features it needs that are not implemented yet (empty: loads completely)
EXPECTED_NOT_IMPLEMENTED = {
    "AdhesionFlexPython_test_run": set(),
    "AdhesionFlexXML_test_run": set(),
    "ChemotaxisCompartment_test_run": set(),
    "CompartmentExampleNewStyle_test_run": set(),
    "CompartmentExample_test_run": set(),
    "ContactLocalProductExampleCustomFunction_test_run": set(),
    "ContactLocalProductExample_test_run": set(),
    "ContactMultiCad_test_run": set(),
    "ConvergentExtension_test_run": set(),
    "Curvature_test_run": set(),
    "ExternalPotential_test_run": set(),
    "FocalPointPlasticityAnchorsPython_test_run": set(),
    "FocalPointPlasticityCompartmentsPython3D_test_run": set(),
    "FocalPointPlasticityCompartmentsPython_test_run": set(),
    "FocalPointPlasticityCustom_test_run": set(),
    "FocalPointPlasticity_test_run": set(),
    "PolarizationOrientationExample_test_run": set(),
    "amoebae_2D_secretion_test_run": set(),
    "amoebae_2D_test_run": set(),
    "bacterium_macrophage_periodic_test_run": set(),
    "bacterium_macrophage_test_run": set(),
    "cellsort_test_run": set(),
    "chemotaxis_by_cell_id_test_run": set(),
    "connectivity_elongation_fast_test_run": set(),
    "connectivity_global_fast_python_test_run": set(),
    "connectivity_global_fast_test_run": set(),
    "elongationFlexTest_test_run": set(),
    "elongationTest3D_test_run": set(),
    "oriented-cellsort_test_run": set(),
    "viscosity_test_run": set(),
}

pytestmark = pytest.mark.skipif(not CONFORMANCE.exists(), reason="conformance data not available")


def scene_file(name):
    d = CONFORMANCE / name
    cc3d = sorted(d.glob("*.cc3d"))
    if cc3d:
        return cc3d[0], {}
    # three scenes ship without a .cc3d: their PIFName is relative to the scene folder
    return sorted((d / "Simulation").glob("*.xml"))[0], {"base_dir": str(d)}


def load(name, **kw):
    path, extra = scene_file(name)
    return load_model(path, **extra, **kw)


def test_every_scene_is_listed():
    found = {p.name for p in CONFORMANCE.iterdir() if p.is_dir()}
    assert found == set(EXPECTED_NOT_IMPLEMENTED)


@pytest.mark.parametrize("name", sorted(EXPECTED_NOT_IMPLEMENTED))
def test_scene_loads_or_needs_only_unimplemented(name):
    expected = EXPECTED_NOT_IMPLEMENTED[name]
    if not expected:
        m = load(name)
        assert m.not_implemented == []
        return
    with pytest.raises(ModelErrors) as ei:
        load(name)
    e = ei.value
    assert e.only_not_implemented, e.messages()
    assert set(e.not_implemented) == expected
    assert e.spec is not None                 # the implemented part is still available
    # and a tool may take the implemented part explicitly
    m = load(name, allow_not_implemented=True)
    assert set(m.not_implemented) == expected
    assert all(p.name not in expected for p in m.plugins)


def test_cellsort_contents():
    m = load("cellsort_test_run")
    assert m.cc3d_version == "3.6.1"
    assert m.type_names == {0: "Medium", 1: "Condensing", 2: "NonCondensing"}
    assert [p.name for p in m.plugins] == ["Volume", "CellType", "Contact"]
    assert m.implicit == ["VolumeTracker"]
    assert m.potts.dim == (100, 100, 1) and m.potts.test_run and m.potts.random_seed == 1
    vol = m.plugin("Volume").params
    assert (vol.mode, vol.target, vol.lambda_) == ("global", 25.0, 2.0)
    contact = m.plugin("Contact").params
    assert contact.neighbor_order == 2 and contact.missing_pairs == []
    (pif,) = m.initializers
    assert pif.path == str(CONFORMANCE / "cellsort_test_run" / "Simulation" / "initial_configuration.piff")
    assert len(pif.boxes) > 100 and pif.boxes[0].cluster_id is not None
    assert m.xml_root is not None and m.xml_root.tag == "CompuCell3D"
    assert m.source_file.endswith("cellsort_2D.xml")


def test_elongation_flex_boundary_x_twice_first_wins():
    m = load("elongationFlexTest_test_run", allow_not_implemented=True)
    assert m.potts.boundary == ("NoFlux", "NoFlux", "NoFlux")      # NoFlux first, Periodic second
    assert any("<Boundary_x> is given 2 times; the first one is used" in w for w in m.warnings)


def test_flip_neighbor_max_distance_in_3d_scene():
    # CompartmentExample: 3D lattice, FlipNeighborMaxDistance 1.75 -> shells 1, sqrt2, sqrt3 -> order 3
    m = load("CompartmentExample_test_run", allow_not_implemented=True)
    assert m.potts.dim[2] > 1
    assert m.potts.flip_neighbor_max_distance == 1.75
    assert m.potts.neighbor_order == 3


def test_surface_with_volume_children_is_by_cell():
    # PolarizationOrientationExample writes TargetVolume/LambdaVolume inside Surface: CompuCell3D
    # then uses per-cell surface parameters (its trace shows Surface dE = 0)
    m = load("PolarizationOrientationExample_test_run", allow_not_implemented=True)
    assert m.plugin("Surface").params.mode == "by_cell"
    assert any("unknown element <TargetVolume> in the Surface plugin" in w and "TargetSurface" in w
               for w in m.warnings)


def test_blob_and_uniform_initializers():
    m = load("PolarizationOrientationExample_test_run", allow_not_implemented=True)
    (blob,) = m.initializers
    (r,) = blob.regions
    assert (r.center, r.radius, r.gap, r.width, r.types) == ((50, 50, 0), 4, 0, 5, (1,))
    m = load("ConvergentExtension_test_run", allow_not_implemented=True)
    (uni,) = m.initializers
    (r,) = uni.regions
    assert (r.box_min, r.box_max, r.width, r.gap) == ((10, 10, 0), (40, 40, 1), 6, 0)


def test_volume_flex_alias_keeps_xml_name():
    m = load("CompartmentExample_test_run", allow_not_implemented=True)
    p = m.plugin("Volume")
    assert p.xml_name == "VolumeFlex" and p.params.mode == "by_type"
    assert m.plugin("Surface").xml_name == "SurfaceFlex"
