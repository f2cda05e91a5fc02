"""FusedRotorComp: the whole BEM analysis, from the air to the performance, in one component."""

import contextlib

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.spanwise_polar import add_thickness_input, has_sections
from rotor_mdo.atmosphere.atmosphere_comp import (
    AIR_OUTPUTS,
    add_air_outputs,
    add_altitude_input,
    declare_atmosphere_option,
    isa_troposphere,
)
from rotor_mdo.bem.compiled_stations import station_array
from rotor_mdo.bem.fused_analysis import Analysis, integrand_derivatives, with_loads_and_totals
from rotor_mdo.bem.fused_chain import (
    component_totals,
    declare_total_partials,
    performance_dependencies,
    performance_partials,
    rotor_total_partials,
    through_altitude,
)
from rotor_mdo.bem.fused_stations import Solution, blade_stations, check_inputs, station_values
from rotor_mdo.bem.node_outcomes import add_status_output, invalid_nodes, no_flow_nodes, solve_reporting
from rotor_mdo.bem.performance_comp import OUTPUTS as PERFORMANCE_OUTPUTS
from rotor_mdo.bem.performance_comp import check_rotor_totals, performance_metrics
from rotor_mdo.bem.rotor_integration_comp import ROTOR_TOTALS, add_rotor_total_outputs, midpoint_weight
from rotor_mdo.bem.station_residual import SOLVED, StationResidual, declare_residual_options
from rotor_mdo.geometry.blade_geometry_comp import add_geometry_inputs, annulus_width, span_fractions
from rotor_mdo.inflow.inflow_comp import add_flight_condition_inputs, azimuth_sines_cosines
from rotor_mdo.utils.node_masks import node_rows, set_node_rows
from rotor_mdo.utils.shapes import along_axis, station_shape

GEOMETRY_INPUTS = ("chord", "twist", "rotor_radius", "hub_radius")


class FusedRotorComp(om.ExplicitComponent):
    """The whole BEM analysis of one rotor in one step: air, geometry, inflow, inflow-angle solve,
    polar, loads, rotor integrals and performance.

    The physics of the chain AtmosphereComp -> BladeGeometryComp -> InflowComp -> PhiComp ->
    AngleOfAttackComp -> PolarComp -> LoadsComp -> RotorIntegrationComp -> PerformanceComp, by the
    same functions, but phi is solved inside ``compute`` and enters the partials by the implicit
    function theorem, dphi/dq = -(dR/dq)/(dR/dphi) at every station (eq. 37 is one equation per
    station: exact and diagonal). One component instead of nine is what makes
    ``BEMGroup(fused=True)`` fast: OpenMDAO's cost per component and partial block in every linear
    solve, not the arithmetic, dominates the modular chain's derivatives.

    Air (``atmosphere="isa"``): the ISA troposphere at the altitude; with ``"given"`` density and
    viscosity are inputs. Geometry (eq. 32): r_i = R_hub + (i + 1/2) (R - R_hub) / N,
    sigma = B c / (2 pi r). Inflow (eq. 62): Vt = Omega r + v_y sin psi - v_z cos psi,
    Re = rho W0 c / mu, W0 = sqrt(Vx^2 + Vt^2). Totals by the midpoint rule over equal annuli,
    averaged over azimuth: X = (dr / N_a) sum dX/dr, P_axial = (dr / N_a) sum u_x dT/dr.
    Performance as PerformanceComp (Table 3 with the errata). The input checks and stations are in
    :mod:`~rotor_mdo.bem.fused_stations`, the loads at the root in
    :mod:`~rotor_mdo.bem.fused_analysis`, the chain rule in :mod:`~rotor_mdo.bem.fused_chain`.

    With ``on_failure="report"`` a node (flight condition) whose analysis fails does not raise: the
    integer output ``status`` (num_nodes,) gives every node's outcome, 0 solved, 1 no bracket of the
    inflow-angle residual holds a sign change at one of its stations, 2 the search did not converge
    there, 3 an input of the node is invalid (Vx, omega, collective_pitch, Vy, Vz not finite, omega
    not positive, the altitude outside the troposphere, density or viscosity not positive, or a
    station without flow), 4 a load is not finite at the root or T, Q, T* or P_axial is zero (a
    quotient of the performance divides by it). Every output of a failed node is NaN and its
    partials are zero; the other nodes are computed as each would be alone (the failed nodes are
    analysed with the flight condition of the first node that has not failed, then discarded:
    :func:`~rotor_mdo.bem.node_outcomes.solve_reporting`). The inputs that all nodes share (chord,
    twist, the radii) still raise an AnalysisError. ``compute_partials`` takes the status, loads
    and totals of the ``compute`` at the same inputs (:class:`~rotor_mdo.bem.fused_analysis.Analysis`).

    The station values of the last successful ``compute`` (radius, sigma, Vt, Re, phi, alpha, Cl, Cd
    and the loads; empty after a ``compute`` that raised) are kept in the dict ``station_values`` for
    plots and reports; they are values only, not OpenMDAO variables, so they carry no derivatives
    (use the modular BEMGroup to connect them).

    Inputs
    ------
    chord, twist : (num_radial,), m and rad
    rotor_radius, hub_radius : scalar, m
    collective_pitch : (num_nodes,), rad
        Added to the twist of every station of its flight condition (default 0).
    omega : (num_nodes,), rad/s
        Rotor speed Omega (connect any angular-speed unit; BEMGroup promotes it as ``rpm``).
    Vx, Vy, Vz : (num_nodes,), m/s
        Free stream; the in-plane Vy, Vz only with ``num_azimuthal > 1``.
    altitude : (num_nodes,), m
        Geometric altitude; only with ``atmosphere="isa"``.
    density : (num_nodes,), kg/m**3
    dynamic_viscosity : (num_nodes,), Pa*s
        Inputs with ``atmosphere="given"``, outputs with ``"isa"`` (with speed_of_sound, m/s).

    Outputs
    -------
    status : (num_nodes,), int
        Discrete output, only with ``on_failure="report"``: the outcome of every node (above).
    thrust, thrust_star, torque, energy_loss, axial_momentum_power : (num_nodes,), N, N*m, W
    power, efficiency, figure_of_merit, CT, CQ, CP, advance_ratio, eta_1, eta_2, eta_3,
    CT_rotorcraft, CQ_rotorcraft : (num_nodes,)
        As PerformanceComp's (power in W, the others unitless).
    """

    def initialize(self):
        declare_residual_options(self.options, blade=True)
        declare_atmosphere_option(self.options, "given")

    def setup(self):
        opt = self.options
        nn, nr, na = opt["num_nodes"], opt["num_radial"], opt["num_azimuthal"]
        self._shape = station_shape(nn, nr, na)
        self._span_fraction = span_fractions(nr)
        self._azimuth = azimuth_sines_cosines(na) if na > 1 else None
        self._station_residual = StationResidual(
            opt["polar"],
            opt["num_blades"],
            opt["tip_loss"],
            opt["hub_loss"],
            opt["compiled"],
            opt["rotational_augmentation"],
        )
        self._isa = opt["atmosphere"] == "isa"
        in_plane = ["Vy", "Vz"] if na > 1 else []
        # The flight-condition variables of the stations, and the inputs they come from.
        self._station_node_inputs = ["omega", "Vx", "density", "dynamic_viscosity", *in_plane]
        air_inputs = ["altitude"] if self._isa else ["density", "dynamic_viscosity"]
        self._node_inputs = ["omega", "Vx", *air_inputs, *in_plane]
        add_geometry_inputs(self, nr, GEOMETRY_INPUTS)
        self._geometry_inputs = list(GEOMETRY_INPUTS)
        if has_sections(opt["polar"]):
            add_thickness_input(self, opt["polar"])
            self._geometry_inputs.append("thickness")
        add_flight_condition_inputs(self, nn, ["omega", "Vx", "collective_pitch", *in_plane])
        if self._isa:
            add_altitude_input(self, nn)
            add_air_outputs(self, nn)
        else:
            add_flight_condition_inputs(self, nn, ("density", "dynamic_viscosity"))
        add_rotor_total_outputs(self, nn)
        for name, (units, desc) in PERFORMANCE_OUTPUTS.items():
            self.add_output(name, shape=(nn,), units=units, desc=desc)
        self._report = opt["on_failure"] == "report"
        if self._report:
            add_status_output(self, nn)
        self.num_residual_evaluations = 0
        self.station_values = {}
        self._memo = None

    def setup_partials(self):
        inputs = [*self._geometry_inputs, *self._node_inputs, "collective_pitch"]
        self._performance_inputs = performance_dependencies(inputs, "altitude" if self._isa else "density")
        nn, nr = self.options["num_nodes"], self.options["num_radial"]
        declared = {output: inputs for output in ROTOR_TOTALS} | self._performance_inputs
        for output, wrt in declared.items():
            declare_total_partials(self, output, wrt, nn, nr)
        self._all_partials = [(output, name) for output, wrt in declared.items() for name in wrt]
        if self._isa:
            self.declare_partials(list(AIR_OUTPUTS), "altitude", diagonal=True)
            self._all_partials += [(name, "altitude") for name in AIR_OUTPUTS]

    def _expand(self, values, axis):
        """Broadcast a (nn,) array (axis 0) or a (nr,) array (axis 1) to the station shape."""
        return along_axis(values, axis, len(self._shape))

    def _analyse(self, inputs):
        """The :class:`Analysis` at these inputs; the last real one is reused for the same inputs,
        so that compute_partials takes the status, loads and totals of the compute before it."""
        key = inputs.asarray()
        if not self.under_complex_step and self._memo is not None and np.array_equal(self._memo[0], key):
            return self._memo[1]
        if self._report:
            node_names = [*self._node_inputs, "collective_pitch"]
            invalid = invalid_nodes(inputs, node_names, self._isa)
            solution, status, inputs = solve_reporting(
                self._solve_nodes, inputs, node_names, invalid, lambda: self._station_residual.station_status
            )
        else:
            solution, status = self._solve_nodes(inputs, key)[0], np.zeros(self.options["num_nodes"], int)
        analysis = Analysis(solution, status, inputs, *(None,) * 5)
        if solution is not None:
            omega, weight = self._expand(inputs["omega"], 0), self._weight(inputs)
            with self._quiet():
                residual, report = self._station_residual, self._report
                analysis = with_loads_and_totals(analysis, residual, omega, weight, report, self.pathname)
        if not self.under_complex_step:
            analysis.make_read_only()  # shared with station_values: nobody may change it
            self._memo = (key.copy(), analysis)
        return analysis

    def _solve_nodes(self, inputs, key=None):
        """The :class:`Solution` of the analysis at ``inputs`` and, with ``on_failure="report"``,
        the nodes with a station without flow (the solve then left out); stations without flow or
        root do not raise there."""
        if self._report:
            key = np.concatenate([np.ravel(value) for value in inputs.values()])
        sections = "thickness" in self._geometry_inputs
        check_inputs(self, inputs, key, self.options["hub_loss"], not self._isa, sections)
        if sections:
            self._station_residual.use_thickness(inputs["thickness"])
        if self._isa:
            air = isa_troposphere(inputs["altitude"], self)
            density, viscosity = air.density, air.dynamic_viscosity
        else:
            air, density, viscosity = None, inputs["density"], inputs["dynamic_viscosity"]
        opt = self.options
        layout = (self._span_fraction, self._azimuth, opt["num_blades"], self._shape)
        stations = blade_stations(self.pathname, inputs, density, viscosity, *layout, self._report)
        radii = (
            (inputs["rotor_radius"][0], inputs["hub_radius"][0]) if self._station_residual.uses_loss else None
        )
        kernel_input = None
        if self._station_residual.compiled_tables is not None and not self.under_complex_step:
            kernel_input = station_array(stations, self._expand(density, 0), self._expand(inputs["omega"], 0))
        no_flow = no_flow_nodes(stations) if self._report else None
        if no_flow is not None and np.any(no_flow):  # the caller solves again with a donor there
            return None, no_flow
        search = (opt["tolerance"], opt["max_iterations"], self.pathname, self.under_complex_step)
        phi, self.num_residual_evaluations = self._station_residual.solve(
            stations, radii, *search, kernel_input, self._report
        )
        return Solution(phi, stations, radii, density, viscosity, air, kernel_input), None

    def _weight(self, inputs):
        """dr / N_a, the midpoint-rule weight of every station (m)."""
        dr = annulus_width(inputs["rotor_radius"][0], inputs["hub_radius"][0], self.options["num_radial"])
        return midpoint_weight(dr, self.options["num_azimuthal"])

    def _performance(self, inputs, totals, density, with_partials):
        """PerformanceComp's outputs (and partials) from the rotor totals (5, num_nodes)."""
        thrust, torque, thrust_star, _, axial_power = totals
        check_rotor_totals(self.pathname, thrust, torque, thrust_star, axial_power)
        flight = (inputs["Vx"], inputs["omega"], density, inputs["rotor_radius"][0])
        return performance_metrics(thrust, torque, thrust_star, axial_power, *flight, with_partials)

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        self.station_values = {}  # until this point succeeds: never the values of another point
        analysis = self._analyse(inputs)
        if self._report:
            discrete_outputs["status"] = analysis.status.copy()
        if analysis.solution is None:  # every node failed (reported)
            outputs.set_val(np.nan)
            return
        solution, failed = analysis.solution, analysis.status != SOLVED
        totals = np.where(failed, 1.0, analysis.totals)  # finite quotients at the failed nodes
        with self._quiet():
            performance = self._performance(analysis.inputs, totals, solution.density, False)[0]
        for name, value in {**dict(zip(ROTOR_TOTALS, analysis.totals, strict=True)), **performance}.items():
            outputs[name] = value
        if self._isa:
            for name in AIR_OUTPUTS:
                outputs[name] = getattr(solution.air, name)
        phi, cl, cd, loads = solution.phi, analysis.cl, analysis.cd, analysis.loads
        if np.any(failed):
            for name in outputs.keys():
                outputs[name][failed] = np.nan
            at_failed = self._expand(failed, 0)
            phi, cl, cd = (np.where(at_failed, np.nan, x) for x in (phi, cl, cd))
            loads = {k: np.where(at_failed, np.nan, v) for k, v in loads.items()}
        self.station_values = station_values(solution.stations, phi, cl, cd, loads)

    def _quiet(self):
        """No floating-point warnings from the failed nodes with ``on_failure="report"`` (their
        values are discarded); numpy's own setting otherwise."""
        return np.errstate(all="ignore") if self._report else contextlib.nullcontext()

    def compute_partials(self, inputs, partials, discrete_inputs=None):
        analysis = self._analyse(inputs)
        if analysis.solution is None:  # every node failed (reported)
            for key in self._all_partials:
                partials[key] = 0.0
            return
        with self._quiet():
            self._compute_partials(analysis, partials)

    def _compute_partials(self, analysis, partials):
        """compute_partials at the analysed inputs; the partials of the failed nodes zero."""
        solution, inputs = analysis.solution, analysis.inputs
        omega = self._expand(inputs["omega"], 0)
        totals = integrand_derivatives(self._station_residual, solution, omega, analysis.loads, self.pathname)
        density, viscosity = (self._expand(x, 0) for x in (solution.density, solution.viscosity))
        chord, span_fraction = (self._expand(x, 1) for x in (inputs["chord"], self._span_fraction))
        blade = (span_fraction, self.options["num_blades"], self._azimuth)
        by_input = component_totals(totals, solution.stations, omega, chord, density, viscosity, *blade)
        nr, na = self.options["num_radial"], self.options["num_azimuthal"]
        d_weight = midpoint_weight(annulus_width(1.0, 0.0, nr), na)  # dw/dR
        summed, _ = rotor_total_partials(
            by_input, analysis.values, self._weight(inputs), d_weight, self._station_node_inputs
        )
        # The pitch of a node shifts the twist of every station of that node.
        summed["collective_pitch"] = summed["twist"].sum(axis=2)
        failed = analysis.status != SOLVED if self._report else None
        air = solution.air
        if air is not None:
            through_altitude(summed, air)
            for name in AIR_OUTPUTS:
                partials[name, "altitude"] = node_rows(getattr(air, "d_" + name), failed)
        for k, total in enumerate(ROTOR_TOTALS):
            for name, value in summed.items():
                partials[total, name] = node_rows(value[k], failed)
        rotor_totals = analysis.totals if failed is None else np.where(failed, 1.0, analysis.totals)
        metric_partials = self._performance(inputs, rotor_totals, solution.density, True)[1]
        blocks = performance_partials(
            metric_partials, summed, self._performance_inputs, None if air is None else air.d_density
        )
        set_node_rows(partials, blocks, failed)
