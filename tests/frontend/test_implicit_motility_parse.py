"""ImplicitMotility and BiasVectorSteppable in CC3DML: modes, defaults, CompuCell3D's rules,
messages for bad values (file:line, what is wrong, what would be right)."""
from __future__ import annotations

from cc3dml.plugins import registry
from cc3dml.plugins.base import PLUGIN, STEPPABLE
from cpm.model.spec import BiasVectorSteppableSpec
from fe_helpers import messages, model_xml, parse

MOT = '<Plugin Name="ImplicitMotility">{}</Plugin>'
BV = '<Steppable Type="BiasVectorSteppable"{}>{}</Steppable>'


def test_registered_and_no_longer_reported_as_not_implemented():
    assert registry.lookup(PLUGIN, "ImplicitMotility").requires == ("CenterOfMass",)
    assert registry.lookup(STEPPABLE, "BiasVectorSteppable") is not None
    assert "ImplicitMotility" not in registry.not_implemented(PLUGIN)
    assert "BiasVectorSteppable" not in registry.not_implemented(STEPPABLE)


def test_by_type_rows_and_by_cell_without_them():
    m = parse(model_xml(body=MOT.format('<MotilityEnergyParameters CellType="Body" LambdaMotility="20"/>'
                                        '<MotilityEnergyParameters CellType="Wall" LambdaMotility="-1.5"/>')))
    p = m.plugin("ImplicitMotility").params
    assert p.mode == "by_type" and p.by_type == {1: 20.0, 2: -1.5}
    assert "CenterOfMass" in m.implicit and m.load_order.index("CenterOfMass") < m.load_order.index("ImplicitMotility")
    assert m.steppables == []               # the implicit BiasVectorSteppable is the engine's (cpm/bias_vector.py)
    p = parse(model_xml(body=MOT.format(""))).plugin("ImplicitMotility").params
    assert p.mode == "by_cell" and p.by_type == {}


def test_a_type_listed_twice_takes_the_last_row_with_a_warning():
    m = parse(model_xml(body=MOT.format('<MotilityEnergyParameters CellType="Body" LambdaMotility="3"/>\n'
                                        '<MotilityEnergyParameters CellType="Body" LambdaMotility="4"/>')))
    assert m.plugin("ImplicitMotility").params.by_type == {1: 4.0}
    assert any("cell type Body is given twice" in w and "LambdaMotility 4 is used" in w for w in m.warnings)


def test_bad_values_say_where_what_and_how():
    xml = model_xml(body="\n  " + MOT.format(
        '\n    <MotilityEnergyParameters CellType="Body" LambdaMotility="fast"/>'
        '\n    <MotilityEnergyParameters CellType="Bdy" LambdaMotility="2"/>'
        '\n    <MotilityEnergyParameters CellType="Body" Lambda="2"/>\n  ')
        + "\n  " + BV.format("", '<BiasChange Type="Sideways"/>'))
    msgs = messages(xml)
    assert msgs == [
        "model.xml:12: /CompuCell3D/Plugin[@Name='ImplicitMotility']/MotilityEnergyParameters[1]: "
        "MotilityEnergyParameters LambdaMotility: 'fast' is not a number (hint: write a number, e.g. 2.5)",
        "model.xml:13: /CompuCell3D/Plugin[@Name='ImplicitMotility']/MotilityEnergyParameters[2]: "
        "unknown cell type 'Bdy' (hint: did you mean 'Body'?)",
        "model.xml:14: /CompuCell3D/Plugin[@Name='ImplicitMotility']/MotilityEnergyParameters[3]: "
        "<MotilityEnergyParameters> needs the attribute LambdaMotility= (hint: write LambdaMotility= instead "
        "of Lambda=)",
        "model.xml:16: /CompuCell3D/Steppable[@Type='BiasVectorSteppable']/BiasChange: BiasChange Type: "
        "'Sideways' is not a bias change type (CompuCell3D: \"Invalid bias change type in BiasChange\") "
        "(hint: write Type=\"white\" (a new random unit vector every MCS), \"persistent\" (with "
        "<BiasChangeParameters CellType=\"...\" Alpha=\"0.5\"/> rows inside <BiasChange>), \"manual\" or "
        "\"custom\")",
    ]
    assert "Alpha" in messages(model_xml(body=BV.format(
        "", '<BiasChange Type="persistent"><BiasChangeParameters CellType="Body" Alpha="x"/></BiasChange>')))[0]
    assert "needs the attribute Type=" in messages(model_xml(body=BV.format("", "<BiasChange/>")))[0]


def test_bias_vector_steppable_defaults_and_types():
    m = parse(model_xml(body=BV.format("", "")))
    s = m.steppables[0]
    assert isinstance(s, BiasVectorSteppableSpec) and s.bias_type == "white" and s.frequency == 1 and not s.implicit
    m = parse(model_xml(body=BV.format(' Frequency="3"', '<BiasChange Type="PerSistent">'
                                       '<BiasChangeParameters CellType="Body" Alpha="0.25"/></BiasChange>')))
    s = m.steppables[0]
    assert (s.bias_type, s.alpha, s.frequency) == ("persistent", {1: 0.25}, 3)     # Type compared lower-cased


def test_bias_vector_steppable_warnings_for_what_compucell3d_ignores():
    def warns(inner):
        return parse(model_xml(body=BV.format("", inner))).warnings
    w = warns('<BiasChange Type="persistent"/><BiasChangeParameters CellType="Body" Alpha="0.5"/>')
    assert any("directly under the steppable is ignored" in x for x in w)
    assert any("without <BiasChangeParameters>: every type has Alpha 0" in x for x in w)
    assert any("is a placeholder in CompuCell3D" in x for x in warns('<BiasChange Type="manual"/>'))
    assert any("ignored with BiasChange Type=\"white\"" in x
               for x in warns('<BiasChange Type="white"><BiasChangeParameters CellType="Body" Alpha="1"/>'
                              '</BiasChange>'))
    assert any("outside [0, 1]" in x for x in warns('<BiasChange Type="persistent"><BiasChangeParameters '
                                                    'CellType="Body" Alpha="1.5"/></BiasChange>'))
