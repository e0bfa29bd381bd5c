"""Parsing ReactionDiffusionSolverFE: the AdditionalTerm compiler's messages (file:line, what is
wrong, what would be right), what CompuCell3D reads without using, and its fields for Chemotaxis."""
from __future__ import annotations

from cpm.model.spec import ReactionDiffusionSolverFESpec
from fe_helpers import model_xml, one_error, parse


def rd(fields: str, extra: str = "") -> str:
    return f'\n  <Steppable Type="ReactionDiffusionSolverFE">{extra}{fields}\n  </Steppable>'


def rfield(name, term=None, data="<DiffusionConstant>0.1</DiffusionConstant>") -> str:
    t = "" if term is None else f"\n      <AdditionalTerm>{term}</AdditionalTerm>"
    return (f"\n    <DiffusionField Name=\"{name}\">\n      <DiffusionData>{data}{t}\n      </DiffusionData>"
            f"\n    </DiffusionField>")


def term_line(xml: str) -> str:
    """``model.xml:N:`` of the first <AdditionalTerm>."""
    return f"model.xml:{xml[:xml.index('<AdditionalTerm>')].count(chr(10)) + 1}:"


def fields_of(m):
    return [f for s in m.steppables if isinstance(s, ReactionDiffusionSolverFESpec) for f in s.fields]


def test_terms_are_read_with_cdata_and_conditionals():
    m = parse(model_xml(body=rd(rfield("F", "F-F*F*F/3+0.3-H") + rfield(
        "H", "<![CDATA[\n   F>0.0 ? 0.08*F-0.064*H+0.056 : 0.08*F-0.064*H\n ]]>") + rfield("G"))))
    f, h, g = fields_of(m)
    assert f.additional_term == "F-F*F*F/3+0.3-H"
    assert h.additional_term.startswith("F>0.0 ?") and g.additional_term is None


def test_unknown_field_name_in_a_term():
    xml = model_xml(body=rd(rfield("F", "0.1*F - 0.2*Hh") + rfield("H")))
    msg = one_error(xml)
    assert msg.startswith(term_line(xml))                      # the <AdditionalTerm> line
    assert "AdditionalTerm of field F: unknown variable 'Hh' in the expression" in msg
    assert "did you mean 'H'?" in msg


def test_bad_syntax_and_unmatched_conditional():
    xml = model_xml(body=rd(rfield("F", "0.1*F +")))
    msg = one_error(xml)
    assert msg.startswith(term_line(xml)) and "AdditionalTerm of field F: cannot parse the expression" in msg
    assert "use numbers, + - * / ^" in msg
    msg = one_error(model_xml(body=rd(rfield("F", "F>1 ? 2"))))
    assert "'?' without a matching ':'" in msg and "condition ? value : other" in msg
    msg = one_error(model_xml(body=rd(rfield("F", "F**2"))))
    assert "'**' is not muParser syntax" in msg and "write powers with ^" in msg
    msg = one_error(model_xml(body=rd(rfield("F", "foo(F)"))))
    assert "unknown function 'foo'" in msg


def test_read_but_unused_elements_warn():
    m = parse(model_xml(body=rd(rfield("F", "F", data="<DiffusionConstant>0.1</DiffusionConstant>"
                                                    "<InitialConcentrationExpression>x</InitialConcentrationExpression>"
                                                    '<ConcentrationThresholds MaxConcentration="3"/>'
                                                    "<DeltaT>0.5</DeltaT>"),
                                extra="<DeltaT>0.1</DeltaT><ExtraTimesPerMCS>3</ExtraTimesPerMCS>")))
    (f,) = fields_of(m)
    assert f.initial_expression is None and f.thresholds is None
    w = "\n".join(m.warnings)
    assert "ReactionDiffusionSolverFE does not use InitialConcentrationExpression" in w
    assert "reads ConcentrationThresholds but never applies them" in w
    assert "the steppable's DeltaT has no effect" in w and "ExtraTimesPerMCS has no effect" in w


def test_warns_when_nothing_diffuses_or_decays():
    m = parse(model_xml(body=rd(rfield("F", "1", data=""))))
    assert any("ReactionDiffusionSolverFE does nothing here" in w for w in m.warnings)


def test_chemotaxis_on_a_reaction_diffusion_field():
    m = parse(model_xml(body='\n  <Plugin Name="CenterOfMass"/>' + rd(rfield("F", "0.01*F")) +
                        '\n  <Plugin Name="Chemotaxis"><ChemicalField Name="F">'
                        '<ChemotaxisByType Type="Body" Lambda="10"/></ChemicalField></Plugin>'))
    assert [c.name for c in m.plugin("Chemotaxis").params.fields] == ["F"]
