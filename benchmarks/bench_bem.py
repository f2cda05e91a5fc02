"""Benchmark of BEMGroup: run_model, total derivatives and residual evaluations per solve.

For num_nodes in {1, 10, 100, 1000} x num_radial in {25, 100} (a 3-bladed rotor, R = 0.75 m,
flight conditions from hover to J = 0.6 at 2095 rpm) and both formulations, the chain of components
(``BEMGroup()``, "modular") and the single ``FusedRotorComp`` (``BEMGroup(fused=True)``, "fused"),
prints the median wall time of

- ``run_model``, with the twist changed by 1e-6 .. 7e-6 relative on every run (the polar and the
  fused component remember their last evaluation, which an optimiser's new point would not hit);
- ``compute_totals()`` of thrust, torque, power, efficiency and figure of merit with respect to
  chord, twist, rotor_radius, hub_radius, rpm, Vx and altitude, declared as a driver would
  (``add_design_var``, ``add_constraint``), in reverse mode (one solve per output entry, 5
  num_nodes solves; only where that is at most 500 solves), under the default ``LinearRunOnce``
  ("rev") and, for the modular group, with ``om.DirectSolver(assemble_jac=True)`` on it
  ("rev direct");
- the same totals in forward mode with OpenMDAO's total coloring ("colored"): the flight
  conditions are independent, so one solve per chord and twist entry, one each for rotor_radius
  and hub_radius, and one per flight-condition input seeded at every node at once, 2 num_radial + 5
  solves whatever num_nodes is (what ``declare_coloring`` finds); checked against the plain totals
  where both run;

and the residual evaluations per solve of the bracketed search at tolerance 1e-12 (points per
station, the two bracket ends included; the most any station took). For one flight condition it
also prints what an optimiser pays: the mean model evaluation and gradient inside a short SLSQP run
(see ``slsqp_costs``). Also the time of one
polar evaluation on the station array, so that one sees what share the polar takes, and
OpenMDAO's own cost for a problem of the single-condition size (a trivial component with the same
inputs, outputs and dense partials). The last lines compare the best configuration with the targets
and name it.

For comparison: CCBlade, Fortran, about 3 ms per flight condition at 25 stations, 4.5 ms
with gradients, on these 2-core machines. Targets: 1 flight condition, run_model + totals, under
5 ms; 100 flight conditions, under 0.5 ms per condition with gradients; at most 12 residual
evaluations per solve. Timings depend on the machine load: the script prints the load average
before and after.

With ``--sections`` it only compares, in one run, the single polar with spanwise sections (a
:class:`~rotor_mdo.airfoil.SpanwisePolar` of two thickness families), each through the compiled
station kernels and through numpy, at 1 x 25 and 100 x 25; with ``--augmentation`` the polar
without rotational augmentation (compiled and numpy) and with it (numpy, the only path it has).

Usage: ``python benchmarks/bench_bem.py [--airfoil NAME|analytic] [--repeats N] [--quick]
[--control-points N] [--sections] [--augmentation]``
"""

import argparse
import contextlib
import io
import os
import time
import warnings

import numpy as np
import openmdao.api as om
from openmdao.utils.om_warnings import OpenMDAOWarning

from rotor_mdo.airfoil import analytic_polar
from rotor_mdo.bem import BEMGroup

OF = ["thrust", "torque", "power", "efficiency", "figure_of_merit"]
WRT = ["chord", "twist", "rotor_radius", "hub_radius", "rpm", "Vx", "altitude"]
NODE_INPUTS = ("rpm", "Vx", "altitude")
MAX_PLAIN_SOLVES = 500


def make_problem(
    polar,
    num_nodes,
    num_radial,
    mode,
    control_points=None,
    direct=False,
    fused=False,
    compiled=True,
    rotational_augmentation=False,
):
    """The benchmark rotor, with the design variables and responses declared as a driver would."""
    problem = om.Problem(reports=False)
    group = problem.model.add_subsystem(
        "bem",
        BEMGroup(
            num_nodes=num_nodes,
            num_radial=num_radial,
            num_blades=3,
            airfoil=polar,
            num_control_points=control_points,
            fused=fused,
            compiled=compiled,
            rotational_augmentation=rotational_augmentation,
        ),
        promotes=["*"],
    )
    if direct:
        group.linear_solver = om.DirectSolver(assemble_jac=True)
    wrt = list(WRT) if control_points is None else ["chord_cp", "twist_cp", *WRT[2:]]
    for name in wrt:
        problem.model.add_design_var(name)
    for name in OF:
        problem.model.add_constraint(name, lower=-np.inf)  # a response; the bound is irrelevant
    problem.setup(mode=mode)
    problem.set_val("rotor_radius", 0.75, units="m")
    problem.set_val("hub_radius", 0.15, units="m")
    suffix, size = ("", num_radial) if control_points is None else ("_cp", control_points)
    problem.set_val("chord" + suffix, np.linspace(0.12, 0.06, size), units="m")
    problem.set_val("twist" + suffix, np.linspace(32.0, 12.0, size), units="deg")
    problem.set_val("rpm", np.full(num_nodes, 2095.0), units="rpm")
    advance_ratio = np.linspace(0.0, 0.6, num_nodes)
    problem.set_val("Vx", advance_ratio * 2095.0 / 60.0 * 1.5, units="m/s")
    problem.set_val("altitude", np.linspace(0.0, 2000.0, num_nodes), units="m")
    return problem


class TrivialRotorComp(om.ExplicitComponent):
    """The benchmark's inputs and five outputs with dense partials and next to no arithmetic.

    Its run_model and compute_totals times are OpenMDAO's own cost for a problem of this size:
    the floor under any BEM implementation made of one component.
    """

    def initialize(self):
        self.options.declare("num_radial", types=int, desc="number of radial stations")

    def setup(self):
        num_radial = self.options["num_radial"]
        for name in WRT:
            self.add_input(
                name,
                val=np.ones(num_radial if name in ("chord", "twist") else 1),
                units=None,
                desc="benchmark input",
            )
        for name in OF:
            self.add_output(name, val=1.0, units=None, desc="benchmark output")
        self.declare_partials(OF, WRT)

    def compute(self, inputs, outputs):
        total = sum(inputs[name].sum() for name in WRT)
        for name in OF:
            outputs[name] = total

    def compute_partials(self, inputs, partials):
        for of in OF:
            for wrt in WRT:
                partials[of, wrt] = 1.0


def framework_floor(num_radial, repeats):
    """Median run_model and reverse compute_totals times (s) of TrivialRotorComp, one condition."""
    problem = om.Problem(reports=False)
    problem.model.add_subsystem("rotor", TrivialRotorComp(num_radial=num_radial), promotes=["*"])
    for name in WRT:
        problem.model.add_design_var(name)
    for name in OF:
        problem.model.add_constraint(name, lower=-np.inf)
    problem.setup(mode="rev")
    problem.run_model()
    return median_time(problem.run_model, repeats), median_time(problem.compute_totals, repeats)


def slsqp_costs(polar, num_radial, fused, iterations=15):
    """Mean wall time (s) of one model evaluation and of one gradient inside an SLSQP run.

    What an optimiser pays per iteration, from OpenMDAO's own DriverResult (model_time /
    model_evals, deriv_time / deriv_evals): ScipyOptimizeDriver calls the model's
    run_solve_nonlinear and a total Jacobian it sets up once, not Problem.run_model and
    Problem.compute_totals, which repeat OpenMDAO's set-up (final_setup, a new total-Jacobian
    object) on every call. One hovering condition of the benchmark rotor: minimise power for 300 N
    of thrust over the same seven inputs, with torque, efficiency and figure of merit as (inactive)
    constraints, so that the Jacobian is that of compute_totals above; ``iterations`` SLSQP
    iterations after one run_model and compute_totals (numba's kernels loaded).
    """
    problem = om.Problem(reports=False)
    problem.model.add_subsystem(
        "bem",
        BEMGroup(num_nodes=1, num_radial=num_radial, num_blades=3, airfoil=polar, fused=fused),
        promotes=["*"],
    )
    problem.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=iterations, tol=1e-12, disp=False)
    bounds = {
        "chord": (0.03, 0.2, "m"),
        "twist": (0.0, 1.0, "rad"),
        "rotor_radius": (0.7, 0.8, "m"),
        "hub_radius": (0.1, 0.2, "m"),
        "rpm": (1800.0, 2400.0, "rpm"),
        "Vx": (0.0, 1.0, "m/s"),
        "altitude": (0.0, 500.0, "m"),
    }
    for name, (lower, upper, units) in bounds.items():
        problem.model.add_design_var(name, lower=lower, upper=upper, units=units)
    problem.model.add_objective("power", ref=1e3)
    problem.model.add_constraint("thrust", lower=300.0, ref=100.0)
    problem.model.add_constraint("torque", upper=1e4)
    problem.model.add_constraint("efficiency", upper=10.0)
    problem.model.add_constraint("figure_of_merit", upper=10.0)
    problem.setup(mode="rev")
    problem.set_val("rotor_radius", 0.75, units="m")
    problem.set_val("hub_radius", 0.15, units="m")
    problem.set_val("chord", np.linspace(0.12, 0.06, num_radial), units="m")
    problem.set_val("twist", np.linspace(32.0, 12.0, num_radial), units="deg")
    problem.set_val("rpm", 2095.0, units="rpm")
    problem.set_val("Vx", 0.5, units="m/s")
    problem.run_model()
    problem.compute_totals()
    with contextlib.redirect_stdout(io.StringIO()):  # "iteration limit reached": on purpose
        problem.run_driver()
    result = problem.driver.result
    return result.model_time / result.model_evals, result.deriv_time / result.deriv_evals


def known_coloring(problem, num_nodes, wrt_names):
    """OpenMDAO total coloring from the known sparsity of the total Jacobian.

    Geometry inputs reach every output row; a flight-condition input at node i reaches only the
    rows of node i. Building the sparsity from this structure instead of from full Jacobians
    (what ``declare_coloring`` does) keeps the set-up cheap at 1000 nodes. This uses OpenMDAO's
    coloring internals (``_compute_coloring``, ``_get_totals_metadata``), as of OpenMDAO 3.45.
    """
    from openmdao.utils.coloring import ColoringMeta, _compute_coloring

    ofs, wrts, _ = problem.model._get_totals_metadata(False, OF, wrt_names)
    column_blocks = []
    for wrt in wrt_names:
        size = problem.get_val(wrt).size
        if wrt in NODE_INPUTS:
            column_blocks.append(np.eye(num_nodes, dtype=bool))
        else:
            column_blocks.append(np.ones((num_nodes, size), dtype=bool))
    sparsity = np.vstack([np.hstack(column_blocks)] * len(OF))
    coloring = _compute_coloring(sparsity, "fwd")
    coloring._row_vars = list(ofs)
    coloring._row_var_sizes = [meta["size"] for meta in ofs.values()]
    coloring._col_vars = list(wrts)
    coloring._col_var_sizes = [meta["size"] for meta in wrts.values()]
    coloring._resolver = problem.model._resolver
    info = ColoringMeta(static=coloring, show_summary=False, min_improve_pct=0.0)
    info.coloring = coloring
    return info, coloring.total_solves()


def median_time(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def perturbed_runs(problem, name):
    """A run_model callable that changes ``name`` slightly on every call.

    Both the polar and FusedRotorComp remember their last evaluation; a run at the same inputs
    again would skip the solve and time nothing an optimiser sees. Seven relative changes of
    1e-6 .. 7e-6 in turn make every run a new one.
    """
    base = problem.get_val(name).copy()
    calls = [0]  # the caller restores the value afterwards

    def run():
        calls[0] += 1
        problem.set_val(name, base * (1.0 + 1e-6 * (1 + calls[0] % 7)))
        problem.run_model()

    return run


TARGET_SINGLE_MS = 5.0  # one flight condition, run_model + totals (the target above)
TARGET_PER_CONDITION_MS = 0.5  # at num_nodes = 100, per condition with gradients
TARGET_EVALUATIONS = 12  # residual evaluations per solve
FORMULATIONS = ("modular", "fused")


def measure(
    polar, num_nodes, num_radial, fused, wrt, repeats, control_points, compiled=True, augmentation=False
):
    """Median times (s) of run_model and of the totals by each method, and evaluations per solve."""
    options = {"fused": fused, "compiled": compiled, "rotational_augmentation": augmentation}
    problem = make_problem(polar, num_nodes, num_radial, "rev", control_points, **options)
    problem.run_model()
    colored_problem = make_problem(polar, num_nodes, num_radial, "fwd", control_points, **options)
    colored_problem.run_model()
    coloring, num_solves = known_coloring(colored_problem, num_nodes, wrt)
    solver = problem.model.bem.rotor if fused else problem.model.bem.phi
    evaluations = []
    run = perturbed_runs(problem, wrt[1])

    def counted_run():
        run()
        evaluations.append(solver.num_residual_evaluations)

    base = problem.get_val(wrt[1]).copy()
    times = {"run_model": median_time(counted_run, repeats)}
    problem.set_val(wrt[1], base)
    problem.run_model()
    if num_nodes * len(OF) <= MAX_PLAIN_SOLVES:
        reference = problem.compute_totals()
        times["rev"] = median_time(problem.compute_totals, repeats)
        if not fused:
            direct_problem = make_problem(
                polar, num_nodes, num_radial, "rev", control_points, direct=True, **options
            )
            direct_problem.run_model()
            check_equal(direct_problem.compute_totals(), reference, "rev direct")
            times["rev direct"] = median_time(direct_problem.compute_totals, repeats)
        check_equal(
            colored_problem.compute_totals(OF, wrt, coloring_info=coloring),
            {(of, w): reference[of, w] for of in OF for w in wrt},
            "colored",
        )
    times["colored"] = median_time(
        lambda p=colored_problem, c=coloring: p.compute_totals(OF, wrt, coloring_info=c), repeats
    )
    return problem, times, num_solves, int(np.median(evaluations))


def main(argv=None):
    # The benchmark declares every output a response and every input a design variable in both
    # modes on purpose; OpenMDAO's advice on the mode choice would only clutter the table.
    warnings.simplefilter("ignore", OpenMDAOWarning)
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--airfoil",
        default="NACA_4412",
        help="library airfoil name, or 'analytic' for the eq. (63) test polar",
    )
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--quick", action="store_true", help="only num_nodes 1 and 10")
    parser.add_argument(
        "--control-points",
        type=int,
        default=None,
        help="chord and twist as B-splines with this many control points (the "
        "totals are then with respect to chord_cp and twist_cp)",
    )
    parser.add_argument(
        "--sections",
        action="store_true",
        help="only compare the single polar with spanwise sections (SpanwisePolar), 1 x 25 and 100 x 25",
    )
    parser.add_argument(
        "--augmentation",
        action="store_true",
        help="only compare the polar without and with rotational augmentation, 1 x 25 and 100 x 25",
    )
    args = parser.parse_args(argv)
    if args.sections:
        compare_sections(args.airfoil, args.repeats)
        return
    if args.augmentation:
        compare_augmentation(args.airfoil, args.repeats)
        return
    if args.airfoil == "analytic":
        polar = analytic_polar()
    else:
        from rotor_mdo.airfoil import load_polar

        polar = load_polar(args.airfoil)
    print(f"airfoil: {polar.name}; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    wrt = list(WRT)
    if args.control_points is not None:
        wrt[:2] = ["chord_cp", "twist_cp"]
        print(f"chord and twist as B-splines of {args.control_points} control points")
    print("median times in ms: run_model (inputs changed on every run); totals in reverse mode under")
    print("LinearRunOnce (rev) and with DirectSolver(assemble_jac=True) (rev direct, modular only);")
    print("forward mode with total coloring (colored, with its number of solves); best = (run_model +")
    print("the fastest totals) / num_nodes; evals = median residual evaluations per solve; polar = one")
    print("evaluate() on the station array. modular = BEMGroup(), fused = BEMGroup(fused=True)")
    print(
        f"{'nodes':>6} {'radial':>6} {'form':>8} {'run_model':>10} {'rev':>9} {'rev direct':>10} "
        f"{'colored':>9} {'solves':>6} {'best':>8} {'evals':>6} {'polar':>7}"
    )
    results = {}
    for num_nodes in (1, 10) if args.quick else (1, 10, 100, 1000):
        for num_radial in (25, 100):
            repeats = max(3, args.repeats // (1 + num_nodes * num_radial // 10000))
            for form in FORMULATIONS:
                problem, times, num_solves, evaluations = measure(
                    polar, num_nodes, num_radial, form == "fused", wrt, repeats, args.control_points
                )
                totals = {key: value for key, value in times.items() if key != "run_model"}
                fastest = min(totals, key=totals.get)
                per_condition = 1e3 * (times["run_model"] + totals[fastest]) / num_nodes
                results[num_nodes, num_radial, form] = (per_condition, fastest, evaluations)
                cells = [
                    f"{1e3 * totals[k]:.2f}" if k in totals else "-" for k in ("rev", "rev direct", "colored")
                ]
                polar_cell = "-"
                if form == "modular":
                    alpha, reynolds = problem.get_val("alpha"), problem.get_val("Re")
                    # Different inputs in turn: the polar remembers its last call.
                    shifted = alpha + 1e-9
                    polar_time = (
                        median_time(
                            lambda a=alpha, b=shifted, r=reynolds: (
                                polar.evaluate(a, r),
                                polar.evaluate(b, r),
                            ),
                            repeats,
                        )
                        / 2
                    )
                    polar_cell = f"{1e3 * polar_time:.3f}"
                print(
                    f"{num_nodes:>6} {num_radial:>6} {form:>8} {1e3 * times['run_model']:>10.2f} "
                    f"{cells[0]:>9} {cells[1]:>10} {cells[2]:>9} {num_solves:>6} "
                    f"{per_condition:>8.3f} {evaluations:>6} {polar_cell:>7}"
                )
    floor_run, floor_totals = framework_floor(25, args.repeats)
    print(
        f"OpenMDAO's own floor, one trivial component with the same inputs and outputs (1 x 25): "
        f"run_model {1e3 * floor_run:.2f} ms, totals {1e3 * floor_totals:.2f} ms"
    )
    slsqp = {form: slsqp_costs(polar, 25, form == "fused") for form in FORMULATIONS}
    for form, (model, gradient) in slsqp.items():
        print(
            f"{form}: inside SLSQP (1 x 25, ScipyOptimizeDriver's DriverResult): model evaluation "
            f"{1e3 * model:.2f} ms + gradient {1e3 * gradient:.2f} ms = {1e3 * (model + gradient):.2f} ms"
        )
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    for form in FORMULATIONS:
        single, single_mode, _ = results[1, 25, form]
        print(
            f"{form}: target 1 x 25 run_model + totals < {TARGET_SINGLE_MS} ms: {single:.2f} ms "
            f"({single_mode}); inside SLSQP {1e3 * sum(slsqp[form]):.2f} ms"
        )
        if (100, 25, form) in results:
            per, mode, _ = results[100, 25, form]
            print(
                f"{form}: target 100 x 25 < {TARGET_PER_CONDITION_MS} ms per condition: {per:.3f} ms ({mode})"
            )
    worst = max(value[2] for value in results.values())
    print(f"target <= {TARGET_EVALUATIONS} residual evaluations per solve: at most {worst}")
    print(
        "recommended: BEMGroup(fused=True) wherever the per-station variables need not be "
        "connected; for one or a few flight conditions reverse mode, for many forward mode with "
        "total coloring (driver.declare_coloring())"
    )


def spanwise_sections(num_radial):
    """The sections of a thin-electric blade: E63 at the root blending into NACA 4412 between 30 and
    60 % of the span, 20 % thick at the hub to 9 % at the tip."""
    from rotor_mdo.airfoil import SpanwisePolar, load_thickness_family
    from rotor_mdo.geometry.blade_geometry_comp import span_fractions

    families = {name: load_thickness_family(name) for name in ("E63", "NACA_4412")}
    thickness = np.linspace(0.20, 0.09, num_radial)
    return SpanwisePolar.from_transition(
        families, span_fractions(num_radial), "E63", "NACA_4412", 0.3, 0.6, thickness
    )


def compare_sections(airfoil, repeats):
    """run_model + fastest totals per condition of one library polar and of spanwise sections, 1 x 25
    and 100 x 25, both formulations, measured in one run (the ratio is the figure that matters)."""
    from rotor_mdo.airfoil import load_polar

    single = load_polar(airfoil)
    sections = spanwise_sections(25)
    print(f"single polar {single.name} against {sections.name}; load average {os.getloadavg()[0]:.2f}")
    # label: (polar, compiled kernels, rotational augmentation); each also through numpy
    compare_rows(
        {
            "single": (single, True, False),
            "single numpy": (single, False, False),
            "spanwise": (sections, True, False),
            "spanw. numpy": (sections, False, False),
        },
        repeats,
    )


def compare_augmentation(airfoil, repeats):
    """The same comparison for rotational augmentation (which runs the numpy code) against the
    library polar through the compiled kernels and through numpy."""
    from rotor_mdo.airfoil import load_polar

    single = load_polar(airfoil)
    print(f"{single.name} without and with rotational augmentation; load average {os.getloadavg()[0]:.2f}")
    compare_rows(
        {
            "compiled": (single, True, False),
            "numpy": (single, False, False),
            "augmented": (single, True, True),
        },
        repeats,
    )


def compare_rows(rows, repeats):
    """Print run_model, fastest totals and their sum per condition of each row, and its ratio to
    the first row's, at 1 x 25 and 100 x 25 in both formulations."""
    header = ("nodes", "form", "case", "run_model", "totals", "per cond.", "ratio")
    print(" ".join(f"{name:>{width}}" for name, width in zip(header, (6, 8, 12, 10, 9, 10, 6), strict=True)))
    first = next(iter(rows))
    for num_nodes in (1, 100):
        for form in FORMULATIONS:
            row = {}
            for label, (polar, compiled, augmentation) in rows.items():
                _, times, _, _ = measure(
                    polar, num_nodes, 25, form == "fused", list(WRT), repeats, None, compiled, augmentation
                )
                totals = min(value for key, value in times.items() if key != "run_model")
                row[label] = (times["run_model"], totals, 1e3 * (times["run_model"] + totals) / num_nodes)
            for label, (run, totals, per) in row.items():
                ratio = per / row[first][2]
                print(
                    f"{num_nodes:>6} {form:>8} {label:>12} {1e3 * run:>10.2f} {1e3 * totals:>9.2f} "
                    f"{per:>10.3f} {ratio:>6.2f}"
                )
    print(f"load average after: {os.getloadavg()[0]:.2f}")


def check_equal(totals, reference, label):
    for key, value in totals.items():
        expected = reference[key]
        if not np.allclose(value, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max()):
            raise RuntimeError(f"{label} totals differ from the reverse-mode totals for {key}")


if __name__ == "__main__":
    main()
