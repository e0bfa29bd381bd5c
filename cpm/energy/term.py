"""What every energy term object is: its plugin name, its kernel, and its declared hooks.

A term module (named by its plugin's descriptor, cpm/model/plugins/) defines
``make_term(plugin_spec, sim) -> Term`` and a :class:`Term` subclass with

    name            CompuCell3D's canonical plugin name (PluginSpec.name)
    kernel(sim)     the TermKernel the generated kernels call (cpm/kernels/compose.py)
    hooks           the optional methods below that the class defines, declared; checked when
                    the class is created (a declared hook it lacks, or a hook method it does not
                    declare, is a TypeError), so callers test ``"resize" in term.hooks``

Optional hooks (all with ``sim``, the Simulation):
    before_sweep(sim)        Python-side work before every MCS (FPP's MCS counter, ...)
    resize(sim) -> params    the cell table grew: the term's new params tuple
    steer(spec, sim)         steering with a new PluginSpec (the kernel reads the new params)

CompuCell3D's Python plugin objects are not terms' business: they are facades in
steppables/facades/, named by the plugin's descriptor.
"""
from __future__ import annotations

from typing import ClassVar

HOOKS = ("before_sweep", "resize", "steer")


class Term:
    name: ClassVar[str] = ""
    hooks: ClassVar[frozenset] = frozenset()

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        unknown = set(cls.hooks) - set(HOOKS)
        if unknown:
            raise TypeError(f"{cls.__name__}.hooks names {sorted(unknown)}, which are not term hooks {HOOKS}")
        for h in HOOKS:
            defined = callable(getattr(cls, h, None))
            if defined and h not in cls.hooks:
                raise TypeError(f"{cls.__name__} defines {h}() but does not declare it in hooks")
            if h in cls.hooks and not defined:
                raise TypeError(f"{cls.__name__} declares the hook {h} but does not define it")

    def kernel(self, sim):                                # pragma: no cover (every term defines it)
        raise NotImplementedError(f"{type(self).__name__}.kernel")
