"""The protocell model at a finer lattice: ``r`` pixels per µm (r = 1 is the paper's model,
10 px cells; r = 2 gives 20 px cells).

Rescaling rule: the energy of the same physical configuration stays the same, so the
Boltzmann weights of shapes, and the temperature, are unchanged.  With lengths L ∝ r,
boundary pixel counts ∝ r, areas V ∝ r²:

==========================  ===================  =====================================
quantity                    ×                    why
==========================  ===================  =====================================
cell diameter, FPP target   r                    a length
and max distance, link gap
target volume               r² (via diameter)    an area
target surface              r  (via diameter)    a perimeter (pixel count)
λ Volume                    1 / r⁴               λ(V − V₀)² with V ∝ r²
λ Surface, λ Length,        1 / r²               λ(L − L₀)² with L ∝ r
λ FPP
Contact J                   1 / r                Σ J over boundary pairs, ∝ r of them
Connectivity penalty        1                    a hard constraint in effect
Temperature, MCS per stage  1                    (time is not rescaled: see below)
zone side                   r                    a length
positions reported          1 / r                pixels → µm
==========================  ===================  =====================================

Time is kept in MCS (100 MCS per actuation stage) so runs are comparable step for step; at
a finer lattice a boundary moves by a finer pixel per accepted copy, so whether the cells
still follow the actuation ramp in 100 MCS is part of what ``benchmarks/accuracy_vs_time.py``
measures, not an assumption.
"""
from __future__ import annotations

import dataclasses

RESOLUTIONS = (1, 2)


def check_resolution(r) -> int:
    try:
        v = int(r)
    except (TypeError, ValueError):
        raise ValueError(f"resolution {r!r}: pixels per µm, choose one of {RESOLUTIONS}") from None
    if v != r or v not in RESOLUTIONS:
        raise ValueError(f"resolution {r!r}: pixels per µm, choose one of {RESOLUTIONS}")
    return v


def steppable_params(base: dict, r: int) -> dict:
    """The steppables' PARAMETERS for resolution r (lengths × r, λ as in the table)."""
    if r == 1:
        return dict(base)
    p = dict(base)
    p["cell_diameter"] = base["cell_diameter"] * r
    p["lambda_volume"] = base["lambda_volume"] / r ** 4
    p["lambda_volume_actuated"] = base["lambda_volume_actuated"] / r ** 4
    p["lambda_surface"] = base["lambda_surface"] / r ** 2
    p["lambda_surface_actuated"] = base["lambda_surface_actuated"] / r ** 2
    p["lambda_length"] = base["lambda_length"] / r ** 2
    p["link_gap"] = base["link_gap"] * r
    p["link_max_distance"] = base["link_max_distance"] * r
    return p


def _fpp_pair(p, r: int):
    return dataclasses.replace(p, lambda_=p.lambda_ / r ** 2, target_distance=p.target_distance * r,
                               max_distance=p.max_distance * r)


def rescale_model(model, r: int):
    """The ModelSpec with its Contact and FocalPointPlasticity parameters rescaled for r."""
    if r == 1:
        return model
    plugins = []
    for pl in model.plugins:
        prm = pl.params
        if pl.name == "Contact" and prm is not None:
            prm = dataclasses.replace(prm, energies={k: v / r for k, v in prm.energies.items()})
        elif pl.name == "FocalPointPlasticity" and prm is not None:
            prm = dataclasses.replace(prm, pairs={k: _fpp_pair(v, r) for k, v in prm.pairs.items()},
                                      internal_pairs={k: _fpp_pair(v, r) for k, v in prm.internal_pairs.items()})
        plugins.append(dataclasses.replace(pl, params=prm))
    return dataclasses.replace(model, plugins=plugins)
