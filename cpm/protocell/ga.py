"""The paper's genetic algorithm (PROTOCELL-MODEL.md, "Evolution"; paper §3.3), as pure functions.

One generation, given the evaluated population and a ``numpy.random.Generator``:

1. rank by F (descending; ties keep the lower index first);
2. the best ``survivors`` go on unchanged;
3. ``children`` new genomes by uniform crossover of two *distinct* parents drawn from the
   survivors (optionally the second parent is first rotated to align with the first:
   ``align`` = ``direction`` turns it so the mean directions of motion agree to the nearest
   quarter turn, ``overlap`` picks the rotation with the most genes in common);
4. ``random`` new random genomes (codes drawn with the configured ``proportions``);
5. every gene of a non-survivor is mutated with probability ``mutation`` to a *different*
   code (uniform among the other codes).

Every random draw goes through the one generator passed in, in a fixed order, so a
generator state fully determines the next population.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np

from .genome import CODES, Genome

ALIGN_MODES = ("none", "direction", "overlap")


@dataclass(frozen=True)
class GAParams:
    population: int = 32
    survivors: int = 6
    children: int = 13
    random: int = 13
    mutation: float = 0.01
    side: int = 5
    codes: tuple = CODES
    proportions: tuple = (0.25, 0.25, 0.25, 0.25)
    align: str = "none"

    def check(self):
        from .evolve import ConfigError
        if self.survivors + self.children + self.random != self.population:
            raise ConfigError(f"survivors + children + random = {self.survivors} + {self.children} + {self.random} "
                              f"= {self.survivors + self.children + self.random} must equal population "
                              f"{self.population}")
        if self.children and self.survivors < 2:
            raise ConfigError(f"survivors: {self.survivors}; crossover needs two distinct parents, "
                              f"so survivors must be >= 2 when children > 0")
        if self.align not in ALIGN_MODES:
            raise ConfigError(f"align: {self.align!r}; allowed values: {', '.join(ALIGN_MODES)}")
        return self


def random_genome(rng: np.random.Generator, p: GAParams) -> Genome:
    prob = np.asarray(p.proportions, dtype=float)
    prob = prob / prob.sum()
    idx = rng.choice(len(p.codes), size=p.side * p.side, p=prob)
    return Genome(tuple(int(p.codes[k]) for k in idx), p.side)


def random_population(rng: np.random.Generator, p: GAParams) -> list:
    return [random_genome(rng, p) for _ in range(p.population)]


def rank(fitness: Sequence[float]) -> list:
    """Indices best first (descending F; NaN last; ties: lower index first)."""
    f = [(-float(x) if np.isfinite(x) else np.inf) for x in fitness]
    return sorted(range(len(f)), key=lambda i: (f[i], i))


def _angle_diff_quarters(a_deg: float, b_deg: float) -> int:
    if not (np.isfinite(a_deg) and np.isfinite(b_deg)):
        return 0
    return int(round(((a_deg - b_deg) % 360.0) / 90.0)) % 4


def align_parent(a: Genome, b: Genome, mode: str, dir_a: float = float("nan"), dir_b: float = float("nan")) -> Genome:
    """``b`` rotated to line up with ``a`` (mode none / direction / overlap)."""
    if mode == "none":
        return b
    if mode == "direction":
        return b.rotate(_angle_diff_quarters(dir_a, dir_b))
    best, best_k = -1, 0
    for k in range(4):
        m = sum(1 for x, y in zip(a.codes, b.rotate(k).codes) if x == y)
        if m > best:
            best, best_k = m, k
    return b.rotate(best_k)


def crossover(rng: np.random.Generator, a: Genome, b: Genome) -> Genome:
    """Uniform crossover: each gene from ``a`` or ``b`` with probability 1/2."""
    mask = rng.random(len(a.codes)) < 0.5
    return Genome(tuple(int(x if m else y) for x, y, m in zip(a.codes, b.codes, mask)), a.side)


def mutate(rng: np.random.Generator, g: Genome, rate: float, codes: Sequence[int] = CODES) -> Genome:
    """Each gene with probability ``rate`` becomes a different code (uniform among the others)."""
    hit = rng.random(len(g.codes)) < rate
    pick = rng.integers(0, len(codes) - 1, size=len(g.codes))
    out = []
    for c, h, k in zip(g.codes, hit, pick):
        if h:
            others = [x for x in codes if x != c]
            c = others[int(k)]
        out.append(int(c))
    return Genome(tuple(out), g.side)


def next_generation(rng: np.random.Generator, population: Sequence[Genome], fitness: Sequence[float], p: GAParams,
                    directions: Optional[Sequence[float]] = None) -> tuple:
    """(new population, roles): survivors first, then children, then random genomes.

    ``roles[i]`` is ``"survivor"``, ``"child"`` or ``"random"``; ``directions`` (mean
    direction of motion per individual, degrees) is used by ``align="direction"``."""
    order = rank(fitness)
    surv = [population[i] for i in order[:p.survivors]]
    sdir = [directions[i] if directions is not None else float("nan") for i in order[:p.survivors]]
    new = list(surv)
    roles = ["survivor"] * len(surv)
    for _ in range(p.children):
        i, j = (int(v) for v in rng.choice(p.survivors, size=2, replace=False))
        b = align_parent(surv[i], surv[j], p.align, sdir[i], sdir[j])
        new.append(mutate(rng, crossover(rng, surv[i], b), p.mutation, p.codes))
        roles.append("child")
    for _ in range(p.random):
        new.append(mutate(rng, random_genome(rng, p), p.mutation, p.codes))
        roles.append("random")
    return new, roles
