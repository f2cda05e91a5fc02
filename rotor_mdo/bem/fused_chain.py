"""The chain rule of FusedRotorComp: from the station loads to the derivatives of the rotor totals.

FusedRotorComp solves phi inside ``compute``, so its partials carry phi's sensitivities by hand: at
every station, by the implicit function theorem, dphi/dq = -(dR/dq) / (dR/dphi) (eq. 37 is one
equation per station), and every integrand I of the rotor totals then has the total derivative

    dI/dq = dI/dq|phi + (dI/dphi|alpha - dI/dalpha) dphi/dq,    alpha = twist - phi,

with dI/dalpha = dI/dCl dCl/dalpha + dI/dCd dCd/dalpha (:func:`station_totals`). The station inputs
q then depend on the component's inputs through the geometry (eq. 32) and the inflow (eq. 62).

Index legend of the arrays here:

- ``j``: the integrand, in the order of :data:`INTEGRANDS` (dT/dr, dQ/dr, dT*/dr, dE/dr and
  u_x dT/dr, whose midpoint sums are the rotor totals thrust, torque, thrust_star, energy_loss and
  axial_momentum_power);
- ``n``: the flight condition (num_nodes); ``r``: the radial station (num_radial); ``a``: the
  azimuthal station (num_azimuthal, an axis only where it is above 1);
- ``q``: a station input of the residual and the loads, :data:`STATION_INPUTS`, or one of
  :data:`EXPLICIT_INPUTS`, on which the integrands depend only explicitly;
- ``o``: a performance output (:data:`~rotor_mdo.bem.performance_comp.OUTPUTS`).

Station arrays have the shape (n, r) or (n, r, a); the integrands and their derivatives are stacked
along a leading ``j`` axis, (j, n, r[, a]). The steps, in order: :func:`station_totals` (through
phi, per station), :func:`component_totals` (through the geometry and the inflow, per station),
:func:`rotor_total_partials` (the midpoint rule: (j, n, r) for chord and twist, (j, n) for the
others), :func:`through_altitude` (ISA air) and :func:`performance_partials` (o, n[, r]). The
compiled mirrors of :func:`integrand_partials` and :func:`station_totals` are in
:mod:`~rotor_mdo.bem.compiled_stations`.
"""

import numpy as np

from rotor_mdo.bem.performance_comp import OUTPUTS as PERFORMANCE_OUTPUTS
from rotor_mdo.bem.performance_comp import performance_metrics
from rotor_mdo.bem.rotor_integration_comp import INTEGRALS, ROTOR_TOTALS
from rotor_mdo.geometry.blade_geometry_comp import local_solidity_partials
from rotor_mdo.inflow.inflow_comp import chord_reynolds_partials

# The integrands of the rotor totals: the loads of INTEGRALS, then u_x dT/dr.
INTEGRANDS = (*INTEGRALS.values(), "axial_power")
# The station inputs through which phi depends on the component's inputs.
STATION_INPUTS = ("sigma", "twist", "radius", "Vx", "Vt", "Re", "rotor_radius", "hub_radius")
# Inputs of the loads that do not enter the residual: density and rotor speed (rad/s).
EXPLICIT_INPUTS = ("density", "omega")


def declare_total_partials(component, output, wrt, num_nodes, num_radial):
    """Declare the partials of a (num_nodes,) output of ``component`` in the inputs ``wrt``.

    A dense block for chord, twist and thickness (the fastest for OpenMDAO to apply) but, at one flight
    condition, the same entries as rows and cols (the cheapest to set there, equally fast to
    apply); a column for each radius; diagonal in the flight-condition inputs. Their values are set
    flat (chord, twist) or as (num_nodes,) arrays.
    """
    nodes = np.arange(num_nodes)
    for name in wrt:
        if name in ("chord", "twist", "thickness"):
            if num_nodes == 1:
                rows, cols = np.zeros(num_radial, dtype=int), np.arange(num_radial)
                component.declare_partials(output, name, rows=rows, cols=cols)
            else:
                component.declare_partials(output, name)
        elif name in ("rotor_radius", "hub_radius"):
            component.declare_partials(output, name, rows=nodes, cols=np.zeros_like(nodes))
        else:
            component.declare_partials(output, name, diagonal=True)


def blade_inputs(by_input):
    """The inputs with one value per radial station among the keys of ``by_input``: chord and twist,
    and the thickness ratio where the sections have one."""
    return ("chord", "twist", "thickness") if "thickness" in by_input else ("chord", "twist")


def integrand_values(loads):
    """The integrands (j, station shape) from the loads of :func:`~rotor_mdo.bem.loads.station_loads`."""
    return np.stack([loads[name] for name in INTEGRALS.values()] + [loads["u_x"] * loads["dT_dr"]])


def integrand_partials(loads, load_partials):
    """The partials of the integrands in the load arguments, each (j, station shape).

    ``loads`` and ``load_partials`` are :func:`~rotor_mdo.bem.loads.station_loads` and
    :func:`~rotor_mdo.bem.loads.station_load_partials`; u_x dT/dr by the product rule.
    """
    u_x, dT = loads["u_x"], loads["dT_dr"]
    shape = np.shape(u_x)
    partials = {}
    for name in load_partials["dT_dr"]:
        # Filled by assignment, which broadcasts scalars and node or radial arrays for free.
        stacked = np.empty((len(INTEGRANDS), *shape), dtype=np.result_type(u_x, float))
        for j, load in enumerate(INTEGRALS.values()):
            stacked[j] = load_partials[load][name]
        stacked[-1] = u_x * load_partials["dT_dr"][name] + dT * load_partials["u_x"][name]
        partials[name] = stacked
    return partials


def station_totals(partials, sensitivities):
    """d(integrand)/dq through phi for the station inputs, and the explicit partials.

    Parameters
    ----------
    partials : dict
        :func:`integrand_partials`.
    sensitivities : ResidualSensitivities
        The residual's partials at the root (:func:`~rotor_mdo.bem.station_residual.residual_sensitivities`),
        with the polar evaluation at alpha = twist - phi.

    Returns
    -------
    dict
        For every name of :data:`STATION_INPUTS` and :data:`EXPLICIT_INPUTS`, a (j, station shape)
        array: dI/dq = I_q + (I_phi - I_alpha) dphi/dq, dphi/dq = -R_q / R_phi.
    """
    d, p = sensitivities, partials
    polar = d.polar
    through_alpha = p["Cl"] * polar.dcl_dalpha + p["Cd"] * polar.dcd_dalpha
    along_phi = p["phi"] - through_alpha
    explicit = {
        "sigma": p["sigma"],
        "twist": through_alpha,
        "radius": p["radius"],
        "Vx": p["axial_velocity"],
        "Vt": p["tangential_velocity"],
        "Re": p["Cl"] * polar.dcl_dre + p["Cd"] * polar.dcd_dre,
        "rotor_radius": p["rotor_radius"],
        "hub_radius": p["hub_radius"],
    }
    if d.lift_geometry is not None:
        # Rotational augmentation: Cl depends on sigma and the blade angle beyond alpha.
        explicit["sigma"] = explicit["sigma"] + p["Cl"] * d.lift_geometry.sigma
        explicit["twist"] = explicit["twist"] + p["Cl"] * d.lift_geometry.twist
    totals = {name: along_phi * (-getattr(d, name) / d.phi) + explicit[name] for name in STATION_INPUTS}
    for name in EXPLICIT_INPUTS:
        totals[name] = p[name]
    if d.thickness is not None:
        # Sections with a thickness ratio t: t enters the residual and the loads through Cl and Cd.
        explicit_thickness = p["Cl"] * polar.dcl_dt + p["Cd"] * polar.dcd_dt
        totals["thickness"] = along_phi * (-d.thickness / d.phi) + explicit_thickness
    return totals


def component_totals(totals, stations, omega, chord, density, viscosity, span_fraction, num_blades, azimuth):
    """d(integrand)/d(component input) at every station: the station totals chained through the
    geometry (eq. 32) and the inflow (eq. 62, Re = rho W0 c / mu).

    Parameters
    ----------
    totals : dict
        :func:`station_totals`.
    stations : Stations
        The stations' sigma, twist, radius, Vx, Vt and Re.
    omega, chord, density, viscosity, span_fraction : ndarray
        Rotor speed (rad/s), chord (m), air density (kg/m**3) and viscosity (Pa*s) and the
        stations' fraction of the span, each broadcast against the station arrays.
    num_blades : int
        Number of blades B.
    azimuth : (ndarray, ndarray) or None
        sin psi and cos psi of the azimuthal stations, None for axial inflow.

    Returns
    -------
    dict
        (j, station shape) arrays for chord, twist, rotor_radius, hub_radius, omega, Vx, density,
        dynamic_viscosity and, with ``azimuth``, Vy and Vz.
    """
    t = totals
    radius = stations.radius
    dsigma_dchord, dsigma_dradius = local_solidity_partials(num_blades, chord, radius)
    d_Re = chord_reynolds_partials(density, viscosity, chord, stations.Vx, stations.Vt)
    # Vt = Omega r + v_y sin psi - v_z cos psi: dVt/dOmega = r, dVt/dr = Omega.
    along_Vt = t["Vt"] + t["Re"] * d_Re.Vt
    along_radius = t["radius"] + t["sigma"] * dsigma_dradius + along_Vt * omega
    by_input = {
        "chord": t["sigma"] * dsigma_dchord + t["Re"] * d_Re.chord,
        "twist": t["twist"],
        # r = R_hub + x (R - R_hub): dr/dR = x, dr/dR_hub = 1 - x.
        "rotor_radius": along_radius * span_fraction + t["rotor_radius"],
        "hub_radius": along_radius * (1.0 - span_fraction) + t["hub_radius"],
        "omega": along_Vt * radius + t["omega"],
        "Vx": t["Vx"] + t["Re"] * d_Re.Vx,
        "density": t["density"] + t["Re"] * d_Re.density,
        "dynamic_viscosity": t["Re"] * d_Re.dynamic_viscosity,
    }
    if "thickness" in t:
        by_input["thickness"] = t["thickness"]
    if azimuth is not None:
        sin_psi, cos_psi = azimuth
        by_input["Vy"] = along_Vt * sin_psi
        by_input["Vz"] = -along_Vt * cos_psi
    return by_input


def rotor_total_partials(by_input, values, weight, d_weight, node_inputs):
    """d(rotor total j)/d(component input) by the midpoint rule X_j = w sum of I_j, w = dr / N_a.

    ``by_input`` is :func:`component_totals`, ``values`` the integrands (j, station shape),
    ``weight`` w (m) and ``d_weight`` dw/dR = -dw/dR_hub (unitless); ``node_inputs`` the
    flight-condition inputs. Returns the partials, (j, n, r) for chord and twist (summed over
    azimuth) and (j, n) for the others, and the rotor totals (j, n).
    """
    station_axes = tuple(range(2, values.ndim))  # all but the integrand and the node
    station_sums = values.sum(axis=station_axes)
    summed = {
        name: weight * by_input[name].sum(axis=station_axes)
        for name in ("rotor_radius", "hub_radius", *node_inputs)
    }
    summed["rotor_radius"] += d_weight * station_sums
    summed["hub_radius"] -= d_weight * station_sums
    for name in blade_inputs(by_input):
        block = by_input[name]
        summed[name] = weight * (block.sum(axis=3) if block.ndim == 4 else block)
    return summed, weight * station_sums


def through_altitude(summed, air):
    """Replace the partials in density and viscosity by those in altitude, where the ISA atmosphere
    (``air``, its AirProperties) gives both."""
    summed["altitude"] = (
        summed.pop("density") * air.d_density + summed.pop("dynamic_viscosity") * air.d_dynamic_viscosity
    )


def performance_dependencies(inputs, density_source):
    """For every performance output, the component inputs (of ``inputs``) it depends on: all of them
    for an output of the rotor totals (a total of node n depends on every chord, twist and radius and
    on the flight condition of node n); for advance_ratio its own inputs only, density through
    ``density_source`` ('altitude' with the ISA atmosphere, else 'density')."""
    one = np.ones(1)
    keys = performance_metrics(one, one, one, one, one, one, one, 1.0)[1]
    dependencies = {}
    for output in PERFORMANCE_OUTPUTS:
        direct = [name for (out, name) in keys if out == output]
        if any(name in ROTOR_TOTALS for name in direct):
            dependencies[output] = list(inputs)
        else:
            dependencies[output] = [
                name for name in inputs if name in direct or (name == density_source and "density" in direct)
            ]
    return dependencies


def performance_partials(metric_partials, summed, wanted, d_density_d_altitude=None):
    """d(performance output)/d(component input): the chain rule through performance_metrics.

    Parameters
    ----------
    metric_partials : dict
        :func:`~rotor_mdo.bem.performance_comp.performance_metrics`' partials, keyed (output, input).
    summed : dict
        :func:`rotor_total_partials` (with :func:`through_altitude` where it applies).
    wanted : dict
        For every performance output o, the component inputs it depends on.
    d_density_d_altitude : ndarray, optional
        drho/dh (kg/m**4) where density comes from altitude, for the metrics' own density partial.

    Returns
    -------
    dict
        ``{(output, input): block}``, (n, r) for chord and twist, (n,) for the others.
    """
    outputs = list(wanted)
    # d(output)/d(total) as one array (o, j, n), zero where independent.
    num_nodes = next(iter(summed.values())).shape[1]
    dtype = np.result_type(*summed.values())
    through_totals = np.zeros((len(outputs), len(ROTOR_TOTALS), num_nodes), dtype=dtype)
    totals = list(ROTOR_TOTALS)
    for (output, name), value in metric_partials.items():
        if name in ROTOR_TOTALS:
            through_totals[outputs.index(output), totals.index(name)] = value
    # Sum over the totals j, for the blade inputs (input, j, n, r) and the others (input, j, n).
    blade = blade_inputs(summed)
    others = [name for name in summed if name not in blade]
    chained = dict(
        zip(
            blade,
            np.einsum("okn,jknr->jonr", through_totals, np.stack([summed[n] for n in blade])),
            strict=True,
        )
    )
    chained.update(
        zip(
            others,
            np.einsum("okn,jkn->jon", through_totals, np.stack([summed[n] for n in others])),
            strict=True,
        )
    )
    # The metrics' direct partials in Vx, omega, R and rho (through altitude with the ISA atmosphere).
    for (output, name), value in metric_partials.items():
        if name in ROTOR_TOTALS:
            continue
        if name == "density" and d_density_d_altitude is not None:
            name, value = "altitude", value * d_density_d_altitude
        chained[name][outputs.index(output)] += value
    return {(output, name): chained[name][k] for k, output in enumerate(outputs) for name in wanted[output]}
