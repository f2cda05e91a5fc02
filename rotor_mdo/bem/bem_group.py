"""BEMGroup: blade element momentum analysis of one rotor at many flight conditions at once."""

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil.polar import declare_airfoil_option
from rotor_mdo.airfoil.polar_comp import PolarComp
from rotor_mdo.airfoil.resolve import resolve_polar
from rotor_mdo.airfoil.spanwise_polar import has_sections
from rotor_mdo.atmosphere.atmosphere_comp import AtmosphereComp, declare_atmosphere_option
from rotor_mdo.bem.angle_of_attack_comp import AngleOfAttackComp
from rotor_mdo.bem.fused_rotor_comp import FusedRotorComp
from rotor_mdo.bem.loads_comp import LoadsComp
from rotor_mdo.bem.performance_comp import PerformanceComp
from rotor_mdo.bem.phi_comp import PhiComp
from rotor_mdo.bem.rotational_augmentation_comp import RotationalAugmentationComp
from rotor_mdo.bem.rotor_integration_comp import RotorIntegrationComp
from rotor_mdo.bem.station_residual import declare_augmentation_option
from rotor_mdo.geometry.blade_geometry_comp import BladeGeometryComp, span_fractions
from rotor_mdo.inflow.inflow_comp import InflowComp
from rotor_mdo.utils.options import (
    declare_compiled_option,
    declare_failure_option,
    declare_loss_options,
    declare_num_blades,
    declare_search_options,
    declare_spline_options,
    declare_station_options,
)


class BEMGroup(om.Group):
    """Blade element momentum analysis (Ruh & Hwang, AIAA 2021-2598, sections III-IV).

    Geometry -> atmosphere -> inflow -> PhiComp (bracketed solve of eq. 37 with the polar inside)
    -> angle of attack -> PolarComp -> loads -> rotor integrals -> performance. There is no feedback
    loop: the group runs once (``NonlinearRunOnce``, ``LinearRunOnce``) and PhiComp's own
    ``solve_linear`` makes the totals exact. With ``fused=True`` one
    :class:`~rotor_mdo.bem.fused_rotor_comp.FusedRotorComp` replaces atmosphere to performance
    (same physics code, same results and totals; faster, but the per-station quantities are then
    values in ``<group>.rotor.station_values`` rather than variables).

    With ``on_failure="report"`` a flight condition whose analysis fails does not raise: the integer
    output ``status`` (num_nodes,) gives every node's outcome (0 solved, 1 no bracket holds a sign
    change, 2 not converged, 3 invalid flight-condition input, 4 undefined load or quotient;
    FusedRotorComp's docstring and docs/theory.md say which), the outputs of a failed node are NaN
    and their partials zero, and the other nodes are computed as each alone. In the modular chain
    ``status`` is PhiComp's, a failed node's NaN phi is the marker every component below it masks
    by, and ``performance_status`` (PerformanceComp's) is 4 at every node whose performance is
    NaN: the fused status is ``status`` where it is not 0 and ``performance_status`` elsewhere. The
    inputs checked upstream of PhiComp (AtmosphereComp's altitude, InflowComp's Vx and rpm) still
    raise there, so status 3 comes only from PhiComp's own checks.
    The default ``"raise"`` raises an AnalysisError naming the node and station.

    Geometry is shared by all flight conditions; the flight-condition variables have a leading
    num_nodes axis; station arrays have the shape (num_nodes, num_radial), or
    (num_nodes, num_radial, num_azimuthal) with ``num_azimuthal > 1``. The README's table lists the
    same variables with their meaning.

    Inputs
    ------
    rotor_radius, hub_radius : scalar, m
        Tip radius R and hub radius R_hub.
    chord : (num_radial,), m
        Chord at the stations; with ``num_control_points`` an output of the B-spline, of shape
        (1, num_radial).
    twist : (num_radial,), rad
        Twist (pitch) angle at the stations; with ``num_control_points`` as chord.
    chord_cp : (1, num_control_points), m
        Chord B-spline control points; only with ``num_control_points``.
    thickness : (num_radial,), unitless
        Section thickness ratio at the stations; only where ``airfoil`` is a
        :class:`~rotor_mdo.airfoil.spanwise_polar.SpanwisePolar` (default its description's).
    twist_cp : (1, num_control_points), rad
        Twist B-spline control points; only with ``num_control_points``.
    collective_pitch : (num_nodes,), rad
        Collective pitch, added to the twist of every station at that flight condition (default 0).
    rpm : (num_nodes,), rpm
        Rotor speed, in any angular-speed unit.
    Vx : (num_nodes,), m/s
        Axial free-stream velocity.
    Vy, Vz : (num_nodes,), m/s
        In-plane free-stream components, eq. (62); only with ``num_azimuthal > 1``.
    altitude : (num_nodes,), m
        Geometric altitude (ISA troposphere); only with ``atmosphere='isa'``.
    density : (num_nodes,), kg/m**3
        Air density: an input with ``atmosphere='given'``, else an output.
    dynamic_viscosity : (num_nodes,), Pa*s
        Air viscosity: an input with ``atmosphere='given'``, else an output.

    Outputs
    -------
    thrust, thrust_star : (num_nodes,), N
        Rotor thrust T and thrust without profile drag T*, eq. (18).
    torque : (num_nodes,), N*m
        Rotor torque Q.
    power, energy_loss, axial_momentum_power : (num_nodes,), W
        Omega Q, Omega Q - Vx T (eq. 47) and the integral of u_x dT.
    efficiency, figure_of_merit, eta_1, eta_2, eta_3 : (num_nodes,), unitless
        Vx T / P, (T / P) sqrt(T / (2 rho A)), and the axial, rotational and profile-drag
        efficiencies (eta = eta_1 eta_2 eta_3).
    CT, CQ, CP, advance_ratio, CT_rotorcraft, CQ_rotorcraft : (num_nodes,), unitless
        Propeller and rotorcraft coefficients and J = Vx / (n D).
    speed_of_sound : (num_nodes,), m/s
        With ``atmosphere='isa'``.
    radius : (num_radial,), m
        Station radii, the cell centres of equal annuli; modular only.
    sigma : (num_radial,), unitless
        Local solidity B c / (2 pi r), eq. (32); modular only.
    dr : scalar, m
        Annulus width (R - R_hub) / num_radial; modular only.
    axial_velocity, tangential_velocity : station shape, m/s
        Vx and Vt without induction; modular only.
    Re, Cl, Cd : station shape, unitless
        Chord Reynolds number from W0 and the section coefficients; modular only.
    Cl_2d : station shape, unitless
        The 2-D polar's Cl before the rotating blade's correction; modular, with
        ``rotational_augmentation`` only (docs/theory.md, "Rotational augmentation").
    phi, alpha : station shape, rad
        Inflow angle (eq. 37) and angle of attack twist + collective_pitch - phi; modular only.
    u_x, u_theta : station shape, m/s
        Axial and swirl velocity at the disk, eqs. (31), (30); modular only.
    dT_dr, dT_star_dr : station shape, N/m
        Thrust and thrust without profile drag per unit span, eqs. (9), (18); modular only.
    dQ_dr : station shape, N*m/m
        Torque per unit span, eq. (15); modular only.
    dE_dr : station shape, W/m
        Energy loss rate per unit span, eq. (47); modular only.
    """

    def initialize(self):
        declare_station_options(self.options, blade=True, num_radial_default=25)
        declare_num_blades(self.options)
        declare_airfoil_option(self.options)
        declare_loss_options(self.options)
        declare_atmosphere_option(self.options, "isa")
        declare_spline_options(self.options)
        declare_search_options(self.options)
        self.options.declare(
            "fused",
            types=bool,
            default=False,
            desc="one FusedRotorComp from atmosphere to performance instead of the "
            "chain of components: the same results and derivatives, 2-3x "
            "faster, without the per-station variables",
        )
        declare_compiled_option(self.options)
        declare_failure_option(self.options)
        declare_augmentation_option(self.options)

    def setup(self):
        opt = self.options
        nn, nr = opt["num_nodes"], opt["num_radial"]
        polar = resolve_polar(opt["airfoil"])
        self.resolved_polar = polar
        sections = has_sections(polar)
        if sections and polar.num_radial != nr:
            raise ValueError(
                f"{self.msginfo}: the spanwise sections describe {polar.num_radial} stations, "
                f"num_radial is {nr}"
            )
        ncp = opt["num_control_points"]
        if ncp is not None:
            self._add_blade_spline(ncp)
        # The options the group passes on, under the same names.
        shape_opts = {name: opt[name] for name in ("num_nodes", "num_radial", "num_azimuthal")}
        loss_opts = {name: opt[name] for name in ("num_blades", "tip_loss", "hub_loss")}
        search_opts = {name: opt[name] for name in ("tolerance", "max_iterations", "compiled")}
        augmentation = opt["rotational_augmentation"]
        if opt["fused"]:
            rotor = FusedRotorComp(
                **shape_opts,
                **loss_opts,
                **search_opts,
                polar=polar,
                atmosphere=opt["atmosphere"],
                on_failure=opt["on_failure"],
                rotational_augmentation=augmentation,
            )
            self.add_subsystem("rotor", rotor, promotes=["*", ("omega", "rpm")])
        else:
            if opt["atmosphere"] == "isa":
                self.add_subsystem("atmosphere", AtmosphereComp(num_nodes=nn), promotes=["*"])
            self.add_subsystem(
                "geometry", BladeGeometryComp(num_radial=nr, num_blades=opt["num_blades"]), promotes=["*"]
            )
            self.add_subsystem("inflow", InflowComp(**shape_opts), promotes=["*"])
            # With "report", a failed node's phi is NaN: every component below gives NaN and zero
            # partials at a node with a NaN input.
            failure = {"on_failure": opt["on_failure"]}
            phi = PhiComp(
                **shape_opts,
                **loss_opts,
                **search_opts,
                **failure,
                polar=polar,
                rotational_augmentation=augmentation,
            )
            self.add_subsystem("phi", phi, promotes=["*"])
            aoa = AngleOfAttackComp(**shape_opts, **failure)
            self.add_subsystem("angle_of_attack", aoa, promotes=["*"])
            # With rotational augmentation the polar's Cl is the 2-D section's, Cl_2d, and Cl the
            # rotating section's.
            coefficients = PolarComp(**shape_opts, **failure, polar=polar)
            self.add_subsystem(
                "coefficients", coefficients, promotes=["*", ("Cl", "Cl_2d")] if augmentation else ["*"]
            )
            if augmentation:
                rotating = RotationalAugmentationComp(
                    **shape_opts, **failure, num_blades=opt["num_blades"], polar=polar
                )
                self.add_subsystem("rotational_augmentation", rotating, promotes=["*"])
            loads = LoadsComp(**shape_opts, **loss_opts, **failure)
            self.add_subsystem("loads", loads, promotes=["*", ("omega", "rpm")])
            self.add_subsystem("integration", RotorIntegrationComp(**shape_opts, **failure), promotes=["*"])
            performance = PerformanceComp(num_nodes=nn, **failure)
            self.add_subsystem("performance", performance, promotes=["*", ("omega", "rpm")])

        self.set_input_defaults("rpm", val=np.full(nn, 1000.0), units="rpm")
        self.set_input_defaults("Vx", val=np.zeros(nn), units="m/s")
        self.set_input_defaults("collective_pitch", val=np.zeros(nn), units="rad")
        self.set_input_defaults("rotor_radius", val=1.0, units="m")
        if opt["atmosphere"] == "given":
            self.set_input_defaults("density", val=np.full(nn, 1.225), units="kg/m**3")
            self.set_input_defaults("dynamic_viscosity", val=np.full(nn, 1.79e-5), units="Pa*s")
        if sections:
            self.set_input_defaults("thickness", val=polar.thickness, units="unitless")
        if ncp is None:
            self.set_input_defaults("chord", val=np.full(nr, 0.1), units="m")
            self.set_input_defaults("twist", val=np.full(nr, 0.3), units="rad")

    def _add_blade_spline(self, ncp):
        """chord and twist at the stations as B-splines of ``ncp`` control points each."""
        order = self.options["spline_order"]
        if ncp < order:
            raise ValueError(
                f"{self.msginfo}: num_control_points must be at least spline_order = {order}, got {ncp}"
            )
        spline = om.SplineComp(
            method="bsplines",
            x_interp_val=span_fractions(self.options["num_radial"]),
            num_cp=ncp,
            interp_options={"order": order},
        )
        for name, units, value in (("chord", "m", 0.1), ("twist", "rad", 0.3)):
            spline.add_spline(
                y_cp_name=f"{name}_cp", y_interp_name=name, y_units=units, y_cp_val=np.full(ncp, value)
            )
        self.add_subsystem("blade_spline", spline, promotes=["*"])
