"""The loads side of FusedRotorComp: the record of one analysis, and the loads and their derivatives
at the root, by the compiled kernels where the polar has compiled tables and by numpy otherwise.

Pure functions of a :class:`~rotor_mdo.bem.station_residual.StationResidual` and a
:class:`~rotor_mdo.bem.fused_stations.Solution`; station arrays have the shape
(num_nodes, num_radial) or (num_nodes, num_radial, num_azimuthal), node arrays are broadcast along
axis 0.
"""

from typing import NamedTuple

import numpy as np

from rotor_mdo.bem.compiled_stations import Input, station_loads_and_derivatives
from rotor_mdo.bem.fused_chain import (
    EXPLICIT_INPUTS,
    STATION_INPUTS,
    integrand_partials,
    integrand_values,
    station_totals,
)
from rotor_mdo.bem.fused_stations import Solution, load_arguments
from rotor_mdo.bem.loads import check_loads, station_load_partials, station_loads
from rotor_mdo.bem.node_outcomes import undefined_nodes
from rotor_mdo.bem.performance_comp import ROTOR_INPUTS
from rotor_mdo.bem.rotor_integration_comp import ROTOR_TOTALS
from rotor_mdo.bem.station_residual import SOLVED, UNDEFINED_RESULT


class Analysis(NamedTuple):
    """What FusedRotorComp's compute leaves for compute_partials at the same inputs."""

    solution: Solution  # None where every node has failed (reported)
    status: np.ndarray  # (num_nodes,) int, every node's outcome (all SOLVED where failures raise)
    inputs: object  # the inputs analysed: with on_failure="report" the donor's at the failed nodes
    cl: np.ndarray  # station shape, at the root
    cd: np.ndarray
    loads: dict  # station_loads at the root
    values: np.ndarray  # the integrands (j, station shape): fused_chain.integrand_values
    totals: np.ndarray  # the rotor totals (5, num_nodes), in the order of ROTOR_TOTALS

    def make_read_only(self):
        """Make every array of the record read-only (the memo shares them with station_values)."""
        arrays = [self.status, self.cl, self.cd, self.values, self.totals, *(self.loads or {}).values()]
        arrays += [] if self.solution is None else [self.solution.phi]
        for array in arrays:
            if array is not None:
                array.flags.writeable = False


def _numpy_load_arguments(residual, solution, omega, polar=None):
    """The arguments of :func:`~rotor_mdo.bem.loads.station_loads` at the root; ``polar`` the
    PolarEvaluation there (evaluated if None), ``omega`` (rad/s) broadcast against the stations."""
    phi, stations = solution.phi, solution.stations
    if polar is None:
        polar = residual.section(phi, stations)[0]
    loss = residual.loss(phi, stations, solution.radii)
    return load_arguments(solution, polar, omega, loss)


def _compiled_loads(residual, solution, with_derivatives):
    """The compiled loads (and their derivatives) at the root: station_loads_and_derivatives."""
    arrays = (solution.phi, solution.kernel_input, solution.radii)
    return station_loads_and_derivatives(
        *arrays, residual.compiled_tables, residual.loss_settings, with_derivatives
    )


def loads_at_root(residual, solution, omega):
    """Cl, Cd and the loads (:func:`~rotor_mdo.bem.loads.station_loads`) at the root of ``solution``;
    ``omega`` (rad/s) broadcast against the stations."""
    if solution.kernel_input is not None:
        loads, _ = _compiled_loads(residual, solution, False)
        return loads.pop("Cl"), loads.pop("Cd"), loads
    arguments = _numpy_load_arguments(residual, solution, omega)
    return arguments[1], arguments[2], station_loads(*arguments)


def integrand_derivatives(residual, solution, omega, loads, pathname):
    """The total derivatives of the integrands (fused_chain.INTEGRANDS) with respect to the station
    inputs (through phi) and their explicit partials in density and omega (fused_chain.station_totals).

    ``loads`` are those of :func:`loads_at_root` at the same root: the numpy path takes them as they
    are; the compiled kernel computes them again with their derivatives, in the same pass (one
    kernel call either way).
    """
    if solution.kernel_input is not None:
        derivatives = _compiled_loads(residual, solution, True)[1]
        totals = {name: derivatives[Input[name]] for name in (*STATION_INPUTS, *EXPLICIT_INPUTS)}
        if len(derivatives) > Input.thickness:
            totals["thickness"] = derivatives[Input.thickness]
        return totals
    d = residual.sensitivities(solution.phi, solution.stations, solution.radii, pathname)
    arguments = _numpy_load_arguments(residual, solution, omega, d.polar)
    return station_totals(integrand_partials(loads, station_load_partials(*arguments)), d)


def with_loads_and_totals(analysis, residual, omega, weight, report, pathname):
    """``analysis`` with Cl, Cd, the loads, the integrands and the rotor totals at its root.

    ``omega`` (rad/s) is broadcast against the stations and ``weight`` is the midpoint-rule weight
    dr / N_a (m). A load that is not finite raises an AnalysisError (check_loads); with ``report``
    (``on_failure="report"``) the status gains UNDEFINED_RESULT instead at the nodes with a
    non-finite integrand or a zero T, Q, T* or P_axial, which a quotient of the performance divides by.
    """
    solution, status = analysis.solution, analysis.status
    cl, cd, loads = loads_at_root(residual, solution, omega)
    if not report:
        check_loads(pathname, loads, solution.stations.Vx, solution.phi)
    values = integrand_values(loads)
    totals = weight * values.sum(axis=tuple(range(2, values.ndim)))
    if report:
        divisors = totals[[list(ROTOR_TOTALS).index(name) for name in ROTOR_INPUTS]]
        status = np.where((status == SOLVED) & undefined_nodes(values, divisors), UNDEFINED_RESULT, status)
    return analysis._replace(status=status, cl=cl, cd=cd, loads=loads, values=values, totals=totals)
