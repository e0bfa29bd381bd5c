"""CompuCell3D version-dependent behaviour (cc3d-semantics §10), decided once per run.

The version comes from the ``.cc3d`` project's ``version`` attribute, or the CLI's
``--cc3d-version``; a bare ``.xml`` gets the newest semantics we follow (4.8.0).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Optional

NEWEST = (4, 8, 0)


def parse_version(v) -> tuple[int, int, int]:
    if v is None or v == "":
        return NEWEST
    if isinstance(v, tuple):
        return tuple(v)  # type: ignore[return-value]
    parts = [int(p) for p in re.findall(r"\d+", str(v))[:3]]
    if not parts:
        raise ValueError(f"cannot read a CompuCell3D version from {v!r}; expected e.g. 4.2.4")
    while len(parts) < 3:
        parts.append(0)
    return tuple(parts)  # type: ignore[return-value]


@dataclass(frozen=True)
class Semantics:
    version: tuple[int, int, int]
    # None: as the version does; True/False: force LengthConstraint's float32 (CompuCell3D
    # <= 4.4) or double path with everything else of the version kept (precision studies)
    length_constraint_precision_override: Optional[bool] = None

    @classmethod
    def for_version(cls, v) -> "Semantics":
        return cls(parse_version(v))

    @property
    def label(self) -> str:
        return ".".join(str(p) for p in self.version)

    @property
    def sweep_at_mcs0(self) -> bool:
        """≤ 4.6: a Potts sweep at MCS 0; 4.7+: none (Steps − 1 sweeps)."""
        return self.version < (4, 7, 0)

    @property
    def connectivity_fixed_penalty(self) -> bool:
        """4.7+: the 2D Connectivity plugin adds 64 and ignores <Penalty>."""
        return self.version >= (4, 7, 0)

    @property
    def length_constraint_float32(self) -> bool:
        if self.length_constraint_precision_override is not None:
            return self.length_constraint_precision_override
        return self.version <= (4, 4, 0)

    @property
    def inertia_ecc_from_new_cell(self) -> bool:
        """≤ 4.2.4: MomentOfInertia's 2D orientation update gave the cell losing a pixel the
        eccentricity of the cell gaining it (fixed in 4.2.5, commit 20a2003d)."""
        return self.version < (4, 2, 5)

    def rng_kind(self, requested) -> str:
        """'mt' (std::mt19937) or 'knuth' (Legacy).  MersenneTwister exists from 4.3.0."""
        if requested == "Legacy":
            return "knuth"
        if self.version < (4, 3, 0):
            return "knuth"
        return "mt"

    def mt_seed(self, seed: int) -> int:
        """4.3.x ignored RandomSeed for MersenneTwister and used mt19937's default 5489."""
        if (4, 3, 0) <= self.version < (4, 4, 0):
            return 5489
        return seed
