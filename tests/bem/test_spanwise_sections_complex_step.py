"""Complex step through BEMGroup with spanwise sections (no rotational augmentation): the analytic
totals, fused and modular, forward and reverse, against check_totals(method='cs') for every
(of, wrt) pair, the thickness ratios included; the compiled station kernels (real only) never see
a complex number on the way; PolarComp's partials with sections against complex step."""

import warnings

import numpy as np
import openmdao.api as om
import pytest
from numpy.exceptions import ComplexWarning

from rotor_mdo.airfoil.polar_comp import PolarComp
from rotor_mdo.airfoil.spanwise_polar import SpanwisePolar
from rotor_mdo.bem import fused_analysis, station_residual
from rotor_mdo.bem.bem_group import BEMGroup
from rotor_mdo.geometry.blade_geometry_comp import span_fractions
from tests.bem.bem_cases import HUB_RADIUS, NUM_RADIAL, ROTOR_RADIUS, RPM, flight_speeds
from tests.helpers import assert_totals_match, check_component_partials

ADVANCE_RATIOS = (0.0, 0.35, 0.6)
# Thin air (Re below the families' data inboard), sea-level air and warm water (Re above the data
# outboard), kg/m^3 and Pa s.
DENSITY = np.array([0.05, 1.225, 996.0])
VISCOSITY = np.array([1.8e-5, 1.79e-5, 8.0e-4])  # the water at 30 C
OF = ["thrust", "torque", "power", "efficiency", "CT", "CP"]
WRT = ["thickness", "chord", "twist", "rpm", "Vx", "rotor_radius", "hub_radius", "collective_pitch"]
WRT += ["density", "dynamic_viscosity"]


@pytest.fixture(scope="module")
def sections(thin_electric_families):
    """E63 at the root blending into NACA 4412; thickness ratios beyond the members at both ends."""
    members = np.concatenate([family.thickness for family in thin_electric_families.values()])
    thickness = np.linspace(members.max() + 0.03, members.min() - 0.01, NUM_RADIAL)
    return SpanwisePolar.from_transition(
        thin_electric_families, span_fractions(NUM_RADIAL), "E63", "NACA_4412", 0.3, 0.6, thickness
    )


def build(polar, fused, mode):
    problem = om.Problem(reports=False)
    group = BEMGroup(
        num_nodes=len(ADVANCE_RATIOS),
        num_radial=NUM_RADIAL,
        num_blades=3,
        airfoil=polar,
        fused=fused,
        tip_loss=True,
        hub_loss=True,
        atmosphere="given",
    )
    problem.model.add_subsystem("bem", group, promotes=["*"])
    problem.setup(mode=mode, force_alloc_complex=True)
    problem.set_val("rotor_radius", ROTOR_RADIUS, units="m")
    problem.set_val("hub_radius", HUB_RADIUS, units="m")
    problem.set_val("chord", np.linspace(0.12, 0.06, NUM_RADIAL), units="m")
    problem.set_val("twist", np.linspace(30.0, 12.0, NUM_RADIAL), units="deg")
    problem.set_val("rpm", np.full(len(ADVANCE_RATIOS), RPM), units="rpm")
    problem.set_val("Vx", flight_speeds(ADVANCE_RATIOS), units="m/s")
    problem.set_val("density", DENSITY, units="kg/m**3")
    problem.set_val("dynamic_viscosity", VISCOSITY, units="Pa*s")
    return problem


def test_the_case_reaches_beyond_the_reynolds_data_and_past_stall(sections):
    problem = build(sections, False, "fwd")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # Re beyond the data
        problem.run_model()
    reynolds, alpha = problem.get_val("Re"), problem.get_val("alpha")
    assert reynolds.min() < sections.re_range[0] and reynolds.max() > sections.re_range[1]
    assert np.abs(alpha).max() > sections.alpha_range[1]


class RealOnly:
    """A compiled kernel's driver, wrapped: counts its calls and fails on any complex argument."""

    def __init__(self, function):
        self.function, self.calls = function, 0

    def __call__(self, *args):
        for arg in args:
            for value in arg if isinstance(arg, tuple) else (arg,):
                assert not np.iscomplexobj(value), f"{self.function.__name__} got complex input"
        self.calls += 1
        return self.function(*args)


@pytest.mark.parametrize("mode", ["fwd", "rev"])
@pytest.mark.parametrize("fused", [True, False], ids=["fused", "modular"])
def test_totals_match_complex_step(sections, fused, mode, monkeypatch):
    solve = RealOnly(station_residual.solve_stations)
    loads = RealOnly(fused_analysis.station_loads_and_derivatives)
    monkeypatch.setattr(station_residual, "solve_stations", solve)
    monkeypatch.setattr(fused_analysis, "station_loads_and_derivatives", loads)
    problem = build(sections, fused, mode)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # Re beyond the data
        warnings.simplefilter("error", ComplexWarning)  # no imaginary part dropped anywhere
        problem.run_model()
        data = problem.check_totals(of=OF, wrt=WRT, method="cs", out_stream=None)
    assert len(data) == len(OF) * len(WRT)
    assert_totals_match(data, atol=1e-9, rtol=1e-8)
    # The real runs went through the kernels, the complex ones did not (or the assertion above
    # in RealOnly would have failed).
    assert solve.calls > 0
    if fused:
        assert loads.calls > 0
    # The thickness partials are not trivially zero.
    for of in OF:
        assert np.abs(data[of, "thickness"]["J_fd"]).max() > 0


def test_polar_comp_partials_match_complex_step(sections):
    """PolarComp with spanwise sections: Cl and Cd in alpha, Re (beyond the data at both ends) and
    thickness (beyond the members) against check_partials(method='cs')."""
    rng = np.random.default_rng(5)
    shape = (3, NUM_RADIAL)
    low, high = np.log10(sections.re_range)
    inputs = {
        "alpha": rng.uniform(-1.0, 2.5, shape),  # negative, attached and post-stall
        "Re": 10.0 ** rng.uniform(low - 0.7, high + 0.7, shape),
        "thickness": sections.thickness * rng.uniform(0.9, 1.1, NUM_RADIAL),
    }
    component = PolarComp(num_nodes=3, num_radial=NUM_RADIAL, polar=sections)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ComplexWarning)
        problem = check_component_partials(component, inputs, atol=1e-10, rtol=1e-9)
    assert np.any(problem.get_val("Re") < sections.re_range[0])
    assert np.any(problem.get_val("Re") > sections.re_range[1])
