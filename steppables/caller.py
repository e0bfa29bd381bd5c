"""``cc3d.CompuCellSetup.CC3DCaller``: run a project in-process and return its result.

As CompuCell3D (cc3d-semantics §3.3): ``run()`` first resets the persistent globals,
stores the output folder and ``sim_input`` (``self.external_input`` in steppables),
runs the project, and returns ``{'result': return_object}`` — or ``{'tag': tag,
'result': ...}`` when ``result_identifier_tag`` is given.  An error in the project
prints its traceback and exits the process with status 1, as CompuCell3D does outside
the Player.

The run uses :data:`steppables.compucellsetup.DEFAULT_OPTIONS` (``cpm exec --sampler
...`` sets them).  With ``output_dir`` the run folder is written there (summary.json,
cells.csv, field.png, return_object.json; ``screenshot_output_frequency`` N adds a
field PNG every N MCS); without it nothing is written.
"""
from __future__ import annotations

import multiprocessing
import sys

from . import compucellsetup as setup


class CC3DCaller:
    def __init__(self, cc3d_sim_fname=None, output_frequency=0, screenshot_output_frequency=0,
                 restart_snapshot_frequency=0, restart_multiple_snapshots=False, output_dir=None,
                 output_file_core_name=None, result_identifier_tag=None, sim_input=None):
        self.cc3d_sim_fname = cc3d_sim_fname
        self.output_frequency = output_frequency
        self.screenshot_output_frequency = screenshot_output_frequency
        self.restart_snapshot_frequency = restart_snapshot_frequency
        self.restart_multiple_snapshots = restart_multiple_snapshots
        self.output_dir = output_dir
        self.output_file_core_name = output_file_core_name
        self.result_identifier_tag = result_identifier_tag
        self.simulation_input = sim_input

    def init_simulation(self):
        setup.resetGlobals()
        pg = setup.persistent_globals
        pg.simulation_file_name = self.cc3d_sim_fname
        pg.output_frequency = self.output_frequency
        pg.screenshot_output_frequency = self.screenshot_output_frequency
        pg.set_output_dir(self.output_dir)
        pg.output_file_core_name = self.output_file_core_name
        pg.restart_snapshot_frequency = self.restart_snapshot_frequency
        pg.restart_multiple_snapshots = self.restart_multiple_snapshots
        pg.input_object = self.simulation_input
        opts = pg.cpm_options
        opts.out = None if self.output_dir is None else str(self.output_dir)
        if opts.out and self.screenshot_output_frequency:
            opts.png_every = int(self.screenshot_output_frequency)
        if self.output_frequency:
            setup.warn_once("output_frequency", "CC3DCaller output_frequency: CompuCell3D's lattice data files "
                                                "are not written by cpm (summary.json, cells.csv and field.png are, "
                                                "with output_dir)")
        if self.restart_snapshot_frequency:
            raise NotImplementedError("CC3DCaller restart_snapshot_frequency: restart snapshots are not "
                                      "supported yet")

    def run(self):
        from cpm.model.errors import ModelErrors
        from .compat import aliases
        from .project import exec_project, report_error
        self.init_simulation()
        pg = setup.persistent_globals
        with aliases():
            try:
                exec_project(self.cc3d_sim_fname)
            except FileNotFoundError as e:
                print(f"error: CC3DCaller: could not find {self.cc3d_sim_fname} ({e})", file=sys.stderr)
            except ModelErrors as e:
                print(e.render(), file=sys.stderr)
                sys.exit(1)
            except Exception as e:
                report_error(e, pg)
                sys.exit(1)
        pg = setup.persistent_globals
        if self.result_identifier_tag is not None:
            return {"tag": self.result_identifier_tag, "result": pg.return_object}
        return {"result": pg.return_object}


class CC3DCallerWorker(multiprocessing.Process):
    """Runs CC3DCaller tasks from a queue (CompuCell3D's worker; a None task ends it)."""

    def __init__(self, task_queue, result_queue):
        multiprocessing.Process.__init__(self)
        self.task_queue = task_queue
        self.result_queue = result_queue

    def run(self):
        while True:
            task = self.task_queue.get()
            if task is None:
                self.task_queue.task_done()
                break
            answer = task.run()
            self.task_queue.task_done()
            self.result_queue.put(answer)
