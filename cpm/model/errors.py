"""Problems found while reading a model, collected and reported together.

Every check in the front end records a :class:`ModelError` in a :class:`Diagnostics`
collector instead of raising at once; at the end, if anything went wrong, one
:class:`ModelErrors` exception carries all of them.  Each renders on one line as::

    file:line: xpath: message (hint: ...)

Two kinds of error exist:

* ``kind="error"``: the input is wrong (malformed XML, unknown names, impossible values).
* ``kind="not_implemented"``: the input is valid CompuCell3D but uses a feature this
  simulator does not have yet (``feature`` names it, e.g. ``"Chemotaxis"``).  Callers
  such as a trace replay can tell the two apart with :attr:`ModelErrors.not_implemented`
  and :attr:`ModelErrors.only_not_implemented`.

Warnings are plain strings in the same ``file:line: xpath: message`` shape; they end
up in ``ModelSpec.warnings`` (and on ``ModelErrors.warnings`` when loading fails).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

from cpm.model.names import did_you_mean, suggest  # noqa: F401  (re-exported for the parsers)

from cpm.model.spec import Source

ERROR = "error"
NOT_IMPLEMENTED = "not_implemented"


def format_location(file: Optional[str], line: Optional[int], xpath: str) -> str:
    loc = file or "<xml>"
    if line is not None:
        loc += f":{line}"
    return f"{loc}: {xpath}" if xpath else loc


@dataclass
class ModelError:
    """One problem: where (file, line, xpath), what (message) and how to fix it (hint)."""
    file: Optional[str]
    line: Optional[int]
    xpath: str
    message: str
    hint: Optional[str] = None
    kind: str = ERROR
    feature: Optional[str] = None          # for kind == "not_implemented": the plugin/steppable/feature name

    def __str__(self) -> str:
        s = f"{format_location(self.file, self.line, self.xpath)}: {self.message}"
        if self.hint:
            s += f" (hint: {self.hint})"
        return s

    @property
    def is_not_implemented(self) -> bool:
        return self.kind == NOT_IMPLEMENTED


class ModelErrors(Exception):
    """All problems of one model, raised together.

    Attributes: ``errors`` (list of :class:`ModelError`), ``warnings`` (list of str),
    ``spec`` (the partially built ``ModelSpec`` when every error is a not-implemented
    item, else None; useful for tools that only need the implemented part).
    """

    def __init__(self, errors: list[ModelError], warnings: Optional[list[str]] = None,
                 spec: Any = None, source: Optional[str] = None):
        self.errors = list(errors)
        self.warnings = list(warnings or [])
        self.spec = spec
        self.source = source
        super().__init__(self.render())

    def __reduce__(self):
        # picklable (e.g. across worker processes); the partial spec holds lxml objects: dropped
        return (ModelErrors, (self.errors, self.warnings, None, self.source))

    # -- classification -------------------------------------------------------------
    @property
    def not_implemented(self) -> list[str]:
        """Names of the not-implemented features, unique, in order of appearance."""
        return list(dict.fromkeys(e.feature or e.message for e in self.errors if e.is_not_implemented))

    @property
    def real_errors(self) -> list[ModelError]:
        return [e for e in self.errors if not e.is_not_implemented]

    @property
    def only_not_implemented(self) -> bool:
        return bool(self.errors) and not self.real_errors

    def messages(self) -> list[str]:
        return [str(e) for e in self.errors]

    # -- rendering ------------------------------------------------------------------
    def render(self) -> str:
        n = len(self.errors)
        where = f" in {self.source}" if self.source else ""
        head = f"{n} problem{'s' if n != 1 else ''}{where}:"
        lines = [head] + ["  " + str(e) for e in self.errors]
        ni = self.not_implemented
        if ni:
            lines.append("  not implemented yet: " + ", ".join(ni))
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.render()


class Diagnostics:
    """Collector used by all parsers: ``error``, ``not_implemented``, ``warn``."""

    MAX_ERRORS = 200

    def __init__(self) -> None:
        self.errors: list[ModelError] = []
        self.warnings: list[str] = []
        self._warned: set[str] = set()          # the warnings already given (each is kept once)
        self._dropped = 0

    def _add(self, err: ModelError) -> ModelError:
        if len(self.errors) >= self.MAX_ERRORS:
            self._dropped += 1
            return err
        self.errors.append(err)
        return err

    @staticmethod
    def _where(src: Optional[Source]) -> tuple[Optional[str], Optional[int], str]:
        if src is None:
            return None, None, ""
        return src.file, src.line, src.xpath

    def error(self, src: Optional[Source], message: str, hint: Optional[str] = None) -> ModelError:
        f, l, x = self._where(src)
        return self._add(ModelError(f, l, x, message, hint))

    def error_at(self, file: Optional[str], line: Optional[int], xpath: str, message: str,
                 hint: Optional[str] = None) -> ModelError:
        return self._add(ModelError(file, line, xpath, message, hint))

    def not_implemented(self, src: Optional[Source], feature: str, message: Optional[str] = None,
                        hint: Optional[str] = None) -> ModelError:
        f, l, x = self._where(src)
        msg = message or f"{feature} is not implemented yet"
        return self._add(ModelError(f, l, x, msg, hint, kind=NOT_IMPLEMENTED, feature=feature))

    def warn(self, src: Optional[Source], message: str, hint: Optional[str] = None) -> None:
        f, l, x = self._where(src)
        s = f"{format_location(f, l, x)}: {message}" if src is not None else message
        if hint:
            s += f" (hint: {hint})"
        self.add_warning(s)

    def warn_at(self, file: Optional[str], line: Optional[int], xpath: str, message: str,
                hint: Optional[str] = None) -> None:
        self.warn(Source(file, line, xpath), message, hint)

    def add_warning(self, s: str) -> None:
        """Keep an already formatted warning, once (a set, so n warnings cost O(n))."""
        if s not in self._warned:
            self._warned.add(s)
            self.warnings.append(s)

    @property
    def has_errors(self) -> bool:
        return bool(self.errors)

    def finalize(self) -> list[ModelError]:
        if self._dropped:
            self.errors.append(ModelError(None, None, "", f"... and {self._dropped} more problems not shown"))
            self._dropped = 0
        return self.errors

    def raise_if_errors(self, spec: Any = None, source: Optional[str] = None) -> None:
        if self.errors:
            errs = self.finalize()
            only_ni = all(e.is_not_implemented for e in errs)
            raise ModelErrors(errs, self.warnings, spec=spec if only_ni else None, source=source)
