"""What a plugin/steppable parser module declares.

A parser module in ``cc3dml/plugins/`` defines one or more :class:`ElementParser`
objects in a module-level list ``PARSERS``; the plugin's descriptor (cpm/model/plugins/)
names the module, which is how the registry finds it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Optional

PLUGIN = "Plugin"
STEPPABLE = "Steppable"

# where the parsed result goes in the ModelSpec
ROLE_PLUGIN = "plugin"            # ModelSpec.plugins (PluginSpec(name, params))
ROLE_INITIALIZER = "initializer"  # ModelSpec.initializers (the returned spec object)
ROLE_STEPPABLE = "steppable"      # ModelSpec.steppables


@dataclass(frozen=True)
class ElementParser:
    name: str                                   # canonical name (PluginSpec.name)
    parse: Callable[[Any, Any], Any]            # parse(element, ParseContext) -> params / spec
    kind: str = PLUGIN                          # which element: <Plugin Name=> or <Steppable Type=>
    aliases: tuple[str, ...] = ()               # other Name= values CompuCell3D accepts
    requires: tuple[str, ...] = ()              # plugins CompuCell3D loads first, in this plugin's init
    extra_requires: tuple[str, ...] = ()        # plugins loaded later, in extraInit
    deps: Optional[Callable[[Any], tuple[tuple[str, ...], tuple[str, ...]]]] = None
    role: str = ROLE_PLUGIN
    summary: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        return (self.name,) + self.aliases

    def dependencies(self, params: Any) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """(init-time, extraInit-time) dependencies for these parameters."""
        if self.deps is not None:
            return self.deps(params)
        return self.requires, self.extra_requires
