"""IdealBladeShapeComp: inflow angle, twist and chord of the ideally loaded blade (section V.C)."""

import numpy as np
import openmdao.api as om

from rotor_mdo.bem.station_residual import SOLVED
from rotor_mdo.ideal.ideal_status_comp import NO_POSITIVE_CHORD, add_component_status_output
from rotor_mdo.ideal.ideal_velocities_comp import (
    add_coefficient_inputs,
    coefficient_columns,
    declare_station_operating_point_option,
)
from rotor_mdo.utils.node_masks import (
    declare_marker_option,
    mark_nodes,
    nonfinite_nodes,
    set_node_rows,
)
from rotor_mdo.utils.options import declare_num_blades, declare_station_options
from rotor_mdo.utils.shapes import broadcast_pattern, diagonal_pattern
from rotor_mdo.utils.variables import add_variables

STATION_INPUTS = ("u_x", "u_theta", "axial_velocity", "tangential_velocity")


def ideal_blade_shape(u_x, u_theta, Vx, Vt, radius, Cl, Cd, num_blades):
    """phi (36), chord from thrust (61) and chord from torque (26) of the ideal blade.

    With V = Vt - u_theta / 2 and W^2 = u_x^2 + V^2 (24), cos phi = V / W and sin phi = u_x / W, so
    Cx = (Cl V - Cd u_x) / W and Ct = (Cl u_x + Cd V) / W (27). Eq. (61) with the momentum thrust
    dT = 4 pi rho r u_x (u_x - Vx) dr (9), and eq. (26) solved for c with the momentum torque
    dQ = 2 pi rho r^2 u_x u_theta dr (15), give (rho and dr cancel)

        c_T = 8 pi r u_x (u_x - Vx) / (B W (Cl V - Cd u_x)),
        c_Q = 4 pi r u_x u_theta / (B W (Cl u_x + Cd V)),

    equal where u_x, u_theta satisfy eq. (58), which eq. (59) makes them do.

    Returns
    -------
    phi, chord, chord_from_torque : ndarray
        rad, m, m.
    """
    swirl_relative = Vt - 0.5 * u_theta
    speed = np.sqrt(u_x * u_x + swirl_relative * swirl_relative)
    phi = np.arctan(u_x / swirl_relative)  # V = eta_2 Vt > 0, so the first or fourth quadrant
    chord = 8.0 * np.pi * radius * u_x * (u_x - Vx) / (num_blades * speed * (Cl * swirl_relative - Cd * u_x))
    chord_from_torque = (
        4.0 * np.pi * radius * u_x * u_theta / (num_blades * speed * (Cl * u_x + Cd * swirl_relative))
    )
    return phi, chord, chord_from_torque


class IdealBladeShapeComp(om.ExplicitComponent):
    """phi (36), twist = phi + alpha*, and the chord by eq. (61) and, as a check, by eq. (26).

    See :func:`ideal_blade_shape` for the formulas. With ``uses_loss_factor`` the momentum thrust
    and torque carry the Prandtl factor F (input ``loss_factor``), and both chords are multiplied
    by F. With ``station_operating_point`` the inputs ``alpha``, ``Cl``, ``Cd`` have station shape
    (the local-Reynolds design) instead of ``alpha_star``, ``Cl_star``, ``Cd_star`` per node.

    With ``on_failure="report"`` a node with a chord not positive at a station, or with a
    non-finite input (a failed node upstream), does not raise: its outputs are NaN and its partials
    zero, and the discrete output ``status`` (num_nodes,) is 7 at the nodes with a chord not
    positive, 0 elsewhere.

    Inputs
    ------
    u_x, u_theta : (num_nodes, num_radial), m/s
    axial_velocity, tangential_velocity : (num_nodes, num_radial), m/s
    radius : (num_radial,), m
    alpha_star, Cl_star, Cd_star : (num_nodes,), rad and unitless
        Or ``alpha``, ``Cl``, ``Cd`` of station shape, see above.
    loss_factor : (num_nodes, num_radial), unitless
        Only with ``uses_loss_factor``.

    Outputs
    -------
    phi : (num_nodes, num_radial), rad
        Inflow angle, tan phi = u_x / (Vt - u_theta / 2) (36).
    twist : (num_nodes, num_radial), rad
        Blade twist (pitch), phi + alpha*.
    chord : (num_nodes, num_radial), m
        Chord from the thrust, eq. (61).
    chord_from_torque : (num_nodes, num_radial), m
        Chord from the torque, eq. (26): equal to ``chord`` (a check).
    """

    def initialize(self):
        declare_station_options(self.options, azimuthal=False)
        declare_num_blades(self.options, default=None)
        declare_station_operating_point_option(self.options)
        self.options.declare(
            "uses_loss_factor",
            types=bool,
            default=False,
            desc="multiply the momentum loads, hence the chord, by the input loss_factor",
        )
        declare_marker_option(self.options)

    def _operating_point_names(self):
        if self.options["station_operating_point"]:
            return ("alpha", "Cl", "Cd")
        return ("alpha_star", "Cl_star", "Cd_star")

    def _shape(self):
        return (self.options["num_nodes"], self.options["num_radial"])

    def setup(self):
        shape = self._shape()
        nn, nr = shape
        add_variables(self, shape, STATION_INPUTS)
        add_variables(self, (nr,), ["radius"])
        add_coefficient_inputs(self, nn, shape, alpha=True)
        if self.options["uses_loss_factor"]:
            add_variables(self, shape, ["loss_factor"])
        self.add_output("phi", val=0.1, shape=shape, units="rad", desc="inflow angle, eq. (36)")
        self.add_output(
            "twist", val=0.2, shape=shape, units="rad", desc="blade twist (pitch) angle, phi + alpha*"
        )
        self.add_output("chord", val=0.1, shape=shape, units="m", desc="chord from the thrust, eq. (61)")
        self.add_output(
            "chord_from_torque",
            val=0.1,
            shape=shape,
            units="m",
            desc="chord from the torque, eq. (26); equals chord (a check)",
        )
        self._report = self.options["on_failure"] == "report"
        if self._report:
            desc = "outcome of every node: 0 solved, 7 the back-computed chord not positive at a station"
            add_component_status_output(self, nn, desc)

    def setup_partials(self):
        shape = self._shape()
        rows, cols = diagonal_pattern(shape)
        node_rows, node_cols = broadcast_pattern(shape, axes=(0,))
        radial_rows, radial_cols = broadcast_pattern(shape, axes=(1,))
        alpha, lift, drag = self._operating_point_names()
        if self.options["station_operating_point"]:
            point_rows, point_cols = rows, cols
        else:
            point_rows, point_cols = node_rows, node_cols
        for output in ("phi", "twist"):
            self.declare_partials(output, ["u_x", "u_theta", "tangential_velocity"], rows=rows, cols=cols)
        self.declare_partials("twist", alpha, rows=point_rows, cols=point_cols, val=1.0)
        self.declare_partials("chord", list(STATION_INPUTS), rows=rows, cols=cols)
        self.declare_partials(
            "chord_from_torque", ["u_x", "u_theta", "tangential_velocity"], rows=rows, cols=cols
        )
        for output in ("chord", "chord_from_torque"):
            self.declare_partials(output, "radius", rows=radial_rows, cols=radial_cols)
            self.declare_partials(output, [lift, drag], rows=point_rows, cols=point_cols)
            if self.options["uses_loss_factor"]:
                self.declare_partials(output, "loss_factor", rows=rows, cols=cols)

    def _arguments(self, inputs):
        return (
            inputs["u_x"],
            inputs["u_theta"],
            inputs["axial_velocity"],
            inputs["tangential_velocity"],
            inputs["radius"][np.newaxis, :],
            *coefficient_columns(self, inputs),
        )

    def _loss_factor(self, inputs):
        return inputs["loss_factor"] if self.options["uses_loss_factor"] else 1.0

    def _alpha(self, inputs):
        if self.options["station_operating_point"]:
            return inputs["alpha"]
        return inputs["alpha_star"][:, np.newaxis]

    def _marked_nodes(self, inputs):
        """The nodes with a non-finite input (``on_failure="report"``; else None)."""
        if not self._report:
            return None
        names = [*STATION_INPUTS, *self._operating_point_names()]
        if self.options["uses_loss_factor"]:
            names.append("loss_factor")
        return nonfinite_nodes(self.options["num_nodes"], *(inputs[name] for name in names))

    def _failed_nodes(self, inputs, chord):
        """(failed, no positive chord) by node in report mode, else (None, None)."""
        marked = self._marked_nodes(inputs)
        if marked is None:
            return None, None
        not_positive = ~(np.real(chord) > 0).all(axis=1) & ~marked
        return marked | not_positive, not_positive

    def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
        with np.errstate(invalid="ignore"):  # complex NaN at a failed node (report mode) stays NaN
            phi, chord, chord_from_torque = ideal_blade_shape(
                *self._arguments(inputs), self.options["num_blades"]
            )
        F = self._loss_factor(inputs)
        chord = F * chord
        chord_from_torque = F * chord_from_torque
        if self._report:
            failed, not_positive = self._failed_nodes(inputs, chord)
            discrete_outputs["status"] = np.where(not_positive, NO_POSITIVE_CHORD, SOLVED)
            values = {
                "phi": phi,
                "twist": phi + self._alpha(inputs),
                "chord": chord,
                "chord_from_torque": chord_from_torque,
            }
            for name, value in values.items():
                outputs[name] = mark_nodes(value, failed)
            return
        if np.any(~(np.real(chord) > 0)):
            raise om.AnalysisError(
                f"{self.pathname}: the back-computed chord is not positive at "
                f"{np.count_nonzero(~(np.real(chord) > 0))} stations (min "
                f"{np.min(np.real(chord)):.6g} m): the ideal loading has no positive thrust there"
            )
        outputs["phi"] = phi
        outputs["twist"] = phi + self._alpha(inputs)
        outputs["chord"] = chord
        outputs["chord_from_torque"] = chord_from_torque

    def compute_partials(self, inputs, partials, discrete_inputs=None):
        failed = None
        if self._report:
            chord = (
                self._loss_factor(inputs)
                * ideal_blade_shape(*self._arguments(inputs), self.options["num_blades"])[1]
            )
            failed, _ = self._failed_nodes(inputs, chord)
        set_node_rows(partials, self._partial_values(inputs), failed)

    def _partial_values(self, inputs):
        """Every partial, flat and for all nodes, as a dict {(of, wrt): values}; the constant one of
        twist in alpha (declared in setup_partials) only in report mode, where its failed rows are zero."""
        partials = {}
        u_x, u_theta, Vx, Vt, radius, Cl, Cd = self._arguments(inputs)
        blades = self.options["num_blades"]
        F = self._loss_factor(inputs)
        alpha, lift, drag = self._operating_point_names()
        V = Vt - 0.5 * u_theta
        W2 = u_x * u_x + V * V
        W = np.sqrt(W2)
        # phi = atan(u_x / V); V depends on u_theta (-1/2) and Vt (1).
        dphi_dux, dphi_dV = V / W2, -u_x / W2
        for output in ("phi", "twist"):
            partials[output, "u_x"] = dphi_dux.ravel()
            partials[output, "u_theta"] = (-0.5 * dphi_dV).ravel()
            partials[output, "tangential_velocity"] = dphi_dV.ravel()
        dW_dux, dW_dV = u_x / W, V / W
        # Each chord is N / (W E): dc = (dN - c (E dW + W dE)) / (W E).
        # The loss factor multiplies both numerators: N = F x the loss-free numerator.
        thrust_N = 8.0 * np.pi * radius * F * u_x * (u_x - Vx) / blades
        thrust_E = Cl * V - Cd * u_x
        torque_N = 4.0 * np.pi * radius * F * u_x * u_theta / blades
        torque_E = Cl * u_x + Cd * V
        zero = np.zeros_like(W)
        forms = {
            "chord": (
                thrust_N,
                thrust_E,
                {
                    "u_x": 8.0 * np.pi * radius * F * (2.0 * u_x - Vx) / blades,
                    "u_theta": zero,
                    "axial_velocity": -8.0 * np.pi * radius * F * u_x / blades,
                },
                {"u_x": -Cd, "V": Cl, "Cl": V, "Cd": -u_x},
            ),
            "chord_from_torque": (
                torque_N,
                torque_E,
                {
                    "u_x": 4.0 * np.pi * radius * F * u_theta / blades,
                    "u_theta": 4.0 * np.pi * radius * F * u_x / blades,
                    "axial_velocity": zero,
                },
                {"u_x": Cl, "V": Cd, "Cl": u_x, "Cd": V},
            ),
        }
        for output, (N, E, dN, dE) in forms.items():
            M = W * E
            c = N / M
            d_ux = (dN["u_x"] - c * (E * dW_dux + W * dE["u_x"])) / M
            d_V = -c * (E * dW_dV + W * dE["V"]) / M
            partials[output, "u_x"] = d_ux.ravel()
            partials[output, "u_theta"] = (dN["u_theta"] / M - 0.5 * d_V).ravel()
            if output == "chord":
                partials[output, "axial_velocity"] = (dN["axial_velocity"] / M).ravel()
            partials[output, "tangential_velocity"] = d_V.ravel()
            partials[output, "radius"] = (c / radius).ravel()
            partials[output, lift] = (-c * dE["Cl"] / E).ravel()
            partials[output, drag] = (-c * dE["Cd"] / E).ravel()
            if self.options["uses_loss_factor"]:
                partials[output, "loss_factor"] = (c / F).ravel()
        if self._report:
            partials["twist", alpha] = np.ones(int(np.prod(self._shape())))
        return partials
