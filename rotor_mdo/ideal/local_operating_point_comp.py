"""LocalOperatingPointComp: eta_2, alpha and Re of every station of the ideal rotor at its own Re."""

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.polar import Polar
from rotor_mdo.bem.node_outcomes import solve_with_donors
from rotor_mdo.bem.residual import prandtl_loss_factor
from rotor_mdo.bem.station_residual import NOT_CONVERGED, SOLVED
from rotor_mdo.ideal.ideal_condition import (
    ETA2_LOWER,
    ETA2_UPPER,
    StationLoss,
    axial_velocity,
    combine,
    condition_value,
    inflow_angle,
    solve_condition,
    station_condition,
    substitute,
)
from rotor_mdo.ideal.ideal_status_comp import (
    NO_ETA2_ROOT,
    NO_LEAST_DRAG_RATIO,
    add_component_status_output,
)
from rotor_mdo.ideal.local_reynolds import (
    best_on_loading_curve,
    drag_slope,
    drag_slope_value,
    log_chord,
    refine_crossings,
    rising_crossings,
)
from rotor_mdo.ideal.loss_slope import (
    loss_factor_partials,
    loss_radius_names,
    rotor_radii,
)
from rotor_mdo.ideal.operating_point_comp import SAMPLE_SPACING, alpha_grid
from rotor_mdo.ideal.station_partials import NODE, RADIAL, SCALAR, STATION, partial_pattern, station_values
from rotor_mdo.utils.node_masks import declare_marker_option, node_rows, nonfinite_nodes, with_donor
from rotor_mdo.utils.options import declare_loss_options, declare_num_blades, declare_station_options
from rotor_mdo.utils.variables import add_variables

STATES = ("eta_2", "alpha", "Re")
# Input kinds. Every residual declares partials with respect to every input, zero where it does not
# depend on it directly: OpenMDAO removes undeclared (output, input) pairs from its data-flow graph,
# which for coupled states would cut the dependence of, say, Re on S through eta_2.
INPUTS = {
    "axial_velocity": STATION,
    "tangential_velocity": STATION,
    "ideal_loading_constant": NODE,
    "density": NODE,
    "dynamic_viscosity": NODE,
    "radius": RADIAL,
    "rotor_radius": SCALAR,
    "hub_radius": SCALAR,
}
# The inputs of a node, with a leading num_nodes axis (the marker of a failed node, report mode).
NODE_INPUTS = (
    "axial_velocity",
    "tangential_velocity",
    "ideal_loading_constant",
    "density",
    "dynamic_viscosity",
    "alpha_start",
    "Re_start",
)
ETA_TOLERANCE = 1.0e-15  # of the bracketed search on eta_2 inside each Newton iteration
MAX_STEP_HALVINGS = 12
# The converged eta_2 and the bracketed root at the converged (alpha, Re) must agree to this.
BRANCH_TOLERANCE = 1.0e-9
# The bracketed search where Newton's method stalls: fixed-point iterations Re <- rho W0 c / mu on
# the grid (each gains a factor of the contraction, |d ln c / d ln Re|, a few tenths at most) and at
# the refined roots (to round-off); eta_2 where it has no root, only to keep the arrays finite.
GRID_ITERATIONS = 8
FIXED_POINT_ITERATIONS = 60
ETA_PLACEHOLDER = 0.75
# Short names of the functions in rotor_mdo.ideal.ideal_condition and local_reynolds -> input names.
ARGUMENT_NAMES = {
    "eta": "eta_2",
    "Vx": "axial_velocity",
    "Vt": "tangential_velocity",
    "S": "ideal_loading_constant",
}


class _NodeFailure(om.AnalysisError):
    """The AnalysisError of a failure at stations of some nodes: the mask of those ``nodes``
    (num_nodes,) and their status ``code`` go with the message (report mode catches it)."""

    def __init__(self, message, nodes, code):
        super().__init__(message)
        self.nodes = nodes
        self.code = code


class LocalSystem:
    """The three residuals of a station and their partials at given states and inputs.

    Residuals (docs/theory.md, "Ideal loading at the local Reynolds number"):

        R_eta   = psi(eta_2; Cl, Cd) / Vt^2          ideal-loading condition (55), with loss F
        R_alpha = s(alpha, Re, phi)                   d(Cd/Cl)/dalpha at constant loading
        R_Re    = ln Re - ln(rho W0 c / mu)           Re of the back-computed chord (61)

    with Cl, Cd = polar(alpha, Re), u_x (59), phi (36) and W0 = sqrt(Vx^2 + Vt^2), as the BEM's Re.
    """

    def __init__(self, polar, num_blades, tip_loss, hub_loss):
        self.polar = polar
        self.num_blades = num_blades
        self.tip_loss = tip_loss
        self.hub_loss = hub_loss

    def loss(self, radius, rotor_radius, hub_radius):
        if not (self.tip_loss or self.hub_loss):
            return None
        return StationLoss(radius, rotor_radius, hub_radius, self.num_blades, self.tip_loss, self.hub_loss)

    def eta(self, alpha, Re, Vx, Vt, S, loss):
        """eta_2 on the physical branch at (alpha, Re), and the failure mask (real inputs)."""
        evaluation = self.polar.evaluate(alpha, Re)
        eta, failed, _ = solve_condition(S, Vx, Vt, evaluation.cd / evaluation.cl, loss, ETA_TOLERANCE)
        return eta, failed

    def _loss_factor(self, phi, loss):
        if loss is None:
            return None
        return prandtl_loss_factor(
            phi,
            loss.radius,
            loss.rotor_radius,
            loss.hub_radius,
            self.num_blades,
            self.tip_loss,
            self.hub_loss,
        )

    def residuals(self, eta, alpha, Re, Vx, Vt, S, density, viscosity, radius, loss):
        """(R_eta, R_alpha, R_Re); complex-step safe where the polar is."""
        evaluation = self.polar.evaluate(alpha, Re)
        Cl, Cd = evaluation.cl, evaluation.cd
        k = Cd / Cl
        psi = condition_value(eta, Vx, Vt, k, S, loss)
        u_x, _ = axial_velocity(eta, Vx, Vt, k)
        phi, _ = inflow_angle(u_x, eta, Vt)
        factor = self._loss_factor(phi, loss)
        F = 1.0 if factor is None else factor.F
        log_c, _ = log_chord(u_x, eta, Vx, Vt, Cl, Cd, F, radius, self.num_blades)
        return (
            psi / (Vt * Vt),
            drag_slope_value(evaluation, Re, np.tan(phi)),
            np.log(Re) - np.log(density) - 0.5 * np.log(Vx * Vx + Vt * Vt) + np.log(viscosity) - log_c,
        )

    def partials(self, eta, alpha, Re, Vx, Vt, S, density, viscosity, radius, loss):
        """The residuals and, for each, a dict of partials by state and input name (real inputs)."""
        evaluation = self.polar.evaluate(alpha, Re)
        Cl, Cd = evaluation.cl, evaluation.cd
        k = Cd / Cl
        dk = {
            "alpha": (evaluation.dcd_dalpha - k * evaluation.dcl_dalpha) / Cl,
            "Re": (evaluation.dcd_dre - k * evaluation.dcl_dre) / Cl,
        }
        psi, dpsi = station_condition(eta, Vx, Vt, k, S, loss)
        dpsi = substitute(dpsi, "k", dk)
        scale = 1.0 / (Vt * Vt)
        d_eta = {name: scale * value for name, value in dpsi.items()}
        d_eta["Vt"] = d_eta["Vt"] - 2.0 * psi * scale / Vt

        u_x, du = axial_velocity(eta, Vx, Vt, k)
        du = substitute(du, "k", dk)
        phi, dphi = inflow_angle(u_x, eta, Vt)
        dphi = substitute(dphi, "u_x", du)
        tan_phi = np.tan(phi)
        slope, d_alpha = drag_slope(self.polar, alpha, Re, tan_phi)
        d_alpha = substitute(d_alpha, "tan_phi", {name: (1.0 + tan_phi**2) * v for name, v in dphi.items()})

        factor = self._loss_factor(phi, loss)
        F = 1.0 if factor is None else factor.F
        log_c, dlog_c = log_chord(u_x, eta, Vx, Vt, Cl, Cd, F, radius, self.num_blades)
        dlog_c = substitute(dlog_c, "u_x", du)
        dlog_c = substitute(dlog_c, "Cl", {"alpha": evaluation.dcl_dalpha, "Re": evaluation.dcl_dre})
        dlog_c = substitute(dlog_c, "Cd", {"alpha": evaluation.dcd_dalpha, "Re": evaluation.dcd_dre})
        if factor is None:
            del dlog_c["F"]
        else:
            dlog_c = substitute(dlog_c, "F", substitute(loss_factor_partials(factor), "phi", dphi))
        W0_squared = Vx * Vx + Vt * Vt
        direct = {
            "Re": 1.0 / Re,
            "density": -1.0 / density,
            "dynamic_viscosity": 1.0 / viscosity,
            "Vx": -Vx / W0_squared,
            "Vt": -Vt / W0_squared,
        }
        d_re = combine((1.0, direct), (-1.0, dlog_c))
        log_w0 = 0.5 * np.log(W0_squared)
        values = (psi * scale, slope, np.log(Re) - np.log(density) - log_w0 + np.log(viscosity) - log_c)
        named = [
            {ARGUMENT_NAMES.get(key, key): value for key, value in d.items()} for d in (d_eta, d_alpha, d_re)
        ]
        return values, dict(zip(STATES, named, strict=True))


def _solve(J, values, shape):
    """J^-1 r per station for residual arrays ``values``; result of shape (*shape, 3)."""
    residual = np.stack([np.ravel(np.broadcast_to(v, shape)) for v in values], axis=-1)
    return np.linalg.solve(J, residual[..., np.newaxis])[..., 0].reshape(*shape, 3)


def _jacobian(partials, shape, log_reynolds=None):
    """Per-station 3x3 Jacobian d(R_eta, R_alpha, R_Re) / d(eta_2, alpha, Re), shape (n, 3, 3).

    With ``log_reynolds`` (the Re array) the last column is per unit ln Re instead of per unit Re.
    """
    size = int(np.prod(shape))
    J = np.empty((size, 3, 3))
    for i, residual in enumerate(STATES):
        for j, state in enumerate(STATES):
            value = partials[residual].get(state, 0.0)
            if state == "Re" and log_reynolds is not None:
                value = value * log_reynolds
            J[:, i, j] = np.broadcast_to(value, shape).ravel()
    return J


class LocalOperatingPointComp(om.ImplicitComponent):
    """eta_2, alpha and Re at every station of the ideal rotor whose sections work at their own Re.

    The ideal-loading design of the paper takes one operating point, the best Cl/Cd at the
    reference section's Reynolds number, for the whole blade. Here each station's operating point
    is the optimum of the energy-loss minimisation with the Re-dependent drag: the chord the station
    needs sets its Reynolds number, Re = rho W0 c / mu, and the angle of attack is where Cd / Cl is
    least along the curve of constant loading (:mod:`rotor_mdo.ideal.local_reynolds`). Per station
    the three residuals of :class:`LocalSystem` couple (eta_2, alpha, Re), a fixed point between the
    chord, its Reynolds number and the operating point.

    ``solve_nonlinear``: from the reference section's operating point (inputs ``alpha_start``,
    ``Re_start``, which only start it), eta_2 by the bracketed search of
    :func:`rotor_mdo.ideal.ideal_condition.solve_condition`, then the least Cd/Cl on a grid along
    each station's loading curve (Cd/Cl can have several minima there), then Newton's method on
    (eta_2, alpha, ln Re) with step halving by the natural monotonicity test; the converged eta_2
    must be the bracketed root on the physical branch. Where Newton's method stalls, a bracketed
    search in alpha takes over at those stations (:meth:`_bracketed`); an ``om.AnalysisError``
    names the first station where that fails too. (Measured on the Vahana rotor with the NACA 4412
    over c_ref 0.04-0.2 m at 0.4-0.8 R, 1500-2500 rpm and 0-40 m/s, 2,700 stations: Newton's
    method stalled at 3 lightly loaded tip stations at Re near 1e5, the bracketed search solved 2;
    the third, c_ref = 0.04 m in hover at 1500 rpm with tip loss, is an AnalysisError: its
    fixed point of chord and Re runs out of the polar's data.)
    ``linearize`` forms the per-station 3x3 Jacobian analytically (the
    polar's second Re derivative by :func:`rotor_mdo.ideal.local_reynolds.reynolds_curvature`) and
    ``solve_linear`` applies its inverse in both modes, the implicit function theorem station by
    station.

    With ``on_failure="report"`` a node with a failed station does not raise: its eta_2, alpha and
    Re are NaN (the marker of a failed node) at every station, the residuals zero, the state
    Jacobian the identity and every other partial zero there, and the discrete output ``status``
    (num_nodes,) is 6 (no root of the ideal-loading condition at the starting point), 8 (the least
    Cd/Cl at a station's loading at the edge of, or nowhere in, the polar's data) or 2 (the
    bracketed search did not converge), 0 elsewhere; a node with a non-finite input (failed
    upstream) is NaN with status 0. The nodes are solved again without the failed ones (their
    inputs those of the first good node, the result discarded), so the other nodes are as alone.

    Inputs
    ------
    axial_velocity, tangential_velocity : (num_nodes, num_radial), m/s
        Vx and Vt without induction.
    ideal_loading_constant : (num_nodes,), m/s
        S (with the loss factor when tip or hub loss is on).
    density, dynamic_viscosity : (num_nodes,), kg/m**3 and Pa*s
    radius : (num_radial,), m
    rotor_radius, hub_radius : scalar, m
        R with tip loss, R_hub with hub loss.
    alpha_start, Re_start : (num_nodes,), rad and unitless
        Starting point of the Newton iteration (no derivatives: the solution does not depend on it).

    Outputs
    -------
    eta_2 : (num_nodes, num_radial), unitless
    alpha : (num_nodes, num_radial), rad
    Re : (num_nodes, num_radial), unitless
        Chord Reynolds number rho W0 c / mu of the back-computed blade.
    """

    def initialize(self):
        declare_station_options(self.options, azimuthal=False)
        declare_num_blades(self.options, default=None)
        self.options.declare("polar", types=Polar, recordable=False, desc="airfoil polar")
        declare_loss_options(self.options)
        declare_marker_option(self.options)
        self.options.declare(
            "tolerance",
            types=float,
            default=1e-12,
            lower=0.0,
            desc="tolerance of the Newton iteration on alpha (rad) and ln Re",
        )
        self.options.declare(
            "max_iterations", types=int, default=50, lower=1, desc="iteration cap of the Newton iteration"
        )

    def _shape(self):
        return (self.options["num_nodes"], self.options["num_radial"])

    def _input_names(self):
        radii = loss_radius_names(self.options["tip_loss"], self.options["hub_loss"])
        return [name for name, kind in INPUTS.items() if kind != SCALAR or name in radii]

    def setup(self):
        opt = self.options
        shape = self._shape()
        nn, nr = shape
        self.local_system = LocalSystem(opt["polar"], opt["num_blades"], opt["tip_loss"], opt["hub_loss"])
        add_variables(self, shape, ("axial_velocity", "tangential_velocity"))
        add_variables(self, (nn,), ("ideal_loading_constant", "density", "dynamic_viscosity"))
        add_variables(self, (nr,), ["radius"])
        add_variables(self, 1, loss_radius_names(opt["tip_loss"], opt["hub_loss"]))
        self.add_input(
            "alpha_start", val=0.1, shape=(nn,), units="rad", desc="start of the Newton iteration in alpha"
        )
        self.add_input(
            "Re_start", val=1.0e6, shape=(nn,), units="unitless", desc="start of the Newton iteration in Re"
        )
        add_variables(self, shape, ["eta_2"], "output", lower=ETA2_LOWER, upper=ETA2_UPPER)
        add_variables(self, shape, ["alpha"], "output")
        add_variables(self, shape, ["Re"], "output", lower=0.0)
        self._report = opt["on_failure"] == "report"
        if self._report:
            desc = (
                "outcome of every node: 0 solved (or failed upstream), 2 not converged, 6 no root of "
                "eta_2, 8 no minimum of Cd/Cl at a station's loading within the polar's data"
            )
            add_component_status_output(self, nn, desc)

    def setup_partials(self):
        shape = self._shape()
        rows, cols = partial_pattern(shape, STATION)
        self.declare_partials(list(STATES), list(STATES), rows=rows, cols=cols)
        for name in self._input_names():
            rows, cols = partial_pattern(shape, INPUTS[name])
            self.declare_partials(list(STATES), name, rows=rows, cols=cols)

    def _arguments(self, inputs):
        column = (slice(None), np.newaxis)
        opt = self.options
        rotor_radius, hub_radius = rotor_radii(inputs, opt["tip_loss"], opt["hub_loss"])
        radius = inputs["radius"][np.newaxis, :]
        return (
            inputs["axial_velocity"],
            inputs["tangential_velocity"],
            inputs["ideal_loading_constant"][column],
            inputs["density"][column],
            inputs["dynamic_viscosity"][column],
            radius,
            self.local_system.loss(radius, rotor_radius, hub_radius),
        )

    def _failed_nodes(self, inputs, outputs):
        """The nodes with a non-finite input or state (``on_failure="report"``; else None)."""
        if not self._report:
            return None
        arrays = [inputs[name] for name in NODE_INPUTS] + [outputs[name] for name in STATES]
        return nonfinite_nodes(self.options["num_nodes"], *arrays)

    def _with_donor(self, inputs, outputs, failed):
        """Inputs and states with those of the ``failed`` nodes the first good node's (None where
        every node has failed)."""
        if failed is None or not np.any(failed):
            return inputs, outputs
        values = with_donor(inputs, NODE_INPUTS, failed)
        if values is None:
            return None, None
        return values, with_donor(outputs, STATES, failed)

    def apply_nonlinear(self, inputs, outputs, residuals, discrete_inputs=None, discrete_outputs=None):
        failed = self._failed_nodes(inputs, outputs)
        inputs, outputs = self._with_donor(inputs, outputs, failed)
        if inputs is None:  # every node has failed
            for name in STATES:
                residuals[name] = 0.0
            return
        states = [outputs[name] for name in STATES]
        values = self.local_system.residuals(*states, *self._arguments(inputs))
        for name, value in zip(STATES, values, strict=True):
            if failed is not None:
                value = np.where(failed[:, np.newaxis], 0.0, value)
            residuals[name] = value

    def _fail(self, message, mask, alpha, Re, Vx, Vt, code):
        node, station = (int(i) for i in np.argwhere(mask)[0])
        raise _NodeFailure(
            f"{self.pathname}: {message} at {np.count_nonzero(mask)} stations, first at (node, station) "
            f"= ({node}, {station}): Vx = {Vx[node, station]:.6g} m/s, Vt = {Vt[node, station]:.6g} m/s, "
            f"alpha = {np.degrees(alpha[node, station]):.6g} deg, Re = {Re[node, station]:.6g}",
            np.any(mask, axis=1),
            code,
        )

    def _start(self, inputs, arguments):
        """Starting states: eta_2 at the reference operating point, then the least Cd/Cl on the grid
        along each station's constant-loading curve, and eta_2 there again."""
        shape = self._shape()
        Vx, Vt, S, density, viscosity, radius, loss = arguments
        system = self.local_system
        alpha = np.array(np.broadcast_to(inputs["alpha_start"][:, np.newaxis], shape))
        reference_re = np.broadcast_to(inputs["Re_start"][:, np.newaxis], shape)
        eta, failed = system.eta(alpha, reference_re, Vx, Vt, S, loss)
        if np.any(failed):
            self._fail(
                "no root of the ideal-loading condition at the starting point",
                failed,
                alpha,
                reference_re,
                Vx,
                Vt,
                NO_ETA2_ROOT,
            )
        # The Re of the chord this loading needs at the reference operating point (R_Re = 0 there),
        # and the least Cd/Cl along the constant-loading curve through it: a start near the optimum.
        values = system.residuals(eta, alpha, reference_re, *arguments)
        Re = reference_re * np.exp(-values[2])
        evaluation = self.options["polar"].evaluate(alpha, reference_re)
        u_x, _ = axial_velocity(eta, Vx, Vt, evaluation.cd / evaluation.cl)
        alpha, Re, at_edge = best_on_loading_curve(
            self.options["polar"], alpha, Re, u_x / (eta * Vt), SAMPLE_SPACING
        )
        if np.any(at_edge):
            self._fail(
                "the least Cd/Cl at the station's loading lies at the edge of the polar's data",
                at_edge,
                alpha,
                Re,
                Vx,
                Vt,
                NO_LEAST_DRAG_RATIO,
            )
        eta, failed = system.eta(alpha, Re, Vx, Vt, S, loss)
        if np.any(failed):
            self._fail(
                "no root of the ideal-loading condition at the starting point",
                failed,
                alpha,
                Re,
                Vx,
                Vt,
                NO_ETA2_ROOT,
            )
        return eta, alpha, Re

    def _newton(self, eta, alpha, Re, arguments):
        """Newton's method on (eta_2, alpha, ln Re) with step halving by the natural monotonicity
        test; the states and the mask of the stations where it stalls or does not converge."""
        shape = self._shape()
        system = self.local_system
        log_re = np.log(Re)
        low, high = self.options["polar"].alpha_range
        tolerance = self.options["tolerance"]
        stalled = np.zeros(shape, dtype=bool)
        size = np.full(shape, np.inf)
        for _ in range(self.options["max_iterations"]):
            values, partials = system.partials(eta, alpha, np.exp(log_re), *arguments)
            J = _jacobian(partials, shape, log_reynolds=np.exp(log_re))
            with np.errstate(all="ignore"):
                step = -_solve(J, values, shape)
            stalled |= ~np.all(np.isfinite(step), axis=-1)
            step = np.where(stalled[..., np.newaxis], 0.0, step)
            size = np.max(np.abs(step), axis=-1)
            if np.all(size <= tolerance):
                eta, alpha, log_re = (x + step[..., i] for i, x in enumerate((eta, alpha, log_re)))
                return eta, alpha, np.exp(log_re), stalled
            t = np.ones(shape)
            accepted = size <= tolerance
            new = [x + step[..., i] * accepted for i, x in enumerate((eta, alpha, log_re))]
            for _ in range(MAX_STEP_HALVINGS):
                trial = [x + t * step[..., i] for i, x in enumerate((eta, alpha, log_re))]
                valid = (
                    (trial[0] > ETA2_LOWER) & (trial[0] < ETA2_UPPER) & (trial[1] >= low) & (trial[1] <= high)
                )
                trial = [np.where(valid, x, y) for x, y in zip(trial, (eta, alpha, log_re), strict=True)]
                with np.errstate(all="ignore"):
                    trial_values = system.residuals(trial[0], trial[1], np.exp(trial[2]), *arguments)
                    simplified = -_solve(J, trial_values, shape)
                trial_size = np.max(np.abs(simplified), axis=-1)
                good = valid & np.isfinite(trial_size) & (trial_size <= (1.0 - 0.5 * t) * size)
                newly = good & ~accepted
                new = [np.where(newly, x, y) for x, y in zip(trial, new, strict=True)]
                accepted |= good
                if np.all(accepted):
                    break
                t = np.where(accepted, t, 0.5 * t)
            stalled |= ~accepted
            eta, alpha, log_re = new
        return eta, alpha, np.exp(log_re), stalled | (size > tolerance)

    def _subset(self, arguments, index, column=False):
        """The station arguments at the flat station ``index`` (1-D; as columns with ``column``)."""
        shape = self._shape()
        *values, loss = arguments
        values = [np.broadcast_to(x, shape).ravel()[index] for x in values]
        if column:
            values = [x[:, np.newaxis] for x in values]
        if loss is not None:
            loss = loss._replace(radius=values[5])
        return (*values, loss)

    def _follow(self, alpha, log_re, subset, iterations):
        """(eta_2, ln Re, R_alpha) at ``alpha`` by the fixed point Re <- rho W0 c / mu with eta_2
        bracketed at every step; NaN where eta_2 has no root."""
        system = self.local_system
        Vx, Vt, S, _, _, _, loss = subset
        for _ in range(iterations):
            eta, failed = system.eta(alpha, np.exp(log_re), Vx, Vt, S, loss)
            eta = np.where(failed, ETA_PLACEHOLDER, eta)
            with np.errstate(all="ignore"):
                values = system.residuals(eta, alpha, np.exp(log_re), *subset)
            # No loading (or no positive chord) at this alpha: not a candidate.
            failed |= ~np.isfinite(values[2])
            log_re = np.where(failed, log_re, log_re - values[2])
        return np.where(failed, np.nan, eta), log_re, np.where(failed, np.nan, values[1])

    def _bracketed(self, index, Re, arguments):
        """The states at the flat station ``index`` by a bracketed search in alpha, where Newton's
        method stalls (a polar whose Cd/Cl has several minima along a loading curve, at low Re).

        At each alpha, (eta_2, Re) follow by a fixed-point iteration that contracts (the chord
        depends on Re only through Cl and Cd); R_alpha is sampled over the polar's data and its
        rises through zero are refined by Chandrupatla's method; the root kept is the least Cd/Cl
        along its own loading curve, then the least Cd/Cl, as at the reference section.
        """
        polar = self.options["polar"]
        low, high = polar.alpha_range
        grid = alpha_grid(low, high)
        alphas = np.broadcast_to(grid, (index.size, grid.size))
        start = np.broadcast_to(np.log(np.ravel(Re)[index])[:, np.newaxis], alphas.shape)
        _, grid_log_re, slopes = self._follow(
            alphas, start, self._subset(arguments, index, True), GRID_ITERATIONS
        )
        station, k, missing = rising_crossings(slopes)
        Vx, Vt = (np.ravel(np.broadcast_to(x, self._shape()))[index] for x in arguments[:2])
        self._raise_at_first(
            missing,
            index,
            Vx,
            Vt,
            "no minimum of Cd/Cl found within the polar's data (no angle of attack sampled gives a loaded "
            "station whose chord works at its own Re) at the loading of",
            NO_LEAST_DRAG_RATIO,
        )
        subset = self._subset(arguments, index[station])
        log_re = 0.5 * (grid_log_re[station, k] + grid_log_re[station, k + 1])
        result = refine_crossings(
            lambda a: self._follow(a, log_re, subset, FIXED_POINT_ITERATIONS)[2],
            grid,
            slopes,
            station,
            k,
            self.options["tolerance"],
            self.options["max_iterations"],
        )
        alpha = result.root
        eta, log_re, slope = self._follow(alpha, log_re, subset, FIXED_POINT_ITERATIONS)
        evaluation = polar.evaluate(alpha, np.exp(log_re))
        with np.errstate(invalid="ignore"):
            u_x, _ = axial_velocity(eta, subset[0], subset[1], evaluation.cd / evaluation.cl)
            best, _, _ = best_on_loading_curve(
                polar, alpha, np.exp(log_re), u_x / (eta * subset[1]), SAMPLE_SPACING
            )
        # Rank: not converged last, then not the least Cd/Cl on its own curve, then by Cd/Cl.
        rank = evaluation.cd / evaluation.cl + np.where(np.abs(best - alpha) <= SAMPLE_SPACING, 0.0, 1.0)
        rank = np.where(result.converged & np.isfinite(slope), rank, np.inf)
        chosen = np.full(index.size, -1)
        for j in np.argsort(rank)[::-1]:
            chosen[station[j]] = j
        unsolved = ~np.isfinite(rank[chosen])
        self._raise_at_first(
            unsolved, index, Vx, Vt, "the bracketed search for alpha did not converge at", NOT_CONVERGED
        )
        return eta[chosen], alpha[chosen], np.exp(log_re[chosen])

    def _raise_at_first(self, failed, index, Vx, Vt, problem, code):
        """An AnalysisError naming the first station where ``failed`` (over the flat stations
        ``index``, with their Vx and Vt in m/s), after the words ``problem``, with the status
        ``code`` of every node with such a station; nothing if none failed."""
        if not np.any(failed):
            return
        first = int(np.flatnonzero(failed)[0])
        node, radial = np.unravel_index(index[first], self._shape())
        nodes = np.zeros(self.options["num_nodes"], dtype=bool)
        nodes[np.unravel_index(index[failed], self._shape())[0]] = True
        raise _NodeFailure(
            f"{self.pathname}: {problem} (node, station) = ({node}, {radial}): Vx = {Vx[first]:.6g} m/s, "
            f"Vt = {Vt[first]:.6g} m/s",
            nodes,
            code,
        )

    def _solve_real(self, inputs):
        """Newton's method from the start of :meth:`_start`; a bracketed search where it stalls."""
        arguments = self._arguments(inputs)
        Vx, Vt, S, _, _, _, loss = arguments
        system = self.local_system
        eta, alpha, Re = self._start(inputs, arguments)
        eta, alpha, Re, unsolved = self._newton(eta, alpha, Re, arguments)
        # The root must be the one on the physical branch (eta* < eta_2 < 1) of its bracket.
        with np.errstate(all="ignore"):
            bracketed, failed = system.eta(alpha, Re, Vx, Vt, S, loss)
        unsolved |= failed | ~(np.abs(bracketed - eta) <= BRANCH_TOLERANCE)
        if np.any(unsolved):
            index = np.flatnonzero(unsolved)
            eta, alpha, Re = (np.array(x, dtype=float) for x in (eta, alpha, Re))
            eta.ravel()[index], alpha.ravel()[index], Re.ravel()[index] = self._bracketed(
                index, Re, arguments
            )
        return eta, alpha, Re

    def _solve_reporting(self, real_inputs):
        """The states with the failed nodes' inputs those of the first good node (each failure found
        adds its nodes and solves again: :func:`~rotor_mdo.bem.node_outcomes.solve_with_donors`),
        the status of every node and the mask of failed ones; states None where every node has
        failed."""

        def solve(values):
            try:
                return self._solve_real(values), None, SOLVED
            except _NodeFailure as failure:
                return None, failure.nodes, failure.code

        nn = self.options["num_nodes"]
        failed = nonfinite_nodes(nn, *(real_inputs[name] for name in NODE_INPUTS))
        states, status, failed, _ = solve_with_donors(
            solve, real_inputs, NODE_INPUTS, failed, np.full(nn, SOLVED)
        )
        return states, status, failed

    def solve_nonlinear(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        real_inputs = {name: np.real(inputs[name]) for name in inputs}
        failed = None
        if self._report:
            states, status, failed = self._solve_reporting(real_inputs)
            discrete_outputs["status"] = status
            if states is None:
                for name in STATES:
                    outputs[name] = np.nan
                return
            eta, alpha, Re = states
            if np.any(failed):
                real_inputs = with_donor(real_inputs, NODE_INPUTS, failed)
                inputs = with_donor(inputs, NODE_INPUTS, failed)
        else:
            eta, alpha, Re = self._solve_real(real_inputs)
        if any(np.iscomplexobj(inputs[name]) for name in inputs):
            # Under complex step: one Newton step from the real solution carries the perturbation.
            shape = self._shape()
            _, partials = self.local_system.partials(eta, alpha, Re, *self._arguments(real_inputs))
            J = _jacobian(partials, shape)
            values = self.local_system.residuals(eta, alpha, Re, *self._arguments(inputs))
            step = -_solve(J, values, shape)
            eta, alpha, Re = eta + step[..., 0], alpha + step[..., 1], Re + step[..., 2]
        for name, value in zip(STATES, (eta, alpha, Re), strict=True):
            outputs[name] = value if failed is None else np.where(failed[:, np.newaxis], np.nan, value)

    def linearize(self, inputs, outputs, partials, discrete_inputs=None, discrete_outputs=None):
        shape = self._shape()
        failed = self._failed_nodes(inputs, outputs)
        inputs, outputs = self._with_donor(inputs, outputs, failed)
        if inputs is None:  # every node has failed: the identity, nothing else
            for residual in STATES:
                for name in (*STATES, *self._input_names()):
                    partials[residual, name] = 1.0 if name == residual else 0.0
            self._inverse = np.broadcast_to(np.eye(3), (int(np.prod(shape)), 3, 3))
            return
        states = [outputs[name] for name in STATES]
        _, derivatives = self.local_system.partials(*states, *self._arguments(inputs))
        if failed is not None and np.any(failed):
            # At a failed node (report mode): the state Jacobian the identity, every other partial zero.
            stations = np.broadcast_to(failed[:, np.newaxis], shape)
            for residual in STATES:
                d = derivatives[residual]
                for name in (*STATES, *self._input_names()):
                    value = station_values(d.get(name, 0.0), shape)
                    if name in STATES:
                        value = np.where(stations.ravel(), 1.0 if name == residual else 0.0, value)
                    else:
                        value = node_rows(value, failed)
                    d[name] = value.reshape(shape)
        for residual in STATES:
            for name in STATES:
                partials[residual, name] = station_values(derivatives[residual].get(name, 0.0), shape)
        for name in self._input_names():
            for residual in STATES:
                partials[residual, name] = station_values(derivatives[residual].get(name, 0.0), shape)
        J = _jacobian(derivatives, shape)
        self._inverse = np.linalg.inv(J)

    def solve_linear(self, d_outputs, d_residuals, mode):
        if mode == "fwd":
            rhs = np.stack([d_residuals[name].ravel() for name in STATES], axis=-1)
            solution = np.einsum("nij,nj->ni", self._inverse, rhs)
            for i, name in enumerate(STATES):
                d_outputs[name] = solution[:, i].reshape(self._shape())
        else:
            rhs = np.stack([d_outputs[name].ravel() for name in STATES], axis=-1)
            solution = np.einsum("nji,nj->ni", self._inverse, rhs)
            for i, name in enumerate(STATES):
                d_residuals[name] = solution[:, i].reshape(self._shape())
