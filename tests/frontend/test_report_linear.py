"""Issue 17 item 4: the problem report is linear in the number of problems.

Element paths used to be computed by scanning all siblings per message (quadratic: 20,000
unknown elements took minutes).  Timing is not asserted here (benchmarks/report_scaling.py
measures it); the tests check the report itself and that each parent's children are indexed
once, however many messages point into it."""
from cc3dml import ModelErrors, parse_xml_string
from cc3dml import context as ctxmod
from cpm.model.errors import Diagnostics

N = 20_000


def model_with_unknown(n: int, where: str) -> str:
    kids = "\n".join(f"<Bogus{i % 7}/>" for i in range(n))
    body = (f'<Plugin Name="Volume"><TargetVolume>25</TargetVolume><LambdaVolume>2</LambdaVolume>\n{kids}\n'
            f'</Plugin>' if where == "plugin" else kids)
    return ('<CompuCell3D>\n<Potts><Dimensions x="20" y="20" z="1"/><Steps>10</Steps></Potts>\n'
            f'<Plugin Name="CellType"><CellType TypeName="Medium" TypeId="0"/></Plugin>\n{body}\n</CompuCell3D>\n')


def test_20000_unknown_elements_give_20000_located_warnings():
    m = parse_xml_string(model_with_unknown(N, "plugin"), None, "m.xml")
    unknown = [w for w in m.warnings if "unknown element <Bogus" in w]
    assert len(unknown) == N
    # element i is on line 5 + i; it is the (i // 7 + 1)-th <Bogus{i % 7}> among its siblings
    for i in (0, 6, 7, 12345, N - 1):
        want = f"m.xml:{5 + i}: /CompuCell3D/Plugin[@Name='Volume']/Bogus{i % 7}[{i // 7 + 1}]: unknown element"
        assert unknown[i].startswith(want), (unknown[i], want)


def test_20000_unknown_root_elements_are_capped_with_a_count():
    try:
        parse_xml_string(model_with_unknown(N, "root"), None, "m.xml")
        raise AssertionError("expected ModelErrors")
    except ModelErrors as e:
        msgs = e.messages()
    assert len(msgs) == Diagnostics.MAX_ERRORS + 1
    assert msgs[-1] == f"<xml>: ... and {N - Diagnostics.MAX_ERRORS} more problems not shown"
    assert msgs[0].startswith("m.xml:4: /CompuCell3D/Bogus0[1]: unknown element <Bogus0> under <CompuCell3D>")


def test_each_parent_is_indexed_once(monkeypatch):
    calls = []
    real = ctxmod.XPaths._index

    def counting(self, parent):
        calls.append(parent.tag)
        return real(self, parent)

    monkeypatch.setattr(ctxmod.XPaths, "_index", counting)
    parse_xml_string(model_with_unknown(2000, "plugin"), None, "m.xml")
    # 2000 messages inside one Plugin: that plugin's children are listed once (not once per message)
    assert calls.count("Plugin") == 1
    assert len(calls) < 10


def test_repeated_warnings_are_kept_once():
    d = Diagnostics()
    for _ in range(3):
        d.warn(None, "same")
        d.add_warning("other")
    assert d.warnings == ["same", "other"]
