"""Close-match hints for names a user got wrong ("did you mean 'Volume'?"), used by every layer
that reports a bad name: the XML front end, the expression compiler, the steppable API."""
from __future__ import annotations

import difflib
from typing import Iterable, Optional


def suggest(name: str, candidates: Iterable[str], n: int = 3, cutoff: float = 0.6) -> list[str]:
    """Close matches of ``name`` among ``candidates`` (case-insensitive), best first.

    Only matches nearly as good as the best one are kept, so a clear typo gets one answer.
    """
    cands = [c for c in dict.fromkeys(candidates) if c is not None]
    if not name or not cands:
        return []
    key = name.lower()
    scored = []
    for c in cands:
        r = difflib.SequenceMatcher(None, key, c.lower()).ratio()
        if r >= cutoff:
            scored.append((r, c))
    if not scored:
        return []
    scored.sort(key=lambda t: -t[0])
    best = scored[0][0]
    return [c for r, c in scored if r >= best - 0.08][:n]


def did_you_mean(name: str, candidates: Iterable[str], what: str = "") -> Optional[str]:
    """A hint string ``did you mean 'X'?`` or, failing that, the list of valid names."""
    cands = list(dict.fromkeys(candidates))
    hits = suggest(name, cands)
    if hits:
        return "did you mean " + " or ".join(f"'{h}'" for h in hits) + "?"
    if cands and len(cands) <= 12:
        label = f"known {what}: " if what else "expected one of: "
        return label + ", ".join(cands)
    return None
