"""The variables of the components: one table of units, start values and descriptions.

Every component declares the variables of :data:`VARIABLES` through :func:`add_variables`, so that a
variable has the same unit, start value and description wherever it is declared, and OpenMDAO can
promote the inputs of several components to one name without ambiguity. A description with
``{site}`` names where the variable is given: at the stations (the default) or at the reference
section of the ideal-loading design.
"""

STATIONS = "at the stations"
REFERENCE_SECTION = "at the reference section"

# name: (units, start value, description).
VARIABLES = {
    # Flight condition and air, one value per node.
    "Vx": ("m/s", 0.0, "axial free-stream velocity"),
    "Vy": ("m/s", 0.0, "in-plane free-stream component along y, eq. (62)"),
    "Vz": ("m/s", 0.0, "in-plane free-stream component along z, eq. (62)"),
    "omega": ("rad/s", 100.0, "rotor speed Omega"),
    "rpm": ("rpm", 1000.0, "rotor speed"),
    "collective_pitch": ("rad", 0.0, "collective pitch, added to the twist of every station"),
    "altitude": ("m", 0.0, "geometric altitude above mean sea level"),
    "density": ("kg/m**3", 1.225, "air density"),
    "dynamic_viscosity": ("Pa*s", 1.79e-5, "dynamic viscosity of the air"),
    "speed_of_sound": ("m/s", 340.0, "speed of sound"),
    # Blade geometry.
    "rotor_radius": ("m", 1.0, "rotor tip radius R"),
    "hub_radius": ("m", 0.2, "hub radius R_hub"),
    "chord": ("m", 0.1, "chord at the stations"),
    "twist": ("rad", 0.3, "blade twist (pitch) angle"),
    "radius": ("m", 0.5, "station radius r"),
    "dr": ("m", 0.1, "width of each annulus, (R - R_hub) / N"),
    "sigma": ("unitless", 0.1, "local solidity B c / (2 pi r), eq. (32)"),
    # Inflow without induction.
    "axial_velocity": ("m/s", 0.0, "axial inflow velocity Vx {site}, without induction"),
    "tangential_velocity": ("m/s", 1.0, "tangential inflow velocity Vt {site}, without induction, eq. (62)"),
    "Re": ("unitless", 1.0e6, "chord Reynolds number {site}, rho W0 c / mu with W0 = sqrt(Vx^2 + Vt^2)"),
    # Induced velocities and loads per unit span, all blades.
    "u_x": ("m/s", 1.0, "axial velocity through the disk, eq. (31) (eq. (59) of the ideal loading)"),
    "u_theta": ("m/s", 0.1, "swirl velocity at the disk, eq. (30) (eq. (57) of the ideal loading)"),
    "dT_dr": ("N/m", 1.0, "thrust per unit span, eq. (9)"),
    "dQ_dr": ("N*m/m", 1.0, "torque per unit span, eq. (15)"),
    "dT_star_dr": ("N/m", 1.0, "thrust without profile drag per unit span, eq. (18)"),
    "dE_dr": ("W/m", 1.0, "energy loss rate per unit span, Omega dQ - Vx dT, eq. (47)"),
    # Rotor totals.
    "thrust": ("N", 1.0, "rotor thrust T"),
    "torque": ("N*m", 1.0, "rotor torque Q"),
    "thrust_star": ("N", 1.0, "rotor thrust without profile drag T*, eq. (18)"),
    "energy_loss": ("W", 1.0, "energy loss rate Omega Q - Vx T, eq. (47)"),
    "axial_momentum_power": ("W", 1.0, "power absorbed by the axial flow, integral of u_x dT"),
    # Rotor performance (Table 3 and section IV.A).
    "power": ("W", 1.0, "shaft power P = Omega Q"),
    "efficiency": ("unitless", 1.0, "propulsive efficiency eta = Vx T / P (0 in hover)"),
    "figure_of_merit": ("unitless", 1.0, "figure of merit (T / P) sqrt(T / (2 rho pi R^2)), Table 3"),
    "CT": ("unitless", 1.0, "thrust coefficient T / (rho n^2 D^4), propeller convention"),
    "CQ": ("unitless", 1.0, "torque coefficient Q / (rho n^2 D^5), propeller convention"),
    "CP": ("unitless", 1.0, "power coefficient P / (rho n^3 D^5), propeller convention"),
    "advance_ratio": ("unitless", 1.0, "advance ratio J = Vx / (n D)"),
    "eta_1": ("unitless", 1.0, "axial efficiency Vx T / P_axial, eq. (12)"),
    "eta_2": ("unitless", 0.9, "swirl (rotational) efficiency eta_2, eqs. (20), (56)"),
    "eta_3": ("unitless", 1.0, "profile-drag efficiency T / T*, eq. (39) corrected"),
    "CT_rotorcraft": ("unitless", 1.0, "thrust coefficient T / (rho pi R^2 (Omega R)^2), rotorcraft"),
    "CQ_rotorcraft": ("unitless", 1.0, "torque coefficient Q / (rho pi R^3 (Omega R)^2), rotorcraft"),
    # Ideal-loading design (section V).
    "reference_radius": ("m", 0.5, "radius r_ref of the reference section"),
    "reference_chord": ("m", 0.1, "chord c_ref of the reference section"),
    "reference_solidity": (
        "unitless",
        0.1,
        "local solidity B c_ref / (2 pi r_ref) of the reference section, eq. (32)",
    ),
    "alpha": ("rad", 0.1, "angle of attack at the stations"),
    "Cl": ("unitless", 1.0, "lift coefficient at the stations"),
    "Cl_2d": (
        "unitless",
        1.0,
        "the 2-D polar's lift coefficient at the stations, before rotational augmentation",
    ),
    "Cd": ("unitless", 0.01, "drag coefficient at the stations"),
    "alpha_star": ("rad", 0.1, "angle of attack alpha* of the operating point"),
    "Cl_star": ("unitless", 1.0, "lift coefficient Cl* at the operating point"),
    "Cd_star": ("unitless", 0.01, "drag coefficient Cd* at the operating point"),
    "phi_ref": ("rad", 0.2, "inflow angle of the reference section"),
    "u_x_ref": ("m/s", 1.0, "axial velocity through the disk at the reference section, eq. (31)"),
    "u_theta_ref": ("m/s", 0.1, "swirl velocity at the reference section, eq. (30)"),
    "ideal_loading_constant": ("m/s", 1.0, "ideal-loading constant S of eq. (55)"),
    "loss_factor": ("unitless", 1.0, "Prandtl tip and hub loss factor F"),
}


def add_variables(component, shape, names, kind="input", site=STATIONS, defaults=None, **bounds):
    """Declare the variables ``names`` of :data:`VARIABLES` as inputs (or, with ``kind="output"``,
    outputs) of ``component``, each of ``shape``.

    ``site`` completes the descriptions that name where the variable is given; ``defaults`` (name:
    value) replaces the start values of the table where a component needs others; ``bounds``
    (lower, upper) apply to all ``names``.
    """
    add = component.add_input if kind == "input" else component.add_output
    defaults = defaults or {}
    for name in names:
        units, val, desc = VARIABLES[name]
        add(
            name, val=defaults.get(name, val), shape=shape, units=units, desc=desc.format(site=site), **bounds
        )


def units_and_descriptions(names):
    """{name: (units, description)} of the variables ``names``, for the modules that list a group of
    them (the rotor totals, the performance metrics)."""
    return {name: (VARIABLES[name][0], VARIABLES[name][2].format(site=STATIONS)) for name in names}
