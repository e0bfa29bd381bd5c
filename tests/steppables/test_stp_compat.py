"""The compatibility surface: plugin handles from one alias table, cc3d.cpp.CompuCell
accessors, the sys.modules aliases (only while running), NotImplementedError for what is
not supported, headless plot windows, and no recompilation when steppables write
per-cell parameters every MCS."""
import sys
import types

import numpy as np
import pytest

from steppables import SteppableBasePy, run_steppables
from steppables.compat import aliases
from steppables.plugins import PLUGIN_ATTRIBUTES
from tests.helpers import contact, volume
from tests.steppables.stp_helpers import small_sim, tracked_plugins
from tests.steppables.test_stp_cells import in_start


def test_plugin_handles_both_spellings_from_one_table():
    def body(s):
        for name, attrs in PLUGIN_ATTRIBUTES.items():
            objs = [getattr(s, a) for a in attrs]
            assert all(o is objs[0] for o in objs), name
        assert s.volume_tracker_plugin is not None          # always loaded
        assert s.volumeTrackerPlugin is s.volume_tracker_plugin
        assert s.focalPointPlasticityPlugin is None and s.focal_point_plasticity_plugin is None
        assert s.lengthConstraintPlugin is None and s.neighborTrackerPlugin is None
        assert s.volume_plugin is not None and s.contactPlugin is not None     # declared terms
        with aliases():
            from cc3d.cpp import CompuCell
            assert CompuCell.getVolumeTrackerPlugin() is s.volumeTrackerPlugin
            assert CompuCell.getFocalPointPlasticityPlugin() is None
            assert CompuCell.getMediumCell() is None
            assert CompuCell.Point3D(1, 2, 3).y == 2
            with pytest.raises(NotImplementedError, match="CompuCell.getFlux"):
                CompuCell.getFlux
    in_start(body)


def test_tracker_handles_answer_from_the_lattice():
    from cpm.model.spec import PluginSpec
    sim = small_sim(plugins=[volume(), contact(), PluginSpec("NeighborTracker"), PluginSpec("PixelTracker"),
                             PluginSpec("BoundaryPixelTracker")])

    def body(s):
        lat = s._session.sim.lattice
        for cell in s.cell_list:
            data = list(s.get_cell_neighbor_data_list(cell))
            mine = lat.field == cell.id
            # recompute the common surfaces with first-order pairs (NoFlux)
            g = lat.grid[:, :, 0]
            want = {}
            for (ax, sh) in ((0, 1), (1, 1)):
                a = np.take(g, range(0, g.shape[ax] - sh), axis=ax)
                b = np.take(g, range(sh, g.shape[ax]), axis=ax)
                for u, v in ((a, b), (b, a)):
                    m = (u == cell.id) & (v != cell.id)
                    for n in v[m].tolist():
                        want[n] = want.get(n, 0) + 1
            got = {(0 if n is None else n.id): a for n, a in data}
            assert got == want
            pix = list(s.get_cell_pixel_list(cell))
            assert len(pix) == cell.volume == int(mine.sum())
            assert all(s.cell_field[p.pixel.x, p.pixel.y, p.pixel.z] is cell for p in pix)
            bnd = list(s.get_cell_boundary_pixel_list(cell))
            assert 0 < len(bnd) <= len(pix)
        cell = next(iter(s.cell_list))
        n0 = len(s.get_cell_neighbor_data_list(cell))
        s.cell_field[0:24, 0:24, 0] = None                 # the cache follows Python writes
        assert len(s.cell_list) == 0
    in_start(body, sim)


def test_get_cell_neighbor_data_list_needs_the_tracker():
    def body(s):
        with pytest.raises(AttributeError, match="NeighborTrackerPlugin"):
            s.get_cell_neighbor_data_list(next(iter(s.cell_list)))
    in_start(body)


def test_not_supported_api_names_the_feature():
    def body(s):
        with pytest.raises(NotImplementedError, match="MaBoSS models"):
            s.add_maboss_to_cell(None, "m")
        with pytest.raises(NotImplementedError, match="simulator.getBoundaryStrategy"):
            s.simulator.getBoundaryStrategy()
    in_start(body)


def test_plot_windows_are_headless_and_warn_once(capsys):
    def body(s):
        w = s.add_new_plot_window(title="Volumes", x_axis_title="MCS", y_axis_title="V")
        w.add_plot("V", style="Dots", color="red")
        w.add_data_point("V", 1, 2)
        s.add_new_plot_window(title="Other", x_axis_title="", y_axis_title="")
        s.add_steering_param(name="temp", val=3.0, min_val=0, max_val=10)
        assert s.get_steering_param("temp") == 3.0
    in_start(body)
    err = capsys.readouterr().err
    assert err.count("plot windows need CompuCell3D's Player") == 1
    assert err.count("steering panel") == 1


def test_aliases_exist_only_while_installed_and_restore_previous():
    assert "cc3d" not in sys.modules
    fake = types.ModuleType("cc3d")
    sys.modules["cc3d"] = fake
    try:
        with aliases():
            import cc3d
            assert cc3d is not fake and cc3d.__cpm_compat__
            from cc3d.core.PySteppables import SteppableBasePy as S, FocalPointPlasticityDataList, CompuCell, np as _np
            assert S is SteppableBasePy
            from cc3d.CompuCellSetup.CC3DCaller import CC3DCaller
            with aliases():                               # nests
                import cc3d.CompuCellSetup
            with pytest.raises(ModuleNotFoundError, match="not supported yet"):
                import cc3d.core.GraphicsUtils            # noqa: F401
            assert "cc3d.CompuCellSetup" in sys.modules
        assert sys.modules["cc3d"] is fake
        assert not any(k.startswith("cc3d.") for k in sys.modules)
    finally:
        del sys.modules["cc3d"]
    import steppables.compucellsetup as cs
    assert not hasattr(cs, "CC3DCaller")                  # attributes added for the aliases are gone


class TargetWriter(SteppableBasePy):
    def step(self, mcs):
        for c in self.cell_list:
            c.targetVolume = 10 + (mcs % 7)
            c.lambdaVolume = 2.0 + 0.1 * (mcs % 3)


@pytest.mark.parametrize("sampler", ["boundary", "exact"])
def test_writing_targets_every_mcs_never_recompiles(sampler):
    sim = small_sim(sampler=sampler, **tracked_plugins())
    K = sim.K
    sweep = K.run_boundary if sampler == "boundary" else K.run_exact      # the compiled entry points
    run_steppables(sim, [TargetWriter(frequency=1)], steps=3)
    sigs = (len(sweep.signatures), len(K.set_pixels.signatures))
    run_steppables(sim, [TargetWriter(frequency=1)], steps=40)
    assert sim.K is K                                     # the same kernel module object
    assert (len(sweep.signatures), len(K.set_pixels.signatures)) == sigs    # no new specialisation
    from cpm.cells import TARGET_VOLUME
    assert set(np.unique(sim.cells.cp[sim.cells.alive_ids(), TARGET_VOLUME])) <= set(range(10, 17))


def test_polarization_vector_and_cell_orientation_handles():
    from cpm.model.spec import CellOrientationParams, PluginSpec
    sim = small_sim(plugins=[volume(), contact(), PluginSpec("PolarizationVector"),
                             PluginSpec("CellOrientation", CellOrientationParams(lambda_=5.0))])

    def body(s):
        a, b = list(s.cell_list)[:2]
        assert s.polarizationVectorPlugin is s.polarization_vector_plugin is not None
        assert s.polarizationVectorPlugin.getPolarizationVector(a) == [0.0, 0.0, 0.0]
        s.polarizationVectorPlugin.setPolarizationVector(a, 0.1, 1, -2)
        assert s.polarizationVectorPlugin.getPolarizationVector(a) == [float(np.float32(0.1)), 1.0, -2.0]
        assert s.polarizationVectorPlugin.getPolarizationVector(b) == [0.0, 0.0, 0.0]
        s.cellOrientationPlugin.setLambdaCellOrientation(b, 3.5)
        assert s.cellOrientationPlugin.getLambdaCellOrientation(b) == 3.5
        assert s.cellOrientationPlugin.getLambdaCellOrientation(a) == 0.0
        # the energy share stays 0 (CompuCell3D's CellOrientation contributes nothing)
        eng = s._session.sim
        i = [tk.name for tk in eng.term_kernels].index("CellOrientationEnergy")
        g = eng.lattice.grid[:, :, 0]
        xs, ys = np.nonzero((g[1:, :] != g[:-1, :]) & (g[1:, :] == a.id))
        assert len(xs)
        _, per_term = eng.delta_energy(int(eng.lattice.index(int(xs[0]), int(ys[0]), 0)), int(g[xs[0] + 1, ys[0]]))
        assert per_term[i] == 0.0 and any(v != 0.0 for v in per_term)
    in_start(body, sim)
