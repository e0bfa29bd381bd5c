"""Plugins: CellType, Volume/Surface modes, Contact, trackers, dependencies, registry."""
from __future__ import annotations

import pytest

from cc3dml.plugins import registry
from cc3dml.plugins.known import NOT_IMPLEMENTED_PLUGINS, NOT_IMPLEMENTED_STEPPABLES
from fe_helpers import errors, model_xml, one_error, parse

FULL_CONTACT = """
  <Plugin Name="Contact">
    <Energy Type1="Medium" Type2="Body">16</Energy><Energy Type1="Body" Type2="Body">2</Energy>
    <Energy Type1="Wall" Type2="Body">30</Energy><Energy Type1="Medium" Type2="Wall">0</Energy>
    <Energy Type1="Wall" Type2="Wall">0</Energy>
  </Plugin>"""


# ------------------------------------------------------------------------------ CellType
def test_cell_types_lowest_free_id_and_freeze():
    types = """<Plugin Name="CellType"><CellType TypeName="A"/><CellType TypeName="Medium" TypeId="0"/>
      <CellType TypeName="B" TypeId="1"/><CellType TypeName="C" Freeze=""/></Plugin>"""
    m = parse(model_xml(types=types))
    assert [(t.id, t.name, t.frozen) for t in m.cell_types] == [
        (0, "Medium", False), (1, "B", False), (2, "A", False), (3, "C", True)]
    assert m.type_id("C") == 3


def test_cell_type_errors():
    types = """<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/>
      <CellType TypeName="A" TypeId="1"/><CellType TypeName="A" TypeId="2"/>
      <CellType TypeName="B" TypeId="1"/><CellType TypeId="3"/></Plugin>"""
    text = "\n".join(errors(model_xml(types=types)).messages())
    assert "cell type 'A' is already defined (line 6)" in text
    assert "type id 1 is already used by 'A' (line 6)" in text
    assert "<CellType> needs the attribute TypeName=" in text


def test_medium_required_with_id_0():
    types = '<Plugin Name="CellType"><CellType TypeName="A" TypeId="1"/></Plugin>'
    assert "Medium cell type is not defined" in one_error(model_xml(types=types))
    types = '<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="2"/></Plugin>'
    assert "Medium must have type id 0, got 2" in one_error(model_xml(types=types))


def test_no_celltype_plugin_means_only_medium():
    m = parse(model_xml(types=""))
    assert m.type_names == {0: "Medium"}
    assert "Contact needs the CellType plugin" in one_error(
        model_xml(types="", body='<Plugin Name="Contact"/>'))


# ------------------------------------------------------------------------------ Volume / Surface
@pytest.mark.parametrize("plugin", ["Volume", "VolumeFlex", "VolumeLocalFlex", "VolumeEnergy"])
def test_volume_modes(plugin):
    m = parse(model_xml(body=f'<Plugin Name="{plugin}"/>'))
    p = m.plugin("Volume")
    assert p.xml_name == plugin and p.params.mode == "by_cell"
    assert m.implicit == ["VolumeTracker"]
    m = parse(model_xml(body=f'<Plugin Name="{plugin}"><TargetVolume>25</TargetVolume>'
                              f'<LambdaVolume>2</LambdaVolume></Plugin>'))
    v = m.plugin("Volume").params
    assert (v.mode, v.target, v.lambda_) == ("global", 25.0, 2.0)
    m = parse(model_xml(body=f"""<Plugin Name="{plugin}">
        <VolumeEnergyParameters CellType="Body" TargetVolume="-30" LambdaVolume="3"/>
        <TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume></Plugin>"""))
    v = m.plugin("Volume").params
    assert v.mode == "by_type" and v.by_type == {1: (30.0, 3.0)}       # |target|
    assert any("ignored because VolumeEnergyParameters is given" in w for w in m.warnings)


def test_volume_lambda_only_is_by_cell_with_warning():
    m = parse(model_xml(body='<Plugin Name="Volume"><LambdaVolume>2</LambdaVolume></Plugin>'))
    assert m.plugin("Volume").params.mode == "by_cell"
    assert any("<LambdaVolume> without <TargetVolume> is ignored" in w for w in m.warnings)


def test_volume_errors():
    msg = one_error(model_xml(body='<Plugin Name="Volume"><TargetVolume>25</TargetVolume>'
                                   '<LambdaVolume>-2</LambdaVolume></Plugin>'))
    assert msg == ("model.xml:10: /CompuCell3D/Plugin[@Name='Volume']/LambdaVolume: LambdaVolume must be "
                   ">= 0, got -2 (hint: a negative lambda rewards moving away from the target; use a value >= 0)")
    msg = one_error(model_xml(body='<Plugin Name="Volume"><VolumeEnergyParameters CellType="Body" '
                                   'TargetVolume="25" LambdaVolume="-1"/></Plugin>'))
    assert "LambdaVolume must be >= 0, got -1" in msg
    msg = one_error(model_xml(body='<Plugin Name="Volume"><TargetVolume>25</TargetVolume></Plugin>'))
    assert "<TargetVolume> needs <LambdaVolume> beside it" in msg
    msg = one_error(model_xml(body='<Plugin Name="Volume"><VolumeEnergyExpression>x</VolumeEnergyExpression>'
                                   '</Plugin>'))          # the expression is an <Expression> child
    assert "<VolumeEnergyExpression> needs an <Expression>" in msg


@pytest.mark.parametrize("plugin", ["Surface", "SurfaceFlex", "SurfaceLocalFlex", "SurfaceEnergy"])
def test_surface_modes(plugin):
    m = parse(model_xml(body=f'<Plugin Name="{plugin}"/>'))
    s = m.plugin("Surface").params
    assert s.mode == "by_cell" and s.scale == 1.0 and s.neighbor_order is None
    assert m.implicit == ["SurfaceTracker"] and m.surface_tracker_order == 1
    m = parse(model_xml(body=f'<Plugin Name="{plugin}"><TargetSurface>20</TargetSurface>'
                              f'<LambdaSurface>1.5</LambdaSurface><ScaleSurface>0.5</ScaleSurface>'
                              f'<NeighborOrder>2</NeighborOrder></Plugin>'))
    s = m.plugin("Surface").params
    assert (s.mode, s.target, s.lambda_, s.scale, s.neighbor_order) == ("global", 20.0, 1.5, 0.5, 2)
    assert m.surface_tracker_order == 2
    m = parse(model_xml(body=f'<Plugin Name="{plugin}"><SurfaceEnergyParameters CellType="Wall" '
                              f'TargetSurface="-8" LambdaSurface="1"/></Plugin>'))
    s = m.plugin("Surface").params
    assert s.mode == "by_type" and s.by_type == {2: (8.0, 1.0)}


def test_surface_tracker_declared_first_keeps_its_order():
    m = parse(model_xml(body='<Plugin Name="SurfaceTracker"><MaxNeighborDistance>1.5</MaxNeighborDistance>'
                             '</Plugin><Plugin Name="Surface"><NeighborOrder>3</NeighborOrder></Plugin>'))
    assert m.plugin("SurfaceTracker").params.neighbor_order == 2
    assert m.surface_tracker_order == 2
    assert any("Surface's NeighborOrder is ignored" in w for w in m.warnings)


def test_surface_lambda_negative():
    assert "LambdaSurface must be >= 0, got -3" in one_error(model_xml(
        body='<Plugin Name="Surface"><TargetSurface>2</TargetSurface><LambdaSurface>-3</LambdaSurface></Plugin>'))


# ------------------------------------------------------------------------------ Contact
def test_contact_symmetric_and_later_overrides():
    m = parse(model_xml(body="""<Plugin Name="Contact">
        <Energy Type1="Body" Type2="Medium">16</Energy><Energy Type1="Medium" Type2="Body">11</Energy>
        <Energy Type1="Body" Type2="Body">2</Energy><Energy Type1="Wall" Type2="Body">-4</Energy>
        <Energy Type1="Medium" Type2="Wall">0</Energy><Energy Type1="Wall" Type2="Wall">0</Energy>
        <Energy Type1="Medium" Type2="Medium">0</Energy></Plugin>"""))
    c = m.plugin("Contact").params
    assert c.energies[(0, 1)] == c.energies[(1, 0)] == 11.0
    assert c.energies[(1, 2)] == c.energies[(2, 1)] == -4.0
    assert all(c.energies[(a, b)] == c.energies[(b, a)] for a, b in c.energies)
    assert c.missing_pairs == [] and c.neighbor_order == 1 and not c.weight_by_distance
    assert any("contact energy Medium-Body given again: 11 overrides 16" in w for w in m.warnings)


def test_contact_missing_pairs_one_warning():
    m = parse(model_xml(body='<Plugin Name="Contact"><Energy Type1="Body" Type2="Body">2</Energy></Plugin>'))
    c = m.plugin("Contact").params
    assert c.missing_pairs == [(0, 1), (0, 2), (1, 2), (2, 2)]     # Medium-Medium is never needed
    contact_warnings = [w for w in m.warnings if "Contact gives no energy" in w]
    assert contact_warnings == [
        "model.xml:10: /CompuCell3D/Plugin[@Name='Contact']: Contact gives no energy for 4 type pairs: "
        "Medium-Body, Medium-Wall, Body-Wall, Wall-Wall; they cost 0 "
        "(hint: add <Energy Type1=... Type2=...>0</Energy> to make this explicit)"]


def test_contact_neighbourhood():
    c = parse(model_xml(body=FULL_CONTACT.replace("</Plugin>", "<NeighborOrder>3</NeighborOrder>"
                                                               "<WeightEnergyByDistance/></Plugin>"))
              ).plugin("Contact").params
    assert c.neighbor_order == 3 and c.depth is None and c.weight_by_distance
    # Depth is a distance and wins over NeighborOrder (as in CompuCell3D's Contact plugin)
    m = parse(model_xml(body=FULL_CONTACT.replace("</Plugin>", "<Depth>2</Depth><NeighborOrder>1</NeighborOrder>"
                                                               "</Plugin>")))
    c = m.plugin("Contact").params
    assert c.depth == 2.0 and c.neighbor_order == 3
    assert any("Contact NeighborOrder is ignored because Depth is given" in w for w in m.warnings)
    c = parse(model_xml(body=FULL_CONTACT.replace("</Plugin>", "<Depth>1.75</Depth></Plugin>"),
                        dim='x="20" y="20" z="20"')).plugin("Contact").params
    assert c.neighbor_order == 3


def test_contact_unknown_type_with_suggestion():
    msg = one_error(model_xml(body='<Plugin Name="Contact"><Energy Type1="Bdy" Type2="Medium">3</Energy>'
                                   '</Plugin>'))
    assert msg == ("model.xml:10: /CompuCell3D/Plugin[@Name='Contact']/Energy: unknown cell type 'Bdy' "
                   "(hint: did you mean 'Body'?)")


# ------------------------------------------------------------------------------ compartments
def test_contact_internal_table_and_neighbourhood():
    m = parse(model_xml(body="""<Plugin Name="ContactInternal">
        <Energy Type1="Body" Type2="Wall">7</Energy><Energy Type1="Body" Type2="Body">-2</Energy>
        <NeighborOrder>2</NeighborOrder><WeightEnergyByDistance/></Plugin>"""))
    c = m.plugin("ContactInternal").params
    assert c.energies == {(1, 2): 7.0, (2, 1): 7.0, (1, 1): -2.0}
    assert c.neighbor_order == 2 and c.weight_by_distance
    assert not any("gives no energy" in w for w in m.warnings)      # unlisted internal pairs are normal


def test_contact_compartment_two_tables_depth_and_ignored_weighting():
    m = parse(model_xml(body=FULL_CONTACT.replace('Name="Contact"', 'Name="ContactCompartment"').replace(
        "</Plugin>", '<InternalEnergy Type1="Body" Type2="Body">4</InternalEnergy><Depth>1.75</Depth>'
                     "<WeightEnergyByDistance/></Plugin>"), dim='x="20" y="20" z="20"'))
    c = m.plugin("ContactCompartment").params
    assert c.energies[(0, 1)] == 16.0 and c.energies[(1, 1)] == 2.0
    assert c.internal_energies == {(1, 1): 4.0}
    assert c.depth == 1.75 and c.neighbor_order == 3
    assert any("ContactCompartment ignores WeightEnergyByDistance" in w for w in m.warnings)


def test_contact_compartment_errors_name_the_element():
    msg = one_error(model_xml(body='<Plugin Name="ContactCompartment"><InternalEnergy Type1="Bdy" '
                                   'Type2="Body">3</InternalEnergy></Plugin>'))
    assert msg == ("model.xml:10: /CompuCell3D/Plugin[@Name='ContactCompartment']/InternalEnergy: "
                   "unknown cell type 'Bdy' (hint: did you mean 'Body'?)")
    msg = one_error(model_xml(body='<Plugin Name="ContactInternal"><Energy Type1="Body" '
                                   'Type2="Body">x</Energy></Plugin>'))
    assert "Internal contact energy Body-Body" in msg


# ------------------------------------------------------------------------------ trackers, deps
def test_trackers_and_implicit_dependencies_in_load_order():
    m = parse(model_xml(body="""<Plugin Name="Volume"/><Plugin Name="Surface"/><Plugin Name="CenterOfMass"/>
      <Plugin Name="NeighborTracker"/><Plugin Name="PixelTracker"/><Plugin Name="MomentOfInertia"/>
      <Plugin Name="BoundaryPixelTracker"/>""" + FULL_CONTACT))
    assert [p.name for p in m.plugins] == ["CellType", "Volume", "Surface", "CenterOfMass", "NeighborTracker",
                                           "PixelTracker", "MomentOfInertia", "BoundaryPixelTracker", "Contact"]
    assert m.implicit == ["VolumeTracker", "SurfaceTracker"]
    assert m.load_order == ["CellType", "VolumeTracker", "Volume", "SurfaceTracker", "Surface", "CenterOfMass",
                            "NeighborTracker", "PixelTracker", "MomentOfInertia", "BoundaryPixelTracker", "Contact"]
    assert m.has("VolumeTracker") and not m.has("FocalPointPlasticity")


def test_moment_of_inertia_pulls_center_of_mass_and_volume_tracker():
    m = parse(model_xml(body='<Plugin Name="MomentOfInertia"/>'))
    assert m.load_order == ["CellType", "VolumeTracker", "CenterOfMass", "MomentOfInertia"]
    assert m.implicit == ["VolumeTracker", "CenterOfMass"]


def test_surface_tracker_params():
    for child, order in [("<MaxNeighborOrder>2</MaxNeighborOrder>", 2), ("<NeighborOrder>3</NeighborOrder>", 3),
                         ("<MaxNeighborDistance>2.1</MaxNeighborDistance>", 3), ("", 1)]:
        m = parse(model_xml(body=f'<Plugin Name="SurfaceTracker">{child}</Plugin>'))
        assert m.plugin("SurfaceTracker").params.neighbor_order == order
        assert m.surface_tracker_order == order


def test_secretion_without_fields():
    m = parse(model_xml(body='<Plugin Name="Secretion"/>'))
    assert m.warnings == ["model.xml:10: /CompuCell3D/Plugin[@Name='Secretion']: Secretion declares no "
                          "<Field>: it secretes only through steppables' get_field_secretor"]
    assert m.load_order == ["CellType", "VolumeTracker", "CenterOfMass", "Secretion", "PixelTracker",
                            "BoundaryPixelTracker"]
    m = parse(model_xml(body='<Plugin Name="Secretion"><DisableBoundaryPixelTracker/></Plugin>'))
    assert "BoundaryPixelTracker" not in m.load_order
    e = errors(model_xml(body='<Plugin Name="Secretion"><Field Name="FGF"/></Plugin>'))
    assert "Secretion: field 'FGF' is not declared by any PDE solver of the model" in e.messages()[0]


def test_initializers_load_volume_tracker():
    body = ('<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/>'
            '<BoxMax x="10" y="10" z="1"/><Width>5</Width><Types>Body, Wall</Types></Region></Steppable>')
    m = parse(model_xml(body=body))
    assert m.implicit == ["VolumeTracker"]
    (u,) = m.initializers
    assert u.regions[0].types == (1, 2) and u.regions[0].width == 5 and u.regions[0].gap == 0


def test_initializer_errors():
    body = ('<Steppable Type="UniformInitializer"><Region><BoxMin x="0" y="0" z="0"/>'
            '<BoxMax x="30" y="10" z="1"/><Types>Bodi</Types></Region></Steppable>'
            '<Steppable Type="BlobInitializer"><Region><Center x="10" y="10" z="0"/><Radius>9</Radius>'
            '<Types>Body</Types></Region></Steppable>')
    text = "\n".join(errors(model_xml(body=body)).messages())
    assert "BoxMax (30, 10, 1) does not fit into the lattice (20, 20, 1)" in text
    assert "unknown cell type 'Bodi' (hint: did you mean 'Body'?)" in text
    assert "Radius 9 must be > 0 with 2*Radius < x dimension - 2 (= 18)" in text


# ------------------------------------------------------------------------------ registry
def test_unknown_plugin_with_suggestion():
    assert one_error(model_xml(body='<Plugin Name="Volum"/>')) == (
        "model.xml:10: /CompuCell3D/Plugin[@Name='Volum']: unknown plugin 'Volum' "
        "(hint: did you mean 'Volume'?)")
    assert "did you mean 'Contact'" in one_error(model_xml(body='<Plugin Name="contact"/>'))


def test_not_implemented_plugin_is_reported_as_such():
    todo = sorted(set(NOT_IMPLEMENTED_PLUGINS) - {"Polarization23"})[0]   # any name still on the to-do list
    e = errors(model_xml(body=f'<Plugin Name="Polarization23"/><Plugin Name="{todo}"/>'))
    assert e.only_not_implemented
    assert e.not_implemented == ["Polarization23", NOT_IMPLEMENTED_PLUGINS[todo]]
    assert e.messages()[0] == ("model.xml:10: /CompuCell3D/Plugin[@Name='Polarization23']: plugin "
                               "Polarization23 is a CompuCell3D plugin that is not implemented yet")
    # mixed with a real error: still both reported, but not "only not implemented"
    e = errors(model_xml(body=f'<Plugin Name="{todo}"/><Plugin Name="Volum"/>'))
    assert not e.only_not_implemented and len(e.real_errors) == 1 and e.spec is None


def test_not_implemented_steppable():
    e = errors(model_xml(body='<Steppable Type="AdvectionDiffusionSolverFE"><DiffusionField/></Steppable>'))
    assert e.not_implemented == ["AdvectionDiffusionSolverFE"]
    assert ("steppable AdvectionDiffusionSolverFE is a CompuCell3D steppable that is not implemented yet"
            in e.messages()[0])
    assert "unknown steppable 'PIFInitialiser' (hint: did you mean 'PIFInitializer'?)" in one_error(
        model_xml(body='<Steppable Type="PIFInitialiser"/>'))
    assert 'Volume is a plugin, not a steppable (hint: write <Plugin Name="Volume">)' in one_error(
        model_xml(body='<Steppable Type="Volume"/>'))


def test_duplicate_plugin_is_an_error():
    msg = one_error(model_xml(body='<Plugin Name="Volume"/><Plugin Name="VolumeFlex"/>'))
    assert msg == ("model.xml:10: /CompuCell3D/Plugin[@Name='VolumeFlex']: plugin Volume is declared twice "
                   "(first as 'Volume' at line 10) (hint: CompuCell3D requires unique plugin names: merge "
                   "the two elements)")
    assert "plugin Contact is declared twice" in one_error(
        model_xml(body=FULL_CONTACT + FULL_CONTACT))


def test_registry_and_known_list_do_not_overlap():
    assert not set(registry.implemented("Plugin")) & set(NOT_IMPLEMENTED_PLUGINS)
    assert not set(registry.implemented("Steppable")) & set(NOT_IMPLEMENTED_STEPPABLES)
    for name in ["Volume", "Surface", "Contact", "CellType", "CenterOfMass", "VolumeTracker", "SurfaceTracker",
                 "NeighborTracker", "PixelTracker", "BoundaryPixelTracker", "MomentOfInertia", "Secretion",
                 "LengthConstraint", "LengthConstraintLocalFlex", "Connectivity", "ConnectivityGlobal",
                 "ExternalPotential"]:
        assert registry.lookup("Plugin", name) is not None


def test_unknown_plugin_child_warns():
    m = parse(model_xml(body='<Plugin Name="Volume"><TargetVolum>3</TargetVolum></Plugin>'))
    assert m.plugin("Volume").params.mode == "by_cell"
    assert m.warnings == ["model.xml:10: /CompuCell3D/Plugin[@Name='Volume']/TargetVolum: unknown element "
                          "<TargetVolum> in the Volume plugin is ignored (hint: did you mean 'TargetVolume'?)"]


def test_registered_parsers_declare_cc3d_dependencies():
    from cc3dml.plugins.known import EXPECTED_REQUIRES
    for name, expected in EXPECTED_REQUIRES.items():
        parser = registry.plugin_by_canonical(name)
        if parser is not None:
            assert parser.requires == expected == parser.dependencies(None)[0], name


def test_adding_a_parser_is_one_registration(monkeypatch):
    """What a new plugin module does: declare an ElementParser; the registry does the rest."""
    from cc3dml.plugins.base import ElementParser
    monkeypatch.setattr(registry, "_BY_KIND", {k: dict(v) for k, v in registry._load().items()})
    monkeypatch.setattr(registry, "_CANONICAL", dict(registry._CANONICAL))
    xml = model_xml(body='<Plugin Name="SecretionLocalFlex"><Lambda x="-1" y="0" z="0"/></Plugin>')
    assert errors(xml).not_implemented == ["SecretionLocalFlex"]

    def parse_ep(el, ctx):
        lam = ctx.first(el, "Lambda")
        return tuple(ctx.float_attr(lam, a) for a in "xyz")

    registry.register(ElementParser(name="SecretionLocalFlex", parse=parse_ep, requires=("CenterOfMass",)))
    m = parse(xml)
    assert m.plugin("SecretionLocalFlex").params == (-1.0, 0.0, 0.0)
    assert m.implicit == ["VolumeTracker", "CenterOfMass"]
    assert m.load_order == ["CellType", "VolumeTracker", "CenterOfMass", "SecretionLocalFlex"]


def test_cell_orientation_params_dependencies_and_zero_energy_warning():
    m = parse(model_xml(body='<Plugin Name="CellOrientation"><LambdaCellOrientation>5</LambdaCellOrientation>'
                             '<Algorithm>CenterOfMassBased</Algorithm></Plugin>'))
    c = m.plugin("CellOrientation").params
    assert c.lambda_ == 5.0 and not c.lambda_flex and c.algorithm == "CenterOfMassBased"
    assert {"PolarizationVector", "CenterOfMass"} <= set(m.implicit)
    assert m.load_order.index("PolarizationVector") < m.load_order.index("CellOrientation")
    assert any("CellOrientation adds no energy" in w for w in m.warnings)
    # no children at all: per-cell lambda from Python, as in CompuCell3D
    assert parse(model_xml(body='<Plugin Name="CellOrientation"/>')).plugin("CellOrientation").params.lambda_flex
    m = parse(model_xml(body='<Plugin Name="CellOrientation"><Algorithm>Fancy</Algorithm></Plugin>'))
    assert m.plugin("CellOrientation").params.algorithm == "PixelBased"
    assert any("CellOrientation Algorithm 'Fancy' is not one CompuCell3D knows" in w for w in m.warnings)


def test_legacy_blob_initializer_form_messages():
    # CompuCell3D's old form without <Region>: needs Radius, makes type 1 (and 2 with CellSortInit)
    assert "the legacy BlobInitializer form needs <Radius>" in one_error(
        model_xml(body='<Steppable Type="BlobInitializer"><Width>5</Width></Steppable>'))
    msg = one_error(model_xml(body='<Steppable Type="BlobInitializer"><Radius>4</Radius><Engulfment '
                                   'BottomType="Body" TopType="Wall" EngulfmentCoordinate="x"/></Steppable>'))
    assert "<Engulfment> needs the attribute EngulfmentCutoff=" in msg
    m = parse(model_xml(body='<Steppable Type="BlobInitializer"><Region><Center x="5" y="5" z="0"/>'
                             '<Radius>3</Radius><Types>Body</Types></Region><Width>4</Width></Steppable>'))
    assert any("top-level Width ignored because <Region> elements are given" in w for w in m.warnings)
