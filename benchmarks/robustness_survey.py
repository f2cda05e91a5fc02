"""Survey of BEMGroup over random blades and flight conditions from steep descent to windmilling.

Every sample is a random rotor (2-6 blades, NACA 4412, NACA 0012 or Clark-Y, radius 0.3-2 m, linear
chord and twist of random slope, random rpm) at ``NUM_NODES`` random flight conditions analysed in
one batch: axial speeds from -3 v_h (v_h the ideal hover induced velocity of a rough thrust
estimate) to windmilling (Vx up to 0.8 Omega R), collective pitch offsets -30..+40 deg. Counted:

- points computed, and AnalysisErrors by kind ("no bracket", "reversed", other);
- "no bracket" at a station where an independent scan of R(phi) over (-pi, pi] (3,601 points, the
  numpy residual) finds a sign change (must be 0), and points where no root exists at all;
- non-finite outputs (must be 0);
- batch vs node-alone differences in thrust and torque (must be 0): every node of a batch that
  failed, and one node per batch otherwise, rerun alone.

With ``--rotational-augmentation`` the rotors have BEMGroup's rotational augmentation (and the
independent scan its residual).

Usage: python benchmarks/robustness_survey.py [--samples N] [--seed S] [--rotational-augmentation]
"""

import argparse
import time
import warnings

import numpy as np
import openmdao.api as om

from rotor_mdo.airfoil import load_polar
from rotor_mdo.bem import BEMGroup
from rotor_mdo.bem.station_residual import StationResidual, Stations

AIRFOILS = ("NACA_4412", "NACA_0012", "CLARK_Y")
NUM_RADIAL = 20
NUM_NODES = 8
SCAN_POINTS = 3601
OUTPUTS = ("thrust", "torque", "power", "figure_of_merit", "efficiency")


def random_rotor(rng):
    radius = rng.uniform(0.3, 2.0)
    hub = rng.uniform(0.1, 0.3) * radius
    chord = np.linspace(*(rng.uniform(0.04, 0.25, 2) * radius), NUM_RADIAL)
    twist = np.linspace(rng.uniform(5.0, 45.0), rng.uniform(-5.0, 20.0), NUM_RADIAL)
    tip_speed = rng.uniform(60.0, 220.0)
    return {
        "airfoil": AIRFOILS[rng.integers(len(AIRFOILS))],
        "num_blades": int(rng.integers(2, 7)),
        "rotor_radius": radius,
        "hub_radius": hub,
        "chord": chord,
        "twist": twist,
        "rpm": tip_speed / radius * 60.0 / (2.0 * np.pi),
        "altitude": rng.uniform(0.0, 5000.0),
    }


def random_conditions(rng, rotor, num_nodes):
    """Vx (m/s) and pitch offsets (deg) from -3 v_h to windmilling, v_h from a thrust estimate."""
    tip_speed = rotor["rpm"] * 2.0 * np.pi / 60.0 * rotor["rotor_radius"]
    solidity = rotor["num_blades"] * rotor["chord"].mean() / (np.pi * rotor["rotor_radius"])
    v_h = tip_speed * np.sqrt(0.1 * solidity / 2.0)  # C_T ~ sigma / 10
    Vx = np.where(
        rng.uniform(size=num_nodes) < 0.6,
        rng.uniform(-3.0, 1.0, num_nodes) * v_h,
        rng.uniform(0.0, 0.8, num_nodes) * tip_speed,
    )
    Vx[rng.uniform(size=num_nodes) < 0.15] = 0.0
    return Vx, rng.uniform(-30.0, 40.0, num_nodes)


def analyse(rotor, polars, Vx, pitch, fused=True, augmentation=False):
    """One batch (num_nodes = len(Vx)); returns the problem, or the AnalysisError."""
    problem = om.Problem(reports=False)
    n = len(Vx)
    problem.model.add_subsystem(
        "bem",
        BEMGroup(
            num_nodes=n,
            num_radial=NUM_RADIAL,
            num_blades=rotor["num_blades"],
            airfoil=polars[rotor["airfoil"]],
            tip_loss=True,
            fused=fused,
            rotational_augmentation=augmentation,
        ),
        promotes=["*"],
    )
    problem.setup()
    for name in ("rotor_radius", "hub_radius", "chord"):
        problem.set_val(name, rotor[name])
    # One twist for all nodes: a pitch offset is a separate analysis (one node) unless all agree.
    problem.set_val("twist", rotor["twist"] + pitch, units="deg")
    problem.set_val("rpm", np.full(n, rotor["rpm"]), units="rpm")
    problem.set_val("Vx", Vx)
    problem.set_val("altitude", np.full(n, rotor["altitude"]))
    try:
        problem.run_model()
    except om.AnalysisError as error:
        return problem, error
    return problem, None


def has_root_everywhere(problem, polar, num_blades, augmentation=False):
    """Whether the numpy residual changes sign on (-pi, pi] at every station (independent scan)."""
    names = ("sigma", "twist", "radius", "axial_velocity", "tangential_velocity", "Re")
    values = [np.broadcast_to(problem.get_val(name), problem.get_val("Re").shape) for name in names]
    residual = StationResidual(
        polar, num_blades, True, False, compiled=False, rotational_augmentation=augmentation
    )
    radii = (problem.get_val("rotor_radius")[0], problem.get_val("hub_radius")[0])
    phi = np.linspace(-np.pi, np.pi, SCAN_POINTS)
    rooted = []
    for index in np.ndindex(values[0].shape):
        stations = Stations(*(np.full(SCAN_POINTS, v[index]) for v in values))
        R = residual.residual(phi, stations, radii)
        rooted.append(np.any(np.sign(R[:-1]) * np.sign(R[1:]) <= 0))
    return np.array(rooted)


def survey(num_samples, seed=0, augmentation=False):
    rng = np.random.default_rng(seed)
    polars = {name: load_polar(name) for name in AIRFOILS}
    counts = dict.fromkeys(
        (
            "points",
            "points computed",
            "no bracket",
            "no bracket with a sign change",
            "points without a root",
            "reversed-flow errors",
            "other errors",
            "non-finite outputs",
            "batch vs alone differences",
            "nodes rerun alone",
        ),
        0,
    )
    for _ in range(num_samples):
        rotor = random_rotor(rng)
        Vx, pitch_offsets = random_conditions(rng, rotor, NUM_NODES)
        pitch = pitch_offsets[0]  # one pitch per batch
        counts["points"] += NUM_NODES
        problem, error = analyse(rotor, polars, Vx, pitch, augmentation=augmentation)
        if error is None:
            counts["points computed"] += NUM_NODES
            outputs = np.concatenate([problem.get_val(name) for name in OUTPUTS])
            counts["non-finite outputs"] += int(np.count_nonzero(~np.isfinite(outputs)))
            alone_nodes = [int(rng.integers(NUM_NODES))]
        else:
            message = str(error)
            if "no bracket" in message:
                counts["no bracket"] += NUM_NODES
                modular, _ = analyse(rotor, polars, Vx, pitch, fused=False, augmentation=augmentation)
                airfoil = polars[rotor["airfoil"]]
                rooted = has_root_everywhere(modular, airfoil, rotor["num_blades"], augmentation)
                counts["no bracket with a sign change"] += NUM_NODES if rooted.all() else 0
            elif "reversed" in message:
                counts["reversed-flow errors"] += NUM_NODES
            else:
                counts["other errors"] += NUM_NODES
            alone_nodes = range(NUM_NODES)
        for node in alone_nodes:
            counts["nodes rerun alone"] += 1
            alone, alone_error = analyse(rotor, polars, Vx[node : node + 1], pitch, augmentation=augmentation)
            if alone_error is not None:
                counts["points without a root"] += 1 if "no bracket" in str(alone_error) else 0
                continue
            if error is None:
                batch = [problem.get_val(name)[node] for name in ("thrust", "torque")]
                single = [alone.get_val(name)[0] for name in ("thrust", "torque")]
                counts["batch vs alone differences"] += int(
                    not np.allclose(batch, single, rtol=1e-12, atol=0)
                )
    return counts


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1500, help="random rotors (NUM_NODES points each)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--rotational-augmentation", action="store_true", help="BEMGroup(rotational_augmentation=True)"
    )
    args = parser.parse_args()
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # Re outside the data, on purpose
        counts = survey(args.samples, args.seed, args.rotational_augmentation)
    for name, value in counts.items():
        print(f"{name:>32}: {value}")
    print(f"{'time':>32}: {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
