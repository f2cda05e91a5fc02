"""The RMTS polar: an SMT RMTB tensor-product B-spline of Cl and ln(Cd) over (alpha, log10 Re).

Section III.C of the paper fits the smoothed, Viterna-extended data with regularised minimal-energy
tensor-product splines (RMTS, Hwang & Martins 2018, the paper's refs. 26-27). SMT's RMTB trains the
spline; evaluation uses the same spline, converted once to one bivariate polynomial per knot cell
(:class:`CellPolynomials`, whose coefficients come from :class:`scipy.interpolate.NdBSpline`
derivatives at the cell corners): an evaluation with both first derivatives is then a cell lookup,
one gather and Horner's scheme in each variable, four to nine times faster than SMT's sparse-matrix
prediction (``benchmarks/bench_polar.py``) and than three ``NdBSpline`` calls.

SMT's RMTB convention, read from its source (``smt/src/rmts/rmtb.cpp``): each input is scaled to
t in [0, 1] over its ``xlimits``; the knot vector of a basis of order k (degree k - 1) with n control
points is uniform and unclamped, t_i = (i - k + 1) / (n - k + 1) for i = 0 .. n + k - 1, so [0, 1]
is exactly the valid span; control points are numbered in C order over the inputs. The same knots in
physical units and the trained coefficients define an identical spline, which the test suite checks.
"""

import copy
import warnings
from dataclasses import asdict, dataclass
from math import factorial

import numpy as np
from scipy.interpolate import NdBSpline

from rotor_mdo.airfoil.polar import CompiledTables, Polar, PolarEvaluation, PolarSecondDerivatives

LN_10 = np.log(10.0)
TWO_PI = 2.0 * np.pi
NUM_INPUTS = 2  # alpha, log10 Re
NUM_OUTPUTS = 2  # Cl, ln Cd


@dataclass(frozen=True)
class RmtbSettings:
    """SMT RMTB training settings; all enter the surrogate cache key.

    Attributes
    ----------
    order : int
        B-spline order in both inputs (4: cubic).
    num_ctrl_alpha, num_ctrl_re : int
        Control points along alpha (over the full circle and its periodic margin: 360 give a
        1.1-deg spacing) and log10 Re. Measured on the NACA 4412 data (9 levels, Re 3e4-1e7): 12
        rather than 8 along Re halve the 95th-percentile Cd error (4 % -> 2 %) and quarter the median
        Cl error; more change nothing.
    energy_weight : float
        Weight of SMT's curvature-energy term against the least-squares data term.
    smoothness_re : float
        SMT ``smoothness`` of the log10 Re direction relative to alpha (1). The data fix the spline
        only on the Re levels; a weak Re energy lets it sag between levels where Cl bends sharply in
        alpha, so the Re direction is weighted strongly.
    regularization_weight : float
        SMT's small penalty on the coefficient norm.
    """

    order: int = 4
    num_ctrl_alpha: int = 360
    num_ctrl_re: int = 12
    energy_weight: float = 1.0e-6
    smoothness_re: float = 1.0e4
    regularization_weight: float = 1.0e-14

    def __post_init__(self):
        for key, value in asdict(self).items():
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"RmtbSettings.{key} must be positive and finite, got {value!r}")
        for key in ("num_ctrl_alpha", "num_ctrl_re"):
            if getattr(self, key) < self.order:
                raise ValueError(
                    f"RmtbSettings.{key} = {getattr(self, key)} must be at least the order {self.order}"
                )


def rmtb_knots(order, num_ctrl, lower, upper):
    """SMT RMTB's uniform, unclamped knot vector in physical units (``order + num_ctrl`` knots)."""
    index = np.arange(order + num_ctrl)
    knots = lower + (upper - lower) * (index - order + 1) / (num_ctrl - order + 1)
    knots[[order - 1, num_ctrl]] = lower, upper  # the valid span's ends exactly, free of rounding
    return knots


def train_rmtb(x, y, xlimits, settings=RmtbSettings()):
    """Train SMT's RMTB on inputs ``x`` (n, 2) and outputs ``y`` (n, 2); returns the SMT model.

    Least-squares data term (``approx_order = 2``) and a direct sparse LU solve: the problem is then
    linear and solved exactly, which also makes the training deterministic.
    """
    from smt.surrogate_models import RMTB

    xlimits = np.asarray(xlimits, dtype=float)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("training data must be finite")
    model = RMTB(
        xlimits=xlimits,
        order=settings.order,
        num_ctrl_pts=[settings.num_ctrl_alpha, settings.num_ctrl_re],
        energy_weight=settings.energy_weight,
        smoothness=[1.0, settings.smoothness_re],
        regularization_weight=settings.regularization_weight,
        approx_order=2,
        solver="lu",
        print_global=False,
    )
    model.set_training_values(np.asarray(x, float), np.asarray(y, float))
    model.train()
    return model


class CellPolynomials:
    """A 2-D tensor-product B-spline as one polynomial per knot cell, for fast evaluation.

    On the cell [x_i, x_i+1) x [y_j, y_j+1) of the valid span, a spline of order k (degree k - 1 in
    each variable) equals its Taylor polynomial at the cell corner,
    S(x, y) = sum over m, n < k of A_ijmn (x - x_i)^m (y - y_j)^n with
    A_ijmn = d^(m+n) S / (dx^m dy^n) (x_i, y_j) / (m! n!), the derivatives taken on the cell
    (NdBSpline picks the cell to the right of a knot). Points outside the span use the nearest end
    cell's polynomial, i.e. the spline's own extrapolation. Values, d/dx and d/dy then cost one
    gather of the cells' coefficients and Horner's scheme in each variable.

    Parameters
    ----------
    spline : scipy.interpolate.NdBSpline
        Bivariate spline with vector-valued coefficients, shape (nx, ny, num_outputs).
    """

    def __init__(self, spline):
        (knots_x, knots_y), degree = spline.t, int(spline.k[0])
        order = degree + 1
        # Cell corners: the knots of the valid span without its upper end.
        self._corners = (knots_x[degree : len(knots_x) - order], knots_y[degree : len(knots_y) - order])
        corner_x, corner_y = np.meshgrid(*self._corners, indexing="ij")
        points = np.stack([corner_x, corner_y], axis=-1)
        num_outputs = spline.c.shape[-1]
        coefficients = np.empty(corner_x.shape + (order, num_outputs, order))
        for m in range(order):
            for n in range(order):
                coefficients[..., m, :, n] = spline(points, nu=(m, n)) / (factorial(m) * factorial(n))
        # One row per cell: (powers of y, powers of x, outputs), so that Horner's scheme in y works
        # on contiguous blocks.
        self._coefficients = np.ascontiguousarray(
            coefficients.reshape(-1, order, num_outputs, order).transpose(0, 3, 1, 2)
        )
        # Knot spacing of each variable where it is uniform (to rounding), else None.
        self._uniform_spacing = tuple(
            float(np.mean(np.diff(c)))
            if len(c) > 1 and np.ptp(np.diff(c)) <= 1e-9 * np.mean(np.diff(c))
            else None
            for c in self._corners
        )
        self._order = order
        self._num_outputs = num_outputs
        self._num_cells_y = len(self._corners[1])

    def uniform_tables(self):
        """(coefficients, x cell corners, x spacing, y cell corners, y spacing) for evaluators of
        their own, or None where a knot vector is not uniform. The coefficients have the shape
        (cells, powers of y, powers of x, outputs), cell (i, j) at row i * (number of y cells) + j;
        the arrays are read-only views of this object's own."""
        if None in self._uniform_spacing:
            return None
        views = [np.asarray(a).view() for a in (self._coefficients, *self._corners)]
        for view in views:
            view.flags.writeable = False
        coefficients, corners_x, corners_y = views
        return coefficients, corners_x, self._uniform_spacing[0], corners_y, self._uniform_spacing[1]

    def _cell(self, values, axis):
        """Cell index of every value (end cells beyond the span) and its offset from the corner;
        complex-step safe (the cell from the real part, the offset carrying the imaginary part)."""
        corners = self._corners[axis]
        spacing = self._uniform_spacing[axis]
        offset = values
        if np.iscomplexobj(values):
            values = values.real
        if spacing is None:
            # Counting the interior corners at or below the value clamps to the end cells by itself.
            cell = np.searchsorted(corners[1:], values, side="right")
        else:
            # Uniform knots (SMT's RMTB): the index by arithmetic, clamped to the end cells. Just
            # below a knot, rounding may pick the cell on the left with an offset of one spacing;
            # the two cells' polynomials agree there (the spline is C2 at its knots).
            # (Truncation toward zero instead of floor only matters below the span: clamped to 0.)
            cell = ((values - corners[0]) * (1.0 / spacing)).astype(np.intp)
            np.clip(cell, 0, len(corners) - 1, out=cell)
        return cell, offset - corners[cell]

    @classmethod
    def stacked(cls, tables):
        """One table of the outputs of several ``tables`` (CellPolynomials on the same knots and of
        the same order), side by side in their order; None unless they share knots and order."""
        first = tables[0]
        for other in tables[1:]:
            same = (
                other._order == first._order
                and all(np.array_equal(a, b) for a, b in zip(other._corners, first._corners, strict=True))
                and other._uniform_spacing == first._uniform_spacing
            )
            if not same:
                return None
        stacked = copy.copy(first)
        stacked._coefficients = np.concatenate([t._coefficients for t in tables], axis=-1)
        stacked._num_outputs = stacked._coefficients.shape[-1]
        return stacked

    @property
    def num_outputs(self):
        """The number of outputs of the spline."""
        return self._num_outputs

    def evaluate(self, x, y, mixed=False):
        """Values, d/dx and d/dy at 1-D arrays ``x``, ``y``; each an array (len(x), num_outputs), and
        with ``mixed`` also d2/(dx dy).

        Horner's scheme in y, then in x, carrying the derivative along (b' <- b' t + b, b <- b t + a):
        a few elementwise operations on the gathered coefficients, fast for any number of points.
        Complex ``x`` or ``y`` (complex step) select the cells by their real parts and give the
        polynomials' complex values.
        """
        cell_x, dx = self._cell(x, 0)
        cell_y, dy = self._cell(y, 1)
        local = np.take(self._coefficients, cell_x * self._num_cells_y + cell_y, axis=0)
        last = self._order - 1
        # In place: the arrays are small, so allocations would cost more than the arithmetic.
        t = dy[:, None, None]
        in_y = local[:, last].astype(np.result_type(local, dx, dy))  # (n, powers of x, outputs)
        d_in_y = np.zeros_like(in_y)
        for power in range(last - 1, -1, -1):
            d_in_y *= t
            d_in_y += in_y
            in_y *= t
            in_y += local[:, power]
        t = dx[:, None]
        value, d_dy = in_y[:, last].copy(), d_in_y[:, last].copy()
        d_dx = np.zeros_like(value)
        d_dxdy = np.zeros_like(value) if mixed else None
        for power in range(last - 1, -1, -1):
            d_dx *= t
            d_dx += value
            value *= t
            value += in_y[:, power]
            if mixed:
                d_dxdy *= t
                d_dxdy += d_dy
            d_dy *= t
            d_dy += d_in_y[:, power]
        if mixed:
            return value, d_dx, d_dy, d_dxdy
        return value, d_dx, d_dy


class RmtsPolar(Polar):
    """Cl and Cd from a trained tensor-product B-spline of Cl and ln(Cd) over (alpha, log10 Re).

    ``alpha`` is wrapped to (-pi, pi] (as by ``wrap_angle``; the spline is fitted to periodic data
    over a margin beyond +-pi). ``Re`` outside :attr:`re_range` (the lowest and highest Reynolds
    number of the data) is clipped to it: the coefficients there are those at the nearest end of the
    range, and the Re derivatives are zero (exactly the derivatives of that clipped function); a
    ``RuntimeWarning`` is issued the first time it happens. Derivatives follow by the chain rule:
    dCd/dx = Cd d(ln Cd)/dx and d/dRe = d/d(log10 Re) / (Re ln 10).

    Parameters
    ----------
    alpha_knots, log_re_knots : ndarray
        Knot vectors (rad, and log10 of Re).
    coefficients : ndarray, shape (num_ctrl_alpha, num_ctrl_re, 2)
        Control-point values of Cl and ln(Cd) (kept as :attr:`control_points`).
    order : int
        B-spline order (degree + 1).
    re_range : tuple of float
        Lowest and highest Reynolds number of the data.
    name : str
        Airfoil name.
    reynolds_levels : ndarray, optional
        The data's Reynolds numbers.
    stall_angles : ndarray, shape (num_levels, 2), optional
        Negative and positive stall angle (rad) of the per-Re fit at each level (for plots and tests).
        If given, :attr:`alpha_range` is the range attached at every level: (highest negative stall
        angle, lowest positive stall angle).
    smt_model : smt RMTB, optional
        The SMT model the coefficients came from, kept after training (not after a cache load) for
        :meth:`evaluate_smt`.
    """

    def __init__(
        self,
        alpha_knots,
        log_re_knots,
        coefficients,
        order,
        re_range,
        name="RMTS polar",
        reynolds_levels=None,
        stall_angles=None,
        smt_model=None,
    ):
        coefficients = np.asarray(coefficients, dtype=float)
        knots = (np.asarray(alpha_knots, float), np.asarray(log_re_knots, float))
        expected = tuple(k.size - order for k in knots) + (NUM_OUTPUTS,)
        if coefficients.shape != expected:
            raise ValueError(
                f"{name}: coefficients have shape {coefficients.shape}, the knots and order "
                f"{order} need {expected}"
            )
        if not all(np.all(np.isfinite(k)) and np.all(np.diff(k) > 0) for k in knots):
            raise ValueError(f"{name}: knot vectors must be finite and strictly increasing")
        if not np.all(np.isfinite(coefficients)):
            raise ValueError(f"{name}: non-finite spline coefficients")
        low, high = float(re_range[0]), float(re_range[1])
        if not 0 < low < high:
            raise ValueError(f"{name}: re_range must satisfy 0 < low < high, got {re_range!r}")
        self.name = name
        self.order = int(order)
        self.alpha_knots, self.log_re_knots = knots
        self.control_points = coefficients
        self.re_range = (low, high)
        self.reynolds_levels = None if reynolds_levels is None else np.asarray(reynolds_levels, float)
        self.stall_angles = None if stall_angles is None else np.asarray(stall_angles, float)
        if self.stall_angles is not None:
            # Attached (fitted, not Viterna-extrapolated) at every Re of the data.
            self.alpha_range = (float(self.stall_angles[:, 0].max()), float(self.stall_angles[:, 1].min()))
        self.smt_model = smt_model
        self._log_re_limits = (np.log10(low), np.log10(high))
        self._spline = NdBSpline(knots, coefficients, self.order - 1, extrapolate=True)
        self._cells = CellPolynomials(self._spline)
        # (alpha, Re, PolarEvaluation) of the last call of evaluate, see there.
        self._last_evaluation = None
        self._warned_re_range = False

    @classmethod
    def train(
        cls,
        x,
        y,
        xlimits,
        settings=RmtbSettings(),
        name="RMTS polar",
        reynolds_levels=None,
        stall_angles=None,
    ):
        """Train with SMT's RMTB (see :func:`train_rmtb`) and wrap the result.

        ``xlimits[1]`` must be the log10 of the data's Re range, which becomes :attr:`re_range`.
        """
        xlimits = np.asarray(xlimits, dtype=float)
        model = train_rmtb(x, y, xlimits, settings)
        knots = [
            rmtb_knots(settings.order, count, *limits)
            for count, limits in zip((settings.num_ctrl_alpha, settings.num_ctrl_re), xlimits, strict=True)
        ]
        coefficients = np.asarray(model.sol_coeff).reshape(
            settings.num_ctrl_alpha, settings.num_ctrl_re, NUM_OUTPUTS
        )
        if reynolds_levels is not None:
            re_range = (float(np.min(reynolds_levels)), float(np.max(reynolds_levels)))
        else:
            re_range = tuple(10.0 ** xlimits[1])
        return cls(
            knots[0],
            knots[1],
            coefficients,
            settings.order,
            re_range,
            name=name,
            reynolds_levels=reynolds_levels,
            stall_angles=stall_angles,
            smt_model=model,
        )

    # --- persistence (plain arrays, for the .npz cache) ------------------------------------------
    def to_arrays(self):
        """The polar as a dict of plain numpy arrays (no objects), for :mod:`rotor_mdo.airfoil.cache`."""
        arrays = {
            "alpha_knots": self.alpha_knots,
            "log_re_knots": self.log_re_knots,
            "control_points": self.control_points,
            "order": np.array(self.order),
            "re_range": np.array(self.re_range),
            "name": np.array(self.name),
        }
        if self.reynolds_levels is not None:
            arrays["reynolds_levels"] = self.reynolds_levels
        if self.stall_angles is not None:
            arrays["stall_angles"] = self.stall_angles
        return arrays

    @classmethod
    def from_arrays(cls, arrays):
        """Rebuild a polar from :meth:`to_arrays` output; raises KeyError or ValueError if malformed."""
        return cls(
            arrays["alpha_knots"],
            arrays["log_re_knots"],
            arrays["control_points"],
            int(arrays["order"]),
            tuple(arrays["re_range"]),
            name=str(arrays["name"]),
            reynolds_levels=arrays.get("reynolds_levels"),
            stall_angles=arrays.get("stall_angles"),
        )

    # --- evaluation --------------------------------------------------------------------------------
    def _prepare(self, alpha, Re):
        """Wrapped alpha, clipped log10 Re, Re and the mask of Re inside the range (None if all are).

        Written for speed on small arrays (each BEM residual evaluation calls it).
        """
        alpha = np.asarray(alpha, dtype=float)
        Re = np.asarray(Re, dtype=float)
        if alpha.shape != Re.shape:
            alpha, Re = np.broadcast_arrays(alpha, Re)
        if not (np.isfinite(alpha).all() and np.isfinite(Re).all() and (Re > 0).all()):
            bad_alpha = alpha[~np.isfinite(alpha)][:3]
            bad_re = Re[~(np.isfinite(Re) & (Re > 0))][:3]
            raise ValueError(
                f"{self.name}: alpha must be finite and Re finite and positive; got alpha "
                f"{bad_alpha} and Re {bad_re}"
            )
        log_re = np.log10(Re)
        low, high = self._log_re_limits
        inside = None
        if log_re.size and (log_re.min() < low or log_re.max() > high):
            inside = (log_re >= low) & (log_re <= high)
            self.warn_outside_re_range(Re[~inside], stacklevel=4)
            log_re = np.minimum(np.maximum(log_re, low), high)
        wrapped = alpha - TWO_PI * np.ceil((alpha - np.pi) / TWO_PI)  # wrap_angle, for real input
        return wrapped, log_re, Re, inside

    def compiled_tables(self):
        """The spline as :class:`~rotor_mdo.airfoil.polar.CompiledTables` for the compiled BEM station
        kernels, or None where a knot vector is not uniform (the library's polars are uniform) or a
        subclass changes :meth:`evaluate` (the kernels would not see its change)."""
        if type(self).evaluate is not RmtsPolar.evaluate:
            return None
        tables = self._cells.uniform_tables()
        if tables is None:
            return None
        return CompiledTables(*tables, np.array(self._log_re_limits, dtype=float), np.nan)

    def note_reynolds_numbers(self, Re):
        """The warning of :meth:`evaluate` (once per polar) where ``Re`` lies outside :attr:`re_range`."""
        low, high = self.re_range
        outside = Re[(Re < low) | (Re > high)]
        if outside.size:
            self.warn_outside_re_range(outside, stacklevel=3)

    def warn_outside_re_range(self, outside, stacklevel=2):
        """The RuntimeWarning (once per polar) that Reynolds numbers ``outside`` (non-empty) lie
        beyond :attr:`re_range`, where the polar is that of the nearest end of the range."""
        if not self._warned_re_range:
            self._warned_re_range = True
            warnings.warn(
                f"{self.name}: Re from {outside.min():.4g} to {outside.max():.4g} lies outside the data "
                f"range {self.re_range[0]:.4g} .. {self.re_range[1]:.4g}; the polar is evaluated at the "
                "nearest end of the range with zero Re derivatives (warned once per polar)",
                RuntimeWarning,
                stacklevel=stacklevel + 1,
            )

    def _dlogre_dre(self, Re, inside):
        dlogre_dre = 1.0 / (Re * LN_10)
        return dlogre_dre if inside is None else np.where(inside, dlogre_dre, 0.0)

    def _assemble(self, values, d_dalpha, d_dlogre, Re, inside):
        cd = np.exp(values[..., 1])
        dlogre_dre = self._dlogre_dre(Re, inside)
        return PolarEvaluation(
            cl=values[..., 0],
            cd=cd,
            dcl_dalpha=d_dalpha[..., 0],
            dcl_dre=d_dlogre[..., 0] * dlogre_dre,
            dcd_dalpha=cd * d_dalpha[..., 1],
            dcd_dre=cd * d_dlogre[..., 1] * dlogre_dre,
        )

    def evaluate(self, alpha, Re):
        """Cl, Cd and derivatives at ``alpha`` (rad) and ``Re``; see :class:`PolarEvaluation`.

        A BEM model asks for the same inputs several times in one run and linearisation (the
        coefficients, their partials and the inflow-angle partials, all at the converged alpha), so
        the last call is remembered: inputs equal to it element for element return its result
        again. That result is a pure function of the inputs (the spline is fixed at construction),
        and its arrays are read-only, so a caller cannot change what a later call returns.

        Raises
        ------
        ValueError
            For non-finite alpha or Re, or Re <= 0.

        Complex ``alpha`` or ``Re`` (complex step) give the complex values of the spline to first
        order in the imaginary parts, which is what complex step reads: the real evaluation plus
        i times the exact first (for the coefficients) and second (for their derivatives) partials
        in alpha and Re applied to the imaginary parts (:meth:`_evaluate_complex`).
        """
        if np.iscomplexobj(alpha) or np.iscomplexobj(Re):
            return self._evaluate_complex(alpha, Re)
        alpha = np.asarray(alpha, dtype=float)
        Re = np.asarray(Re, dtype=float)
        last = self._last_evaluation
        if (
            last is not None
            and last[0].shape == alpha.shape
            and last[1].shape == Re.shape
            and (last[0] == alpha).all()
            and (last[1] == Re).all()
        ):
            return last[2]
        a, log_re, reynolds, inside = self._prepare(alpha, Re)
        shape = a.shape + (NUM_OUTPUTS,)
        values, d_dalpha, d_dlogre = (
            array.reshape(shape) for array in self._cells.evaluate(a.ravel(), log_re.ravel())
        )
        result = self._assemble(values, d_dalpha, d_dlogre, reynolds, inside)
        if a.ndim:  # scalar inputs give numpy scalars, which are immutable anyway and not kept
            for array in result:
                array.flags.writeable = False
            self._last_evaluation = (alpha.copy(), Re.copy(), result)
        return result

    def _evaluate_complex(self, alpha, Re):
        """:meth:`evaluate` at complex inputs: f(x + i h) = f(x) + i f'(x) h + O(h^2) for every
        returned quantity, with the spline's exact second derivatives (zero Re parts where Re is
        clipped to the data, as for the real evaluation)."""
        alpha, Re = np.broadcast_arrays(np.asarray(alpha), np.asarray(Re))
        d_alpha, d_re = np.imag(alpha), np.imag(Re)
        alpha, Re = np.real(alpha).astype(float), np.real(Re).astype(float)
        real = self.evaluate(alpha, Re)
        second = self.second_derivatives(alpha, Re)
        # d2/dRe2 of Cl and Cd, the one second derivative second_derivatives does not give.
        a, log_re, reynolds, inside = self._prepare(alpha, Re)
        points = np.stack([a, log_re], axis=-1)
        g_r, g_rr = self._spline(points, nu=(0, 1)), self._spline(points, nu=(0, 2))
        dlogre_dre = self._dlogre_dre(reynolds, inside)
        # d/dRe (f_r dlog10Re/dRe) = f_rr (dlog10Re/dRe)^2 - f_r dlog10Re/dRe / Re
        d2cl_dre2 = g_rr[..., 0] * dlogre_dre**2 - g_r[..., 0] * dlogre_dre / reynolds
        cd = real.cd
        d2cd_dre2 = cd * (g_rr[..., 1] + g_r[..., 1] ** 2) * dlogre_dre**2 - real.dcd_dre / reynolds
        return PolarEvaluation(
            cl=real.cl + 1j * (real.dcl_dalpha * d_alpha + real.dcl_dre * d_re),
            cd=cd + 1j * (real.dcd_dalpha * d_alpha + real.dcd_dre * d_re),
            dcl_dalpha=real.dcl_dalpha + 1j * (second.d2cl_dalpha2 * d_alpha + second.d2cl_dalpha_dre * d_re),
            dcl_dre=real.dcl_dre + 1j * (second.d2cl_dalpha_dre * d_alpha + d2cl_dre2 * d_re),
            dcd_dalpha=real.dcd_dalpha + 1j * (second.d2cd_dalpha2 * d_alpha + second.d2cd_dalpha_dre * d_re),
            dcd_dre=real.dcd_dre + 1j * (second.d2cd_dalpha_dre * d_alpha + d2cd_dre2 * d_re),
        )

    def evaluate_smt(self, alpha, Re):
        """The same as :meth:`evaluate` through SMT's own ``predict_values``/``predict_derivatives``.

        Available only on a freshly trained polar (:attr:`smt_model` is not cached); for tests and
        benchmarks.
        """
        if self.smt_model is None:
            raise RuntimeError(f"{self.name}: no SMT model (this polar was loaded from the cache)")
        a, log_re, Re, inside = self._prepare(alpha, Re)
        shape = a.shape
        points = np.column_stack([a.ravel(), log_re.ravel()])
        model = self.smt_model
        values, d_dalpha, d_dlogre = (
            array.reshape(shape + (NUM_OUTPUTS,))
            for array in (
                model.predict_values(points),
                model.predict_derivatives(points, 0),
                model.predict_derivatives(points, 1),
            )
        )
        return self._assemble(values, d_dalpha, d_dlogre, Re, inside)

    def second_derivatives(self, alpha, Re):
        """Exact d2/dalpha2 and d2/(dalpha dRe) of Cl and Cd from the spline (zero Re parts where clipped).

        With g = ln Cd: d2Cd/dalpha2 = Cd (g_aa + g_a^2) and d2Cd/(dalpha dRe) = Cd (g_ar + g_a g_r)
        dlog10Re/dRe, where subscripts a and r are derivatives in alpha and log10 Re.
        """
        a, log_re, Re, inside = self._prepare(alpha, Re)
        points = np.stack([a, log_re], axis=-1)
        spline = self._spline
        values = spline(points)
        d_a, d_r = spline(points, nu=(1, 0)), spline(points, nu=(0, 1))
        d_aa, d_ar = spline(points, nu=(2, 0)), spline(points, nu=(1, 1))
        cd = np.exp(values[..., 1])
        dlogre_dre = self._dlogre_dre(Re, inside)
        return PolarSecondDerivatives(
            d2cl_dalpha2=d_aa[..., 0],
            d2cl_dalpha_dre=d_ar[..., 0] * dlogre_dre,
            d2cd_dalpha2=cd * (d_aa[..., 1] + d_a[..., 1] ** 2),
            d2cd_dalpha_dre=cd * (d_ar[..., 1] + d_a[..., 1] * d_r[..., 1]) * dlogre_dre,
        )
