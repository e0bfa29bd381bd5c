"""Per-element parsers for CC3DML plugins and steppables (see ``registry``)."""
from .base import ElementParser, PLUGIN, STEPPABLE  # noqa: F401
from .registry import lookup, implemented, all_known  # noqa: F401
