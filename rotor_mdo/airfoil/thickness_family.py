"""A family of one airfoil scaled to several thickness ratios: Cl and Cd over (alpha, Re, t).

Each member of a family is the base section scaled by XFOIL to one maximum thickness ratio t (camber
kept), with XFOIL polars at the same Reynolds numbers (``airfoil_data/thickness/<FAMILY>/``). Every
member goes through the library's pipeline on its own (fit per Re, Viterna extension, stall blends,
SMT RMTB over (alpha, log10 Re), cached: :func:`~rotor_mdo.airfoil.library.load_polar`), so every
member shares the same knots, and the family is the tensor-product spline

    S(alpha, log10 Re, t) = sum_ijm c_ijm B_i(alpha) B_j(log10 Re) N_m(t)

of Cl and ln Cd, where N_m is the cubic B-spline basis (not-a-knot) that interpolates the members in
t. Its coefficients are linear in the members' RMTB coefficients, c_ijm = sum_k M_mk c^(k)_ij, with
M the interpolation matrix; at a member's thickness S is that member's surrogate exactly, and S is
C2 in every input. This is the brief's 3-D RMTB made of the members' 2-D fits: a 3-D RMTB trained on
the stacked samples would add an energy term across t on top of the same data, with no data between
the members to need it, and would lose the property that a member is reproduced.

Evaluation: the 2-D spline carries the K members' control surfaces as 2 K outputs (one cell lookup
and Horner's scheme in alpha and log10 Re for all of them, as for a single polar), then the t basis
combines them. Outside the members' thickness range the surfaces continue linearly in t with their
end slope (C1, defined for any t an optimiser may try).

Reynolds numbers outside the data (:attr:`ThicknessFamily.re_range`) are not clipped. Below the
lowest, the section drag follows the power law Cd ~ Re^n, the Reynolds scaling of QPROP's section
model (Drela, "QPROP formulation", 2006: CD = CD0(...) (Re/REref)^REexp), with n =
:data:`LOW_REYNOLDS_DRAG_EXPONENT` = -0.7, measured (docs/section_data.md): d ln Cd / d ln Re at
fixed Cl is -0.78 pooled over six clean sections of the UIUC Low-Speed Airfoil Tests at Re 6e4-1e5
and -0.69 at 1e5-2e5, and -0.69 .. -0.98 for the 8-18 % Clark-Y and NACA 4412 members at Re 2e4-3e4
(QPROP's laminar -0.5 is flatter than all of these); Cl tends to its value at the lowest Re. Above
the highest Re, Cd ~ Re^-0.2 (:data:`HIGH_REYNOLDS_DRAG_EXPONENT`, the turbulent flat plate's skin
friction) and Cl levels off. To keep every function C1 across the ends of the data, the slope
d/d ln Re of each output moves from the data's own at the end, s, to its asymptote (n for ln Cd, 0
for Cl) over :data:`REYNOLDS_BLEND_WIDTH` in ln Re:

    f(x) = f0 + n x + (s - n) w (exp(x / w) - 1),   x = ln(Re / Re_low) < 0,

so f, df/dx = n + (s - n) exp(x / w) and the alpha and t derivatives are continuous at x = 0 (above
the data the same blend mirrored, x > 0).
"""

from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy.interpolate import BSpline, NdBSpline, make_interp_spline

from rotor_mdo.airfoil.library import airfoil_data_directory, load_polar
from rotor_mdo.airfoil.piecewise_polar import wrap_angle
from rotor_mdo.airfoil.polar import Polar, PolarEvaluation
from rotor_mdo.airfoil.polar_file import polar_files, read_polar_file
from rotor_mdo.airfoil.rmts_polar import LN_10, CellPolynomials

# d ln Cd / d ln Re below the data's lowest Re: measured on the tunnel sections and the families
# (docs/section_data.md, run_scripts/section_data.py), see the module docstring.
LOW_REYNOLDS_DRAG_EXPONENT = -0.7
# d ln Cd / d ln Re above the data's highest Re: the turbulent flat plate's Cf ~ Re^-0.2.
HIGH_REYNOLDS_DRAG_EXPONENT = -0.2
# Width in ln Re (a factor of two in Re) over which the Re slope of Cl and ln Cd moves from the
# data's own at an end of the data to the asymptotic one beyond it.
REYNOLDS_BLEND_WIDTH = np.log(2.0)
# Order of the interpolating B-spline in thickness ratio (4: cubic, C2).
THICKNESS_ORDER = 4
# The header key of the polar files naming a member's thickness ratio, measured on its coordinates.
THICKNESS_HEADER = "thickness_measured"
# Sub-directory of the airfoil data directory that holds the thickness families.
FAMILY_DIRECTORY = "thickness"
NUM_OUTPUTS = 2  # Cl, ln Cd
# The transition setting (XFOIL's Ncrit) of the members the loader selects unless told: that of the
# calibrated validation model (rotor_mdo.validation.apc_pe0.SECTION_NCRIT).
DEFAULT_NCRIT = 5.0


class FamilyEvaluation(NamedTuple):
    """Cl, Cd and their partials in alpha (per rad), Re (per unit Re) and thickness ratio t."""

    cl: np.ndarray
    cd: np.ndarray
    dcl_dalpha: np.ndarray
    dcl_dre: np.ndarray
    dcl_dt: np.ndarray
    dcd_dalpha: np.ndarray
    dcd_dre: np.ndarray
    dcd_dt: np.ndarray

    def at_fixed_thickness(self):
        """The :class:`~rotor_mdo.airfoil.polar.PolarEvaluation` part (alpha and Re partials)."""
        return PolarEvaluation(self.cl, self.cd, self.dcl_dalpha, self.dcl_dre, self.dcd_dalpha, self.dcd_dre)


def member_thickness(directory):
    """The thickness ratio of a family member: :data:`THICKNESS_HEADER` of its first polar file."""
    path = polar_files(directory)[0]
    header = read_polar_file(path).header
    if THICKNESS_HEADER not in header:
        raise ValueError(f"{path}: no '{THICKNESS_HEADER}' header line naming the section's thickness ratio")
    return float(header[THICKNESS_HEADER])


def _reynolds_extension(x, slope, asymptote, width):
    """The blend of the module docstring: (f - f0 - n x, its d/dx, its d/ds) for offsets ``x`` in
    ln Re from the end of the data (negative below, positive above), end slopes ``slope`` s and
    asymptotic slopes ``asymptote`` n. h(x) = sign(x) w (1 - exp(-|x| / w)), h'(x) = exp(-|x| / w).
    Complex-step safe: the sign is that of the real part and |x| = sign(x) x."""
    sign = np.sign(np.real(x))
    decay = np.exp(-(sign * x) / width)
    h = sign * width * (1.0 - decay)
    return (slope - asymptote) * h, asymptote + (slope - asymptote) * decay, h


def as_real_or_complex(x):
    """``x`` as an array of floats, or of complex numbers where it is complex (complex step)."""
    x = np.asarray(x)
    return x if np.iscomplexobj(x) else x.astype(float, copy=False)


def _combine(surfaces, weights):
    """Sum over the t-basis surfaces m of (points, m, outputs) values weighted (points, m)."""
    return np.einsum("nmo,nm->no", surfaces, weights)


class SurfacePoints(NamedTuple):
    """Where a family's surfaces are evaluated: flat arrays of the points."""

    alpha: np.ndarray  # rad, wrapped to (-pi, pi]
    reynolds: np.ndarray  # Re
    log_re: np.ndarray  # log10 Re
    clipped: np.ndarray  # log10 Re clipped to the data's range (where the surfaces are evaluated)
    outside: np.ndarray  # bool: Re outside the data's range (the Reynolds extension applies)


def surface_points(alpha, Re, log_re_limits):
    """:class:`SurfacePoints` of flat ``alpha`` (rad, any real) and ``Re`` (> 0) for surfaces whose
    data cover log10 Re in ``log_re_limits``. Complex-step safe: the wrap and the clip act on the
    real parts, and a clipped point holds the (real) end of the data."""
    log_re = np.log10(Re)
    if np.iscomplexobj(log_re):
        real = np.clip(log_re.real, *log_re_limits)
        outside = log_re.real != real
        clipped = np.where(outside, real, log_re)
    else:
        clipped = np.clip(log_re, *log_re_limits)
        outside = log_re != clipped
    return SurfacePoints(wrap_angle(alpha), Re, log_re, clipped, outside)


def evaluate_surfaces(cells, points):
    """Values, d/dalpha and d/dlog10 Re of the surfaces of ``cells`` (CellPolynomials whose outputs
    are (surface, Cl or ln Cd) pairs) at ``points``, each (points, surfaces, 2), and their mixed
    d2/(dalpha dlog10 Re) at the points outside the data (None where there is none)."""
    shape = (-1, cells.num_outputs // NUM_OUTPUTS, NUM_OUTPUTS)
    values, d_a, d_r = (v.reshape(shape) for v in cells.evaluate(points.alpha, points.clipped))
    mixed = None
    if np.any(points.outside):
        outside = points.outside
        mixed = cells.evaluate(points.alpha[outside], points.clipped[outside], mixed=True)[3].reshape(shape)
    return values, d_a, d_r, mixed


class ThicknessFamily:
    """Cl and Cd of one airfoil family over (alpha, Re, thickness ratio); see the module docstring.

    Parameters
    ----------
    members : sequence of RmtsPolar
        The members' surrogates, all on the same knots, at least two.
    thickness : sequence of float
        The members' thickness ratios (unitless, distinct).
    name : str
        Family name (e.g. 'CLARK_Y').
    low_re_exponent : float
        d ln Cd / d ln Re below the data's lowest Re (default :data:`LOW_REYNOLDS_DRAG_EXPONENT`).

    Attributes
    ----------
    thickness : ndarray
        The members' thickness ratios, increasing.
    re_range : tuple of float
        Lowest and highest Re of the data.
    """

    def __init__(self, members, thickness, name="family", low_re_exponent=LOW_REYNOLDS_DRAG_EXPONENT):
        thickness = np.asarray(thickness, dtype=float)
        if len(members) != thickness.size or thickness.size < 2:
            raise ValueError(f"{name}: need at least two members with one thickness each")
        order = np.argsort(thickness)
        thickness = thickness[order]
        members = [members[k] for k in order]
        if np.any(np.diff(thickness) <= 0):
            raise ValueError(f"{name}: member thickness ratios must be distinct, got {thickness}")
        first = members[0]
        for member in members[1:]:
            same = (
                np.array_equal(member.alpha_knots, first.alpha_knots)
                and np.array_equal(member.log_re_knots, first.log_re_knots)
                and member.order == first.order
                and member.re_range == first.re_range
            )
            if not same:
                raise ValueError(f"{name}: member {member.name} is not on the knots of {first.name}")
        self.name = name
        self.member_names = [member.name for member in members]
        self.thickness = thickness
        self.re_range = first.re_range
        self.alpha_range = (
            max(member.alpha_range[0] for member in members),
            min(member.alpha_range[1] for member in members),
        )
        self.low_re_exponent = float(low_re_exponent)
        self._log_re_limits = np.log10(np.array(self.re_range))
        num_members = thickness.size
        degree = min(THICKNESS_ORDER, num_members) - 1
        # The interpolating spline of the identity: coefficient m of member k's data is M[m, k].
        cardinal = make_interp_spline(thickness, np.eye(num_members), k=degree)
        self._t_basis = BSpline(cardinal.t, np.eye(cardinal.c.shape[0]), degree)
        self._t_basis_slope = self._t_basis.derivative()
        stacked = np.stack([member.control_points for member in members], axis=-2)  # (na, nr, K, 2)
        surfaces = np.einsum("mk,ijko->ijmo", cardinal.c, stacked)
        self._num_surfaces = surfaces.shape[2]
        knots = (first.alpha_knots, first.log_re_knots)
        flat = surfaces.reshape(*surfaces.shape[:2], -1)
        self._spline = NdBSpline(knots, flat, first.order - 1, extrapolate=True)
        self._cells = CellPolynomials(self._spline)

    @property
    def surface_spline(self):
        """The 2-D spline over (alpha, log10 Re) whose outputs are the t-basis surfaces of Cl and
        ln Cd, (surface, output) flattened with the output fastest."""
        return self._spline

    @property
    def log_re_limits(self):
        """log10 of :attr:`re_range`."""
        return self._log_re_limits

    def thickness_basis(self, t):
        """The t-basis weights of the surfaces at the thickness ratios ``t`` (1-D), (len(t), surfaces),
        and their d/dt; linear in t beyond the members (see the module docstring). Complex ``t``
        (complex step) gives both to first order in its imaginary part (:meth:`_weights`)."""
        t = np.asarray(t)
        return self._weights(t if np.iscomplexobj(t) else t.astype(float, copy=False))

    def _weights(self, t):
        """Basis weights of the surfaces at ``t`` (n, m) and their d/dt, linear beyond the members.

        For complex ``t`` the clip acts on the real part: the weights B(c) + (t - c) B'(c) at c =
        clip(Re t) are then B(Re t) + i Im t B'(Re t) between the members (first order, which is what
        complex step reads) and exactly linear beyond them, and the slope gains i Im t B''(Re t)
        between the members (none beyond, where it is constant)."""
        low, high = self.thickness[0], self.thickness[-1]
        inside = np.clip(np.real(t), low, high)
        slope = self._t_basis_slope(inside)
        weights = self._t_basis(inside) + (t - inside)[:, None] * slope
        if np.iscomplexobj(t):
            between = (np.real(t) >= low) & (np.real(t) <= high)
            slope_spline = self._t_basis_slope
            curvature = slope_spline.derivative()(inside) if slope_spline.k > 0 else np.zeros_like(slope)
            slope = slope + 1j * (np.where(between, np.imag(t), 0.0)[:, None] * curvature)
        return weights, slope

    @property
    def cells(self):
        """The :class:`~rotor_mdo.airfoil.rmts_polar.CellPolynomials` of :attr:`surface_spline`."""
        return self._cells

    @property
    def num_surfaces(self):
        """The number of t-basis surfaces (one per B-spline basis function in t)."""
        return self._num_surfaces

    @property
    def reynolds_slopes(self):
        """d/d ln Re of (Cl, ln Cd) far below and far above the data, each (2,): the asymptotes of
        the Reynolds extension (module docstring)."""
        return np.array([0.0, self.low_re_exponent]), np.array([0.0, HIGH_REYNOLDS_DRAG_EXPONENT])

    def evaluate(self, alpha, Re, thickness):
        """Cl, Cd and their partials (:class:`FamilyEvaluation`) at ``alpha`` (rad, any real),
        ``Re`` (> 0) and thickness ratio ``thickness`` (unitless), broadcast against each other;
        complex-step safe in each (see :meth:`combine`).

        Raises
        ------
        ValueError
            For non-finite inputs or Re <= 0.
        """
        alpha, Re, t = np.broadcast_arrays(*(as_real_or_complex(x) for x in (alpha, Re, thickness)))
        shape = alpha.shape
        if not (
            np.isfinite(alpha).all()
            and np.isfinite(t).all()
            and np.isfinite(Re).all()
            and (np.real(Re) > 0).all()
        ):
            raise ValueError(f"{self.name}: alpha, Re and thickness must be finite and Re positive")
        points = surface_points(np.ravel(alpha), np.ravel(Re), self._log_re_limits)
        surfaces = evaluate_surfaces(self._cells, points)
        weights, d_weights = self._weights(np.ravel(t))
        result = self.combine(points, surfaces, weights, d_weights)
        return FamilyEvaluation(*(v.reshape(shape) for v in result))

    def combine(self, points, surfaces, weights, d_weights):
        """The family's :class:`FamilyEvaluation` (flat) from its t-basis surfaces at the points.

        Parameters
        ----------
        points : SurfacePoints
            The points (:func:`surface_points`).
        surfaces : tuple of ndarray
            Values, d/dalpha and d/dlog10 Re of the surfaces (points, surfaces, 2), and their mixed
            d2/(dalpha dlog10 Re) at the points outside the data's Re range (or None where none
            is): :func:`evaluate_surfaces`.
        weights, d_weights : ndarray
            The t-basis weights at the points' thickness ratios and their d/dt, (points, surfaces).

        Complex surfaces, weights or Re (complex step) give complex results: the branches (which
        end of the data, the extension's sign) are taken on the real parts, the arithmetic carries
        the imaginary parts.
        """
        values, d_a, d_r, mixed = surfaces
        f, f_a, f_r = _combine(values, weights), _combine(d_a, weights), _combine(d_r, weights)
        f_t = _combine(values, d_weights)
        dtype = np.result_type(f, f_t, points.log_re)
        if dtype.kind == "c":
            f, f_a, f_r, f_t = (v.astype(dtype, copy=False) for v in (f, f_a, f_r, f_t))
        # Per unit ln Re from here on: d/d log10 Re = ln 10 d/d ln Re.
        f_x = f_r / LN_10
        outside = points.outside
        if mixed is not None:
            # The end slope s depends on alpha and t: its partials use the mixed second derivative.
            w, dw = weights[outside], d_weights[outside]
            s = f_x[outside]  # (p, 2): the data's slope at the end, per unit ln Re
            s_a = _combine(mixed, w) / LN_10
            s_t = _combine(d_r[outside], dw) / LN_10
            x = ((points.log_re[outside] - points.clipped[outside]) * LN_10)[:, None]
            low, high = self.reynolds_slopes
            asymptote = np.where(np.real(x) < 0, low, high)
            offset, slope, h = _reynolds_extension(x, s, asymptote, REYNOLDS_BLEND_WIDTH)
            f[outside] += asymptote * x + offset
            f_a[outside] += s_a * h
            f_t[outside] += s_t * h
            f_x[outside] = slope
        cd = np.exp(f[:, 1])
        inv_re = 1.0 / points.reynolds
        return FamilyEvaluation(
            cl=f[:, 0],
            cd=cd,
            dcl_dalpha=f_a[:, 0],
            dcl_dre=f_x[:, 0] * inv_re,
            dcl_dt=f_t[:, 0],
            dcd_dalpha=cd * f_a[:, 1],
            dcd_dre=cd * f_x[:, 1] * inv_re,
            dcd_dt=cd * f_t[:, 1],
        )

    def at_thickness(self, thickness):
        """The family at one thickness ratio as a 2-D :class:`~rotor_mdo.airfoil.polar.Polar`."""
        return FixedThicknessPolar(self, thickness)


class FixedThicknessPolar(Polar):
    """A :class:`ThicknessFamily` at one thickness ratio: a Polar over (alpha, Re).

    Parameters
    ----------
    family : ThicknessFamily
    thickness : float
        Thickness ratio (unitless).
    """

    def __init__(self, family, thickness):
        self.family = family
        self.thickness = float(thickness)
        self.name = f"{family.name} t = {self.thickness:.4g}"
        self.re_range = family.re_range
        self.alpha_range = family.alpha_range

    def evaluate(self, alpha, Re):
        """Cl, Cd and their alpha and Re partials of the family at this thickness."""
        return self.family.evaluate(alpha, Re, self.thickness).at_fixed_thickness()


def family_directory(family, data_dir=None):
    """``<airfoil data>/thickness/<FAMILY>``: one sub-directory of polar files per member."""
    directory = airfoil_data_directory(data_dir) / FAMILY_DIRECTORY / family
    if not directory.is_dir():
        raise FileNotFoundError(f"no thickness family {family!r}: {directory} does not exist")
    return directory


def member_ncrit(directory):
    """The transition setting Ncrit of a family member's polars, the same in each of its files."""
    values = sorted({read_polar_file(path).ncrit for path in polar_files(directory)})
    if len(values) != 1:
        raise ValueError(f"{directory}: polar files at more than one Ncrit: {values}")
    return values[0]


def family_members(family, data_dir=None, ncrit=DEFAULT_NCRIT):
    """(member name, member directory, thickness ratio) of every member of a family whose polars are
    at the transition setting ``ncrit``, by thickness.

    Raises
    ------
    FileNotFoundError
        If the family has no member at ``ncrit`` (the message names the settings it has).
    """
    directory = family_directory(family, data_dir)
    candidates = [path for path in sorted(Path(directory).iterdir()) if path.is_dir() and polar_files(path)]
    settings = {path: member_ncrit(path) for path in candidates}
    members = [
        (path.name, path, member_thickness(path)) for path in candidates if settings[path] == float(ncrit)
    ]
    if not members:
        found = sorted(set(settings.values()))
        raise FileNotFoundError(
            f"thickness family {family!r} has no member at Ncrit {ncrit:g} (found {found})"
        )
    return sorted(members, key=lambda member: member[2])


def load_thickness_family(
    family, *, ncrit=DEFAULT_NCRIT, exclude=(), data_dir=None, cache_dir=None, **settings
):
    """The :class:`ThicknessFamily` of ``family`` ('NACA_4412', 'CLARK_Y', 'E63') from the XFOIL data of
    its members at one transition setting, each member's surrogate built and cached as :func:`load_polar`
    does.

    Parameters
    ----------
    family : str
        A family of ``<airfoil data>/thickness/``.
    ncrit : float
        The members' Ncrit (the ``ncrit`` header of their polar files): only members at this setting
        are used (default :data:`DEFAULT_NCRIT`, that of the calibrated validation model).
    exclude : sequence of str
        Member names to leave out (for tests on held-out members).
    data_dir, cache_dir : optional
        As for :func:`load_polar`.
    **settings
        ``low_re_exponent`` for :class:`ThicknessFamily`; the rest (``fit_settings``,
        ``training_settings``, ``rmtb_settings``, ``use_cache``) go to :func:`load_polar`.
    """
    low_re_exponent = settings.pop("low_re_exponent", LOW_REYNOLDS_DRAG_EXPONENT)
    members = [member for member in family_members(family, data_dir, ncrit) if member[0] not in set(exclude)]
    polars = [
        load_polar(name, data_dir=path.parent, cache_dir=cache_dir, **settings) for name, path, _ in members
    ]
    return ThicknessFamily(polars, [t for *_, t in members], name=family, low_re_exponent=low_re_exponent)
