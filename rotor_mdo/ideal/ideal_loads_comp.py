"""IdealLoadsComp: thrust, torque and energy loss per unit span of the ideal rotor (momentum forms)."""

import numpy as np
import openmdao.api as om

from rotor_mdo.utils.node_masks import (
    declare_marker_option,
    mark_nodes,
    nonfinite_nodes,
    set_node_rows,
)
from rotor_mdo.utils.options import declare_station_options
from rotor_mdo.utils.shapes import broadcast_pattern, diagonal_pattern
from rotor_mdo.utils.variables import add_variables


class IdealLoadsComp(om.ExplicitComponent):
    """Load distributions of the ideal rotor from its velocities, all blades, per unit span.

        dT/dr  = 4 pi rho r F u_x (u_x - Vx)                 (9)
        dQ/dr  = 2 pi rho r^2 F u_x u_theta                  (15)
        dT*/dr = 2 pi rho r F (Vt - u_theta / 2) u_theta     (18), thrust without profile drag
        dE/dr  = Omega dQ/dr - Vx dT/dr                      (47)

    F = 1 without loss factor, as the paper's ideal loading; with ``uses_loss_factor`` it is the
    input ``loss_factor``, as in the BEM group's LoadsComp with tip or hub loss. The names are
    those of LoadsComp.

    Inputs
    ------
    u_x, u_theta, axial_velocity, tangential_velocity : (num_nodes, num_radial), m/s
    radius : (num_radial,), m
    density : (num_nodes,), kg/m**3
    omega : (num_nodes,), rad/s
        Rotor speed Omega (connect any angular-speed unit; IdealLoadingGroup promotes it as ``rpm``).
    loss_factor : (num_nodes, num_radial), unitless
        Only with ``uses_loss_factor``.

    Outputs
    -------
    dT_dr, dT_star_dr : (num_nodes, num_radial), N/m
    dQ_dr : (num_nodes, num_radial), N*m/m
    dE_dr : (num_nodes, num_radial), W/m

    With ``on_failure="report"`` a node with a non-finite input (a failed node upstream) gives NaN
    loads and zero partials.
    """

    def initialize(self):
        declare_station_options(self.options, azimuthal=False)
        declare_marker_option(self.options)
        self.options.declare(
            "uses_loss_factor", types=bool, default=False, desc="multiply the loads by the input loss_factor"
        )

    def _shape(self):
        return (self.options["num_nodes"], self.options["num_radial"])

    def setup(self):
        shape = self._shape()
        nn, nr = shape
        add_variables(self, shape, ("u_x", "u_theta", "axial_velocity", "tangential_velocity"))
        add_variables(self, (nr,), ["radius"])
        add_variables(self, (nn,), ("density", "omega"))
        if self.options["uses_loss_factor"]:
            add_variables(self, shape, ["loss_factor"])
        add_variables(self, shape, ("dT_dr", "dQ_dr", "dT_star_dr", "dE_dr"), "output")

    def setup_partials(self):
        shape = self._shape()
        rows, cols = diagonal_pattern(shape)
        by_node_rows, by_node_cols = broadcast_pattern(shape, axes=(0,))
        radial_rows, radial_cols = broadcast_pattern(shape, axes=(1,))
        station = {
            "dT_dr": ["u_x", "axial_velocity"],
            "dQ_dr": ["u_x", "u_theta"],
            "dT_star_dr": ["u_theta", "tangential_velocity"],
            "dE_dr": ["u_x", "u_theta", "axial_velocity"],
        }
        for output, names in station.items():
            if self.options["uses_loss_factor"]:
                names = [*names, "loss_factor"]
            self.declare_partials(output, names, rows=rows, cols=cols)
            self.declare_partials(output, ["radius"], rows=radial_rows, cols=radial_cols)
            self.declare_partials(output, ["density"], rows=by_node_rows, cols=by_node_cols)
        self.declare_partials("dE_dr", "omega", rows=by_node_rows, cols=by_node_cols)

    def _loads(self, inputs):
        u_x, u_theta = inputs["u_x"], inputs["u_theta"]
        Vx, Vt = inputs["axial_velocity"], inputs["tangential_velocity"]
        r = inputs["radius"][np.newaxis, :]
        rho = inputs["density"][:, np.newaxis]
        omega = inputs["omega"][:, np.newaxis]
        F = inputs["loss_factor"] if self.options["uses_loss_factor"] else 1.0
        # Every load carries the factor rho F (F = 1 without loss).
        rho_F = rho * F
        thrust = 4.0 * np.pi * rho_F * r * u_x * (u_x - Vx)
        torque = 2.0 * np.pi * rho_F * r * r * u_x * u_theta
        thrust_star = 2.0 * np.pi * rho_F * r * (Vt - 0.5 * u_theta) * u_theta
        return u_x, u_theta, Vx, Vt, r, rho_F, omega, thrust, torque, thrust_star

    def _failed_nodes(self, inputs):
        """The nodes with a non-finite input (``on_failure="report"``; else None)."""
        if self.options["on_failure"] != "report":
            return None
        names = ["u_x", "u_theta", "axial_velocity", "tangential_velocity", "density", "omega"]
        if self.options["uses_loss_factor"]:
            names.append("loss_factor")
        return nonfinite_nodes(self.options["num_nodes"], *(inputs[name] for name in names))

    def compute(self, inputs, outputs):
        _, _, Vx, _, _, _, omega, thrust, torque, thrust_star = self._loads(inputs)
        failed = self._failed_nodes(inputs)
        loads = {
            "dT_dr": thrust,
            "dQ_dr": torque,
            "dT_star_dr": thrust_star,
            "dE_dr": omega * torque - Vx * thrust,
        }
        for name, value in loads.items():
            outputs[name] = value if failed is None else mark_nodes(value, failed)

    def compute_partials(self, inputs, partials):
        set_node_rows(partials, self._partial_values(inputs), self._failed_nodes(inputs))

    def _partial_values(self, inputs):
        """Every declared partial, flat and for all nodes, as a dict {(of, wrt): values}."""
        partials = {}
        # rho here is rho F: the velocity partials carry the loss factor too.
        u_x, u_theta, Vx, Vt, r, rho, omega, thrust, torque, thrust_star = self._loads(inputs)
        density = inputs["density"][:, np.newaxis]
        dT_dux = 4.0 * np.pi * rho * r * (2.0 * u_x - Vx)
        dT_dvx = -4.0 * np.pi * rho * r * u_x
        dQ_dux = 2.0 * np.pi * rho * r * r * u_theta
        dQ_dut = 2.0 * np.pi * rho * r * r * u_x
        partials["dT_dr", "u_x"] = dT_dux.ravel()
        partials["dT_dr", "axial_velocity"] = dT_dvx.ravel()
        partials["dT_dr", "radius"] = (thrust / r).ravel()
        partials["dT_dr", "density"] = (thrust / density).ravel()
        partials["dQ_dr", "u_x"] = dQ_dux.ravel()
        partials["dQ_dr", "u_theta"] = dQ_dut.ravel()
        partials["dQ_dr", "radius"] = (2.0 * torque / r).ravel()
        partials["dQ_dr", "density"] = (torque / density).ravel()
        partials["dT_star_dr", "u_theta"] = (2.0 * np.pi * rho * r * (Vt - u_theta)).ravel()
        partials["dT_star_dr", "tangential_velocity"] = (2.0 * np.pi * rho * r * u_theta).ravel()
        partials["dT_star_dr", "radius"] = (thrust_star / r).ravel()
        partials["dT_star_dr", "density"] = (thrust_star / density).ravel()
        partials["dE_dr", "u_x"] = (omega * dQ_dux - Vx * dT_dux).ravel()
        partials["dE_dr", "u_theta"] = (omega * dQ_dut).ravel()
        partials["dE_dr", "axial_velocity"] = (-thrust - Vx * dT_dvx).ravel()
        partials["dE_dr", "radius"] = ((omega * 2.0 * torque - Vx * thrust) / r).ravel()
        partials["dE_dr", "density"] = ((omega * torque - Vx * thrust) / density).ravel()
        partials["dE_dr", "omega"] = torque.ravel()
        if self.options["uses_loss_factor"]:
            F = inputs["loss_factor"]
            partials["dT_dr", "loss_factor"] = (thrust / F).ravel()
            partials["dQ_dr", "loss_factor"] = (torque / F).ravel()
            partials["dT_star_dr", "loss_factor"] = (thrust_star / F).ravel()
            partials["dE_dr", "loss_factor"] = ((omega * torque - Vx * thrust) / F).ravel()
        return partials
