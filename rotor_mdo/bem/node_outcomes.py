"""Per-node outcomes of the fused analysis with ``on_failure="report"``: which flight conditions
(nodes) have no analysis, the donor flight condition they are analysed with, and the rows of the
partials that are zeroed for them (docs/theory.md, "Per-node outcomes").

Node arrays have the leading num_nodes axis; station arrays the shape (num_nodes, num_radial) or
(num_nodes, num_radial, num_azimuthal).
"""

import numpy as np

from rotor_mdo.atmosphere.atmosphere_comp import outside_troposphere
from rotor_mdo.bem.station_residual import INVALID_INPUT, SOLVED, node_status
from rotor_mdo.utils.node_masks import with_donor


def add_status_output(component, num_nodes):
    """Declare the discrete output ``status`` (num_nodes,) of ``component``: every node's outcome."""
    component.add_discrete_output(
        "status", val=np.zeros(num_nodes, dtype=int), desc="outcome of every node: 0 solved, else failed"
    )


def invalid_nodes(inputs, node_inputs, isa):
    """True at every node (flight condition) whose own inputs have no analysis: a non-finite value of
    one of ``node_inputs``, a rotor speed ``omega`` not positive, and a density or viscosity not
    positive (inputs) or an altitude outside the ISA troposphere (with ``isa``)."""
    real = {name: np.real(inputs[name]) for name in node_inputs}
    invalid = ~np.all([np.isfinite(value) for value in real.values()], axis=0)
    with np.errstate(invalid="ignore"):
        invalid |= ~(real["omega"] > 0)
        if isa:
            invalid |= outside_troposphere(np.where(invalid, 0.0, real["altitude"]))
        else:
            invalid |= ~(real["density"] > 0) | ~(real["dynamic_viscosity"] > 0)
    return invalid


def no_flow_nodes(stations):
    """True at every node with a station that sees no flow (Re = 0: no inflow angle is defined)."""
    return ~(np.real(stations.Re) > 0).reshape(stations.Re.shape[0], -1).all(axis=1)


def solve_with_donors(solve, inputs, node_inputs, failed, status):
    """Solve until no node fails that has not failed before: every failure found gives its nodes
    the inputs of the first node that has not failed (:func:`~rotor_mdo.utils.node_masks.with_donor`)
    and the nodes are solved again, so that the result at every other node is as alone.

    Parameters
    ----------
    solve : callable
        ``solve(values)`` solves at a dict of inputs and returns ``(result, failing, code)``:
        ``failing`` (num_nodes,) True at the nodes whose analysis failed (None: none), ``code``
        their status (an int, or an int array (num_nodes,)).
    inputs : mapping
        The component's inputs.
    node_inputs : sequence of str
        The inputs with a leading num_nodes axis that a failed node takes from its donor.
    failed : ndarray of bool
        (num_nodes,) the nodes failed before the first solve.
    status : ndarray of int
        (num_nodes,) the status of every node before the first solve.

    Returns
    -------
    (result, status, failed, values)
        The result of the last solve and the inputs it was found at (both None if every node has
        failed), the status of every node with the codes of the failures found, and the mask of the
        failed nodes (new arrays).

    Raises
    ------
    RuntimeError
        Where a solve fails at nodes that have all failed before (they have a donor's inputs, which
        the solve before did not fail at).
    """
    status, failed = np.array(status), np.array(failed, dtype=bool)
    while True:  # ends: every pass that does not return fails one more node
        values = with_donor(inputs, node_inputs, failed)
        if values is None:
            return None, status, failed, None
        result, failing, code = solve(values)
        if failing is None or not np.any(failing):
            return result, status, failed, values
        new = failing & ~failed
        if not np.any(new):
            raise RuntimeError(f"the solve failed again at nodes {np.flatnonzero(failing).tolist()}")
        status[new] = np.broadcast_to(code, status.shape)[new]
        failed |= new


def solve_reporting(solve, inputs, node_inputs, invalid, station_status):
    """The report-mode solve: every node that has an analysis solved, the others reported.

    Parameters
    ----------
    solve : callable
        ``solve(values)`` solves at a dict of inputs without raising for a station without root
        and returns ``(result, no_flow)``: ``no_flow`` (num_nodes,) True at the nodes with a
        station that sees no flow (result then unused; None: no such node).
    inputs : mapping
        The component's inputs.
    node_inputs : sequence of str
        The inputs with a leading num_nodes axis that a failed node takes from its donor.
    invalid : ndarray of bool
        (num_nodes,) the nodes whose own inputs have no analysis.
    station_status : callable
        ``station_status()``: the outcome of every station of the last solve.

    Returns
    -------
    (result, status, values)
        The result of the last solve and the inputs it was found at (both None if every node has
        failed), and the status of every node (int): INVALID_INPUT for the ``invalid`` nodes and
        those without flow, then the search outcome (node_status) of the others. Every station of
        the result has a root (the failed nodes' the donor's: loads, partials and the Newton steps
        of complex step are evaluated there), which the caller discards.
    """

    def solve_nodes(values):
        result, no_flow = solve(values)
        if no_flow is not None and np.any(no_flow):  # the search is not run: no status to read
            return result, no_flow, INVALID_INPUT
        search = node_status(station_status())
        return result, search != SOLVED, search

    status = np.where(invalid, INVALID_INPUT, SOLVED)
    result, status, _, values = solve_with_donors(solve_nodes, inputs, node_inputs, invalid, status)
    return result, status, values


def undefined_nodes(values, divisors):
    """True at the nodes with a non-finite integrand (``values``: j, station shape) or a zero rotor
    total among the ``divisors`` (k, num_nodes: the totals a quotient of the performance divides
    by), where ``on_failure="report"`` gives UNDEFINED_RESULT."""
    divisors = np.real(np.asarray(divisors))
    by_node = np.moveaxis(np.real(values), 1, 0).reshape(divisors.shape[1], -1)
    return ~np.isfinite(by_node).all(axis=1) | np.any(divisors == 0, axis=0)
