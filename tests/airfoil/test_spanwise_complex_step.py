"""Complex step through spanwise sections: SpanwisePolar.evaluate at complex alpha, Re and thickness
ratios carries the analytic partials in its imaginary parts, and its real parts are those of the
real evaluation.

The analytic partials come from the derivative terms of Horner's scheme and the t basis's own
derivative, the complex values from complex arithmetic on the values alone: two independent
routes to the same numbers.
"""

import warnings

import numpy as np
import pytest

from rotor_mdo.airfoil import SpanwisePolar
from rotor_mdo.geometry.blade_geometry_comp import span_fractions

STEP = 1e-30
RTOL = 1e-10
REAL_PART_TOLERANCE = 1e-15
NUM_NODES = 40
NUM_RADIAL = 7
SPAN = span_fractions(NUM_RADIAL)
FIELDS = ("cl", "cd", "dcl_dalpha", "dcl_dre", "dcd_dalpha", "dcd_dre", "dcl_dt", "dcd_dt")


def thickness_cases(families):
    """Thickness ratios of the stations: beyond both ends of the members of every family used,
    and between the members."""
    members = np.concatenate([families[name].thickness for name in ("E63", "NACA_4412")])
    low, high = members.min(), members.max()
    return {
        "beyond the members": np.linspace(high + 0.04, low - 0.015, NUM_RADIAL),
        "between the members": np.linspace(low + 0.01, high - 0.01, NUM_RADIAL)[::-1],
    }


def sections(families, thickness):
    return SpanwisePolar.from_transition(
        families, SPAN, "E63", "NACA_4412", 0.3, 0.7, thickness, drag_factor=1.15
    )


def station_points(families, seed):
    """alpha over several turns, negative and post-stall (rad), and Re below, inside and above
    the families' data, each (NUM_NODES, NUM_RADIAL)."""
    rng = np.random.default_rng(seed)
    shape = (NUM_NODES, NUM_RADIAL)
    alpha = rng.uniform(-4.0 * np.pi, 4.0 * np.pi, shape)
    low = min(f.re_range[0] for f in families.values())
    high = max(f.re_range[1] for f in families.values())
    log_re = rng.uniform(np.log10(low) - 1.0, np.log10(high) + 1.0, shape)
    # Make sure that every kind of point is there: far below, far above and inside the data.
    log_re[0], log_re[1], log_re[2] = np.log10(low) - 0.8, np.log10(high) + 0.8, np.log10(low * high) / 2
    return alpha, 10.0**log_re


def assert_close(actual, expected, name):
    """Equal to RTOL of each entry, with RTOL of the field's largest entry as the floor (for
    entries that cross zero)."""
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=RTOL * scale, err_msg=name)


def assert_real_parts(value, real, name):
    """The real parts of a complex evaluation are the real evaluation's, to rounding (complex
    arithmetic rounds in its own order): 1e-15 of the field's largest entry."""
    scale = np.max(np.abs(real))
    np.testing.assert_allclose(value.real, real, rtol=0, atol=REAL_PART_TOLERANCE * scale, err_msg=name)


def evaluate(polar, alpha, Re):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning: no imaginary part dropped anywhere
        return polar.evaluate(alpha, Re)


@pytest.fixture(scope="module", params=["beyond the members", "between the members"])
def case(request, thin_electric_families):
    thickness = thickness_cases(thin_electric_families)[request.param]
    polar = sections(thin_electric_families, thickness)
    alpha, Re = station_points(thin_electric_families, seed=len(request.param))
    return polar, thickness, alpha, Re, evaluate(polar, alpha, Re)


def test_the_case_covers_stall_both_signs_and_every_reynolds_region(case, thin_electric_families):
    polar, thickness, alpha, Re, real = case
    wrapped = np.angle(np.exp(1j * alpha))
    assert (
        np.any(wrapped < -0.5) and np.any(np.abs(wrapped) > 0.5 * np.pi) and np.any(np.abs(alpha) > 2 * np.pi)
    )
    assert np.any(Re < polar.re_range[0]) and np.any(Re > polar.re_range[1])
    assert np.any((Re > polar.re_range[0]) & (Re < polar.re_range[1]))
    assert np.all(np.isfinite(real.cl)) and np.all(real.cd > 0)


def test_complex_alpha_carries_the_alpha_partials(case):
    polar, _, alpha, Re, real = case
    result = evaluate(polar, alpha + 1j * STEP, Re)
    assert_close(result.cl.imag / STEP, real.dcl_dalpha, "dcl_dalpha")
    assert_close(result.cd.imag / STEP, real.dcd_dalpha, "dcd_dalpha")
    for name in FIELDS:
        assert_real_parts(getattr(result, name), getattr(real, name), name)


def test_complex_reynolds_number_carries_the_reynolds_partials(case):
    polar, _, alpha, Re, real = case
    result = evaluate(polar, alpha, Re * (1.0 + 1j * STEP))
    # Im f(Re + i h Re) / h = Re df/dRe
    assert_close(result.cl.imag / STEP, Re * real.dcl_dre, "dcl_dre")
    assert_close(result.cd.imag / STEP, Re * real.dcd_dre, "dcd_dre")
    for name in FIELDS:
        assert_real_parts(getattr(result, name), getattr(real, name), name)


def test_complex_thickness_carries_the_thickness_partials(case):
    polar, thickness, alpha, Re, real = case
    stepped = polar.with_thickness(thickness + 1j * STEP)
    result = evaluate(stepped, alpha, Re)
    assert_close(result.cl.imag / STEP, real.dcl_dt, "dcl_dt")
    assert_close(result.cd.imag / STEP, real.dcd_dt, "dcd_dt")
    for name in FIELDS:
        assert_real_parts(getattr(result, name), getattr(real, name), name)


def test_the_imaginary_parts_of_the_partials_are_their_own_derivatives(case):
    """The partials' imaginary parts (second derivatives) against central differences of the real
    partials: what complex step through a component's compute_partials would read."""
    polar, thickness, alpha, Re, real = case
    h = 1e-6
    steps = {
        "alpha": (lambda d: polar.evaluate(alpha + d, Re), 1j * STEP, h),
        "Re": (lambda d: polar.evaluate(alpha, Re * (1.0 + d)), 1j * STEP, h),
        "t": (lambda d: polar.with_thickness(thickness + d).evaluate(alpha, Re), 1j * STEP, h),
    }
    for variable, (at, complex_step, real_step) in steps.items():
        stepped = at(complex_step)
        up, down = at(real_step), at(-real_step)
        for name in ("dcl_dalpha", "dcd_dalpha", "dcl_dt", "dcd_dt"):
            central = (getattr(up, name) - getattr(down, name)) / (2 * real_step)
            scale = np.max(np.abs(central))
            np.testing.assert_allclose(
                getattr(stepped, name).imag / STEP,
                central,
                rtol=1e-5,
                atol=1e-5 * scale,
                err_msg=f"{name} {variable}",
            )


def test_a_restricted_polar_and_zero_imaginary_thickness(case):
    """A restricted polar (the bracketed search's active stations) takes complex input too; thickness
    ratios with zero imaginary parts bind the real sections."""
    polar, thickness, alpha, Re, real = case
    index = np.array([3, 10, 11, 40, 97])
    restricted = polar.restricted(alpha.shape, index)
    result = evaluate(restricted, alpha.ravel()[index] + 1j * STEP, Re.ravel()[index])
    np.testing.assert_allclose(result.cl.imag / STEP, real.dcl_dalpha.ravel()[index], rtol=RTOL)
    bound = polar.with_thickness(thickness + 0j)
    assert not np.iscomplexobj(bound.thickness)
    assert bound.compiled_tables() is not None
    assert polar.with_thickness(thickness + 1j * STEP).compiled_tables() is None
