"""IdealLossFactorComp: the Prandtl factor at the stations of the ideal rotor, from its velocities."""

import numpy as np
import openmdao.api as om

from rotor_mdo.bem.residual import prandtl_loss_factor
from rotor_mdo.ideal.loss_slope import loss_radius_names, rotor_radii
from rotor_mdo.ideal.station_partials import RADIAL, SCALAR, STATION, partial_pattern, station_values
from rotor_mdo.utils.node_masks import (
    declare_marker_option,
    mark_nodes,
    nonfinite_nodes,
    set_node_rows,
)
from rotor_mdo.utils.options import declare_loss_component_options
from rotor_mdo.utils.variables import add_variables


class IdealLossFactorComp(om.ExplicitComponent):
    """F = F_tip F_hub at every station, at phi = atan(u_x / (Vt - u_theta / 2)) (eq. 36).

    The BEM's Prandtl factor (:func:`rotor_mdo.bem.residual.prandtl_loss_factor`), for the chord
    (61) and the momentum loads (9, 15, 18) of the ideal rotor with tip or hub loss.

    Inputs
    ------
    u_x, u_theta, tangential_velocity : (num_nodes, num_radial), m/s
    radius : (num_radial,), m
    rotor_radius, hub_radius : scalar, m
        R with tip loss, R_hub with hub loss.

    Outputs
    -------
    loss_factor : (num_nodes, num_radial), unitless

    With ``on_failure="report"`` a node with a non-finite input (a failed node upstream) gives NaN
    factors and zero partials.
    """

    def initialize(self):
        declare_loss_component_options(self.options)
        declare_marker_option(self.options)

    def _shape(self):
        return (self.options["num_nodes"], self.options["num_radial"])

    def _radii(self):
        return loss_radius_names(self.options["tip_loss"], self.options["hub_loss"])

    def setup(self):
        if not self._radii():
            raise ValueError(f"{self.msginfo}: needs tip_loss or hub_loss")
        shape = self._shape()
        add_variables(self, shape, ("u_x", "u_theta", "tangential_velocity"))
        add_variables(self, shape[1:], ["radius"])
        add_variables(self, 1, self._radii())
        add_variables(self, shape, ["loss_factor"], "output")

    def setup_partials(self):
        shape = self._shape()
        kinds = {"u_x": STATION, "u_theta": STATION, "tangential_velocity": STATION, "radius": RADIAL}
        kinds.update({name: SCALAR for name in self._radii()})
        for name, kind in kinds.items():
            rows, cols = partial_pattern(shape, kind)
            self.declare_partials("loss_factor", name, rows=rows, cols=cols)

    def _loss(self, inputs):
        opt = self.options
        u_x, u_theta, Vt = inputs["u_x"], inputs["u_theta"], inputs["tangential_velocity"]
        V = Vt - 0.5 * u_theta
        phi = np.arctan(u_x / V)
        loss = prandtl_loss_factor(
            phi,
            inputs["radius"][np.newaxis, :],
            *rotor_radii(inputs, opt["tip_loss"], opt["hub_loss"]),
            opt["num_blades"],
            opt["tip_loss"],
            opt["hub_loss"],
        )
        return loss, u_x, V

    def _failed_nodes(self, inputs):
        """The nodes with a non-finite input (``on_failure="report"``; else None)."""
        if self.options["on_failure"] != "report":
            return None
        names = ("u_x", "u_theta", "tangential_velocity")
        return nonfinite_nodes(self.options["num_nodes"], *(inputs[name] for name in names))

    def compute(self, inputs, outputs):
        failed = self._failed_nodes(inputs)
        with np.errstate(invalid="ignore"):  # complex NaN at a failed node (report mode) stays NaN
            F = self._loss(inputs)[0].F
        outputs["loss_factor"] = F if failed is None else mark_nodes(F, failed)

    def compute_partials(self, inputs, partials):
        set_node_rows(partials, self._partial_values(inputs), self._failed_nodes(inputs))

    def _partial_values(self, inputs):
        """Every partial, flat and for all nodes, as a dict {(of, wrt): values}."""
        partials = {}
        shape = self._shape()
        with np.errstate(invalid="ignore"):  # complex NaN at a failed node (report mode) stays NaN
            loss, u_x, V = self._loss(inputs)
        W2 = u_x * u_x + V * V
        # phi = atan(u_x / V), V = Vt - u_theta / 2.
        dF_dV = loss.d_phi * (-u_x / W2)
        partials["loss_factor", "u_x"] = station_values(loss.d_phi * V / W2, shape)
        partials["loss_factor", "u_theta"] = station_values(-0.5 * dF_dV, shape)
        partials["loss_factor", "tangential_velocity"] = station_values(dF_dV, shape)
        partials["loss_factor", "radius"] = station_values(loss.d_radius, shape)
        for name, value in (("rotor_radius", loss.d_rotor_radius), ("hub_radius", loss.d_hub_radius)):
            if name in self._radii():
                partials["loss_factor", name] = station_values(value, shape)
        return partials
