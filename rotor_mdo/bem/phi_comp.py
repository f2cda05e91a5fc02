"""PhiComp: the inflow angle at every station, from the BEM residual with the polar inside it."""

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.spanwise_polar import add_thickness_input, has_sections
from rotor_mdo.bem.node_outcomes import add_status_output, solve_reporting
from rotor_mdo.bem.station_residual import (
    SOLVED,
    StationResidual,
    Stations,
    declare_residual_options,
    require_hub_for_hub_loss,
)
from rotor_mdo.geometry.blade_geometry_comp import add_geometry_inputs
from rotor_mdo.inflow.inflow_comp import INFLOW_VARIABLES, add_flight_condition_inputs, add_inflow_variables
from rotor_mdo.utils.input_checks import require_finite, require_positive
from rotor_mdo.utils.node_masks import with_donor
from rotor_mdo.utils.shapes import along_axis, broadcast_pattern, diagonal_pattern, station_dimensions

# The station inputs of an invalid node where no node is valid (on_failure="report"): finite values
# whose results are discarded.
NO_DONOR = {"collective_pitch": 0.0, "axial_velocity": 0.0, "tangential_velocity": 1.0, "Re": 1.0}
# The inputs with a leading num_nodes axis: those a failed node takes from its donor.
NODE_INPUTS = tuple(NO_DONOR)


class PhiComp(om.ImplicitComponent):
    """Inflow angle phi solving R(phi) = 0, eq. (37) multiplied by Vt, at every station.

    R(phi) = Vt (sigma Cx - 4 F sin^2 phi) + Vx (sigma Ct + 4 F sin phi cos phi), with Cl and Cd
    evaluated inside the residual at alpha = twist + collective_pitch - phi (docs/theory.md: no feedback loop
    through a separate polar component), F the optional Prandtl tip/hub loss factor.

    ``solve_nonlinear`` is a vectorised bracketed search (Chandrupatla) over all stations at once,
    on [eps, pi/2] where the paper's theorem (section IV.B) applies and on Ning-style fallback
    brackets elsewhere (:mod:`rotor_mdo.bem.phi_solver`). Where no bracket holds a sign change, or
    the search does not converge within ``max_iterations``, it raises ``om.AnalysisError`` naming
    the station, Vx, Vt, r and twist. ``linearize`` fills the diagonal dR/dphi (polar and loss-factor
    derivatives included) and the partials with respect to the inputs; ``solve_linear`` divides by
    dR/dphi in both modes, so no Newton or direct solver is needed.

    With ``on_failure="report"`` a node (flight condition) whose solve fails does not raise: the
    integer output ``status`` (num_nodes,) gives every node's outcome, 0 solved, 1 no bracket holds a
    sign change at one of its stations, 2 the search did not converge there, 3 an input of the node
    is invalid (axial_velocity, tangential_velocity, Re or collective_pitch not finite, Re not
    positive). phi is NaN at every station of a failed node, its residual there zero and its
    partials zero (dR/dphi one); the other nodes are solved as each would be alone. sigma and twist
    still raise an AnalysisError.

    Inputs
    ------
    sigma, twist, radius : (num_radial,)
        Local solidity (unitless), twist (rad) and station radius (m).
    collective_pitch : (num_nodes,), rad
        Added to the twist of every station of its flight condition (default 0).
    axial_velocity, tangential_velocity : station shape, m/s
        Vx and Vt without induction.
    Re : station shape, unitless
        Chord Reynolds number from W0 (independent of phi).
    rotor_radius, hub_radius : scalar, m
        Only with ``tip_loss`` or ``hub_loss``.
    thickness : (num_radial,), unitless
        Section thickness ratios; only with a
        :class:`~rotor_mdo.airfoil.spanwise_polar.SpanwisePolar`.

    Outputs
    -------
    phi : station shape, rad
        Inflow angle; station shape is (nn, nr) or (nn, nr, na).
    status : (num_nodes,), int
        Discrete output, only with ``on_failure="report"``: the outcome of every node (above).
    """

    def initialize(self):
        declare_residual_options(self.options)

    def setup(self):
        nn, nr, na, shape = station_dimensions(self.options)
        self._shape = shape
        self._uses_loss = self.options["tip_loss"] or self.options["hub_loss"]
        add_geometry_inputs(self, nr, ("sigma", "twist", "radius"))
        add_inflow_variables(self, shape, INFLOW_VARIABLES)
        add_flight_condition_inputs(self, nn, ["collective_pitch"])
        if self._uses_loss:
            add_geometry_inputs(self, nr, ("rotor_radius", "hub_radius"))
        self._sections = has_sections(self.options["polar"])
        if self._sections:
            add_thickness_input(self, self.options["polar"])
        self.add_output(
            "phi",
            val=0.2,
            shape=shape,
            units="rad",
            lower=-np.pi,
            upper=np.pi,
            desc="inflow angle solving the BEM residual, eq. (37)",
        )
        self._report = self.options["on_failure"] == "report"
        if self._report:
            add_status_output(self, nn)
        self.num_residual_evaluations = 0
        self._station_residual = StationResidual(
            self.options["polar"],
            self.options["num_blades"],
            self.options["tip_loss"],
            self.options["hub_loss"],
            self.options["compiled"],
            self.options["rotational_augmentation"],
        )

    def setup_partials(self):
        shape = self._shape
        rows, _ = diagonal_pattern(shape)
        # diagonal=True: OpenMDAO applies these as elementwise products (no index gathers).
        self.declare_partials("phi", ["phi", "axial_velocity", "tangential_velocity", "Re"], diagonal=True)
        radial_rows, radial_cols = broadcast_pattern(shape, axes=(1,))
        radial_inputs = ["sigma", "twist"] + (["radius"] if self._uses_loss else [])
        radial_inputs += ["thickness"] if self._sections else []
        self.declare_partials("phi", radial_inputs, rows=radial_rows, cols=radial_cols)
        node_rows, node_cols = broadcast_pattern(shape, axes=(0,))
        self.declare_partials("phi", "collective_pitch", rows=node_rows, cols=node_cols)
        self._rotor_inputs = (["rotor_radius"] if self.options["tip_loss"] else []) + (
            ["hub_radius"] if self.options["hub_loss"] else []
        )
        if self._rotor_inputs:
            self.declare_partials("phi", self._rotor_inputs, rows=rows, cols=np.zeros_like(rows))

    def _expand(self, radial_values):
        return along_axis(radial_values, 1, len(self._shape))

    def _invalid_nodes(self, inputs):
        """True at the nodes whose own inputs have no solve (``on_failure="report"``)."""
        nn = self.options["num_nodes"]
        station = [
            np.real(inputs[name]).reshape(nn, -1) for name in ("axial_velocity", "tangential_velocity")
        ]
        Re = np.real(inputs["Re"]).reshape(nn, -1)
        pitch = np.real(inputs["collective_pitch"])
        with np.errstate(invalid="ignore"):
            valid = np.isfinite(station[0]).all(axis=1) & np.isfinite(station[1]).all(axis=1)
            valid &= (np.isfinite(Re) & (Re > 0)).all(axis=1) & np.isfinite(pitch)
        return ~valid

    def _station_inputs(self, inputs, failed=None):
        """Inputs broadcast to the station shape (:class:`Stations`) after the checks of the shared
        inputs; with the nodes ``failed`` (``on_failure="report"``) carrying the station inputs of
        the first node that has not failed (:func:`~rotor_mdo.bem.node_outcomes.with_donor`)."""
        self._check_shared_inputs(inputs)
        if failed is None:
            require_finite(self, "collective_pitch", inputs["collective_pitch"])
            require_finite(self, "axial_velocity", inputs["axial_velocity"])
            require_finite(self, "tangential_velocity", inputs["tangential_velocity"])
            require_positive(self, "Re", inputs["Re"], "")
        elif np.any(failed):
            inputs = with_donor(inputs, NODE_INPUTS, failed, NO_DONOR)
        return self._stations(inputs)

    def _check_shared_inputs(self, inputs):
        """Raise for invalid inputs that all nodes share; bind the section thickness ratios."""
        require_positive(self, "sigma", inputs["sigma"], "")
        require_finite(self, "twist", inputs["twist"])
        if self._sections:
            require_positive(self, "thickness", inputs["thickness"], "")
            self._station_residual.use_thickness(inputs["thickness"])

    def _stations(self, values):
        """:class:`Stations` from a mapping of the inputs, without checks."""
        ndim = len(self._shape)
        twist = self._expand(values["twist"]) + along_axis(values["collective_pitch"], 0, ndim)
        station_values = (self._expand(values["sigma"]), twist, self._expand(values["radius"]))
        station_values += tuple(values[name] for name in ("axial_velocity", "tangential_velocity", "Re"))
        return Stations(*(np.broadcast_to(x, self._shape) for x in station_values))

    def _failed_nodes(self, inputs, outputs):
        """With ``on_failure="report"``: the nodes that failed (phi NaN there) or whose inputs are
        invalid, and a copy of phi with the value 0 there (so the residual can be evaluated); else
        (None, phi)."""
        phi = outputs["phi"]
        if not self._report:
            return None, phi
        failed = self._invalid_nodes(inputs)
        failed |= ~np.isfinite(np.real(phi)).reshape(len(failed), -1).all(axis=1)
        return failed, np.where(self._node_mask(failed), 0.0, phi)

    def _node_mask(self, failed):
        """``failed`` (num_nodes,) broadcast to the station shape."""
        return np.broadcast_to(along_axis(failed, 0, len(self._shape)), self._shape)

    def _rotor_radii(self, inputs):
        """(R, R_hub) for the loss factor, or None when no loss is applied."""
        if not self._uses_loss:
            return None
        hub_radius = inputs["hub_radius"][0]
        if self.options["hub_loss"]:
            require_hub_for_hub_loss(self, hub_radius)
        return inputs["rotor_radius"][0], hub_radius

    def apply_nonlinear(self, inputs, outputs, residuals, discrete_inputs=None, discrete_outputs=None):
        failed, phi = self._failed_nodes(inputs, outputs)
        residual = self._station_residual.residual(
            phi, self._station_inputs(inputs, failed), self._rotor_radii(inputs)
        )
        residuals["phi"] = residual if failed is None else np.where(self._node_mask(failed), 0.0, residual)

    def solve_nonlinear(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        search = (self.options["tolerance"], self.options["max_iterations"], self.pathname)
        if not self._report:
            phi, self.num_residual_evaluations = self._station_residual.solve(
                self._station_inputs(inputs), self._rotor_radii(inputs), *search, self.under_complex_step
            )
            outputs["phi"] = phi
            return
        self._check_shared_inputs(inputs)
        radii, complex_step = self._rotor_radii(inputs), self.under_complex_step

        def solve(values):
            stations = self._stations(values)
            phi, self.num_residual_evaluations = self._station_residual.solve(
                stations, radii, *search, complex_step, None, True
            )
            return phi, None

        phi, status, _ = solve_reporting(
            solve,
            inputs,
            NODE_INPUTS,
            self._invalid_nodes(inputs),
            lambda: self._station_residual.station_status,
        )
        outputs["phi"] = np.nan if phi is None else np.where(self._node_mask(status != SOLVED), np.nan, phi)
        discrete_outputs["status"] = status

    def linearize(self, inputs, outputs, partials, discrete_inputs=None, discrete_outputs=None):
        failed, phi = self._failed_nodes(inputs, outputs)
        stations, radii = self._station_inputs(inputs, failed), self._rotor_radii(inputs)
        ignore = None if failed is None else self._node_mask(failed)
        d = self._station_residual.sensitivities(phi, stations, radii, self.pathname, ignore)
        if failed is not None and np.any(failed):
            mask = ignore
            d = d._replace(
                **{
                    name: np.where(mask, 0.0, value)
                    for name, value in d._asdict().items()
                    if name not in ("phi", "polar", "loss")
                },
                phi=np.where(mask, 1.0, d.phi),
            )
        if self._uses_loss:
            partials["phi", "radius"] = d.radius.ravel()
            for name in self._rotor_inputs:
                partials["phi", name] = getattr(d, name).ravel()
        partials["phi", "phi"] = d.phi.ravel()
        partials["phi", "twist"] = d.twist.ravel()
        partials["phi", "collective_pitch"] = d.twist.ravel()
        partials["phi", "sigma"] = d.sigma.ravel()
        partials["phi", "axial_velocity"] = d.Vx.ravel()
        partials["phi", "tangential_velocity"] = d.Vt.ravel()
        partials["phi", "Re"] = d.Re.ravel()
        if self._sections:
            partials["phi", "thickness"] = d.thickness.ravel()
        self._inverse_dR_dphi = 1.0 / d.phi

    def solve_linear(self, d_outputs, d_residuals, mode):
        if mode == "fwd":
            d_outputs["phi"] = d_residuals["phi"] * self._inverse_dR_dphi
        else:
            d_residuals["phi"] = d_outputs["phi"] * self._inverse_dR_dphi
