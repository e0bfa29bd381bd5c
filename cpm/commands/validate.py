"""``cpm validate MODEL``: parse and check a model without running it."""
from __future__ import annotations

import sys


def add_arguments(p):
    p.add_argument("model", help="CC3DML .xml file or CompuCell3D .cc3d project")
    p.add_argument("--cc3d-version", help="CompuCell3D semantics to check against")


def main(args) -> int:
    from cc3dml.errors import ModelErrors
    from cpm import api
    try:
        model = api.load_model(args.model, args.cc3d_version)
    except ModelErrors as e:
        print(e.render(), file=sys.stderr)
        return 1
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    for w in model.warnings:
        print(f"warning: {w}", file=sys.stderr)
    p = model.potts
    print(f"{args.model}: OK — lattice {p.dim[0]}x{p.dim[1]}x{p.dim[2]}, {len(model.cell_types)} cell types, "
          f"plugins {', '.join(pl.name for pl in model.plugins) or '-'}, steps {p.steps}")
    return 0
