"""Parsers of AdhesionFlex, ContactLocalProduct and ContactMultiCad: values, CompuCell3D's
choice rules, and the errors CompuCell3D stops on (with file:line, what, and a hint)."""
from __future__ import annotations

from fe_helpers import errors, model_xml, one_error, parse

ADHESION = """<Plugin Name="AdhesionFlex">
    <AdhesionMolecule Molecule="NCad"/><AdhesionMolecule Molecule="NCam"/>
    <AdhesionMoleculeDensity CellType="Body" Molecule="NCam" Density="4.5"/>
    <AdhesionMoleculeDensity CellType="Medium" Molecule="NCad" Density="1"/>
    <BindingFormula Name="Binary"><Formula>{formula}</Formula>
      <Variables><AdhesionInteractionMatrix>
        <BindingParameter Molecule1="NCad" Molecule2="NCam">-3</BindingParameter>
        {extra}
      </AdhesionInteractionMatrix></Variables></BindingFormula>
    <NeighborOrder>2</NeighborOrder>
  </Plugin>"""


def adhesion(formula="min(Molecule1,Molecule2)", extra=""):
    return model_xml(body=ADHESION.format(formula=formula, extra=extra))


def test_adhesion_flex_values():
    p = parse(adhesion(extra='<BindingParameter Molecule1="NCam" Molecule2="NCam">2</BindingParameter>'
                       )).plugin("AdhesionFlex").params
    assert p.molecules == ["NCad", "NCam"]
    assert p.densities == {1: [0.0, 4.5], 0: [1.0, 0.0]}
    assert p.binding == {(0, 1): -3.0, (1, 0): -3.0, (1, 1): 2.0}
    assert p.formula == "min(Molecule1,Molecule2)" and p.neighbor_order == 2 and not p.weight_by_distance


def test_adhesion_flex_undeclared_molecule():
    msg = one_error(adhesion(extra='<BindingParameter Molecule1="NCad" Molecule2="Ncam">1</BindingParameter>'))
    assert msg == ("model.xml:17: /CompuCell3D/Plugin[@Name='AdhesionFlex']/BindingFormula/Variables/"
                   "AdhesionInteractionMatrix/BindingParameter[2]: BindingParameter: molecule 'Ncam' was not "
                   "declared in an <AdhesionMolecule> element (hint: did you mean 'NCam'?)")


def test_adhesion_flex_binding_parameter_twice():
    msg = one_error(adhesion(extra='<BindingParameter Molecule1="NCam" Molecule2="NCad">1</BindingParameter>'))
    assert "BindingParameter for NCam NCad is already set (line 16)" in msg
    assert msg.startswith("model.xml:17: ")


def test_adhesion_flex_bad_formula():
    msg = one_error(adhesion(formula="min(Molecule1,Molecul2)"))
    assert msg == ("model.xml:14: /CompuCell3D/Plugin[@Name='AdhesionFlex']/BindingFormula/Formula: BindingFormula: "
                   "unknown variable 'Molecul2' in the expression (hint: did you mean 'Molecule2'?)")
    assert "unknown function 'exec'" in one_error(adhesion(formula="exec(Molecule1)"))
    assert "unsupported syntax" in one_error(adhesion(formula="Molecule1.__class__"))


def test_adhesion_flex_needs_binding_formula_and_unique_molecules():
    text = "\n".join(errors(model_xml(body='<Plugin Name="AdhesionFlex"><AdhesionMolecule Molecule="A"/>'
                                           '<AdhesionMolecule Molecule="A"/></Plugin>')).messages())
    assert "adhesion molecule 'A' is declared twice" in text
    assert "AdhesionFlex needs a <BindingFormula>" in text


CLP = """<Plugin Name="ContactLocalProduct">
    <ContactSpecificity Type1="Medium" Type2="Body">-16</ContactSpecificity>
    <ContactSpecificity Type1="Body" Type2="Body">-2</ContactSpecificity>
    <ContactSpecificity Type1="Wall" Type2="Wall">-1</ContactSpecificity>
    <EnergyOffset>0.5</EnergyOffset>{extra}
  </Plugin>"""


def clp(extra=""):
    return model_xml(body=CLP.format(extra=extra))


def test_contact_local_product_values_and_choice_rules():
    p = parse(clp()).plugin("ContactLocalProduct").params
    assert (p.function, p.medium_local, p.energy_offset) == ("linear", False, 0.5)
    assert p.specificity[(1, 0)] == p.specificity[(0, 1)] == -16.0
    p = parse(clp("<ContactFunctionType>Quadratic</ContactFunctionType><UseMediumLocal/>")
              ).plugin("ContactLocalProduct").params
    assert (p.function, p.medium_local) == ("quadratic", True)
    # UseMediumLocal alone is ignored, as in CompuCell3D
    m = parse(clp("<UseMediumLocal/>"))
    assert not m.plugin("ContactLocalProduct").params.medium_local
    assert any("<UseMediumLocal/> is ignored" in w for w in m.warnings)
    p = parse(clp("<CustomFunction><Variable>a</Variable><Variable>b</Variable>"
                  "<Expression>a*b^2</Expression></CustomFunction>")).plugin("ContactLocalProduct").params
    assert (p.function, p.expression, p.variables) == ("custom", "a*b^2", ("a", "b"))
    m = parse(clp("<ContactFunctionType>Cubic</ContactFunctionType>"))
    assert m.plugin("ContactLocalProduct").params.function == "linear"
    assert any("ContactFunctionType 'Cubic' is not one of Linear, Quadratic, Min" in w for w in m.warnings)


def test_contact_local_product_errors():
    msg = one_error(model_xml(body='<Plugin Name="ContactLocalProduct">'
                                   '<ContactSpecificity Type1="Body" Type2="Body">1</ContactSpecificity></Plugin>'))
    assert msg == ("model.xml:10: /CompuCell3D/Plugin[@Name='ContactLocalProduct']: ContactLocalProduct lists no "
                   "ContactSpecificity for cell types Medium, Wall; CompuCell3D requires specificity coefficients "
                   "between all cell types (hint: add <ContactSpecificity Type1=... Type2=...>K</ContactSpecificity> "
                   "for every type (Medium included))")
    msg = one_error(clp("<CustomFunction><Variable>J1</Variable><Expression>J1</Expression></CustomFunction>"))
    assert "<CustomFunction> needs two <Variable> names" in msg and "got 1" in msg
    msg = one_error(clp("<CustomFunction><Variable>J1</Variable><Variable>J2</Variable>"
                        "<Expression>J1*J3</Expression></CustomFunction>"))
    assert "CustomFunction: unknown variable 'J3' in the expression" in msg


def test_contact_multi_cad_values():
    m = parse(model_xml(body="""<Plugin Name="ContactMultiCad">
        <Energy Type1="Body" Type2="Body">3</Energy>
        <SpecificityCadherin>
          <Specificity Cadherin1="NCam" Cadherin2="NCad">-1</Specificity>
          <Specificity Cadherin1="ECad" Cadherin2="ECad">2</Specificity>
        </SpecificityCadherin>
        <SpecificityCadherin><Specificity Cadherin1="NCad" Cadherin2="NCam">-4</Specificity></SpecificityCadherin>
        <EnergyOffset>1.5</EnergyOffset><Depth>1.5</Depth></Plugin>"""))
    p = m.plugin("ContactMultiCad").params
    assert p.cadherins == ["ECad", "NCad", "NCam"]          # sorted, as CompuCell3D's std::set
    assert p.specificity == {(2, 1): -4.0, (1, 2): -4.0, (0, 0): 2.0}
    assert p.energy_offset == 1.5 and p.neighbor_order == 2 and p.energies[(1, 1)] == 3.0
    assert any("cadherin specificity NCad-NCam given again: -4 overrides -1" in w for w in m.warnings)
    assert any("ContactMultiCad gives no energy for" in w for w in m.warnings)
