"""The ``cpm`` command.  Each subcommand lives in ``cpm/commands/<name>.py`` and exposes
``add_arguments(parser)`` and ``main(args) -> int``; adding a command is one file plus
one entry in ``COMMANDS``."""
from __future__ import annotations

import argparse
import importlib
import sys

COMMANDS = {
    "run": "Run a CC3DML model (.xml) or CompuCell3D project (.cc3d)",
    "validate": "Check a model without running it",
    "exec": "Run a Python script (e.g. a CC3DCaller batch driver) with CompuCell3D's modules available",
    "measure": "Measure a protocell morphology: K runs of T actuation cycles, the paper's D, sigma and F",
    "reproduce": "Reproduce the protocell paper's table (ours beside the paper's, 4.2.4 and 4.8 semantics)",
    "evolve": "Evolve protocell morphologies with the paper's genetic algorithm (resumable; processes or a dask cluster)",
    "view": "Write a self-contained HTML player of a run's frames (cpm run --snapshot-every N)",
    "movie": "Write a movie (.mp4 or .gif) of a run's frames",
    "export": "Export a run's frames (--vtk: .vti files and a .pvd time series for ParaView)",
}


def build_parser() -> argparse.ArgumentParser:
    import cpm
    p = argparse.ArgumentParser(prog="cpm", description="CompuCell3D-compatible Cellular Potts simulator")
    p.add_argument("--version", action="version", version=f"cpm {cpm.__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for name, help_ in COMMANDS.items():
        sp = sub.add_parser(name, help=help_, description=help_)
        mod = importlib.import_module(f"cpm.commands.{name}")
        mod.add_arguments(sp)
        sp.set_defaults(_module=mod)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    try:
        return int(args._module.main(args) or 0)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
