"""``cc3d.core.Validation.PDESuiteTest``: CompuCell3D's PDE solver test suite steppable (headless).

CompuCell3D's Validation/PDESuiteTests demos subclass :class:`PDESuiteTestSteppable`: they
name the solver fields to compare (``fields_list_names``), choose an analytic solution
(``analytic_setup``: a built-in name such as ``'line_x'``, ``'sine_y_t'``, ``'lambda'`` with
``analytic_lambda(x, y, z, t)``, or ``'manual'``) and call :meth:`load_inits` in ``__init__``.
Every ``step`` then fills the ``analytic_sol`` field (time ``t`` = the MCS), computes per
solver field the largest relative error against it (the value of largest magnitude, sign
kept, first in x, y, z order; sites where the analytic value is 0 count as 0), writes the
error fields ``err_<field>`` when ``error_contours`` is set, and with ``compare_solvers`` the
largest relative difference between every pair of solvers (and against the analytic
solution), skipping sites where the reference solver is 0.  It prints CompuCell3D's two
reports ("Error report (analytic): Step N", "Difference report: Step N") line for line.

Headless: the plot windows are created (cpm has no Player, ``add_new_plot_window`` says so
once) and not drawn.  The result dictionaries (``max_error_dict``, ``max_diff_dict``) are
keyed by field name here: CompuCell3D keys them by its field objects, and cpm's fields are
numpy arrays, which cannot be dictionary keys.  ``max_diff_hist[mcs]`` is a snapshot of that
step's differences (CompuCell3D stores the live dictionary, so its history repeats the last).
"""
from __future__ import annotations

import math
import re

import numpy as np

from .base import SteppableBasePy
from .field import Point3D

_AXES = {"x": 0, "y": 1, "z": 2}


def _axis(direction: str) -> int:
    if direction not in _AXES:
        raise AssertionError(f"direction must be 'x', 'y' or 'z', got {direction!r}")
    return _AXES[direction]


def analytic_lambda_factory_0(_d, _l, _n_terms, _dir: str, _resl, _resu, _resi):
    """Transient diffusion along ``_dir`` on a line of length ``_l`` between the values
    ``_resl`` (before the first site) and ``_resu`` (after the last), starting from the
    uniform value ``_resi``: the steady line plus ``_n_terms - 1`` Fourier sine modes,
    coordinate ``c + 1`` (the boundary lies one site outside the lattice)."""
    a = _axis(_dir)
    length = float(_l)

    def value(x, y, z, t):
        if t == 0:
            return _resi
        c = float((x, y, z)[a]) + 1.0
        total = _resl + (_resu - _resl) * c / _l
        for k in range(1, _n_terms):
            w = k * math.pi / length
            amp = 2.0 * ((-1.0) ** k * (_resu - _resi) + _resi - _resl) / (k * math.pi)
            total += amp * math.exp(-_d * float(t) * w ** 2.0) * math.sin(w * c)
        return total

    return value


def analytic_lambda_factory_1(_d, _l, _dir: str, _m, _a, _n):
    """A sine wave ``_m + _a sin(2 pi _n c / _l)`` along ``_dir`` (periodic) decaying by diffusion."""
    a = _axis(_dir)

    def value(x, y, z, t):
        w = 2 * math.pi * _n / float(_l)
        return _m + _a * math.exp(-_d * t * w ** 2.0) * math.sin(w * (x, y, z)[a])

    return value


def lambda_analytic_factory_2(_d, _l, _dir: str, _m, _a, _n):
    """A cosine wave ``_m + _a cos(2 pi _n c / _l)`` along ``_dir`` (no-flux ends) decaying by diffusion."""
    a = _axis(_dir)

    def value(x, y, z, t):
        w = 2 * math.pi * _n / float(_l)
        return _m + _a * math.exp(-_d * w ** 2.0 * t) * math.cos(w * (x, y, z)[a])

    return value


def _extreme(values: np.ndarray) -> float:
    """The entry of largest magnitude (the first in C order, NaN ignored), 0.0 when all are 0."""
    mag = np.abs(values)
    mag = np.where(np.isnan(mag), 0.0, mag)
    if mag.size == 0:
        return 0.0
    i = int(np.argmax(mag))
    return float(values.flat[i]) if mag.flat[i] > 0 else 0.0


class PDESuiteTestSteppable(SteppableBasePy):
    """Base class of CompuCell3D's PDE solver tests (see the module docstring)."""

    def __init__(self, frequency=1):
        super().__init__(frequency=frequency)
        self.fields_list_names = []
        self.analytic_setup = None
        self.analytic_lambda = None
        self.analytic_diff_coeff = None
        self.error_contours = False
        self.compare_solvers = True
        self.sample_set_pixels = None
        self.sample_set_values = None
        self.analytic_sol = None
        self.analytic_coeffs = None
        self.plot_win_comp = None
        self.plot_win_comp_hist = None
        self.plot_win_sol = None
        self.plot_win_err = None
        self.error_fields_names_dict = {}
        self.fields_list = []
        self.fields_dict = {}
        self.error_fields_dict = {}
        self.max_error_dict = {}
        self.max_diff_dict = {}
        self.max_diff_hist = {}
        self.max_diff_legend_str = {}

    # ---------------------------------------------------------------- set-up (subclass __init__)
    def load_inits(self):
        if self.analytic_setup is not None:
            self.create_scalar_field_py("analytic_sol")
        if len(self.fields_list_names) < 2:
            self.compare_solvers = False
        if self.error_contours:
            self.error_fields_names_dict = {n: "err_" + n for n in self.fields_list_names}
            for name in self.error_fields_names_dict.values():
                self.create_scalar_field_py(name)

    def lambda_generator(self, _model_str: str):
        d = self.dim
        lines = {"line_x": d.x, "line_y": d.y, "line_z": d.z}
        if _model_str in lines:           # steady line from 0 (one site before) to 1 (one site after)
            a, n = _AXES[_model_str[-1]], lines[_model_str]
            return lambda _x, _y, _z, _t: ((_x, _y, _z)[a] + 1.0) / (n + 1.0)
        kind, _, axis = _model_str[:-2].rpartition("_") if _model_str.endswith("_t") else ("", "", "")
        if kind in ("line", "sine", "flat_end") and axis in _AXES:
            assert self.analytic_diff_coeff is not None
            size, c = getattr(d, axis), self.analytic_coeffs
            if kind == "line":                # Dirichlet ends one site outside the lattice
                return analytic_lambda_factory_0(self.analytic_diff_coeff, size + 1, 20, axis, c[0], c[1], c[2])
            if kind == "sine":                # periodic
                return analytic_lambda_factory_1(self.analytic_diff_coeff, size, axis, c[0], c[1], c[2])
            return lambda_analytic_factory_2(self.analytic_diff_coeff, size - 1, axis, c[0], c[1], c[2])
        if _model_str in ("manual", "lambda"):
            return None
        return lambda _x, _y, _z, _t: 0.0

    def load_transient_line_coeffs(self, _dir: str, _diff_coeff, _lower_val, _upper_val, _initial_val=0.0):
        self.analytic_diff_coeff = _diff_coeff
        self.analytic_setup = {"x": "line_x_t", "y": "line_y_t", "z": "line_z_t"}[_dir]
        self.analytic_coeffs = [_lower_val, _upper_val, _initial_val]

    def load_transient_sine_coeffs(self, _dir: str, _diff_coeff, _mean_val, _ampl_val, _wave_num: int):
        assert 0 < _ampl_val < _mean_val
        assert _wave_num > 0
        self.analytic_diff_coeff = _diff_coeff
        self.analytic_setup = {"x": "sine_x_t", "y": "sine_y_t", "z": "sine_z_t"}[_dir]
        self.analytic_coeffs = [_mean_val, _ampl_val, _wave_num]

    def load_flat_line_coeffs(self, _dir: str, _diff_coeff, _mean_val, _ampl_val, _wave_num: int):
        assert 0 < _ampl_val < _mean_val
        assert _wave_num > 0
        self.analytic_diff_coeff = _diff_coeff
        self.analytic_setup = {"x": "flat_end_x_t", "y": "flat_end_y_t", "z": "flat_end_z_t"}[_dir]
        self.analytic_coeffs = [_mean_val, _ampl_val, _wave_num]

    # ---------------------------------------------------------------- run
    def start(self):
        from .compucell import getConcentrationField
        if self.sample_set_pixels is not None and not self.sample_set_pixels:
            self.sample_set_pixels = None
        if self.sample_set_pixels is not None:
            pts = [[p.x, p.y, p.z] if isinstance(p, Point3D) else list(p) for p in self.sample_set_pixels]
            d = self.dim               # CompuCell3D's filter keeps coordinates up to the dimension itself
            self.sample_set_pixels = [p for p in pts if 0 <= p[0] <= d.x and 0 <= p[1] <= d.y and 0 <= p[2] <= d.z]
        if self.analytic_setup is not None:
            self.analytic_sol = self.field.analytic_sol
            if self.analytic_setup not in ("manual", "lambda"):
                self.analytic_lambda = self.lambda_generator(self.analytic_setup)
            if self.analytic_setup != "manual":
                self._fill_analytic(0)
        for name in self.fields_list_names:
            f = getConcentrationField(self.simulator, name)
            if f is None:
                raise KeyError(f"PDESuiteTestSteppable: no chemical field named {name!r} (fields_list_names)")
            self.fields_list.append(f)
            self.fields_dict[name] = f
            if self.error_contours:
                self.error_fields_dict[name] = getattr(self.field, self.error_fields_names_dict[name])
            self.max_error_dict[name] = 0.0
        if self.compare_solvers:
            for s in self.fields_list_names:
                self.max_diff_dict[s] = {t: 0.0 for t in self.fields_list_names if t != s}
                if self.analytic_setup is not None:
                    self.max_diff_dict[s]["analytic"] = 0.0
                self.max_diff_legend_str[s] = {t: f"{s} - {t}" for t in self.max_diff_dict[s]}
            self.plot_win_comp = self.add_new_plot_window(title="Solver differences", x_axis_title="Solver label",
                                                          y_axis_title="Max. relative difference")
            self.plot_win_comp_hist = self.add_new_plot_window(title="Solver differences history",
                                                               x_axis_title="Step",
                                                               y_axis_title="Max. relative difference",
                                                               y_scale_type="log")
        if self.sample_set_pixels is not None:
            self.sample_set_values = {k: [] for k in self.fields_list_names}
            self.plot_win_sol = self.add_new_plot_window(title="Solution sample set",
                                                         x_axis_title="Sample point number",
                                                         y_axis_title="Sample value")
            if self.analytic_setup is not None:
                self.plot_win_err = self.add_new_plot_window(title="Solution sample set error",
                                                             x_axis_title="Sample point number",
                                                             y_axis_title="Sample value error")

    def _fill_analytic(self, t):
        d = self.dim
        lam = self.analytic_lambda
        vals = np.array([lam(x, y, z, t) for x in range(d.x) for y in range(d.y) for z in range(d.z)],
                        dtype=np.float64).reshape(d.x, d.y, d.z)
        self.analytic_sol[:, :, :] = vals

    def step(self, mcs):
        if self.analytic_sol is not None and self.analytic_setup != "manual":
            self._fill_analytic(mcs)
        sol = np.asarray(self.analytic_sol, dtype=np.float64) if self.analytic_sol is not None else None
        values = {n: np.asarray(self.fields_dict[n], dtype=np.float64) for n in self.fields_list_names}
        if sol is not None:
            nz = sol != 0
            for n, v in values.items():
                err = np.zeros_like(v)
                np.divide(v - sol, sol, out=err, where=nz)
                if self.error_contours:
                    self.error_fields_dict[n][:, :, :] = err
                self.max_error_dict[n] = _extreme(err)
        if self.compare_solvers:
            for s, targets in self.max_diff_dict.items():
                ref = values[s]
                ok = ref != 0
                for t in targets:
                    other = sol if t == "analytic" else values[t]
                    diff = np.zeros_like(ref)
                    np.divide(other - ref, ref, out=diff, where=ok)
                    targets[t] = _extreme(diff)
        if self.sample_set_pixels is not None:
            for n in self.fields_list_names:
                self.sample_set_values[n] = [float(values[n][x, y, z]) for x, y, z in self.sample_set_pixels
                                             if x < self.dim.x and y < self.dim.y and z < self.dim.z]
        if sol is not None:
            print("Error report (analytic): Step", mcs)
            for n in self.fields_list_names:
                print("\t", n, ": ", self.max_error_dict[n])
        if self.compare_solvers:
            self.max_diff_hist[mcs] = {s: dict(t) for s, t in self.max_diff_dict.items()}
            print("Difference report: Step", mcs)
            for s, targets in self.max_diff_dict.items():
                print("\tSolver: ", s)
                for t, diff in targets.items():
                    if t == "analytic":
                        print("\t\tAnalytic: {}".format(diff))
                    else:
                        print("\t\tSolver {}: {}".format(t, diff))

    def finish(self):
        pass


_IDENTIFIER = re.compile(r"^\w+$")


def validate_cc3d_entity_identifier(entity_identifier: str, entity_type_label: str = ""):
    """``cc3d.core.Validation.sanity_checkers``: AttributeError unless the name starts with a letter
    and holds only letters, digits and underscores (cell types, fields)."""
    label = entity_type_label or "identifier"
    if not entity_identifier.strip():
        raise AttributeError(f'{label} "{entity_identifier}" contains whitespaces')
    if not entity_identifier[0].isalpha():
        raise AttributeError(f'Invalid {label} "{entity_identifier}" . {label} must start with a letter')
    if not _IDENTIFIER.match(entity_identifier):
        raise AttributeError(f'Invalid character detected in a {label} "{entity_identifier}" . {label} must '
                             f'consist of alphanumeric characters and (optionally) an underscore')


__all__ = ["PDESuiteTestSteppable", "validate_cc3d_entity_identifier", "analytic_lambda_factory_0", "analytic_lambda_factory_1",
           "lambda_analytic_factory_2"]
