"""``get_xml_element(id)`` and script steering (cc3d-semantics §6.2).

:class:`XMLIdLocator` indexes every element with an ``id`` attribute that lies inside a
``Potts``, ``Plugin``, ``Steppable`` or ``Metadata`` element (not on those module
elements themselves; a duplicate id: the last one wins).  :class:`XMLElemAdapter` gives
``.cdata`` (the text, a string) and one attribute per XML attribute (strings).
Assigning ``el.cdata = v`` or ``el.Attr = v`` writes ``str(v)`` into the XML and marks
the module dirty; assigning an attribute the element did not have raises
AttributeError, as in CompuCell3D.

At the end of the MCS (after every steppable) :meth:`Steering.apply` re-reads the
modified XML through the front end and applies what changed in each dirty module:

* ``Potts``: Temperature / FluctuationAmplitude (global and per type), Steps, Offset,
  KBoltzmann, AcceptanceFunctionName, FluctuationAmplitudeFunctionName,
  Flip2DimRatio.  Anything else (dimensions, boundaries, neighbour order, seed, random
  generator...) raises NotImplementedError.
* ``Plugin``: a term that defines ``steer(plugin_spec, sim)`` is handed its new spec;
  the stateless terms (Volume, Surface, Contact, ExternalPotential) are rebuilt from
  it when their compiled functions stay the same (a mode change would need a new
  kernel: NotImplementedError).  Other plugins: NotImplementedError if they changed.
* ``Steppable``: DiffusionSolverFE takes the new diffusion/decay constants, secretion and
  boundary conditions of its fields (the same fields: none can be added or renamed, as in
  CompuCell3D); initializers: nothing to do after start.  ``Metadata``: nothing.
"""
from __future__ import annotations

from typing import Optional

MODULE_TAGS = ("Potts", "Plugin", "Steppable", "Metadata")
STATELESS_TERMS = ("Volume", "Surface", "Contact", "ExternalPotential")


def _is_element(node) -> bool:
    return isinstance(getattr(node, "tag", None), str)


class XMLElemAdapter:
    """One XML element with an ``id``: ``.cdata`` and its attributes, all strings."""

    def __init__(self, element, super_parent):
        d = self.__dict__
        d["_element"] = element
        d["_super_parent"] = super_parent
        d["_allowed"] = ("cdata",) + tuple(element.attrib.keys())
        d["_dirty_flag"] = False

    @property
    def super_parent(self):
        return self._super_parent

    @property
    def dirty(self) -> bool:
        return self._dirty_flag

    def set_dirty(self, flag=True):
        self.__dict__["_dirty_flag"] = bool(flag)

    @property
    def cdata(self) -> str:
        return self._element.text or ""

    @property
    def name(self) -> str:
        return self._element.tag

    def getAttributes(self) -> dict:
        return dict(self._element.attrib)

    def __getattr__(self, key):
        el = self.__dict__.get("_element")
        if el is not None and key in el.attrib:
            return el.attrib[key]
        raise AttributeError(f"XML element <{el.tag if el is not None else '?'}> has no attribute {key!r}")

    def __setattr__(self, key, value):
        if key == "_dirty_flag":
            self.__dict__[key] = value
            return
        if key not in self._allowed:
            raise AttributeError(f"Attribute {key} is not assignable. The list of assignable attributes is: "
                                 f"{list(self._allowed)}")
        if key == "cdata":
            self._element.text = str(value)
        else:
            self._element.set(key, str(value))
        self.__dict__["_dirty_flag"] = True

    def __repr__(self):
        attrs = " ".join(f'{k}="{v}"' for k, v in self._element.attrib.items())
        return f"<XMLElemAdapter <{self._element.tag} {attrs}>{self.cdata}>"


class XMLIdLocator:
    def __init__(self, root):
        self.root_elem = root
        self.id_elements_dict: dict[str, XMLElemAdapter] = {}
        self._recently_accessed_elems: dict[str, XMLElemAdapter] = {}
        if root is not None:
            self._walk(root, [])

    def _walk(self, elem, parents):
        pushed = elem.tag in MODULE_TAGS
        if pushed:
            parents.append(elem)
        for child in elem:
            if not _is_element(child):
                continue
            if "id" in child.attrib and parents:
                self.id_elements_dict[child.get("id")] = XMLElemAdapter(child, parents[-1])
            self._walk(child, parents)
        if pushed:
            parents.pop()

    locate_id_elements = lambda self: None     # indexing happens in __init__

    @property
    def recently_accessed_elems(self):
        return self._recently_accessed_elems

    def get_xml_element(self, tag) -> Optional[XMLElemAdapter]:
        el = self._recently_accessed_elems.get(tag)
        if el is not None:
            return el
        el = self.id_elements_dict.get(tag)
        if el is not None:
            self._recently_accessed_elems[tag] = el
        return el

    def dirty_modules(self) -> list:
        """The module elements (Potts, Plugin, ...) whose id elements were modified, in first-seen order."""
        out = []
        for a in self._recently_accessed_elems.values():
            if a.dirty and all(a.super_parent is not m for m in out):
                out.append(a.super_parent)
        return out

    def reset(self):
        for a in self._recently_accessed_elems.values():
            a.set_dirty(False)
        self._recently_accessed_elems = {}


def module_label(el) -> str:
    if el.tag == "Plugin":
        return f'<Plugin Name="{el.get("Name")}">'
    if el.tag == "Steppable":
        return f'<Steppable Type="{el.get("Type")}">'
    return f"<{el.tag}>"


class Steering:
    """Applies XML changes made through get_xml_element at the end of an MCS."""

    def __init__(self, session):
        self.session = session

    def __call__(self):
        self.apply()

    def apply(self):
        loc = self.session.xml_id_locator
        if loc is None:
            return
        dirty = loc.dirty_modules()
        if dirty:
            self.apply_modules(dirty)
        loc.reset()

    def apply_modules(self, dirty):
        """Re-read the model XML and apply what changed in these module elements (also used by
        the PyCoreSpecs ``spec.steer()``, which replaces its module element first)."""
        loc = self.session.xml_id_locator
        sim = self.session.sim
        from cc3dml.parse import parse_element
        old = sim.model
        base_dir = old.project.folder if old.project is not None else None
        if base_dir is None and old.source_file:
            import os
            base_dir = os.path.dirname(old.source_file)
        new = parse_element(loc.root_elem, base_dir, source_file=old.source_file,
                            cc3d_version=old.cc3d_version, project=old.project)
        for el in dirty:
            if el.tag == "Potts":
                self._potts(old.potts, new.potts)
            elif el.tag == "Plugin":
                self._plugin(el.get("Name"), old, new)
            elif el.tag == "Steppable":
                self._steppable(el.get("Type"), new)
            # initializers (ran at start) and Metadata: nothing to re-apply
        new.initializers = old.initializers            # already applied; keep the originals
        sim.model = new

    # ---------------------------------------------------------------- Potts
    def _potts(self, old, new):
        sim = self.session.sim
        handled = {"temperature", "fluctuation_by_type", "steps", "offset", "k_boltzmann",
                   "acceptance_function", "fluctuation_function", "flip2dim_ratio", "source",
                   "debug_output_frequency", "metropolis_algorithm", "test_output_generate", "test_run"}
        for f in old.__dataclass_fields__:
            if f not in handled and getattr(old, f) != getattr(new, f):
                raise NotImplementedError(f"steering <Potts> {f} (changed from {getattr(old, f)!r} to "
                                          f"{getattr(new, f)!r}) is not supported yet")
        acc_fn = 1 if new.acceptance_function == "FirstOrderExpansion" else 0
        fluct_fn = {"Min": 0, "Max": 1, "ArithmeticAverage": 2}.get(new.fluctuation_function, 0)
        sim.acc[:] = (new.temperature, new.offset, new.k_boltzmann, acc_fn, fluct_fn)
        sim.temp_by_type[:] = -1.0
        for t, v in new.fluctuation_by_type.items():
            sim.temp_by_type[t] = v
        if new.flip2dim_ratio != old.flip2dim_ratio:
            sim.n_attempts = int(sim.lattice.n_sites * new.flip2dim_ratio)
        if new.steps != old.steps and self.session.runner is not None:
            self.session.runner.set_max_mcs(new.steps)

    # ---------------------------------------------------------------- steppables
    def _steppable(self, typ, new_model):
        """PDE solvers take their new constants, secretion and boundaries (CompuCell3D's update());
        initializers ran at start: nothing to do."""
        sim = self.session.sim
        for solver in getattr(sim, "solvers", ()):
            if solver.name == typ:
                spec = next(s for s in new_model.steppables if getattr(s, "type", None) == typ)
                solver.steer(spec)

    # ---------------------------------------------------------------- plugins
    def _plugin(self, xml_name, old_model, new_model):
        from cc3dml.plugins import registry
        from cc3dml.plugins.base import PLUGIN
        sim = self.session.sim
        parser = registry.lookup(PLUGIN, xml_name)
        name = parser.name if parser is not None else xml_name
        old_spec, new_spec = old_model.plugin(name), new_model.plugin(name)
        if old_spec is None or new_spec is None:
            raise NotImplementedError(f'steering <Plugin Name="{xml_name}"> is not supported yet')
        for i, term in enumerate(sim.terms):
            if term.name != name:
                continue
            if "steer" in term.hooks:
                term.steer(new_spec, sim)             # new params in place; the kernel stays
                sim.refresh_params()
                return
            if name not in STATELESS_TERMS:
                raise NotImplementedError(f'steering <Plugin Name="{xml_name}"> is not supported yet '
                                          f'(the term keeps state)')
            from cpm.energy import make_term
            new_term = make_term(new_spec, sim)
            tk = new_term.kernel(sim)
            old_tk = sim.term_kernels[i]
            if tk.key != old_tk.key or frozenset(tk.trackers) != frozenset(old_tk.trackers):
                raise NotImplementedError(f'steering <Plugin Name="{xml_name}">: the change switches the term to '
                                          f'another mode (a different compiled kernel); not supported yet')
            sim.terms[i] = new_term
            sim.term_kernels[i] = tk
            sim.refresh_params()
            return
        if old_spec.params != new_spec.params:
            raise NotImplementedError(f'steering <Plugin Name="{xml_name}"> is not supported yet')
