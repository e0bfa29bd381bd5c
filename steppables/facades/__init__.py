"""CompuCell3D's plugin objects over the engine's terms, one module per plugin (named like its
term module in ``cpm/energy/``); each descriptor (cpm/model/plugins/) names its ``facade``.

A term's facade is ONE object per term, whoever asks first: the steppable handle
(``self.adhesionFlexPlugin``, ``CompuCell.getAdhesionFlexPlugin()``, through
``steppables.plugins.plugin_object``) and engine tests (:func:`of`) get the same object, so its
Python-side state (Chemotaxis data objects, FPP ``link.dict``, CellOrientation's λ) lives as
long as the term.  The cache is keyed weakly by the term and a facade holds its term (and the
cell resolver a session gives it) weakly, so a finished run is freed with its facades; a
facade used after its simulation is gone raises ReferenceError.

The engine never imports this package: facades read and write the terms' numpy tables and
call their snake_case methods (``repack``, ``ensure_capacity``, ``entries`` ...).
"""
from __future__ import annotations

import inspect
import weakref

_FACADES: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def of(term, session=None):
    """The facade of ``term`` (its descriptor's ``facade(session, term)``), created on first use."""
    f = _FACADES.get(term)
    if f is None:
        from cpm.model import plugins as descriptors
        d = descriptors.get(term.name)
        if d is None or not d.facade:
            raise LookupError(f"plugin {term.name!r} has no facade (its descriptor names none)")
        f = descriptors.resolve(d.facade)(session, term)
        _FACADES[term] = f
    return f


def plugin_of(sim, name: str):
    """The facade of ``sim``'s term named ``name`` (None when the model has no such term)."""
    term = next((t for t in getattr(sim, "terms", ()) if t.name == name), None)
    return None if term is None else of(term)


class TermFacade:
    """Base of a term's facade: ``_t`` is the term (held weakly); ``cell(id)`` hands a cell back
    through the steppables' resolver (``set_cell_resolver``; held weakly when it is a bound
    method, as ``session.inventory.view`` is), else as :meth:`unresolved` gives it."""

    def __init__(self, session, term):
        self._term_ref = weakref.ref(term)
        self._resolver = None

    @property
    def _t(self):
        t = self._term_ref()
        if t is None:
            raise ReferenceError(f"{type(self).__name__}: its simulation no longer exists")
        return t

    def set_cell_resolver(self, fn):
        """The id -> cell function for cells handed back (``steppables.plugins.plugin_object``)."""
        self._resolver = weakref.WeakMethod(fn) if inspect.ismethod(fn) else (lambda: fn)

    def cell(self, cid: int):
        fn = None if self._resolver is None else self._resolver()
        return self.unresolved(cid) if fn is None else fn(cid)

    def unresolved(self, cid: int):
        """A cell handed back with no resolver: its id."""
        return cid
