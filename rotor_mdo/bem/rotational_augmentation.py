"""Rotational augmentation: the lift a section of a rotating blade keeps beyond its 2-D polar.

On a rotating blade the centrifugal and Coriolis forces on the separated boundary layer delay stall:
the inboard sections, where the chord is large against the radius, keep lift to higher angles of
attack than in a 2-D wind tunnel. Chaviaropoulos & Hansen (J. Fluids Eng. 122, 2000, pp. 330-336)
correct the 2-D lift towards the potential-flow lift Cl_inv by

    Cl = Cl_2D + f (Cl_inv - Cl_2D),    f = a (c/r)^h cos^n(theta),    a = 2.2, h = 1, n = 4,

with theta the blade angle from the rotor plane; drag is left as the 2-D polar's. Here
c/r = 2 pi sigma / B (sigma of eq. 32), Cl_inv = pi sin 2(alpha - alpha_0), which is the usual
2 pi (alpha - alpha_0) to first order but stays bounded and vanishes at 90 deg, where a rotating
section and a 2-D one alike are flat plates, so the correction is defined and smooth at every angle
(reversed flow, descent). alpha_0 is the 2-D section's own zero-lift angle at the station's Reynolds
number (:class:`ZeroLiftAngle`), so that the correction is zero at zero lift at every Re. f is
saturated smoothly below 1 (:func:`saturated_factor`), so that the lift never passes Cl_inv.
docs/theory.md ("Rotational augmentation") derives the partials.
"""

import functools
from typing import NamedTuple

import numpy as np

from rotor_mdo.airfoil.spanwise_polar import has_sections
from rotor_mdo.utils.shapes import along_axis

# The constants of Chaviaropoulos & Hansen's correction: f = a (c/r)^h cos^n(theta).
AUGMENTATION_SCALE = 2.2  # a
CHORD_RATIO_POWER = 1.0  # h
BLADE_ANGLE_POWER = 4.0  # n
# f = f_raw up to this value, then 1 - 1 / (4 f_raw): continuous in value and slope, below 1.
SATURATION_ONSET = 0.5
# The grid of angles on which the sections' zero-lift angle alpha_0 is bracketed, and the Newton
# steps that refine it from the bracket's linear interpolation.
ZERO_LIFT_SEARCH_DEG = (-20.0, 10.0, 0.5)  # first, last, step
ZERO_LIFT_NEWTON_STEPS = 3
# alpha_0(Re) is tabulated at this spacing in log10 Re, from this far below the polar's data to as far
# above it, and held constant beyond.
ZERO_LIFT_RE_STEP_DECADES = 0.05
ZERO_LIFT_RE_MARGIN_DECADES = 0.5
# The table's span for a polar whose re_range is open (a table valid at every Re, e.g. (0, inf)).
ZERO_LIFT_RE_LIMITS = (1.0e4, 1.0e8)


class AugmentationFactor(NamedTuple):
    """f and its partials in the local solidity sigma and the blade angle theta (1/rad)."""

    value: np.ndarray
    d_sigma: np.ndarray
    d_blade_angle: np.ndarray


class RotatingLift(NamedTuple):
    """The rotating section's Cl and its partials: in the 2-D Cl, in alpha at fixed 2-D Cl
    (through Cl_inv, 1/rad), in the zero-lift angle (1/rad), in sigma and in the blade angle theta
    (1/rad)."""

    cl: np.ndarray
    d_cl_2d: np.ndarray
    d_alpha: np.ndarray
    d_zero_lift: np.ndarray
    d_sigma: np.ndarray
    d_blade_angle: np.ndarray


def saturated_factor(raw):
    """f = raw up to SATURATION_ONSET, 1 - 1 / (4 raw) above it, and df/draw (both C1 at the onset
    0.5, where each is 0.5 with slope 1; f < 1 for every raw)."""
    low = np.real(raw) <= SATURATION_ONSET
    high_raw = np.where(low, 1.0, raw)
    value = np.where(low, raw, 1.0 - 0.25 / high_raw)
    slope = np.where(low, 1.0, 0.25 / high_raw**2)
    return value, slope


def augmentation_factor(sigma, blade_angle, num_blades):
    """f of Chaviaropoulos & Hansen at every station, saturated, with its partials.

    Parameters
    ----------
    sigma : array_like
        Local solidity B c / (2 pi r) (unitless), eq. (32): c/r = 2 pi sigma / B.
    blade_angle : array_like
        Blade angle theta from the rotor plane, twist plus collective pitch (rad).
    num_blades : int
        Number of blades B.

    Returns
    -------
    AugmentationFactor
    """
    chord_ratio = 2.0 * np.pi * np.asarray(sigma) / num_blades
    cos, sin = np.cos(blade_angle), np.sin(blade_angle)
    scale = AUGMENTATION_SCALE * chord_ratio**CHORD_RATIO_POWER
    raw = scale * cos**BLADE_ANGLE_POWER
    d_raw_d_sigma = CHORD_RATIO_POWER * raw / sigma
    d_raw_d_angle = -BLADE_ANGLE_POWER * scale * cos ** (BLADE_ANGLE_POWER - 1.0) * sin
    value, slope = saturated_factor(raw)
    return AugmentationFactor(value, slope * d_raw_d_sigma, slope * d_raw_d_angle)


def potential_lift(alpha, zero_lift_angle):
    """Cl_inv = pi sin 2(alpha - alpha_0) and dCl_inv/dalpha (1/rad)."""
    angle = 2.0 * (alpha - zero_lift_angle)
    return np.pi * np.sin(angle), 2.0 * np.pi * np.cos(angle)


def corrected_lift(cl_2d, alpha, zero_lift_angle, factor):
    """Cl = Cl_2D + f (Cl_inv - Cl_2D) for a given factor f: Cl, the gain Cl_inv - Cl_2D and
    dCl/dalpha at fixed Cl_2D and f (1/rad; dCl/dalpha_0 is its negative)."""
    inviscid, d_inviscid = potential_lift(alpha, zero_lift_angle)
    gain = inviscid - cl_2d
    return cl_2d + factor * gain, gain, factor * d_inviscid


def rotating_lift(cl_2d, alpha, sigma, blade_angle, zero_lift_angle, num_blades):
    """Cl = Cl_2D + f (Cl_inv - Cl_2D) and its partials (:class:`RotatingLift`).

    ``cl_2d`` is the 2-D polar's Cl at ``alpha`` (rad); ``sigma``, ``blade_angle`` (rad) and
    ``num_blades`` as :func:`augmentation_factor`; ``zero_lift_angle`` alpha_0 (rad) of the section.
    """
    factor = augmentation_factor(sigma, blade_angle, num_blades)
    cl, gain, d_alpha = corrected_lift(cl_2d, alpha, zero_lift_angle, factor.value)
    return RotatingLift(
        cl=cl,
        d_cl_2d=1.0 - factor.value,
        d_alpha=d_alpha,
        d_zero_lift=-d_alpha,
        d_sigma=gain * factor.d_sigma,
        d_blade_angle=gain * factor.d_blade_angle,
    )


class LiftGeometryPartials(NamedTuple):
    """The partials of the rotating section's Cl in sigma and in the blade angle theta (1/rad) at
    fixed alpha: how the section's lift depends on the blade beyond its angle of attack."""

    sigma: np.ndarray
    twist: np.ndarray


def corrected_evaluation(evaluation, alpha, zero_lift, factor):
    """A polar evaluation (PolarEvaluation or SectionEvaluation) of the 2-D sections at ``alpha``
    with Cl corrected by a given factor f (:func:`corrected_lift`): Cl and its partials in alpha, Re
    and the thickness ratio replaced, Cd as it is; and the gain Cl_inv - Cl_2D. ``zero_lift`` is
    (alpha_0, d alpha_0 / dRe) at the stations (:meth:`ZeroLiftAngle.at`)."""
    zero_lift_angle, d_zero_lift_d_re = zero_lift
    cl, gain, d_alpha = corrected_lift(evaluation.cl, alpha, zero_lift_angle, factor)
    kept = 1.0 - factor
    changed = {
        "cl": cl,
        "dcl_dalpha": kept * evaluation.dcl_dalpha + d_alpha,
        "dcl_dre": kept * evaluation.dcl_dre - d_alpha * d_zero_lift_d_re,
    }
    if hasattr(evaluation, "dcl_dt"):
        changed["dcl_dt"] = kept * evaluation.dcl_dt
    return evaluation._replace(**changed), gain


def augmented_evaluation(evaluation, alpha, sigma, blade_angle, zero_lift, num_blades):
    """:func:`corrected_evaluation` with Chaviaropoulos & Hansen's f (:func:`augmentation_factor`),
    and the :class:`LiftGeometryPartials` of the new Cl."""
    factor = augmentation_factor(sigma, blade_angle, num_blades)
    corrected, gain = corrected_evaluation(evaluation, alpha, zero_lift, factor.value)
    return corrected, LiftGeometryPartials(gain * factor.d_sigma, gain * factor.d_blade_angle)


def zero_lift_angles(polar, num_radial, reynolds=None):
    """The zero-lift angle alpha_0 (rad) of the section at every radial station: (num_radial,) at
    one Reynolds number, (len(reynolds), num_radial) at an array of them.

    Cl of ``polar`` at Re = ``reynolds`` (default the largest of its data, ``polar.re_range[1]``):
    the first interval of the grid ZERO_LIFT_SEARCH_DEG where Cl rises through zero, then
    ZERO_LIFT_NEWTON_STEPS Newton steps from the linear interpolation in it. All Reynolds numbers
    in one polar call per step.

    Raises
    ------
    ValueError
        If Cl does not rise through zero on the grid at some station.
    """
    reynolds = polar.re_range[1] if reynolds is None else reynolds
    levels = np.atleast_1d(np.asarray(reynolds, dtype=float))
    first, last, step = ZERO_LIFT_SEARCH_DEG
    grid = np.radians(np.arange(first, last + 0.5 * step, step))
    # Axis 0: (Re level, angle) flattened; axis 1: the radial stations, as the polars take them.
    shape = (levels.size, grid.size, num_radial)

    def lift(angles):
        rows = angles.reshape(-1, num_radial)
        at = polar.evaluate(
            rows, np.broadcast_to(np.repeat(levels, rows.shape[0] // levels.size)[:, None], rows.shape)
        )
        return (np.broadcast_to(value, rows.shape).reshape(angles.shape) for value in (at.cl, at.dcl_dalpha))

    cl, _ = lift(np.broadcast_to(grid[None, :, None], shape))
    rising = (cl[:, :-1] <= 0.0) & (cl[:, 1:] > 0.0)
    missing = ~rising.any(axis=1)
    if missing.any():
        level, station = np.argwhere(missing)[0]
        raise ValueError(
            f"{getattr(polar, 'name', polar)}: Cl does not rise through zero between {first:g} and "
            f"{last:g} deg at Re {levels[level]:g} at radial station {station}"
        )
    below = rising.argmax(axis=1)  # (levels, stations)
    level_index, station_index = np.indices(below.shape)
    lower, upper = cl[level_index, below, station_index], cl[level_index, below + 1, station_index]
    angle = grid[below] - lower * (grid[1] - grid[0]) / (upper - lower)
    for _ in range(ZERO_LIFT_NEWTON_STEPS):
        value, slope = lift(angle[:, None, :])
        angle = angle - value[:, 0] / slope[:, 0]
    return angle[0] if np.ndim(reynolds) == 0 else angle


class ZeroLiftAngle:
    """alpha_0(Re) (rad) of a polar's sections at every radial station: :func:`zero_lift_angles` every
    ZERO_LIFT_RE_STEP_DECADES in log10 Re over the polar's data (``re_range``, within
    ZERO_LIFT_RE_LIMITS) and ZERO_LIFT_RE_MARGIN_DECADES beyond it at both ends, joined by cubic
    Hermite pieces in log10 Re with finite-difference slopes, zero at the table's ends, and held
    constant beyond them: C1 in Re everywhere, its partial exact. In the margins the polar is read
    at the end of its data, so beyond the data alpha_0 is the end value: the polar's own for the
    library's polars, which hold their lift there too; the thickness families' lift keeps changing
    below their data (alpha_0 by 0.5-2 deg per decade of Re), which the table does not follow.

    Parameters
    ----------
    polar : Polar
        A single polar (one section for the whole blade) or spanwise sections (one per station).
    """

    def __init__(self, polar):
        self.num_radial = polar.num_radial if has_sections(polar) else 1
        # A polar that states no range of data is read over the whole of ZERO_LIFT_RE_LIMITS.
        data_low, data_high = np.clip(getattr(polar, "re_range", ZERO_LIFT_RE_LIMITS), *ZERO_LIFT_RE_LIMITS)
        low, high = np.log10(data_low), np.log10(data_high)
        if high > low:
            low, high = low - ZERO_LIFT_RE_MARGIN_DECADES, high + ZERO_LIFT_RE_MARGIN_DECADES
            points = int(np.ceil((high - low) / ZERO_LIFT_RE_STEP_DECADES)) + 1
        else:
            points = 1  # a Reynolds-independent polar
        self.log_re = np.linspace(low, high, points)
        # In the margins the polar is read at the end of its data: alpha_0 held there, smoothly.
        self.values = zero_lift_angles(
            polar, self.num_radial, np.clip(10.0**self.log_re, data_low, data_high)
        )
        self.slopes = (
            np.gradient(self.values, self.log_re, axis=0) if points > 1 else np.zeros_like(self.values)
        )
        self.slopes[[0, -1]] = 0.0

    def at_stations(self, Re, subset=None):
        """:meth:`at` the stations: ``Re`` of the station shape (radial axis 1), or of ``subset``
        (station shape, flat indices of the stations given); with one section, of any shape."""
        if self.num_radial == 1:
            radial = 0
        elif subset is None:
            radial = along_axis(np.arange(np.shape(Re)[1]), 1, np.ndim(Re))
        else:
            shape, index = subset
            radial = np.unravel_index(index, shape)[1]
        return self.at(Re, radial)

    def at(self, Re, radial):
        """alpha_0 (rad) and d alpha_0 / dRe at chord Reynolds numbers ``Re`` of the radial stations
        ``radial`` (integer indices, broadcast against ``Re``)."""
        radial = np.broadcast_to(radial if self.num_radial > 1 else 0, np.shape(Re))
        if self.log_re.size == 1:
            return self.values[0][radial], np.zeros(np.shape(Re))
        x = np.log10(Re)
        step = self.log_re[1] - self.log_re[0]
        inside = np.clip(np.real(x), self.log_re[0], self.log_re[-1])
        cell = np.minimum(((inside - self.log_re[0]) / step).astype(int), self.log_re.size - 2)
        t = np.where(
            np.real(x) == inside, (x - self.log_re[cell]) / step, (inside - self.log_re[cell]) / step
        )
        y0, y1 = self.values[cell, radial], self.values[cell + 1, radial]
        m0, m1 = self.slopes[cell, radial] * step, self.slopes[cell + 1, radial] * step
        t2, t3 = t * t, t * t * t
        value = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * m1
        d_dt = (
            (6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * m1
        )
        # dt/dRe = 1 / (step Re ln 10) inside the table, 0 beyond it (alpha_0 held constant there).
        d_re = np.where(np.real(x) == inside, d_dt / (step * Re * np.log(10.0)), 0.0)
        return value, d_re


@functools.lru_cache(maxsize=32)
def zero_lift_table(polar):
    """The :class:`ZeroLiftAngle` of ``polar``, built once per polar object (each problem of a
    rotor model, and both formulations, share its polar)."""
    return ZeroLiftAngle(polar)
