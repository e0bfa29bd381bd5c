"""Parsing DiffusionSolverFE and Chemotaxis: what is read, CompuCell3D's reading rules, and the
messages for bad input (file:line, what is wrong, what would be right)."""
from __future__ import annotations

import pytest

from cpm.model.spec import BC_DERIVATIVE, BC_PERIODIC, BC_VALUE, DiffusionSolverFESpec
from fe_helpers import errors, model_xml, one_error, parse


def solver(fields: str, attrs: str = "") -> str:
    return f'\n  <Steppable Type="DiffusionSolverFE"{attrs}>{fields}</Steppable>'


def dfield(name="F", data="", secretion="", bc="", name_attr=True) -> str:
    head = f'<DiffusionField Name="{name}">' if name_attr else "<DiffusionField>"
    return (f"{head}<DiffusionData>{'' if name_attr else f'<FieldName>{name}</FieldName>'}{data}</DiffusionData>"
            f"{f'<SecretionData>{secretion}</SecretionData>' if secretion else ''}"
            f"{f'<BoundaryConditions>{bc}</BoundaryConditions>' if bc else ''}</DiffusionField>")


def chemotaxis(body: str) -> str:
    return f'\n  <Plugin Name="Chemotaxis">{body}</Plugin>'


def fields_of(m):
    return [f for s in m.steppables if isinstance(s, DiffusionSolverFESpec) for f in s.fields]


def test_diffusion_field_is_read_with_compucell3ds_rules():
    m = parse(model_xml(potts="<Boundary_y>Periodic</Boundary_y>", body=solver(dfield(
        "FGF", data="<DiffusionConstant>0.1</DiffusionConstant><GlobalDiffusionConstant>0.2</GlobalDiffusionConstant>"
                    "<DecayConstant>0.01</DecayConstant>"
                    '<DiffusionCoefficient CellType="Body">0.05</DiffusionCoefficient>'
                    '<DiffusionCoefficient CellType="Body">0.07</DiffusionCoefficient>'
                    '<DecayCoefficient CellType="Wall">0</DecayCoefficient>',
        secretion='<Secretion Type="Body">3</Secretion><Secretion Type="Body">4</Secretion>'
                  '<SecretionOnContact Type="Body" SecreteOnContactWith="Medium">1.5</SecretionOnContact>'
                  '<ConstantConcentration Type="Wall">9</ConstantConcentration>'
                  '<Uptake Type="Medium" MaxUptake="2" RelativeUptakeRate="0.1"/>'), ' Frequency="3"')))
    (f,) = fields_of(m)
    assert m.steppables[0].frequency == 3
    assert f.name == "FGF" and f.diffusion_constant == 0.2 and f.decay_constant == 0.01     # Global* wins
    assert f.diffusion_by_type == {1: 0.05} and f.decay_by_type == {2: 0.0}                # the first entry wins
    assert f.secretion == {1: 3.0} and f.secretion_on_contact == {1: {0: 1.5}}
    assert f.constant_concentration == {2: 9.0} and f.uptake == {0: (2.0, 0.1)}
    # no <BoundaryConditions>: the Potts boundary (periodic y, zero-flux x and z)
    assert f.bc_kinds == (BC_DERIVATIVE, BC_DERIVATIVE, BC_PERIODIC, BC_PERIODIC, BC_DERIVATIVE, BC_DERIVATIVE)
    assert any("DiffusionCoefficient (field FGF) of Body is given again: CompuCell3D keeps the first value" in w
               for w in m.warnings)


def test_boundary_conditions_element():
    m = parse(model_xml(body=solver(dfield(bc='<Plane Axis="X"><ConstantValue PlanePosition="Min" Value="1"/>'
                                             '<ConstantDerivative PlanePosition="max" Value="0.5"/></Plane>'))))
    (f,) = fields_of(m)
    # X as given; Y not mentioned: CompuCell3D's default plane is Periodic (not the Potts NoFlux)
    assert f.bc_kinds[:4] == (BC_VALUE, BC_DERIVATIVE, BC_PERIODIC, BC_PERIODIC)
    assert f.bc_values[:2] == (1.0, 0.5)
    assert any("does not mention axis Y, so CompuCell3D's DiffusionSolverFE makes it Periodic" in w
               for w in m.warnings)


def test_fields_compucell3d_ignores_get_a_warning_and_unsupported_ones_are_not_implemented():
    m = parse(model_xml(body=solver(dfield(data="<DoNotDiffuseTo>Wall</DoNotDiffuseTo><DeltaT>0.5</DeltaT>"))))
    assert any("CompuCell3D's DiffusionSolverFE reads DoNotDiffuseTo but never uses it: ignored, as in "
               "CompuCell3D (hint: give the type a zero coefficient" in w for w in m.warnings)
    assert any("DeltaT has no effect in DiffusionSolverFE" in w for w in m.warnings)
    e = errors(model_xml(body=solver(dfield(data="<UseBoxWatcher/>"))))
    assert e.only_not_implemented and e.not_implemented == ["DiffusionSolverFE UseBoxWatcher"]


def test_chemotaxis_is_read():
    m = parse(model_xml(body=chemotaxis(
        '<Algorithm>Reciprocated</Algorithm><ChemicalField Name="F" Source="DiffusionSolverFE">'
        '<ChemotaxisByType Type="Body" Lambda="3" SaturationLinearCoef="0.2" ChemotactTowards="Medium, Wall"/>'
        '<ChemotaxisByType Type="Wall" Lambda="1" PowerCoef="2" DisallowChemotaxisBetweenCompartments=""/>'
        '</ChemicalField>') + solver(dfield())))
    p = m.plugin("Chemotaxis").params
    assert p.algorithm == "reciprocated" and [f.name for f in p.fields] == ["F"]
    body, wall = p.fields[0].by_type[1], p.fields[0].by_type[2]
    assert (body.lambda_, body.saturation, body.formula, body.towards) == (3.0, 0.2,
                                                                          "SaturationLinearChemotaxisFormula", (0, 2))
    assert (wall.power, wall.formula, wall.allow_between_compartments) == (2.0, "PowerChemotaxisFormula", False)
    assert "CenterOfMass" in m.implicit


def test_unknown_chemical_field_names_the_fields_there_are():
    assert one_error(model_xml(body=chemotaxis('<ChemicalField Name="FGG"/>') + solver(dfield("FGF")))) == (
        "model.xml:11: /CompuCell3D/Plugin[@Name='Chemotaxis']/ChemicalField: Chemotaxis: no chemical field named "
        "'FGG' (CompuCell3D: \"No chemical field has been loaded!\") (hint: did you mean 'FGF'?)")


def test_chemotaxis_without_a_field_and_without_a_solver():
    assert "the Chemotaxis plugin has no <ChemicalField>" in one_error(model_xml(body=chemotaxis("")))
    msg = one_error(model_xml(body=chemotaxis('<ChemicalField Name="F"/>')))
    assert "no chemical field named 'F'" in msg and 'Steppable Type="DiffusionSolverFE"' in msg


def test_chemotaxis_on_a_solver_not_implemented_yet():
    todo = "ReactionDiffusionSolverFE_OpenCL_Implicit"          # a solver still on the to-do list
    from cc3dml.plugins.known import NOT_IMPLEMENTED_STEPPABLES
    assert todo in NOT_IMPLEMENTED_STEPPABLES, "pick another solver of cc3dml/plugins/known.py"
    e = errors(model_xml(body=chemotaxis('<ChemicalField Name="F"/>') +
                         f'<Steppable Type="{todo}"><DiffusionField Name="F"/></Steppable>'))
    assert e.only_not_implemented and e.not_implemented == [todo]


def test_bad_chemotaxis_entries():
    msgs = errors(model_xml(body=chemotaxis(
        '<Algorithm>fast</Algorithm><ChemicalField Name="F"><ChemotaxisByType Type="Bdy" Lambda="1"/>'
        '<ChemotaxisByType Type="Body" Lambda="x"/>'
        '<ChemotaxisByType Type="Body" FormulaName="SaturationChemotaxisFormula"/></ChemicalField>')
        + solver(dfield()))).messages()
    assert any("unknown chemotaxis Algorithm 'fast' (hint: write Merks (the default), Regular or Reciprocated)" in m
               for m in msgs)
    assert any("unknown cell type 'Bdy' (hint: did you mean 'Body'?)" in m for m in msgs)
    assert any("ChemotaxisByType Lambda: 'x' is not a number" in m for m in msgs)
    assert any("FormulaName SaturationChemotaxisFormula needs a coefficient (CompuCell3D exits here) "
               "(hint: add SaturationCoef=" in m for m in msgs)


def test_bad_solver_input():
    msgs = errors(model_xml(body=solver(
        dfield("F", data="<InitialConcentrationExpression>x*t</InitialConcentrationExpression>"
                         '<ConcentrationThresholds MinConcentration="0"/>',
               secretion='<Secretion Type="Bdy">1</Secretion><SecretionOnContact Type="Body">2</SecretionOnContact>',
               bc='<Plane Axis="W"><Periodic/></Plane><Plane Axis="X">'
                  '<ConstantValue PlanePosition="Left" Value="1"/></Plane>')
        + dfield("F") + "<DiffusionField/>"))).messages()
    want = ["InitialConcentrationExpression of field F: unknown variable 't' in the expression",
            "MinConcentration 0 is too small: CompuCell3D requires a value above the smallest positive float",
            "unknown cell type 'Bdy' (hint: did you mean 'Body'?)",
            "<SecretionOnContact> needs the attribute SecreteOnContactWith=",
            "Plane Axis='W' is not an axis (hint: write Axis=\"X\", \"Y\" or \"Z\")",
            "PlanePosition='Left' must be Min or Max",
            "field F is declared twice (first at line 11)",
            "<DiffusionField> has no name"]
    for w in want:
        assert any(w in m for m in msgs), (w, msgs)
    assert all(m.startswith("model.xml:") for m in msgs)


def test_concentration_file_problems_point_at_the_file_line(tmp_path):
    (tmp_path / "c.txt").write_text("0 0 0 1\n1 0 0\n1.5 0 0 2\n30 0 0 1\n2 2 0 nan\n")
    msgs = errors(model_xml(body=solver(dfield(data="<ConcentrationFileName>c.txt</ConcentrationFileName>"))),
                  base_dir=str(tmp_path)).messages()
    p = tmp_path / "c.txt"
    assert msgs == [
        f"{p}:2: ConcentrationFileName of field F: expected 4 numbers 'x y z value', found 3 fields: '1 0 0' "
        "(hint: one site per line: integer x y z, then the concentration)",
        f"{p}:3: ConcentrationFileName of field F: coordinate x is not an integer "      # one line quoted, no more
        "(hint: CompuCell3D reads x y z as integers)",
        f"{p}:4: ConcentrationFileName of field F: site outside the lattice: x=30 (0..19)",
        f"{p}:5: ConcentrationFileName of field F: the concentration is not a finite number"]
    assert "concentration file not found" in one_error(
        model_xml(body=solver(dfield(data="<ConcentrationFileName>none.txt</ConcentrationFileName>"))),
        base_dir=str(tmp_path))


def test_expression_wins_over_the_file(tmp_path):
    (tmp_path / "c.txt").write_text("0 0 0 1\n")
    m = parse(model_xml(body=solver(dfield(data="<InitialConcentrationExpression>x</InitialConcentrationExpression>"
                                                "<ConcentrationFileName>c.txt</ConcentrationFileName>"))),
              base_dir=str(tmp_path))
    (f,) = fields_of(m)
    assert f.initial_expression == "x" and f.initial_points is None
    assert any("ConcentrationFileName is ignored because InitialConcentrationExpression is given" in w
               for w in m.warnings)


@pytest.mark.parametrize("expr,problem", [("x**2", "'**' is not muParser syntax"),
                                          ("__import__('os')", "unknown function '__import__'"),
                                          ("x.real", "unsupported syntax")])
def test_initial_expression_is_never_evaluated_as_python(expr, problem):
    msg = one_error(model_xml(body=solver(dfield(
        data=f"<InitialConcentrationExpression>{expr}</InitialConcentrationExpression>"))))
    assert problem in msg
