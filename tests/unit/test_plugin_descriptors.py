"""Every plugin descriptor (cpm/model/plugins/) names parts that exist and agree with it.

The descriptor is the one registration of a plugin; the front end, the engine and the steppable
layer each resolve their own part from it.  A wrong dotted path or a part that disagrees on
the plugin's name would otherwise show up only when a model uses that plugin.
"""
from __future__ import annotations

import importlib

import pytest

from cpm.model import plugins
from cpm.model.plugins import PLUGIN, Plugin, default_attributes

ALL = plugins.descriptors()
IDS = [f"{d.kind}:{d.name}" for d in ALL]


def test_descriptors_are_found_and_unique():
    assert len(ALL) >= 30
    assert len({(d.kind, d.name) for d in ALL}) == len(ALL)
    assert plugins.get("Volume").term == "cpm.energy.volume"
    assert plugins.get("NoSuchPlugin") is None


@pytest.mark.parametrize("d", ALL, ids=IDS)
def test_parser_module_parses_exactly_this_plugin(d: Plugin):
    from cc3dml.plugins import registry
    mod = importlib.import_module(d.parser)
    names = [(p.kind, p.name) for p in mod.PARSERS]
    assert (d.kind, d.name) in names
    assert registry.lookup(d.kind, d.name).name == d.name


@pytest.mark.parametrize("d", [d for d in ALL if d.term], ids=[f"{d.kind}:{d.name}" for d in ALL if d.term])
def test_term_module_builds_a_term_of_this_name(d: Plugin):
    from cpm.energy.term import Term
    mod = importlib.import_module(d.term)
    assert callable(mod.make_term)
    classes = [v for v in vars(mod).values()
               if isinstance(v, type) and issubclass(v, Term) and v.__module__ == mod.__name__ and v.name == d.name]
    assert classes, f"{d.term} defines no Term subclass named {d.name!r}"
    # GENERIC_SLOTS = () declares a term that runs on its specialised kernel only (docs/engine-internals.md)
    assert hasattr(mod, "GENERIC_SLOTS"), f"{d.term} declares no GENERIC_SLOTS (a tuple, empty for none)"


@pytest.mark.parametrize("d", [d for d in ALL if d.facade], ids=[d.name for d in ALL if d.facade])
def test_facade_resolves_to_a_callable(d: Plugin):
    assert callable(plugins.resolve(d.facade))


@pytest.mark.parametrize("d", [d for d in ALL if d.specs], ids=[d.name for d in ALL if d.specs])
def test_pycorespecs_class_registers_this_name(d: Plugin):
    from steppables import corespecs
    cls = getattr(corespecs, d.specs)
    assert cls.registered_name == d.name


def test_steppable_attributes_come_from_the_descriptors():
    from steppables.plugins import PLUGIN_ATTRIBUTES
    for d in ALL:
        if d.kind == PLUGIN and d.handle_attributes:
            assert PLUGIN_ATTRIBUTES[d.name] == d.handle_attributes
    assert default_attributes("BoundaryPixelTracker") == ("boundary_pixel_tracker_plugin",
                                                           "boundaryPixelTrackerPlugin")
    assert default_attributes("Polarization23") == ("polarization_23_plugin", "polarization23Plugin")


def test_term_hooks_are_declared_not_guessed():
    from cpm.energy.term import Term

    with pytest.raises(TypeError, match="defines resize"):
        class Undeclared(Term):             # noqa: F841
            def resize(self, sim):
                return ()

    with pytest.raises(TypeError, match="does not define it"):
        class Missing(Term):                # noqa: F841
            hooks = frozenset({"before_sweep"})

    with pytest.raises(TypeError, match="not term hooks"):
        class Unknown(Term):                # noqa: F841
            hooks = frozenset({"after_sweep"})


def test_a_new_descriptor_module_needs_no_central_table(tmp_path, monkeypatch):
    """A plugin added as three modules (descriptor, parser, term) is parsed and simulated."""
    pkg = tmp_path / "extra_plugin"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "parser.py").write_text(
        "from cc3dml.plugins.base import ElementParser\n"
        "PARSERS = [ElementParser('ZeroEnergy', lambda el, ctx: None)]\n")
    (pkg / "term.py").write_text(
        "from cpm.energy.term import Term\n"
        "class ZeroTerm(Term):\n"
        "    name = 'ZeroEnergy'\n"
        "def make_term(p, sim):\n"
        "    return None\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    from cc3dml.plugins import registry
    d = Plugin("ZeroEnergy", "extra_plugin.parser", term="extra_plugin.term")
    monkeypatch.setattr(plugins, "_ALL", plugins.descriptors() + (d,))
    monkeypatch.setitem(plugins._BY_NAME, (PLUGIN, "ZeroEnergy"), d)
    monkeypatch.setattr(registry, "_BY_KIND", None)
    try:
        from cc3dml.parse import parse_xml_string
        m = parse_xml_string('<CompuCell3D><Potts><Dimensions x="4" y="4" z="1"/></Potts>'
                             '<Plugin Name="ZeroEnergy"/></CompuCell3D>')
        assert m.has("ZeroEnergy")
        from cpm.energy import make_term
        assert make_term(m.plugin("ZeroEnergy"), None) is None
    finally:
        registry._BY_KIND = None
