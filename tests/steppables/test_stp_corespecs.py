"""``cc3d.core.PyCoreSpecs`` (steppables/corespecs.py): every spec's XML parses to the same model as
the equivalent hand-written CC3DML, CompuCell3D's defaults and checks, register_specs and run,
steering through ``self.specs``, the bundled example, and CompuCell3D's PyCoreSpecs demos."""
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from cc3dml.parse import parse_element, parse_xml_string
from cpm.cli import main as cli
from tests import cc3d_source
from steppables import corespecs as cs

ROOT = Path(__file__).resolve().parents[2]

SKIP = {"source", "xml_root", "warnings", "source_file", "project", "xml_name"}


def norm(x):
    """A model spec as plain data, without where things came from."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: norm(getattr(x, f.name)) for f in dataclasses.fields(x) if f.name not in SKIP}
    if isinstance(x, dict):
        return {k: norm(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [norm(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    return x


def from_specs(*specs, base=None):
    return parse_element(cs.build_xml(*specs), base)


def from_text(body, base=None):
    return parse_xml_string(f"<CompuCell3D>{body}</CompuCell3D>", base)


POTTS = '<Potts><Dimensions x="30" y="30" z="1"/><Steps>10</Steps><Temperature>10.0</Temperature></Potts>'
TYPES = ('<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/><CellType TypeName="A" TypeId="1"/>'
         '<CellType TypeName="B" TypeId="2"/></Plugin>')


def base_specs():
    return [cs.PottsCore(dim_x=30, dim_y=30, steps=10), cs.CellTypePlugin("A", "B")]


# ------------------------------------------------------------------ each spec vs hand-written CC3DML
def _potts():
    p = cs.PottsCore(dim_x=40, dim_y=30, steps=7, fluctuation_amplitude_function="Max", boundary_x="Periodic",
                     boundary_y="Periodic", neighbor_order=3, random_seed=11, offset=0.5)
    p.fluctuation_amplitude_type("A", 5)
    p.fluctuation_amplitude_type("B", 7)
    return [p, cs.CellTypePlugin("A", "B")]


def _types():
    ct = cs.CellTypePlugin("A", "B")
    ct.cell_type_append("W", type_id=5, frozen=True)
    return [cs.PottsCore(dim_x=30, dim_y=30, steps=10), ct]


def _volume():
    v = cs.VolumePlugin(cs.VolumeEnergyParameter("A", target_volume=25, lambda_volume=2.0))
    v.param_new("B", target_volume=16, lambda_volume=1.5)
    return base_specs() + [v]


def _surface():
    s = cs.SurfacePlugin(2, 0.5)
    s.param_new("A", target_surface=20, lambda_surface=0.5)
    s.param_new("B", target_surface=18.5, lambda_surface=1)
    return base_specs() + [s]


def _contact():
    c = cs.ContactPlugin(3, None, True)
    for t1, t2, e in (("Medium", "A", 16), ("A", "A", 2), ("A", "B", 11), ("B", "B", 16), ("B", "Medium", 14),
                      ("Medium", "Medium", 0)):
        c.param_new(type_1=t1, type_2=t2, energy=e)
    return base_specs() + [c]


def _contact_depth():
    c = cs.ContactPlugin(depth=1.5)
    c.param_new("A", "B", 3.5)
    return base_specs() + [c]


def _contact_internal():
    c = cs.ContactInternalPlugin(neighbor_order=2)
    c.param_new("A", "B", 30)
    c.param_new("A", "A", 5)
    return base_specs() + [c]


def _trackers():
    return base_specs() + [cs.CenterOfMassPlugin(), cs.NeighborTrackerPlugin(), cs.PixelTrackerPlugin(track_medium=True),
                           cs.BoundaryPixelTrackerPlugin(neighbor_order=2), cs.MomentOfInertiaPlugin(),
                           cs.SurfaceTrackerPlugin(max_neighbor_order=2)]


def _length():
    lc = cs.LengthConstraintPlugin()
    lc.params_new("A", target_length=12, lambda_length=0.5)
    lc.params_new("B", target_length=10, lambda_length=1, minor_target_length=4)
    return base_specs() + [lc]


def _connectivity():
    g = cs.ConnectivityGlobalPlugin(True, "A")
    g.cell_type_append("B")
    return base_specs() + [cs.ConnectivityPlugin(), g]


def _external():
    e = cs.ExternalPotentialPlugin(lambda_x=-0.5, com_based=True)
    e.param_new("A", x=1.0, z=2)
    return base_specs() + [e]


def _fpp():
    f = cs.FocalPointPlasticityPlugin(2)
    f.params_new("A", "A", lambda_fpp=10, activation_energy=-50, target_distance=7, max_distance=20, max_junctions=2)
    law = cs.LinkConstituentLaw("LambdaExtra*Lambda*(Length-TargetLength)^2")
    law.variable["LambdaExtra"] = 2.0
    f.params_new("A", "B", lambda_fpp=5, activation_energy=-20, target_distance=5, max_distance=15,
                 neighbor_order=2, internal=True, law=law)
    return base_specs() + [f]


def _secretion():
    return base_specs() + [cs.SecretionPlugin(pixel_tracker=False, boundary_pixel_tracker=False)]


def _fields():
    solver = cs.DiffusionSolverFE()
    f = solver.field_new("F")
    f.diff_data.diff_global = 0.1
    f.diff_data.decay_global = 1e-3
    f.diff_data.diff_types["Medium"] = 0.2
    f.diff_data.decay_types["A"] = 0.01
    f.diff_data.init_expression = "x/30"
    f.secretion_data_new("A", 0.5)
    f.secretion_data_new("B", 0.25, contact_type="A")
    f.secretion_data_new("B", 1.0, constant=True)
    f.bcs.y_min_type, f.bcs.y_max_type = "Flux", "Flux"
    f.bcs.x_max_val = 1.0
    chemo = cs.ChemotaxisPlugin()
    c = chemo.param_new("F", solver.registered_name)
    c.params_new("A", lambda_chemo=100.0, sat_cf=0.5)
    c.params_new("B", lambda_chemo=-50.0, towards="Medium")
    return base_specs() + [solver, chemo]


def _adhesion():
    a = cs.AdhesionFlexPlugin(neighbor_order=2)
    a.density_new("M1", "A", 1.0)
    a.density_new("M2", "B", 2.0)
    formula = a.formula_new()
    formula.param_set("M1", "M1", -1.0)
    formula.param_set("M1", "M2", 0.5)
    formula["M2"]["M2"] = 2.0
    return base_specs() + [a]


def _initializers():
    blob = cs.BlobInitializer()
    blob.region_new(width=3, radius=8, center=(15, 15, 0), cell_types=["A", "B"], gap=1)
    unif = cs.UniformInitializer()
    unif.region_new(pt_min=(0, 0, 0), pt_max=(10, 10, 1), width=4, cell_types=["B"])
    return base_specs() + [blob, unif]


CASES = {
    "potts": (_potts, '<Potts><Dimensions x="40" y="30" z="1"/><Steps>7</Steps><FluctuationAmplitude>'
              '<FluctuationAmplitudeParameters CellType="A" FluctuationAmplitude="5"/>'
              '<FluctuationAmplitudeParameters CellType="B" FluctuationAmplitude="7"/></FluctuationAmplitude>'
              '<FluctuationAmplitudeFunctionName>Max</FluctuationAmplitudeFunctionName>'
              '<Boundary_x>Periodic</Boundary_x><Boundary_y>Periodic</Boundary_y><NeighborOrder>3</NeighborOrder>'
              '<RandomSeed>11</RandomSeed><Offset>0.5</Offset></Potts>' + TYPES),
    "celltype": (_types, POTTS + '<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/>'
                 '<CellType TypeName="A" TypeId="1"/><CellType TypeName="B" TypeId="2"/>'
                 '<CellType TypeName="W" TypeId="5" Freeze=""/></Plugin>'),
    "volume": (_volume, POTTS + TYPES + '<Plugin Name="Volume">'
               '<VolumeEnergyParameters CellType="A" TargetVolume="25" LambdaVolume="2"/>'
               '<VolumeEnergyParameters CellType="B" TargetVolume="16" LambdaVolume="1.5"/></Plugin>'),
    "surface": (_surface, POTTS + TYPES + '<Plugin Name="Surface">'
                '<SurfaceEnergyParameters CellType="A" TargetSurface="20" LambdaSurface="0.5"/>'
                '<SurfaceEnergyParameters CellType="B" TargetSurface="18.5" LambdaSurface="1"/>'
                '<NeighborOrder>2</NeighborOrder><ScaleSurface>0.5</ScaleSurface></Plugin>'),
    "contact": (_contact, POTTS + TYPES + '<Plugin Name="Contact"><Energy Type1="Medium" Type2="Medium">0</Energy>'
                '<Energy Type1="A" Type2="Medium">16</Energy><Energy Type1="B" Type2="Medium">14</Energy>'
                '<Energy Type1="A" Type2="A">2</Energy><Energy Type1="B" Type2="A">11</Energy>'
                '<Energy Type1="B" Type2="B">16</Energy><WeightEnergyByDistance/>'
                '<NeighborOrder>3</NeighborOrder></Plugin>'),
    "contact_depth": (_contact_depth, POTTS + TYPES + '<Plugin Name="Contact"><Energy Type1="A" Type2="B">3.5'
                      '</Energy><Depth>1.5</Depth></Plugin>'),
    "contact_internal": (_contact_internal, POTTS + TYPES + '<Plugin Name="ContactInternal">'
                         '<Energy Type1="A" Type2="B">30</Energy><Energy Type1="A" Type2="A">5</Energy>'
                         '<NeighborOrder>2</NeighborOrder></Plugin>'),
    "trackers": (_trackers, POTTS + TYPES + '<Plugin Name="CenterOfMass"/><Plugin Name="NeighborTracker"/>'
                 '<Plugin Name="PixelTracker"><TrackMedium/></Plugin>'
                 '<Plugin Name="BoundaryPixelTracker"><NeighborOrder>2</NeighborOrder></Plugin>'
                 '<Plugin Name="MomentOfInertia"/>'
                 '<Plugin Name="SurfaceTracker"><MaxNeighborOrder>2</MaxNeighborOrder></Plugin>'),
    "length": (_length, POTTS + TYPES + '<Plugin Name="LengthConstraint">'
               '<LengthEnergyParameters CellType="A" TargetLength="12" LambdaLength="0.5"/>'
               '<LengthEnergyParameters CellType="B" TargetLength="10" LambdaLength="1" MinorTargetLength="4"/>'
               '</Plugin>'),
    "connectivity": (_connectivity, POTTS + TYPES + '<Plugin Name="Connectivity"/><Plugin Name="ConnectivityGlobal">'
                     '<FastAlgorithm/><ConnectivityOn Type="A"/><ConnectivityOn Type="B"/></Plugin>'),
    "external_potential": (_external, POTTS + TYPES + '<Plugin Name="ExternalPotential">'
                           '<Lambda x="-0.5" y="0" z="0"/><Algorithm>CenterOfMassBased</Algorithm>'
                           '<ExternalPotentialParameters CellType="A" x="1" y="0" z="2"/></Plugin>'),
    "fpp": (_fpp, POTTS + TYPES + '<Plugin Name="FocalPointPlasticity"><NeighborOrder>2</NeighborOrder>'
            '<Parameters Type1="A" Type2="A"><Lambda>10</Lambda><ActivationEnergy>-50</ActivationEnergy>'
            '<TargetDistance>7</TargetDistance><MaxDistance>20</MaxDistance>'
            '<MaxNumberOfJunctions NeighborOrder="1">2</MaxNumberOfJunctions></Parameters>'
            '<InternalParameters Type1="A" Type2="B"><Lambda>5</Lambda><ActivationEnergy>-20</ActivationEnergy>'
            '<TargetDistance>5</TargetDistance><MaxDistance>15</MaxDistance>'
            '<MaxNumberOfJunctions NeighborOrder="2">1</MaxNumberOfJunctions><LinkConstituentLaw>'
            '<Formula>LambdaExtra*Lambda*(Length-TargetLength)^2</Formula>'
            '<Variable Name="LambdaExtra" Value="2"/></LinkConstituentLaw></InternalParameters></Plugin>'),
    "secretion": (_secretion, POTTS + TYPES + '<Plugin Name="Secretion"><DisablePixelTracker/>'
                  '<DisableBoundaryPixelTracker/></Plugin>'),
    "diffusion_chemotaxis": (_fields, POTTS + TYPES + '<Steppable Type="DiffusionSolverFE"><DiffusionField Name="F">'
                             '<DiffusionData><FieldName>F</FieldName><DiffusionConstant>0.1</DiffusionConstant>'
                             '<DecayConstant>0.001</DecayConstant>'
                             '<DiffusionCoefficient CellType="Medium">0.2</DiffusionCoefficient>'
                             '<DecayCoefficient CellType="A">0.01</DecayCoefficient>'
                             '<InitialConcentrationExpression>x/30</InitialConcentrationExpression></DiffusionData>'
                             '<SecretionData><Secretion Type="A">0.5</Secretion>'
                             '<SecretionOnContact Type="B" SecreteOnContactWith="A">0.25</SecretionOnContact>'
                             '<ConstantConcentration Type="B">1</ConstantConcentration></SecretionData>'
                             '<BoundaryConditions><Plane Axis="X"><ConstantValue PlanePosition="Min" Value="0"/>'
                             '<ConstantValue PlanePosition="Max" Value="1"/></Plane><Plane Axis="Y">'
                             '<ConstantDerivative PlanePosition="Min" Value="0"/>'
                             '<ConstantDerivative PlanePosition="Max" Value="0"/></Plane><Plane Axis="Z">'
                             '<ConstantValue PlanePosition="Min" Value="0"/>'
                             '<ConstantValue PlanePosition="Max" Value="0"/></Plane></BoundaryConditions>'
                             '</DiffusionField></Steppable><Plugin Name="Chemotaxis">'
                             '<ChemicalField Name="F" Source="DiffusionSolverFE">'
                             '<ChemotaxisByType Type="A" Lambda="100" SaturationCoef="0.5"/>'
                             '<ChemotaxisByType Type="B" Lambda="-50" ChemotactTowards="Medium"/>'
                             '</ChemicalField></Plugin>'),
    "adhesion_flex": (_adhesion, POTTS + TYPES + '<Plugin Name="AdhesionFlex"><AdhesionMolecule Molecule="M1"/>'
                      '<AdhesionMolecule Molecule="M2"/>'
                      '<AdhesionMoleculeDensity CellType="A" Molecule="M1" Density="1"/>'
                      '<AdhesionMoleculeDensity CellType="B" Molecule="M2" Density="2"/>'
                      '<BindingFormula Name="Binary"><Formula>min(Molecule1,Molecule2)</Formula><Variables>'
                      '<AdhesionInteractionMatrix><BindingParameter Molecule1="M1" Molecule2="M1">-1'
                      '</BindingParameter><BindingParameter Molecule1="M1" Molecule2="M2">0.5</BindingParameter>'
                      '<BindingParameter Molecule1="M2" Molecule2="M2">2</BindingParameter>'
                      '</AdhesionInteractionMatrix></Variables></BindingFormula>'
                      '<NeighborOrder>2</NeighborOrder></Plugin>'),
    "initializers": (_initializers, POTTS + TYPES + '<Steppable Type="BlobInitializer"><Region><Gap>1</Gap>'
                     '<Width>3</Width><Radius>8</Radius><Center x="15" y="15" z="0"/><Types>A,B</Types></Region>'
                     '</Steppable><Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/>'
                     '<BoxMax x="10" y="10" z="1"/><Gap>0</Gap><Width>4</Width><Types>B</Types></Region>'
                     '</Steppable>'),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_spec_xml_parses_like_hand_written_cc3dml(case):
    make, text = CASES[case]
    specs = make()
    got, want = from_specs(*specs), from_text(text)
    assert norm(got) == norm(want)
    for s in specs:                                  # and the specs validate against each other
        s.validate(*specs)


def test_pif_initializer(tmp_path):
    (tmp_path / "cells.piff").write_text("1 A 0 4 0 4 0 0\n2 B 5 9 0 4 0 0\n")
    got = from_specs(*base_specs(), cs.PIFInitializer("cells.piff"), base=str(tmp_path))
    want = from_text(POTTS + TYPES + '<Steppable Type="PIFInitializer"><PIFName>cells.piff</PIFName></Steppable>',
                     base=str(tmp_path))
    assert norm(got) == norm(want) and len(got.initializers) == 1


def test_exact_xml_text_of_a_few_specs():
    """The element CompuCell3D writes, attribute for attribute (values through str())."""
    def text(spec):
        return spec.xml.getCC3DXMLElementString().replace("\n", "").replace("    ", "")
    assert text(cs.PottsCore(dim_x=100, dim_y=100, steps=1000, neighbor_order=2)) == (
        '<Potts><Dimensions x="100" y="100" z="1"/><Steps>1000</Steps><Temperature>10.0</Temperature>'
        '<NeighborOrder>2</NeighborOrder></Potts>')
    ct = cs.CellTypePlugin("Condensing", "NonCondensing")
    ct.frozen_set("NonCondensing", True)
    assert text(ct) == ('<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/>'
                        '<CellType TypeName="Condensing" TypeId="1"/>'
                        '<CellType TypeName="NonCondensing" TypeId="2" Freeze=""/></Plugin>')
    assert text(cs.ContactPlugin()) == '<Plugin Name="Contact"><NeighborOrder>1</NeighborOrder></Plugin>'
    assert text(cs.ExternalPotentialPlugin(lambda_y=2)) == (
        '<Plugin Name="ExternalPotential"><Lambda x="0.0" y="2" z="0.0"/></Plugin>')
    # CompuCell3D's quirk: a plane writes both sides with the kind of its max side
    bc = cs.PDEBoundaryConditions(x_min_type="Flux", x_max_type="Value", x_max_val=1)
    assert text(bc).startswith('<BoundaryConditions><Plane Axis="X"><ConstantValue PlanePosition="Min" Value="0.0"/>'
                               '<ConstantValue PlanePosition="Max" Value="1"/></Plane>')
    root = cs.build_xml(cs.PottsCore())
    assert root.CC3DXMLElement.tag == "CompuCell3D" and root.CC3DXMLElement.get("Version") == "4.8.0"


# ------------------------------------------------------------------ defaults
def test_defaults_match_compucell3d():
    p = cs.PottsCore()
    assert p.spec_dict == {"dim_x": 1, "dim_y": 1, "dim_z": 1, "steps": 0, "anneal": 0,
                           "fluctuation_amplitude": 10.0, "fluctuation_amplitude_function": "Min",
                           "boundary_x": "NoFlux", "boundary_y": "NoFlux", "boundary_z": "NoFlux",
                           "neighbor_order": 1, "debug_output_frequency": 0, "random_seed": None,
                           "lattice_type": "Cartesian", "offset": 0, "energy_function_calculator": None}
    assert cs.Metadata().spec_dict == {"num_processors": 1, "debug_output_frequency": 0}
    ct = cs.CellTypePlugin("A", "B")
    assert ct.cell_types == ["Medium", "A", "B"] and ct.cell_type_ids == [0, 1, 2] and ct.is_frozen("A") is False
    c = cs.ContactPlugin()
    assert (c.neighbor_order, c.depth, c.weight_energy_by_distance) == (1, None, False)
    s = cs.SurfacePlugin()
    assert (s.neighbor_order, s.scale_surface) == (None, None)
    assert cs.BoundaryPixelTrackerPlugin().neighbor_order == 1 and cs.PixelTrackerPlugin().track_medium is False
    fpp = cs.FocalPointPlasticityPlugin().params_new("A", "B", 1, -1, 5, 10)
    assert (fpp.max_junctions, fpp.neighbor_order, fpp.internal, fpp.law) == (1, 1, False, None)
    assert cs.FocalPointPlasticityPlugin().neighbor_order == 1 and cs.AdhesionFlexPlugin().neighbor_order == 1
    f = cs.AdhesionFlexPlugin().formula_new()
    assert (f.formula_name, f.formula) == ("Binary", "min(Molecule1,Molecule2)")
    sec = cs.SecretionPlugin()
    assert sec.pixel_tracker and sec.boundary_pixel_tracker
    assert [d.__name__ for d in sec.depends_on] == ["PottsCore", "CellTypePlugin", "PixelTrackerPlugin",
                                                     "BoundaryPixelTrackerPlugin"]
    t = cs.ChemotaxisTypeParameters("A")
    assert (t.lambda_chemo, t.sat_cf, t.linear_sat_cf, t.towards) == (0.0, None, None, None)
    assert (cs.ExternalPotentialPlugin().com_based, cs.ExternalPotentialPlugin().lambda_x) == (False, None)
    r = cs.BlobInitializer().region_new()
    assert (r.gap, r.width, r.radius, tuple(r.center)) == (0, 0, 0, (0, 0, 0))
    solver = cs.DiffusionSolverFE()
    field = solver.field_new("F")
    assert (solver.fluc_comp, solver.gpu, solver.registered_name) == (False, False, "DiffusionSolverFE")
    solver.gpu = True
    assert solver.registered_name == "DiffusionSolverFE_OpenCL"
    assert (field.diff_data.diff_global, field.diff_data.decay_global, field.diff_data.init_expression) == (0.0, 0.0, "")
    assert [getattr(field.bcs, f"{a}_{s}_type") for a in "xyz" for s in ("min", "max")] == ["Value"] * 6
    assert cs.SteadyStateDiffusionSolver().registered_name == "SteadyStateDiffusionSolver2D"
    assert cs.KernelDiffusionSolver().field_new("K").bcs.x_min_type == "Periodic"
    assert cs.PIFInitializer("a.piff").name == "pif_initiazer"          # CompuCell3D's spelling
    assert not hasattr(cs.VolumePlugin(), "steer") and hasattr(cs.ContactPlugin(), "steer")   # as CompuCell3D


def test_compucell3d_positional_quirks_kept():
    g = cs.ConnectivityGlobalPlugin("A", "B")           # fast="A", types ["B"], as in CompuCell3D
    assert g.fast == "A" and g.cell_types == ["B"]
    bc = cs.PDEBoundaryConditions()
    bc.x_min_type = "Periodic"
    assert bc.x_max_type == "Periodic"                  # periodic goes with both sides
    bc.x_max_type = "Flux"
    assert bc.x_min_type == "Flux"


# ------------------------------------------------------------------ bad parameters
def test_bad_parameter_messages_name_parameter_value_and_choices():
    with pytest.raises(cs.SpecValueError) as e:
        cs.PottsCore(boundary_x="Open", dim_y=0)
    msg = str(e.value)
    assert "boundary_x='Open'" in msg and "['NoFlux', 'Periodic']" in msg and "dim_y=0" in msg
    assert e.value.names == ["dim_y", "boundary_x"]
    with pytest.raises(cs.SpecValueError, match=r"lattice_type='Square'.*\['Cartesian', 'Hexagonal'\]"):
        cs.PottsCore(lattice_type="Square")
    p = cs.PottsCore()
    with pytest.raises(cs.SpecValueCheckError, match="neighbor_order=0: Neighbor order must be positive"):
        p.neighbor_order = 0
    with pytest.raises(cs.SpecValueError, match="fluctuation_amplitude_function='Mean'.*ArithmeticAverage"):
        p.fluctuation_amplitude_function = "Mean"
    with pytest.raises(cs.SpecValueError, match="target_volume=-1: Target volume must be non-negative"):
        cs.VolumePlugin().param_new("A", target_volume=-1, lambda_volume=1)
    with pytest.raises(cs.SpecValueError, match="only VolumeEnergyParameter instances"):
        cs.VolumePlugin("A")
    with pytest.raises(cs.SpecValueError, match="Cell type A already specified"):
        v = cs.VolumePlugin()
        v.param_new("A", 1, 1)
        v.param_new("A", 2, 2)
    with pytest.raises(cs.SpecValueError, match=r"Contact parameter already specified for \(B, A\)"):
        c = cs.ContactPlugin()
        c.param_new("A", "B", 1)
        c.param_new("B", "A", 2)
    with pytest.raises(cs.SpecValueError, match="Type name A already specified"):
        cs.CellTypePlugin("A", "A")
    with pytest.raises(cs.SpecValueReadOnlyError):
        cs.KernelDiffusionSolver().field_new("K").bcs.x_min_type = "Value"
    with pytest.raises(cs.SpecValueError, match="Valid boundary types are"):
        cs.DiffusionSolverFE().field_new("F").bcs.y_min_type = "Open"
    with pytest.raises(cs.SpecValueError, match="ReactionDiffusionSolverFE does not support constant"):
        cs.ReactionDiffusionSolverFE().field_new("F").secretion_data_new("A", 1, constant=True)
    with pytest.raises(cs.SpecValueError, match="cannot both be employed"):
        cs.SecretionParameters("A", 1, constant=True, contact_type="B")


def test_validate_reports_missing_types_and_dependencies():
    potts, ct = cs.PottsCore(dim_x=20, dim_y=20), cs.CellTypePlugin("A")
    c = cs.ContactPlugin()
    c.param_new("A", "X", 1)
    c.param_new("Y", "A", 1)
    with pytest.raises(cs.SpecValueError) as e:
        c.validate(potts, ct, c)
    assert "ContactPlugin: cell type(s) ['X', 'Y'] are not defined" in str(e.value) and e.value.names == ["X", "Y"]
    with pytest.raises(cs.SpecValueError, match="single instance of CellType"):
        cs.VolumePlugin().validate(potts)
    blob = cs.BlobInitializer()
    blob.region_new(width=2, radius=15, center=(10, 10, 0), cell_types=["A"])
    with pytest.raises(cs.SpecValueError, match="beyond the lattice"):
        blob.validate(potts, ct, blob)
    chemo = cs.ChemotaxisPlugin()
    chemo.param_new("F", "DiffusionSolverFE").params_new("A", 1.0)
    with pytest.raises(cs.SpecValueError, match=r"field\(s\) \['F'\] are not defined by any PDE solver"):
        chemo.validate(potts, ct, chemo)


# ------------------------------------------------------------------ register_specs and projects
def make_project(tmp, main, steppables=""):
    sim = tmp / "Simulation"
    sim.mkdir(parents=True, exist_ok=True)
    (sim / "main.py").write_text(main)
    (sim / "ProjSteppables.py").write_text("from cc3d.core.PySteppables import *\n" + steppables)
    (tmp / "p.cc3d").write_text('<Simulation version="4.8.0"><PythonScript Type="PythonScript">Simulation/main.py'
                                '</PythonScript></Simulation>')
    return tmp / "p.cc3d"


SPECS_MAIN = '''
from cc3d import CompuCellSetup
from cc3d.core.PyCoreSpecs import *
{extra_import}
potts = PottsCore(dim_x=40, dim_y=40, steps={steps}, neighbor_order=2)
volume = VolumePlugin()
contact = ContactPlugin(neighbor_order=2)
for t in ("A", "B"):
    volume.param_new(t, target_volume=25, lambda_volume=2)
    contact.param_new("Medium", t, 16)
contact.param_new("A", "A", 2)
contact.param_new("A", "B", 11)
contact.param_new("B", "B", 16)
uni = UniformInitializer()
uni.region_new(pt_min=(5, 5, 0), pt_max=(35, 35, 1), width=5, cell_types=["A", "B"])
CompuCellSetup.register_specs([potts, CellTypePlugin("A", "B")])
CompuCellSetup.register_specs(volume, contact, uni)
{body}
CompuCellSetup.run()
'''


def test_validate_a_specs_project_and_errors_point_at_register_line(tmp_path, capsys):
    p = make_project(tmp_path / "ok", SPECS_MAIN.format(steps=5, extra_import="", body=""))
    assert cli(["validate", "--exec", str(p)]) == 0
    assert "OK — lattice 40x40x1, 3 cell types, plugins CellType, Volume, Contact" in capsys.readouterr().out
    main = SPECS_MAIN.format(steps=5, extra_import="", body='bad = VolumePlugin()\nbad.param_new("X", 1, 1)\n'
                                                               'CompuCellSetup.register_specs(bad)')
    bad = make_project(tmp_path / "bad", main.replace("volume = VolumePlugin()", "volume = None").replace(
        "    volume.param_new(t, target_volume=25, lambda_volume=2)\n", "").replace("volume, contact", "contact"))
    assert cli(["validate", "--exec", str(bad)]) == 1
    err = capsys.readouterr().err
    line = next(i for i, t in enumerate(bad.parent.joinpath("Simulation/main.py").read_text().splitlines(), 1)
                if "register_specs(bad)" in t)
    assert f"main.py:{line}: /CompuCell3D/Plugin[@Name='Volume']" in err and "'X'" in err


def test_registry_rules(tmp_path, capsys):
    main = SPECS_MAIN.format(steps=5, extra_import="", body="CompuCellSetup.register_specs(PottsCore())")
    assert cli(["validate", "--exec", str(make_project(tmp_path / "dup", main))]) == 1
    assert "a PottsCore spec (name 'potts') is already registered" in capsys.readouterr().err
    main = SPECS_MAIN.format(steps=5, extra_import="", body="CompuCellSetup.register_specs(object())")
    assert cli(["validate", "--exec", str(make_project(tmp_path / "obj", main))]) == 1
    assert "is not a core specs instance" in capsys.readouterr().err
    # a steppable this engine does not implement (cc3dml/plugins/known.py): the parser's not-implemented report
    main = SPECS_MAIN.format(steps=5, extra_import="",
                             body="CompuCellSetup.register_specs(PIFDumperSteppable('out.piff', 10))")
    assert cli(["validate", "--exec", str(make_project(tmp_path / "pifd", main))]) == 1
    assert "steppable PIFDumper is a CompuCell3D steppable that is not implemented yet" in capsys.readouterr().err


STEER_STEPPABLES = '''
from steppables import compucellsetup as _setup


class Steer(SteppableBasePy):
    def J(self):
        sim = _setup.persistent_globals.session.sim
        i = [t.name for t in sim.terms].index("Contact")
        return float(sim.TP[i][0][self.A, self.B])

    def step(self, mcs):
        specs = self.specs
        log = self.shared_steppable_vars.setdefault("log", [])
        if mcs == 1:
            specs.contact["A"]["B"].energy = 3
            specs.contact.steer()
            specs.potts.fluctuation_amplitude_const(20)
            specs.potts.steer()
            specs.contact.steer()                      # unchanged: nothing to do
        sim = _setup.persistent_globals.session.sim
        log.append([mcs, self.J(), float(sim.acc[0])])

    def finish(self):
        self.external_output = {"log": self.shared_steppable_vars["log"], "names": self.specs.spec_names,
                                "missing": self.specs.chemotaxis, "volume_A": self.specs.volume["A"].target_volume}
'''


def test_run_a_specs_project_with_steering(tmp_path):
    main = SPECS_MAIN.format(steps=4, extra_import="from ProjSteppables import Steer",
                             body="CompuCellSetup.register_steppable(steppable=Steer(frequency=1))")
    p = make_project(tmp_path / "proj", main, STEER_STEPPABLES)
    out = tmp_path / "out"
    assert cli(["run", str(p), "--out", str(out), "--quiet", "--seed", "3"]) == 0
    ro = json.loads((out / "return_object.json").read_text())
    assert ro["log"] == [[0, 11.0, 10.0], [1, 3.0, 20.0], [2, 3.0, 20.0], [3, 3.0, 20.0]]
    assert ro["names"] == ["potts", "cell_type", "volume", "contact", "uniform_initializer"]
    assert ro["missing"] is None and ro["volume_A"] == 25
    s = json.loads((out / "summary.json").read_text())
    assert s["mcs"] == 4 and s["cells"] > 0


FIELD_MAIN = """
from cc3d import CompuCellSetup
from cc3d.core.PyCoreSpecs import *
from ProjSteppables import SteerField
solver = DiffusionSolverFE()
f = solver.field_new("F")
f.diff_data.diff_global = 0.1
f.diff_data.decay_global = 0.01
f.secretion_data_new("A", 1.0)
chemo = ChemotaxisPlugin()
chemo.param_new("F", solver.registered_name).params_new("A", 10.0)
vol = VolumePlugin()
vol.param_new("A", 16, 2)
uni = UniformInitializer()
uni.region_new(pt_min=(2, 2, 0), pt_max=(18, 18, 1), width=4, cell_types=["A"])
CompuCellSetup.register_specs(PottsCore(dim_x=20, dim_y=20, steps=3), CellTypePlugin("A"), vol, uni, solver, chemo)
CompuCellSetup.register_steppable(steppable=SteerField(frequency=1))
CompuCellSetup.run()
"""

FIELD_STEPPABLES = '''
from steppables import compucellsetup as _setup


class SteerField(SteppableBasePy):
    def step(self, mcs):
        if mcs == 1:
            solver = self.specs.diffusion_solver_fe
            solver.fields["F"].diff_data.decay_global = 0.5
            solver.fields["F"].bcs.x_max_val = 2.0
            solver.steer()
            fs = _setup.persistent_globals.session.sim.solvers[0].spec.fields[0]
            self.shared_steppable_vars["after"] = [fs.decay_constant, fs.bc_values[1]]
            self.specs.chemotaxis["F"]["A"].lambda_chemo = 20.0
            try:
                self.specs.chemotaxis.steer()
            except NotImplementedError as e:
                self.shared_steppable_vars["chemotaxis"] = str(e)
            chem = _setup.persistent_globals.session.sim.model.plugin("Chemotaxis").params
            self.shared_steppable_vars["model_lambda"] = chem.fields[0].by_type[1].lambda_

    def finish(self):
        self.external_output = dict(self.shared_steppable_vars)
'''


def test_steer_a_diffusion_solver_spec(tmp_path):
    p = make_project(tmp_path / "proj", FIELD_MAIN, FIELD_STEPPABLES)
    out = tmp_path / "out"
    assert cli(["run", str(p), "--out", str(out), "--quiet", "--seed", "3"]) == 0
    ro = json.loads((out / "return_object.json").read_text())
    assert ro["after"] == [0.5, 2.0]
    # what the engine cannot steer says so, and the running model keeps the old values
    assert 'steering <Plugin Name="Chemotaxis"> is not supported yet' in ro["chemotaxis"]
    assert ro["model_lambda"] == 10.0


def test_steer_outside_a_run_is_a_clear_error(monkeypatch):
    from steppables import compucellsetup as setup
    monkeypatch.setattr(setup, "persistent_globals", setup.PersistentGlobals())
    with pytest.raises(cs.SteerableError, match="no simulation is running"):
        cs.ContactPlugin().steer()


def test_cellsort_specs_example_runs(tmp_path):
    out = tmp_path / "out"
    assert cli(["run", str(ROOT / "models" / "cellsort_specs" / "cellsort_specs.cc3d"), "--steps", "20",
                "--out", str(out), "--quiet", "--seed", "1"]) == 0
    ro = json.loads((out / "return_object.json").read_text())
    assert ro["cell_types"] == ["Medium", "Condensing", "NonCondensing"]
    assert (ro["energy_before"], ro["energy_after"], ro["steered_at"]) == (11, 8, 10)
    assert ro["cells"] == ro["condensing"] + ro["noncondensing"] > 30
    s = json.loads((out / "summary.json").read_text())
    assert s["mcs"] == 20 and s["steppables"] == ["SortingMonitor"]


# ------------------------------------------------------------------ CompuCell3D's PyCoreSpecs demos
DEMOS = "CompuCell3D/core/Demos/PyCoreSpecs"
# demo -> None (validates) or the not-implemented features cpm validate reports
DEMO_EXPECTED = {
    "SortingDemo": None,
    "AdhesionDemo": None,
    "ElongationDemo": None,
    "ContactInternalDemo": None,
    "CurvatureDemo": ["Curvature"],
    "ChemotaxisDemo": ["ReactionDiffusionSolverFE FluctuationCompensator"],
    "SteadyStateSolverDemo": ["SteadyStateDiffusionSolver2D"],
    "SurfaceDemo": ["Secretion"],
}


@pytest.fixture(scope="module")
def demos(tmp_path_factory):
    return cc3d_source.extract([DEMOS], tmp_path_factory.mktemp("cc3d_demos")) / DEMOS


@pytest.mark.parametrize("demo", sorted(DEMO_EXPECTED))
def test_compucell3d_pycorespecs_demos_validate(demos, demo, capsys):
    project = demos / demo / f"{demo}.cc3d"
    rc = cli(["validate", "--exec", str(project)])
    captured = capsys.readouterr()
    expected = DEMO_EXPECTED[demo]
    if expected is None:
        assert rc == 0, captured.err
        assert "OK — lattice" in captured.out
    else:
        assert rc == 1
        assert "not implemented yet" in captured.err
        for feature in expected:
            assert feature in captured.err
        assert "Traceback" not in captured.err
