"""RotationalAugmentationComp: the rotating blade's section lift from the 2-D polar's."""

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.polar import declare_polar_option
from rotor_mdo.bem.rotational_augmentation import rotating_lift, zero_lift_table
from rotor_mdo.utils.node_masks import declare_marker_option, node_rows, nonfinite_nodes
from rotor_mdo.utils.options import declare_num_blades, declare_station_options
from rotor_mdo.utils.shapes import along_axis, broadcast_pattern, station_dimensions
from rotor_mdo.utils.variables import add_variables


class RotationalAugmentationComp(om.ExplicitComponent):
    """Cl = Cl_2D + f (Cl_inv - Cl_2D) at every station (:mod:`~rotor_mdo.bem.rotational_augmentation`:
    Chaviaropoulos & Hansen's f = 2.2 (c/r) cos^4(theta), c/r = 2 pi sigma / B, theta = alpha + phi
    the blade angle, Cl_inv = pi sin 2(alpha - alpha_0) about the zero-lift angle of ``polar``'s
    sections at the station's Re).

    Inputs
    ------
    Cl_2d : station shape, unitless
        The 2-D polar's lift coefficient at alpha (PolarComp's Cl).
    alpha, phi : station shape, rad
        Angle of attack and inflow angle.
    Re : station shape, unitless
        Chord Reynolds number (the zero-lift angle's).
    sigma : (num_radial,), unitless
        Local solidity B c / (2 pi r), eq. (32).

    Outputs
    -------
    Cl : station shape, unitless
        The rotating section's lift coefficient.

    With ``on_failure="report"`` a node with a non-finite input (a failed node) gives NaN and zero
    partials.
    """

    def initialize(self):
        declare_station_options(self.options)
        declare_num_blades(self.options)
        declare_polar_option(self.options)
        declare_marker_option(self.options)

    def setup(self):
        nn, nr, na, self._shape = station_dimensions(self.options)
        self._zero_lift = zero_lift_table(self.options["polar"])
        add_variables(self, self._shape, ("Cl_2d", "alpha", "Re"))
        self.add_input("phi", val=0.2, shape=self._shape, units="rad", desc="inflow angle")
        add_variables(self, (nr,), ("sigma",))
        add_variables(self, self._shape, ("Cl",), "output")

    def setup_partials(self):
        for name in ("Cl_2d", "alpha", "phi", "Re"):
            self.declare_partials("Cl", name, diagonal=True)
        rows, cols = broadcast_pattern(self._shape, axes=(1,))
        self.declare_partials("Cl", "sigma", rows=rows, cols=cols)

    def _lift(self, inputs):
        """The rotating lift and d alpha_0 / dRe at every station."""
        ndim = len(self._shape)
        alpha, Re = inputs["alpha"], inputs["Re"]
        finite = np.isfinite(Re) & (np.real(Re) > 0)  # a failed node's NaN Re: evaluated at Re 1
        zero_lift, d_zero_lift_d_re = self._zero_lift.at_stations(np.where(finite, Re, 1.0))
        lift = rotating_lift(
            inputs["Cl_2d"],
            alpha,
            along_axis(inputs["sigma"], 1, ndim),
            alpha + inputs["phi"],
            zero_lift,
            self.options["num_blades"],
        )
        return lift, d_zero_lift_d_re

    def _failed(self, inputs):
        if self.options["on_failure"] != "report":
            return None
        nn = self.options["num_nodes"]
        return nonfinite_nodes(nn, inputs["Cl_2d"], inputs["alpha"], inputs["phi"], inputs["Re"])

    def compute(self, inputs, outputs):
        cl = self._lift(inputs)[0].cl
        failed = self._failed(inputs)
        outputs["Cl"] = cl if failed is None else np.where(along_axis(failed, 0, cl.ndim), np.nan, cl)

    def compute_partials(self, inputs, partials):
        lift, d_zero_lift_d_re = self._lift(inputs)
        failed = self._failed(inputs)
        full = np.ones(self._shape)
        values = {
            "Cl_2d": lift.d_cl_2d * full,
            "alpha": lift.d_alpha + lift.d_blade_angle,  # theta = alpha + phi
            "phi": lift.d_blade_angle,
            "Re": lift.d_zero_lift * d_zero_lift_d_re,
            "sigma": lift.d_sigma,
        }
        for name, value in values.items():
            partials["Cl", name] = node_rows(value, failed)
