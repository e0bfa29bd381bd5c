"""<Plugin Name="FocalPointPlasticity">: parameters, defaults, overrides, the custom law, errors."""
from __future__ import annotations

import math

import pytest

from cc3dml import ModelErrors, parse_xml_string
from cpm.model.expr import LawError, compile_law, evaluate_law

TYPES = """
  <Plugin Name="CellType">
    <CellType TypeName="Medium" TypeId="0"/>
    <CellType TypeName="A" TypeId="1"/>
    <CellType TypeName="B" TypeId="2"/>
  </Plugin>"""


def xml(body: str) -> str:
    return (f'<CompuCell3D>\n  <Potts>\n    <Dimensions x="20" y="20" z="1"/>\n    <Steps>10</Steps>\n  </Potts>'
            f'{TYPES}\n  <Plugin Name="FocalPointPlasticity">{body}</Plugin>\n</CompuCell3D>\n')


def parse(body: str):
    return parse_xml_string(xml(body), None, "model.xml")


def messages(body: str) -> list[str]:
    with pytest.raises(ModelErrors) as ei:
        parse(body)
    return ei.value.messages()


PAIR = """<Parameters Type1="A" Type2="B"><Lambda>10</Lambda><ActivationEnergy>-50</ActivationEnergy>
  <TargetDistance>7</TargetDistance><MaxDistance>20.5</MaxDistance>
  <MaxNumberOfJunctions NeighborOrder="3">2</MaxNumberOfJunctions></Parameters>"""


def test_pairs_symmetric_defaults_and_centre_of_mass_dependency():
    m = parse(PAIR + '<Parameters Type1="A" Type2="A"><MaxNumberOfJunctions>1</MaxNumberOfJunctions></Parameters>')
    p = m.plugin("FocalPointPlasticity").params
    assert not p.local and p.neighbor_order == 1 and p.law_expression is None
    ab = p.pairs[(1, 2)]
    assert p.pairs[(2, 1)] is ab
    assert (ab.lambda_, ab.activation_energy, ab.target_distance, ab.max_distance, ab.max_junctions) == \
        (10.0, -50.0, 7.0, 20.5, 2)
    aa = p.pairs[(1, 1)]
    assert (aa.lambda_, aa.activation_energy, aa.target_distance, aa.max_distance, aa.max_junctions) == \
        (0.0, 0.0, 0.0, 100000.0, 1)
    assert m.has("CenterOfMass") and m.has("VolumeTracker")
    assert m.load_order.index("CenterOfMass") < m.load_order.index("FocalPointPlasticity")


def test_local_neighbor_order_overrides_internal_and_law():
    body = PAIR + """<Local/><NeighborOrder>3</NeighborOrder>
      <InternalParameters Type1="A" Type2="B"><Lambda>11</Lambda><MaxNumberOfJunctions>1</MaxNumberOfJunctions>
      </InternalParameters>
      <MaxTotalNumberOfLinks CellType="A">5</MaxTotalNumberOfLinks>
      <InternalMaxTotalNumberOfLinks CellType="B">3</InternalMaxTotalNumberOfLinks>
      <LinkConstituentLaw><Variable Name="k" Value="2.5"/><Expression>k*Lambda*(Length-TargetLength)^2</Expression>
      </LinkConstituentLaw>"""
    p = parse(body).plugin("FocalPointPlasticity").params
    assert p.local and p.neighbor_order == 3
    assert p.internal_pairs[(2, 1)].lambda_ == 11.0 and p.internal_pairs[(1, 2)].max_junctions == 1
    assert p.max_total_links == {1: 5} and p.internal_max_total_links == {2: 3}
    assert p.law_expression == "k*Lambda*(Length-TargetLength)^2" and p.law_variables == {"k": 2.5}


def test_later_pair_overrides_earlier_with_warning():
    m = parse(PAIR + '<Parameters Type1="B" Type2="A"><Lambda>3</Lambda>'
                     '<MaxNumberOfJunctions>4</MaxNumberOfJunctions></Parameters>')
    p = m.plugin("FocalPointPlasticity").params
    assert p.pairs[(1, 2)].lambda_ == 3.0 and p.pairs[(1, 2)].max_junctions == 4
    assert any("given again; this one overrides line" in w for w in m.warnings)


def test_missing_max_junctions_warns_default_zero():
    m = parse('<Parameters Type1="A" Type2="B"><Lambda>3</Lambda></Parameters>')
    assert m.plugin("FocalPointPlasticity").params.pairs[(1, 2)].max_junctions == 0
    assert any("default is 0" in w for w in m.warnings)


def test_errors_with_hints():
    text = "\n".join(messages('<Parameters Type1="A" Type2="C"><MaxNumberOfJunctions>1</MaxNumberOfJunctions>'
                              '</Parameters><Parameters Type1="A"><Lambda>x</Lambda></Parameters>'
                              '<MaxTotalNumberOfLinks CellType="Q">2</MaxTotalNumberOfLinks>'
                              '<NeighborOrder>0</NeighborOrder>'))
    assert "unknown cell type 'C'" in text
    assert "<Parameters> needs the attribute Type2=" in text
    assert "Lambda: 'x' is not a number" in text or "Lambda" in text
    assert "unknown cell type 'Q'" in text
    assert "NeighborOrder must be >= 1" in text


def test_law_errors():
    text = "\n".join(messages(PAIR + "<LinkConstituentLaw><Expression>Lambda*(Lenght-TargetLength)^2"
                                     "</Expression></LinkConstituentLaw>"))
    assert "unknown variable 'Lenght'" in text and "did you mean 'Length'" in text
    text = "\n".join(messages(PAIR + "<LinkConstituentLaw><Expression>__import__('os')</Expression>"
                                     "</LinkConstituentLaw>"))
    assert "LinkConstituentLaw" in text
    text = "\n".join(messages(PAIR + "<LinkConstituentLaw><Formula>Lambda</Formula></LinkConstituentLaw>"))
    assert "needs an <Expression>" in text and "Formula" in text


@pytest.mark.parametrize("expr", ["Lambda.__class__", "().__class__", "lambda: 1", "[1][0]", "Lambda if 1 else 2",
                                  "open('x')", "a", "1 + ", "x ? 1 : 2", "Lambda**2", "min()", "sin(1, 2)"])
def test_compile_law_rejects(expr):
    with pytest.raises(LawError):
        compile_law(expr, {})


@pytest.mark.parametrize("expr, expect", [
    ("Lambda*(Length-TargetLength)^2", lambda l, L, T: l * (L - T) ** 2),
    ("-2^2 + Length", lambda l, L, T: -4 + L),                     # muParser: ^ binds tighter than unary minus
    ("2^3^2", lambda l, L, T: 512.0),                              # right-associative
    ("sqrt(abs(Length-TargetLength))*exp(-Lambda/100)+ln(_e)+log10(100)+log(_e)",
     lambda l, L, T: math.sqrt(abs(L - T)) * math.exp(-l / 100) + 4.0),
    ("min(Length, TargetLength, 3) + max(1, 2) + sum(1,2,3) + avg(2, 4) + atan2(1, 1)",
     lambda l, L, T: min(L, T, 3) + 2 + 6 + 3 + math.atan2(1, 1)),
    ("(Length > TargetLength) * Lambda + sign(-3) + rint(2.4)", lambda l, L, T: (L > T) * l - 1 + 2),
])
def test_compile_law_evaluates_like_muparser(expr, expect):
    prog, consts, depth = compile_law(expr, {})
    for args in ((10.0, 12.5, 7.0), (3.0, 1.0, 4.0)):
        assert evaluate_law(prog, consts, *args) == pytest.approx(expect(*args), rel=1e-12)
