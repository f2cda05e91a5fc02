"""The inflow-angle residual of every station with the polar inside: solve and sensitivities.

Shared by :class:`~rotor_mdo.bem.phi_comp.PhiComp` (phi as an implicit state) and
:class:`~rotor_mdo.bem.fused_rotor_comp.FusedRotorComp` (phi solved inside an explicit component),
so that both use one implementation of the solve, its error reports and the partials of eq. (37).
"""

from typing import NamedTuple

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.polar import declare_polar_option
from rotor_mdo.bem.compiled_stations import (
    CONVERGED,
    NO_BRACKET,
    NOT_CONVERGED,
    loss_settings,
    search_settings,
    solve_stations,
    station_array,
)
from rotor_mdo.bem.phi_solver import solve_inflow_angle
from rotor_mdo.bem.residual import (
    bem_residual,
    bem_residual_and_slope,
    bem_residual_partials,
    momentum_residual_offset,
    prandtl_loss_factor,
)
from rotor_mdo.bem.rotational_augmentation import augmented_evaluation, zero_lift_table
from rotor_mdo.utils.options import (
    declare_compiled_option,
    declare_failure_option,
    declare_loss_options,
    declare_num_blades,
    declare_search_options,
    declare_station_options,
)

# The outcome of a flight condition (node) with ``on_failure="report"``: its ``status`` output.
# Station outcomes (SOLVED, NO_BRACKET, NOT_CONVERGED) are those of the compiled search.
SOLVED = CONVERGED
INVALID_INPUT = 3  # a flight-condition input not finite or out of range, or a station without flow
UNDEFINED_RESULT = 4  # a load not finite at the root, or a rotor total zero where a quotient needs it
STATUS_CODES = {
    SOLVED: "solved",
    NO_BRACKET: "no bracket of the inflow-angle residual holds a sign change",
    NOT_CONVERGED: "the bracketed search did not converge",
    INVALID_INPUT: "invalid flight-condition input",
    UNDEFINED_RESULT: "a load or a quotient of the performance is undefined",
}
# How many failing stations an error message lists.
STATIONS_LISTED = 5
# Newton steps on the complex residual after the real bracketed solve, under complex step.
COMPLEX_STEP_NEWTON_STEPS = 2


class Stations(NamedTuple):
    """The residual's inputs at every station, each broadcast to the station shape."""

    sigma: np.ndarray  # local solidity (unitless)
    twist: np.ndarray  # rad
    radius: np.ndarray  # m
    Vx: np.ndarray  # axial inflow velocity without induction (m/s)
    Vt: np.ndarray  # tangential inflow velocity without induction (m/s)
    Re: np.ndarray  # chord Reynolds number (unitless)


class ResidualSensitivities(NamedTuple):
    """Partials of R at a root: dR/dphi (through the polar and F) and dR/d(each input)."""

    phi: np.ndarray
    sigma: np.ndarray
    twist: np.ndarray
    radius: np.ndarray  # through F only (zero without loss)
    Vx: np.ndarray
    Vt: np.ndarray
    Re: np.ndarray
    rotor_radius: np.ndarray  # through F only
    hub_radius: np.ndarray  # through F only
    polar: object  # the PolarEvaluation at alpha = twist - phi
    loss: object  # the LossFactor, or None without loss
    thickness: object = None  # dR/dt where the polar's sections have a thickness ratio t, else None
    # With rotational augmentation, the LiftGeometryPartials of Cl (in sigma and the blade angle at
    # fixed alpha), else None.
    lift_geometry: object = None


def declare_residual_options(options, blade=False):
    """Declare the options of a component that solves the residual: the station shape (``blade``:
    of a whole blade, at least two radial stations), the number of blades, the polar, the loss
    factors, the tolerance and iteration cap of the search, and whether the compiled kernels run."""
    declare_station_options(options, blade=blade)
    declare_num_blades(options)
    declare_polar_option(options)
    declare_loss_options(options)
    declare_search_options(options)
    declare_compiled_option(options)
    declare_failure_option(options)
    declare_augmentation_option(options)


def declare_augmentation_option(options):
    """Declare ``rotational_augmentation``: the rotating blade's lift of
    :mod:`~rotor_mdo.bem.rotational_augmentation` instead of the 2-D polar's."""
    options.declare(
        "rotational_augmentation",
        types=bool,
        default=False,
        desc="correct the polar's lift for the rotating blade (Chaviaropoulos & Hansen 2000: stall "
        "delayed inboard, where the chord is large against the radius); runs the numpy code",
    )


def node_status(station_status):
    """The status of every node from that of its stations: NO_BRACKET where a station has no
    bracket, else NOT_CONVERGED where one did not converge, else SOLVED; (num_nodes,) int."""
    by_node = np.reshape(station_status, (np.shape(station_status)[0], -1))
    status = np.full(by_node.shape[0], SOLVED, dtype=int)
    status[(by_node == NOT_CONVERGED).any(axis=1)] = NOT_CONVERGED
    status[(by_node == NO_BRACKET).any(axis=1)] = NO_BRACKET
    return status


class StationResidual:
    """R(phi) of eq. (37) times Vt at every station, Cl and Cd from ``polar`` at twist - phi.

    Parameters
    ----------
    polar : Polar
        Airfoil polar.
    num_blades : int
        Number of blades B (enters the loss factor).
    tip_loss, hub_loss : bool
        Prandtl loss factors to apply.
    compiled : bool
        Solve with the compiled per-station kernel (:mod:`~rotor_mdo.bem.compiled_stations`) where
        the polar has :meth:`~rotor_mdo.airfoil.polar.Polar.compiled_tables` and the inputs are real;
        the vectorised numpy search otherwise (and always with False). Both take the same steps; the
        kernel avoids numpy's per-call cost.
    rotational_augmentation : bool
        Cl of the rotating blade (:mod:`~rotor_mdo.bem.rotational_augmentation`) instead of the
        polar's, about the zero-lift angle of ``polar``'s sections as given; the numpy code runs.
    """

    def __init__(self, polar, num_blades, tip_loss, hub_loss, compiled=True, rotational_augmentation=False):
        self.polar = polar
        self.base_polar = polar
        # The polar of the bracketed search, which runs on real values: :attr:`polar` but at the
        # real parts of complex-step thickness ratios (use_thickness).
        self.search_polar = polar
        # The thickness ratios ``polar`` was last bound to (use_thickness), None before.
        self.thickness = None
        self.num_blades = num_blades
        self.tip_loss = tip_loss
        self.hub_loss = hub_loss
        self.uses_loss = tip_loss or hub_loss
        # The outcome of every station in the last solve (compiled_stations' CONVERGED, NO_BRACKET or
        # NOT_CONVERGED).
        self.station_status = None
        # The polar's tables for the compiled kernels, None where the numpy code is used.
        # The sections' zero-lift angle alpha_0(Re); None without rotational augmentation (which
        # the compiled kernels do not hold).
        self.zero_lift = zero_lift_table(polar) if rotational_augmentation else None
        self.compiled = compiled and not rotational_augmentation
        self.compiled_tables = polar.compiled_tables() if self.compiled else None
        self.loss_settings = loss_settings(num_blades, tip_loss, hub_loss)

    def use_thickness(self, thickness):
        """Evaluate the sections of a :class:`~rotor_mdo.airfoil.spanwise_polar.SpanwisePolar` at the
        thickness ratios ``thickness`` (num_radial,) from now on; the sections are bound anew only
        where the thickness changed (every solve and linearisation passes it)."""
        if self.thickness is not None and np.array_equal(thickness, self.thickness):
            return
        self.polar = self.base_polar.with_thickness(thickness)
        stepped = np.iscomplexobj(thickness) and np.any(np.imag(thickness))
        self.search_polar = self.base_polar.with_thickness(np.real(thickness)) if stepped else self.polar
        self.thickness = np.array(thickness, copy=True)
        self.compiled_tables = self.polar.compiled_tables() if self.compiled else None

    def section(self, phi, stations, polar=None, subset=None):
        """The sections' coefficients and partials at alpha = twist - phi: the PolarEvaluation of
        ``polar`` (default :attr:`polar`), with rotational augmentation that of the rotating blade,
        and the :class:`~rotor_mdo.bem.rotational_augmentation.LiftGeometryPartials` of its Cl (None
        without). ``subset``: (station shape, flat indices) where ``stations`` are those stations."""
        alpha = stations.twist - phi
        evaluation = (self.polar if polar is None else polar).evaluate(alpha, stations.Re)
        if self.zero_lift is None:
            return evaluation, None
        zero_lift = self.zero_lift.at_stations(stations.Re, subset)
        return augmented_evaluation(
            evaluation, alpha, stations.sigma, stations.twist, zero_lift, self.num_blades
        )

    def loss(self, phi, stations, radii, at_wake_angle=True):
        """Prandtl loss factor and partials at the :class:`Stations` ``stations``, or None when no
        loss is applied; at the wake's convection angle (:func:`prandtl_loss_factor` with Vx and
        Vt), or with ``at_wake_angle`` False at |sin phi| (momentum theory's)."""
        if radii is None:
            return None
        velocities = (stations.Vx, stations.Vt) if at_wake_angle else (None, None)
        options = (self.num_blades, self.tip_loss, self.hub_loss)
        return prandtl_loss_factor(phi, stations.radius, radii[0], radii[1], *options, *velocities)

    def residual(self, phi, stations, radii):
        """R(phi) (m/s) at every station; ``radii`` is (R, R_hub), or None without loss."""
        if self.zero_lift is None:
            cl, cd = self.polar.coefficients(stations.twist - phi, stations.Re)
        else:
            evaluation = self.section(phi, stations)[0]
            cl, cd = evaluation.cl, evaluation.cd
        loss = self.loss(phi, stations, radii)
        return bem_residual(
            phi, cl, cd, stations.sigma, stations.Vx, stations.Vt, 1.0 if loss is None else loss.F
        )

    def residual_and_slope(self, phi, stations, radii, polar=None, subset=None):
        """R(phi) and its total derivative dR/dphi (through the polar and F), one polar call;
        ``polar`` is the Polar of these stations (default :attr:`polar`), ``subset`` as in
        :meth:`section`."""
        polar = self.section(phi, stations, polar, subset)[0]
        loss = self.loss(phi, stations, radii)
        F = 1.0 if loss is None else loss.F
        return bem_residual_and_slope(
            phi,
            polar.cl,
            polar.cd,
            -polar.dcl_dalpha,
            -polar.dcd_dalpha,
            stations.sigma,
            stations.Vx,
            stations.Vt,
            F,
            0.0 if loss is None else loss.d_phi,
        )

    def start_offset(self, phi, stations, radii):
        """The change of R and dR/dphi at ``phi`` with momentum theory's mass-flux ratio |sin phi| in
        place of Buhl's (:func:`momentum_residual_offset`, no polar call): the search's first point
        interpolates momentum theory's R from the primary bracket's lower end, phi = eps, where the
        axial induction is 1 and Buhl's curve applies for any Vx != 0 (docs/theory.md)."""
        loss = self.loss(phi, stations, radii)
        if loss is None:
            return momentum_residual_offset(phi, stations.Vx, stations.Vt)
        momentum = self.loss(phi, stations, radii, at_wake_angle=False)
        return momentum_residual_offset(
            phi, stations.Vx, stations.Vt, loss.F, loss.d_phi, momentum.F, momentum.d_phi
        )

    def solve(
        self,
        stations,
        radii,
        tolerance,
        max_iterations,
        pathname,
        complex_step=False,
        station_array=None,
        report=False,
    ):
        """phi at every station by the bracketed search of :func:`solve_inflow_angle`.

        With :attr:`compiled_tables` and real inputs, the compiled kernel takes the same steps;
        ``station_array`` is its input (:func:`~rotor_mdo.bem.compiled_stations.station_array`)
        where the caller has made it already. With ``report``, failing stations do not raise: phi
        is NaN there and :attr:`station_status` holds every station's outcome.

        Returns
        -------
        phi : ndarray
            Inflow angle (rad), station shape.
        num_evaluations : int
            Calls of the residual on the station array (bracket ends included).

        Raises
        ------
        om.AnalysisError
            Where no bracket holds a sign change or the search does not converge, naming the
            stations (node, radial, azimuthal index), Vx, Vt, r and twist.
        """
        shape = stations.Vx.shape
        # The bracketed search runs on real values (complex step is handled below).
        real_stations = Stations(*(np.real(x) for x in stations))
        real_radii = None if radii is None else tuple(np.real(x) for x in radii)
        if self.compiled_tables is not None and not complex_step:
            return self._solve_compiled(
                real_stations, real_radii, tolerance, max_iterations, pathname, station_array, report
            )
        flat = [np.ravel(x) for x in real_stations]

        def residual_fun(phi, index):
            if index is None:
                return self.residual_and_slope(phi, real_stations, real_radii, self.search_polar)
            subset = Stations(*(x[index] for x in flat))
            restricted = self.search_polar.restricted(shape, index)
            return self.residual_and_slope(phi, subset, real_radii, restricted, (shape, index))

        def start_offset(phi, index):
            return self.start_offset(phi, Stations(*(x[index] for x in flat)), real_radii)

        solution = solve_inflow_angle(
            residual_fun,
            shape,
            xtol=tolerance,
            max_iter=max_iterations,
            with_derivative=True,
            start_offset=start_offset,
        )
        status = np.where(
            solution.no_bracket, NO_BRACKET, np.where(solution.converged, CONVERGED, NOT_CONVERGED)
        )
        self.station_status = status
        if not report:
            raise_failed_stations(
                pathname, solution.no_bracket, ~solution.converged, max_iterations, real_stations
            )
        phi = np.where(status == CONVERGED, solution.phi, np.nan)
        if complex_step:
            # The bracketed search works on real parts; Newton steps on the complex residual then
            # carry the complex-step perturbation of the inputs into phi (to O(h^2) after one).
            # Only at the stations with a root (report: the others stay NaN; the polar needs finite alpha).
            solved = status == CONVERGED
            for _ in range(COMPLEX_STEP_NEWTON_STEPS):
                residual, slope = self.residual_and_slope(np.where(solved, phi, 0.0), stations, radii)
                step = np.divide(residual, slope, out=np.zeros_like(residual), where=solved)
                phi = np.where(solved, phi - step, np.nan)
        return phi, solution.num_evaluations

    def _solve_compiled(self, stations, radii, tolerance, max_iterations, pathname, array=None, report=False):
        """:meth:`solve` by the compiled kernel; ``num_evaluations`` is the most any station took."""
        if array is None:
            array = station_array(stations, None, None)
        self.polar.note_reynolds_numbers(stations.Re)
        solution = solve_stations(
            array,
            stations.Vx.shape,
            radii,
            self.compiled_tables,
            self.loss_settings,
            search_settings(tolerance, max_iterations),
        )
        status = solution.status
        self.station_status = status
        if not report:
            raise_failed_stations(
                pathname, status == NO_BRACKET, status == NOT_CONVERGED, max_iterations, stations
            )
            return solution.phi, int(solution.evaluations.max())
        return np.where(status == CONVERGED, solution.phi, np.nan), int(solution.evaluations.max())

    def sensitivities(self, phi, stations, radii, pathname, ignore=None):
        """Partials of R at ``phi`` (:class:`ResidualSensitivities`); ``ignore``: the stations whose
        partials are discarded (reported failures), not checked.

        Raises
        ------
        om.AnalysisError
            Where dR/dphi is zero (a double root), naming the stations.
        """
        polar, lift_geometry = self.section(phi, stations)
        loss = self.loss(phi, stations, radii)
        d = residual_sensitivities(phi, polar, loss, stations.sigma, stations.Vx, stations.Vt, lift_geometry)
        singular = np.real(d.phi) == 0
        if ignore is not None:
            singular &= ~ignore
        if np.any(singular):
            raise om.AnalysisError(
                station_report(pathname, "dR/dphi is zero (a double root)", singular, stations)
            )
        return d


def residual_sensitivities(phi, polar, loss, sigma, Vx, Vt, lift_geometry=None):
    """Partials of R (eq. 37 times Vt) at ``phi``: dR/dphi through the polar (alpha = twist - phi)
    and the loss factor, and dR/d(each station input).

    Parameters
    ----------
    phi : ndarray
        Inflow angle (rad).
    polar : PolarEvaluation
        The polar at alpha = twist - phi and the station Re.
    loss : LossFactor or None
        The Prandtl loss factor at the wake angle and its partials, None without loss.
    sigma, Vx, Vt : array_like
        Local solidity (unitless) and inflow velocities without induction (m/s).
    lift_geometry : LiftGeometryPartials, optional
        With rotational augmentation, dCl/dsigma and dCl/d(blade angle) at fixed alpha.

    Returns
    -------
    ResidualSensitivities
    """
    F = 1.0 if loss is None else loss.F
    d = bem_residual_partials(phi, polar.cl, polar.cd, sigma, Vx, Vt, F)
    dR_dtwist = d.Cl * polar.dcl_dalpha + d.Cd * polar.dcd_dalpha
    dR_dphi = d.phi - dR_dtwist
    dR_dsigma = d.sigma
    if lift_geometry is not None:
        dR_dsigma = dR_dsigma + d.Cl * lift_geometry.sigma
        dR_dtwist = dR_dtwist + d.Cl * lift_geometry.twist
    zero = np.zeros(np.shape(phi))
    through_F = {"radius": zero, "rotor_radius": zero, "hub_radius": zero}
    dR_dVx, dR_dVt = d.Vx, d.Vt
    if loss is not None:
        dR_dphi = dR_dphi + d.F * loss.d_phi
        through_F = {
            "radius": d.F * loss.d_radius,
            "rotor_radius": d.F * loss.d_rotor_radius,
            "hub_radius": d.F * loss.d_hub_radius,
        }
        # F at the wake angle depends on Vx and Vt where Buhl's mass flux applies.
        dR_dVx = dR_dVx + d.F * loss.d_Vx
        dR_dVt = dR_dVt + d.F * loss.d_Vt
    return ResidualSensitivities(
        phi=dR_dphi,
        sigma=dR_dsigma,
        twist=dR_dtwist,
        radius=through_F["radius"],
        Vx=dR_dVx,
        Vt=dR_dVt,
        Re=d.Cl * polar.dcl_dre + d.Cd * polar.dcd_dre,
        rotor_radius=through_F["rotor_radius"],
        hub_radius=through_F["hub_radius"],
        polar=polar,
        loss=loss,
        thickness=d.Cl * polar.dcl_dt + d.Cd * polar.dcd_dt if hasattr(polar, "dcl_dt") else None,
        lift_geometry=lift_geometry,
    )


def require_hub_for_hub_loss(component, hub_radius):
    """AnalysisError unless R_hub > 0, which the hub loss factor divides by (``component`` names the
    source)."""
    if not np.real(hub_radius) > 0:
        raise om.AnalysisError(
            f"{component.pathname}: hub loss needs hub_radius > 0, got {float(np.real(hub_radius))!r} m"
        )


def raise_failed_stations(pathname, no_bracket, not_converged, max_iterations, stations):
    """AnalysisError naming the stations without a bracket (first) or without convergence."""
    if np.any(no_bracket):
        raise om.AnalysisError(
            station_report(
                pathname, "no bracket of the inflow-angle residual holds a sign change", no_bracket, stations
            )
        )
    if np.any(not_converged):
        raise om.AnalysisError(
            station_report(
                pathname,
                f"the bracketed search did not converge in {max_iterations} iterations",
                not_converged,
                stations,
            )
        )


def station_report(pathname, problem, failed, stations):
    """An error message naming up to STATIONS_LISTED failing stations with Vx, Vt, r and twist."""
    index = np.argwhere(failed)
    lines = [f"{pathname}: {problem} at {len(index)} station(s):"]
    for station in index[:STATIONS_LISTED]:
        at = tuple(station)
        names = ("node", "radial", "azimuthal")
        where = ", ".join(f"{name} {i}" for name, i in zip(names, at, strict=False))
        lines.append(
            f"  {where}: Vx = {float(np.real(stations.Vx[at])):.6g} m/s, Vt = "
            f"{float(np.real(stations.Vt[at])):.6g} m/s, r = "
            f"{float(np.real(stations.radius[at])):.6g} m, twist = "
            f"{np.degrees(float(np.real(stations.twist[at]))):.6g} deg"
        )
    return "\n".join(lines)
