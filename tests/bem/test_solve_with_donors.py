"""solve_with_donors and solve_reporting on a made-up per-node solve: each failure found gives its
nodes the first good node's inputs and solves again, until no node that has not failed fails."""

import numpy as np
import pytest

from rotor_mdo.bem.node_outcomes import solve_reporting, solve_with_donors
from rotor_mdo.bem.station_residual import INVALID_INPUT, NO_BRACKET, NOT_CONVERGED, SOLVED

NEGATIVE, LARGE = 5, 7  # two made-up status codes


class OneKindPerSolve:
    """Fails the nodes with x < 0 (code NEGATIVE); only where there are none, those with x > 10
    (code LARGE), as a solve that stops at the first kind of failure; records every x it sees."""

    def __init__(self):
        self.seen = []

    def __call__(self, values):
        x = values["x"]
        self.seen.append(x.copy())
        if np.any(x < 0):
            return None, x < 0, NEGATIVE
        if np.any(x > 10):
            return None, x > 10, LARGE
        return 2.0 * x + values["shared"], None, SOLVED


def test_each_failure_found_takes_the_first_good_nodes_inputs_until_none_fails():
    inputs = {"x": np.array([1.0, -1.0, 20.0, 2.0]), "shared": np.array([0.5])}
    failed = np.array([True, False, False, False])  # node 0 failed before (status 3)
    status = np.array([3, SOLVED, SOLVED, SOLVED])
    solve = OneKindPerSolve()
    result, new_status, new_failed, values = solve_with_donors(solve, inputs, ["x"], failed, status)
    # Donors in turn: node 1 (fails, x < 0), node 2 (fails, x > 10), node 3 (solves).
    expected_seen = [[-1.0, -1.0, 20.0, 2.0], [20.0, 20.0, 20.0, 2.0], [2.0, 2.0, 2.0, 2.0]]
    np.testing.assert_array_equal(solve.seen, expected_seen)
    assert new_status.tolist() == [3, NEGATIVE, LARGE, SOLVED]
    assert new_failed.tolist() == [True, True, True, False]
    np.testing.assert_array_equal(result, [4.5, 4.5, 4.5, 4.5])
    np.testing.assert_array_equal(values["x"], [2.0, 2.0, 2.0, 2.0])
    # The arguments are left as they were.
    assert inputs["x"].tolist() == [1.0, -1.0, 20.0, 2.0] and failed.tolist() == [True, False, False, False]
    assert status.tolist() == [3, SOLVED, SOLVED, SOLVED]


def test_a_code_per_node_is_taken_at_the_new_failures_only():
    codes = np.array([11, 12, 13])

    def solve(values):
        failing = values["x"] > 0
        return values["x"], failing, codes

    inputs = {"x": np.array([0.0, 1.0, 1.0])}
    _, status, failed, _ = solve_with_donors(solve, inputs, ["x"], np.zeros(3, bool), np.zeros(3, int))
    assert status.tolist() == [SOLVED, 12, 13] and failed.tolist() == [False, True, True]


def test_every_node_failed_gives_no_result():
    def solve(values):
        return values["x"], values["x"] < 0, NEGATIVE

    inputs = {"x": np.array([-1.0, -2.0])}
    result, status, failed, values = solve_with_donors(
        solve, inputs, ["x"], np.zeros(2, bool), np.zeros(2, int)
    )
    assert result is None and values is None
    assert status.tolist() == [NEGATIVE, NEGATIVE] and failed.all()


def test_a_failure_only_at_nodes_failed_before_raises():
    # A solve that fails node 0 whatever its inputs: node 0's donor inputs fail it again.
    def solve(values):
        return values["x"], np.array([True, False]), NEGATIVE

    with pytest.raises(RuntimeError, match=r"nodes \[0\]"):
        solve_with_donors(
            solve, {"x": np.array([1.0, 2.0])}, ["x"], np.array([True, False]), np.zeros(2, int)
        )


def test_solve_reporting_marks_nodes_without_flow_before_it_reads_the_search_status():
    # x == 0: no flow (the solve stops before the search); x > 5: a station without bracket, x > 3:
    # one not converged; two stations per node.
    calls = []

    def solve(values):
        x = values["x"]
        calls.append(x.copy())
        if np.any(x == 0):
            return None, x == 0
        return 10.0 * x, None

    def station_status():
        x = calls[-1][:, np.newaxis] * np.array([1.0, 1.5])
        return np.where(x > 5, NO_BRACKET, np.where(x > 3, NOT_CONVERGED, SOLVED))

    inputs = {"x": np.array([np.nan, 0.0, 1.0, 2.5, 4.0])}
    invalid = np.array([True, False, False, False, False])
    result, status, values = solve_reporting(solve, inputs, ["x"], invalid, station_status)
    assert status.tolist() == [INVALID_INPUT, INVALID_INPUT, SOLVED, NOT_CONVERGED, NO_BRACKET]
    np.testing.assert_array_equal(calls, [[0.0, 0.0, 1.0, 2.5, 4.0], [1.0, 1.0, 1.0, 2.5, 4.0], [1.0] * 5])
    np.testing.assert_array_equal(result, np.full(5, 10.0))
    np.testing.assert_array_equal(values["x"], np.ones(5))
