"""The ``cpm`` command.  Each subcommand lives in ``cpm/cli/<name>.py`` and exposes
``add_arguments(parser)`` and ``main(args) -> int``; adding a command is one file plus
one entry in ``COMMANDS``.

The failure policy of every command is implemented here (docs/cli.md): a bad command line
is one line and exit 2; a bad model or input (:data:`INPUT_ERRORS`) one message and exit 1;
SIGINT/SIGTERM exit 130/143 (runs stop at an MCS and keep their outputs, see
``cpm.interrupts``); anything unexpected one line naming the command and exit 1, with the
traceback only under ``cpm --debug``.
"""
from __future__ import annotations

import argparse
import importlib
import sys
import traceback

DEBUG = False          # cpm --debug: full tracebacks (also of the user's own errors)

COMMANDS = {
    "run": "Run a CC3DML model (.xml) or CompuCell3D project (.cc3d)",
    "validate": "Check a model without running it",
    "exec": "Run a Python script (e.g. a CC3DCaller batch driver) with CompuCell3D's modules available",
    "measure": "Measure a protocell morphology: K runs of T actuation cycles, the paper's D, sigma and F",
    "reproduce": "Reproduce the protocell paper's table (ours beside the paper's, 4.2.4 and 4.8 semantics)",
    "evolve": "Evolve protocell morphologies with the paper's genetic algorithm (resumable; processes or a dask cluster)",
    "warmup": "Compile the generic kernels once per machine, so new models start at once (fresh install, CI)",
    "view": "Write a self-contained HTML player of a run's frames (cpm run --snapshot-every N)",
    "movie": "Write a movie (.mp4 or .gif) of a run's frames",
    "export": "Export a run's frames (--vtk: .vti files and a .pvd time series for ParaView)",
    "examples": "List the example projects that ship with cpm, or copy one out to start from (--copy NAME DIR)",
}


def _shared_options() -> dict:
    """Options that mean the same on every command, checked by one type (cpm/cli/options.py).
    Applied by name to each command's options declared as plain ``int`` (or untyped, for
    --cc3d-version), so no command accepts a value another one refuses."""
    from cpm.cli import options as o
    return {"--steps": o.nonnegative_int, "--snapshot-every": o.nonnegative_int, "--seed": o.seed,
            "--zone": o.positive_int, "--workers": o.positive_int, "--jobs": o.positive_int,
            "--runs": o.positive_int, "--cycles": o.positive_int, "--population": o.positive_int,
            "--cc3d-version": o.cc3d_version}


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error (exit 2): ``cpm run: error: argument --steps: ...``."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    import cpm
    p = Parser(prog="cpm", description="CompuCell3D-compatible Cellular Potts simulator",
               epilog="Exit status: 0 success, 1 bad model or input, 2 bad command line, 130/143 interrupted "
                      "(SIGINT/SIGTERM). See docs/cli.md.")
    p.add_argument("--version", action="version", version=f"cpm {cpm.__version__}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    shared = _shared_options()
    for name, help_ in COMMANDS.items():
        sp = sub.add_parser(name, help=help_, description=help_)
        mod = importlib.import_module(f"cpm.cli.{name}")
        mod.add_arguments(sp)
        sp.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show the traceback of an unexpected error (also: cpm --debug COMMAND)")
        for action in sp._actions:
            for opt in action.option_strings:
                if opt in shared and (action.type is int or (action.type is None and opt == "--cc3d-version")):
                    action.type = shared[opt]
        sp.set_defaults(_module=mod)
    return p


def input_errors() -> tuple:
    """Exceptions that mean "the model or an input file is wrong": their message is the report."""
    from cpm.model.errors import ModelErrors
    from cpm.model.concentration import ConcentrationFileError
    from cpm.io.outputs import OutputFolderError
    from cpm.model.pif import PifError
    from cpm.io.trace import TraceError
    from cpm.resources import ResourceError
    return (ModelErrors, OutputFolderError, TraceError, PifError, ConcentrationFileError, ResourceError)


def _message(e) -> str:
    render = getattr(e, "render", None)
    return render() if callable(render) else f"error: {e}"


def main(argv=None) -> int:
    from cpm import interrupts
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "command", None):
        parser.print_help()
        return 2
    name = f"cpm {args.command}"
    global DEBUG
    debug = DEBUG = bool(getattr(args, "debug", False))
    previous = interrupts.install()
    try:
        return int(args._module.main(args) or 0)
    except KeyboardInterrupt as e:     # RunInterrupted (SIGINT/SIGTERM) or Python's own Ctrl-C
        interrupts.stop_children()     # worker processes: do not wait for their runs in flight
        sig = e.name if isinstance(e, interrupts.RunInterrupted) else "SIGINT"
        print(f"\n{name}: interrupted by {sig}", file=sys.stderr)
        return e.exit_code if isinstance(e, interrupts.RunInterrupted) else 130
    except input_errors() as e:
        if debug:
            traceback.print_exc()
        print(_message(e), file=sys.stderr)
        return 1
    except BrokenPipeError:            # e.g. `cpm measure --list | head`
        return 1
    except Exception as e:             # last resort: one line, the traceback only with --debug
        if debug:
            traceback.print_exc()
        what = str(e).strip().splitlines()[0][:300] if str(e).strip() else ""
        print(f"{name}: unexpected error: {type(e).__name__}" + (f": {what}" if what else ""), file=sys.stderr)
        if not debug:
            print(f"(run with --debug for the traceback: cpm --debug {args.command} ...)", file=sys.stderr)
        return 1
    finally:
        interrupts.restore(previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
