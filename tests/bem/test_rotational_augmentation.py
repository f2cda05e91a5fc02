"""Rotational augmentation (rotor_mdo.bem.rotational_augmentation): the correction by hand, the
zero-lift angle against the polar itself, and the BEM with it: fused = modular, the loads against
the formula at the solved stations, exact partials and totals in both modes."""

import warnings

import numpy as np
import openmdao.api as om
import pytest
from scipy.optimize import brentq

from rotor_mdo.airfoil.rmts_polar import RmtsPolar
from rotor_mdo.airfoil.spanwise_polar import SpanwisePolar
from rotor_mdo.bem.bem_group import BEMGroup
from rotor_mdo.bem.phi_comp import PhiComp
from rotor_mdo.bem.rotational_augmentation import (
    ZeroLiftAngle,
    augmentation_factor,
    rotating_lift,
    saturated_factor,
)
from rotor_mdo.bem.rotational_augmentation_comp import RotationalAugmentationComp
from tests.helpers import assert_totals_match, check_component_partials

NUM_RADIAL = 10
SPAN = (np.arange(NUM_RADIAL) + 0.5) / NUM_RADIAL
RADIUS, HUB = 0.127, 0.02
CHORD = np.linspace(0.032, 0.016, NUM_RADIAL)
TWIST = np.radians(np.linspace(38.0, 12.0, NUM_RADIAL))
THICKNESS = np.linspace(0.16, 0.09, NUM_RADIAL)


def test_the_factor_and_the_lift_by_hand():
    """A station of chord 5 cm at r = 0.15 m on a two-bladed rotor, blade angle 30 deg: c/r = 1/3,
    f = 2.2 / 3 * cos^4(30 deg) = 2.2 / 3 * 9 / 16 = 0.4125; at alpha - alpha_0 = 15 deg
    Cl_inv = pi sin 30 deg = pi / 2, and Cl = 0.8 + 0.4125 (pi / 2 - 0.8)."""
    sigma = 2 * 0.05 / (2 * np.pi * 0.15)
    factor = augmentation_factor(sigma, np.radians(30.0), 2)
    assert factor.value == pytest.approx(2.2 / 3 * 9 / 16, rel=1e-13)
    lift = rotating_lift(0.8, np.radians(13.0), sigma, np.radians(30.0), np.radians(-2.0), 2)
    assert lift.cl == pytest.approx(0.8 + 0.4125 * (np.pi / 2 - 0.8), rel=1e-13)
    # At the zero-lift angle and at 90 deg from it Cl_inv is zero: Cl is (1 - f) Cl_2D.
    at_zero = rotating_lift(0.1, -0.03, sigma, np.radians(30.0), -0.03, 2)
    assert at_zero.cl == pytest.approx(0.1 * (1 - 0.4125), rel=1e-13)
    flat = rotating_lift(0.9, np.pi / 2 - 0.03, sigma, np.radians(30.0), -0.03, 2)
    assert flat.cl == pytest.approx(0.9 * (1 - 0.4125), rel=1e-12)


def test_the_saturation_is_c1_and_stays_below_one():
    raw = np.array([0.0, 0.3, 0.5, 0.5 + 1e-9, 1.0, 10.0, 1e6])
    value, slope = saturated_factor(raw)
    np.testing.assert_allclose(value[:3], raw[:3], rtol=0, atol=0)
    assert value[3] == pytest.approx(0.5 + 1e-9, abs=1e-15) and slope[3] == pytest.approx(1.0, abs=1e-8)
    assert value[4] == 0.75 and np.all(value < 1.0)
    assert np.all(np.diff(value) > 0)


def test_partials_of_the_lift_match_complex_step():
    rng = np.random.default_rng(7)
    cl2d, alpha, sigma = rng.uniform(-1, 1.5, 50), rng.uniform(-3, 3, 50), rng.uniform(0.01, 0.6, 50)
    angle, zero_lift = rng.uniform(-1.5, 1.5, 50), rng.uniform(-0.1, 0.0, 50)
    lift = rotating_lift(cl2d, alpha, sigma, angle, zero_lift, 3)
    assert np.any(augmentation_factor(sigma, angle, 3).value > 0.5)  # the saturated branch too
    h = 1e-30
    for name, position in (
        ("d_cl_2d", 0),
        ("d_alpha", 1),
        ("d_sigma", 2),
        ("d_blade_angle", 3),
        ("d_zero_lift", 4),
    ):
        args = [cl2d, alpha, sigma, angle, zero_lift]
        args[position] = args[position] + 1j * h
        # alpha enters through Cl_inv only: the 2-D Cl is an argument of its own.
        expected = np.imag(rotating_lift(*args, 3).cl) / h
        np.testing.assert_allclose(getattr(lift, name), expected, rtol=1e-12, atol=1e-14, err_msg=name)


@pytest.mark.filterwarnings("ignore:NACA_4412.*outside the data range:RuntimeWarning")
def test_the_zero_lift_angle_is_the_polars_own_at_every_re(naca_4412):
    """At the table's Re the polar's Cl at alpha_0 is zero to the search's refinement; between them
    within 0.01 (an independent brentq root on the polar differs by under 0.05 deg); d alpha_0/dRe
    equals complex step; the pieces join in value and slope."""
    # A copy of its own: the polar is evaluated beyond its data here, which it warns about once.
    naca_4412 = RmtsPolar.from_arrays(naca_4412.to_arrays())
    table = ZeroLiftAngle(naca_4412)
    knots = 10.0**table.log_re
    alpha0, _ = table.at(knots, 0)
    assert np.max(np.abs(naca_4412.evaluate(alpha0, knots).cl)) < 1e-10
    # Midpoints inside the data, away from its ends (where the polar's own lift has a kink in Re).
    middle = 10.0 ** (0.5 * (table.log_re[1:] + table.log_re[:-1]))
    low, high = np.log10(naca_4412.re_range)
    middle = middle[(np.log10(middle) > low + 0.1) & (np.log10(middle) < high - 0.1)]
    alpha0, slope = table.at(middle, 0)
    for re, angle in zip(middle, alpha0, strict=True):
        root = brentq(lambda a, re=re: float(naca_4412.evaluate(a, re).cl), -0.3, 0.1)
        assert abs(root - angle) < np.radians(0.05)
    h = 1e-30
    cs = np.imag(table.at(middle + 1j * h * middle, 0)[0]) / (h * middle)
    np.testing.assert_allclose(slope, cs, rtol=1e-10, atol=1e-20)
    # Continuity at a knot: value and slope from both sides.
    knot, eps = knots[7], 1e-9
    (below, above), (slope_below, slope_above) = table.at(np.array([knot * (1 - eps), knot * (1 + eps)]), 0)
    assert abs(below - above) < 1e-9 and abs(slope_below - slope_above) < 1e-3 * abs(slope_below) + 1e-15
    # Beyond the data the polar holds its lift, and the table the polar's alpha_0, with zero slope.
    low, high = naca_4412.re_range
    for re in (0.3 * low, 3.0 * high, 1e-3 * low, 1e3 * high):
        angle, slope = table.at(np.array([re]), 0)
        root = brentq(lambda a, re=re: float(naca_4412.evaluate(a, re).cl), -0.3, 0.1)
        assert abs(angle[0] - root) < 1e-9 and slope[0] == 0.0


def spanwise_sections(families):
    return SpanwisePolar.from_transition(families, SPAN, "E63", "NACA_4412", 0.3, 0.7, THICKNESS, "test")


def build(polar, fused, thickness=False, num_nodes=2, on_failure="raise", mode="auto"):
    problem = om.Problem(reports=False)
    group = BEMGroup(
        num_nodes=num_nodes,
        num_radial=NUM_RADIAL,
        num_blades=2,
        airfoil=polar,
        fused=fused,
        atmosphere="given",
        rotational_augmentation=True,
        on_failure=on_failure,
    )
    problem.model.add_subsystem("bem", group, promotes=["*"])
    problem.setup(mode=mode, force_alloc_complex=True)
    problem.set_val("rotor_radius", RADIUS)
    problem.set_val("hub_radius", HUB)
    problem.set_val("chord", CHORD)
    problem.set_val("twist", TWIST)
    problem.set_val("rpm", np.linspace(5000.0, 6500.0, num_nodes))
    problem.set_val("Vx", np.linspace(1.0, 14.0, num_nodes))
    if thickness:
        problem.set_val("thickness", THICKNESS * 1.02)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # Re below the data at the root
        problem.run_model()
    return problem


OUTPUTS = ("thrust", "torque", "power", "CT", "CP", "efficiency")


@pytest.mark.parametrize("sections", [False, True], ids=["one polar", "spanwise sections"])
def test_fused_equals_modular_and_the_lift_is_the_formula(naca_4412, thin_electric_families, sections):
    polar = spanwise_sections(thin_electric_families) if sections else naca_4412
    fused, modular = build(polar, True, sections), build(polar, False, sections)
    for name in OUTPUTS:
        np.testing.assert_allclose(
            fused.get_val(name), modular.get_val(name), rtol=1e-12, atol=0, err_msg=name
        )
    # The modular chain's Cl at its solved stations against the formula with an independent root
    # for the zero-lift angle at each station's Re (the table's interpolation aside: 1e-3).
    alpha, phi, re = (modular.get_val(name) for name in ("alpha", "phi", "Re"))
    cl_2d, cl = modular.get_val("Cl_2d"), modular.get_val("Cl")
    sigma = modular.get_val("sigma")
    assert np.max(np.abs(cl - cl_2d)) > 0.01  # the correction acts
    for node, station in ((0, 0), (0, NUM_RADIAL // 2), (1, 2)):
        a, r = alpha[node, station], re[node, station]
        bound = polar.with_thickness(THICKNESS * 1.02) if sections else polar  # the thickness input
        section = bound.restricted((1, NUM_RADIAL), np.array([station])) if sections else polar

        def lift(angle, section=section, r=r):
            return float(section.evaluate(np.array([angle]), np.array([r])).cl[0])

        # The table's alpha_0 is the polar's own to 0.05 deg (the test above), here checked again.
        zero_lift = ZeroLiftAngle(polar).at(np.array([r]), station if sections else 0)[0][0]
        assert abs(zero_lift - brentq(lift, -0.3, 0.1)) < np.radians(0.05)
        blade_angle = a + phi[node, station]
        chord_over_r = 2 * np.pi * sigma[station] / 2
        f = 2.2 * chord_over_r * np.cos(blade_angle) ** 4
        f = f if f <= 0.5 else 1 - 1 / (4 * f)
        expected = lift(a) + f * (np.pi * np.sin(2 * (a - zero_lift)) - lift(a))
        assert cl[node, station] == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize("fused", [True, False], ids=["fused", "modular"])
@pytest.mark.parametrize("sections", [False, True], ids=["one polar", "spanwise sections"])
def test_totals_fwd_and_rev_match_complex_step(naca_4412, thin_electric_families, fused, sections):
    """Against complex step, with one polar and with spanwise sections (complex thickness
    ratios included)."""
    polar = spanwise_sections(thin_electric_families) if sections else naca_4412
    wrt = ["chord", "twist", "rpm", "Vx", "rotor_radius", "hub_radius", "collective_pitch", "density"]
    wrt += ["thickness"] if sections else []
    for mode in ("fwd", "rev"):
        problem = build(polar, fused, mode=mode)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            data = problem.check_totals(of=["thrust", "power"], wrt=wrt, method="cs", out_stream=None)
        assert_totals_match(data, atol=1e-9, rtol=1e-8)


def test_the_component_partials_match_complex_step(thin_electric_families):
    shape = (2, NUM_RADIAL)
    rng = np.random.default_rng(11)
    inputs = {
        "Cl_2d": rng.uniform(-0.5, 1.4, shape),
        "alpha": rng.uniform(-0.3, 0.6, shape),
        "phi": rng.uniform(0.05, 0.8, shape),
        "Re": 10.0 ** rng.uniform(4.3, 6.2, shape),  # beyond the families' data at both ends too
        "sigma": rng.uniform(0.05, 0.5, NUM_RADIAL),
    }
    component = RotationalAugmentationComp(
        num_nodes=2, num_radial=NUM_RADIAL, num_blades=2, polar=spanwise_sections(thin_electric_families)
    )
    check_component_partials(component, inputs, atol=1e-10, rtol=1e-9)


def test_phi_comp_partials_match_complex_step(naca_4412):
    shape = (2, NUM_RADIAL)
    radius = HUB + (RADIUS - HUB) * SPAN
    inputs = {
        "sigma": 2 * CHORD / (2 * np.pi * radius),
        "twist": TWIST,
        "radius": radius,
        "axial_velocity": np.broadcast_to(np.array([[1.0], [14.0]]), shape),
        "tangential_velocity": np.broadcast_to(np.array([[5000.0], [6500.0]]) * np.pi / 30 * radius, shape),
        "Re": np.broadcast_to(1e5 * SPAN + 3e4, shape),
        "rotor_radius": RADIUS,
        "hub_radius": HUB,
    }
    component = PhiComp(
        num_nodes=2,
        num_radial=NUM_RADIAL,
        num_blades=2,
        polar=naca_4412,
        tip_loss=True,
        rotational_augmentation=True,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        check_component_partials(component, inputs, atol=1e-9, rtol=1e-8)


def test_compiled_option_runs_the_numpy_code_with_the_same_results(naca_4412):
    """The compiled kernels do not hold the correction: with it, compiled=True runs numpy, and the
    results equal those of compiled=False."""
    results = []
    for compiled in (True, False):
        problem = om.Problem(reports=False)
        problem.model.add_subsystem(
            "bem",
            BEMGroup(num_nodes=1, num_radial=NUM_RADIAL, num_blades=2, airfoil=naca_4412, fused=True,
                     rotational_augmentation=True, compiled=compiled),
            promotes=["*"],
        )  # fmt: skip
        problem.setup()
        problem.set_val("rotor_radius", RADIUS)
        problem.set_val("hub_radius", HUB)
        problem.set_val("chord", CHORD)
        problem.set_val("twist", TWIST)
        problem.set_val("rpm", 6000.0)
        problem.set_val("Vx", 5.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            problem.run_model()
        assert problem.model.bem.rotor._station_residual.compiled_tables is None
        results.append(problem.get_val("thrust")[0])
    assert results[0] == results[1]


def test_a_failed_node_is_nan_with_zero_partial_rows_in_the_component(naca_4412):
    shape = (2, NUM_RADIAL)
    inputs = {
        "Cl_2d": np.full(shape, 0.8),
        "alpha": np.full(shape, 0.2),
        "phi": np.vstack([np.full(NUM_RADIAL, np.nan), np.full(NUM_RADIAL, 0.3)]),
        "Re": np.full(shape, 1e5),
        "sigma": np.full(NUM_RADIAL, 0.2),
    }
    component = RotationalAugmentationComp(
        num_nodes=2, num_radial=NUM_RADIAL, num_blades=2, polar=naca_4412, on_failure="report"
    )
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("comp", component, promotes=["*"])
    problem.setup()
    for name, value in inputs.items():
        problem.set_val(name, value)
    problem.run_model()
    cl = problem.get_val("Cl")
    assert np.all(np.isnan(cl[0])) and np.all(np.isfinite(cl[1]))
    partials = problem.check_partials(out_stream=None, method="fd")["comp"]
    for (_, wrt), entry in partials.items():
        rows = np.asarray(entry["J_fwd"]).reshape(2, NUM_RADIAL, -1)
        np.testing.assert_array_equal(rows[0], 0.0, err_msg=wrt)
        assert np.any(rows[1] != 0.0), wrt


def test_report_mode_fails_nodes_alike_and_computes_the_others_as_alone():
    """The unconverged case of test_node_outcomes (four iterations to 1e-10) with the correction:
    modular and fused give the same status, NaN at the failed nodes, equal values at the others,
    and those equal a model of the good nodes alone."""
    from tests.bem.test_node_outcomes import NOT_CONVERGED_CASE, OUTPUTS, rotor_problem, run_nodes

    Vx, rpm, altitude, options = NOT_CONVERGED_CASE
    options = {**options, "rotational_augmentation": True}
    modular, fused = (
        run_nodes(rotor_problem(len(Vx), "NACA_4412", fused=form, **options), Vx, rpm, altitude)
        for form in (False, True)
    )
    status = fused.get_val("status")
    assert np.any(status != 0) and np.any(status == 0), status
    np.testing.assert_array_equal(modular.get_val("status"), status)
    good = status == 0
    alone = run_nodes(
        rotor_problem(int(good.sum()), "NACA_4412", **options), Vx[good], rpm[good], altitude[good]
    )
    for name in OUTPUTS:
        for problem in (modular, fused):
            assert np.isnan(problem.get_val(name)[~good]).all(), name
        np.testing.assert_allclose(
            modular.get_val(name)[good], fused.get_val(name)[good], rtol=1e-12, err_msg=name
        )
        np.testing.assert_allclose(fused.get_val(name)[good], alone.get_val(name), rtol=1e-12, err_msg=name)


def test_the_residual_takes_stations_of_any_shape_with_one_polar(naca_4412):
    """With one polar for the whole blade the correction needs no radial axis: R on flat station
    arrays (an independent scan's) equals R on the same stations laid out as one node."""
    from rotor_mdo.bem.station_residual import StationResidual, Stations

    residual = StationResidual(naca_4412, 2, True, False, compiled=False, rotational_augmentation=True)
    radius = HUB + (RADIUS - HUB) * SPAN
    values = (
        2 * CHORD / (2 * np.pi * radius),
        TWIST,
        radius,
        np.full(NUM_RADIAL, 3.0),
        500.0 * radius,
        1e5 + 0 * SPAN,
    )
    phi = np.linspace(0.05, 0.6, NUM_RADIAL)
    flat = residual.residual(phi, Stations(*values), (RADIUS, HUB))
    laid_out = residual.residual(phi[None, :], Stations(*(v[None, :] for v in values)), (RADIUS, HUB))
    np.testing.assert_array_equal(flat, laid_out[0])
    assert np.all(np.isfinite(flat))
