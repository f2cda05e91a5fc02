"""Continuity of BEMGroup in smooth sweeps: collective pitch and axial speed, 2,000 points each.

Sweeps of a pitch offset added to the twist (-30..+40 deg) in hover and in cruise, and of the axial
speed from -3 v_h (v_h the ideal hover induced velocity) to windmilling, on a three-bladed NACA 4412
rotor with tip loss. Each sweep is one batch of 2,000 flight conditions where the blade is shared
(the speed sweep), or 2,000 runs of one node (the pitch sweeps). For each of thrust, torque and the
tip station's inflow angle it prints the largest step-to-step change against the median one (a jump
shows as a ratio far above the few that curvature explains) and plots the sweeps into
docs/images/continuity_sweeps.png.

With ``--rotational-augmentation`` the rotor has BEMGroup's rotational augmentation.

Usage: python run_scripts/continuity_sweeps.py [--points N] [--out DIR] [--rotational-augmentation]
"""

import argparse
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import openmdao.api as om  # noqa: E402

from rotor_mdo.airfoil import load_polar  # noqa: E402
from rotor_mdo.bem import BEMGroup  # noqa: E402

NUM_RADIAL = 20
RPM = 2000.0
ROTOR_RADIUS, HUB_RADIUS = 0.75, 0.12
CRUISE_SPEED = 25.0  # m/s


def rotor_problem(num_nodes, polar, augmentation=False):
    problem = om.Problem(reports=False)
    problem.model.add_subsystem(
        "bem",
        BEMGroup(
            num_nodes=num_nodes,
            num_radial=NUM_RADIAL,
            num_blades=3,
            airfoil=polar,
            tip_loss=True,
            fused=True,
            rotational_augmentation=augmentation,
        ),
        promotes=["*"],
    )
    problem.setup()
    problem.set_val("rotor_radius", ROTOR_RADIUS)
    problem.set_val("hub_radius", HUB_RADIUS)
    problem.set_val("chord", np.linspace(0.10, 0.05, NUM_RADIAL))
    problem.set_val("rpm", np.full(num_nodes, RPM), units="rpm")
    problem.set_val("altitude", np.zeros(num_nodes))
    return problem


BASE_TWIST = np.linspace(28.0, 10.0, NUM_RADIAL)


def windmilling_speed():
    """The sweep's largest Vx (m/s): 1.2 times the axial speed at which the tip's geometric inflow
    angle is 5 deg above its twist, well into the windmill state."""
    return 1.2 * RPM * 2 * np.pi / 60 * ROTOR_RADIUS * np.tan(np.radians(BASE_TWIST[-1] + 5.0))


def pitch_sweep(polar, offsets, Vx, augmentation=False):
    problem = rotor_problem(1, polar, augmentation)
    problem.set_val("Vx", [Vx])
    out = {"thrust": [], "torque": [], "phi tip": []}
    for offset in offsets:
        problem.set_val("twist", BASE_TWIST + offset, units="deg")
        problem.run_model()
        out["thrust"].append(problem.get_val("thrust")[0])
        out["torque"].append(problem.get_val("torque")[0])
        out["phi tip"].append(np.degrees(problem.model.bem.rotor.station_values["phi"][0, -1]))
    return {name: np.array(values) for name, values in out.items()}


def speed_sweep(polar, speeds, augmentation=False):
    problem = rotor_problem(len(speeds), polar, augmentation)
    problem.set_val("twist", BASE_TWIST, units="deg")
    problem.set_val("Vx", speeds)
    problem.run_model()
    return {
        "thrust": problem.get_val("thrust"),
        "torque": problem.get_val("torque"),
        "phi tip": np.degrees(problem.model.bem.rotor.station_values["phi"][:, -1]),
    }


def jump_ratio(values):
    """Largest step-to-step change over the median one."""
    steps = np.abs(np.diff(values))
    return steps.max() / max(np.median(steps), 1e-300), int(np.argmax(steps))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=2000)
    parser.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "docs" / "images"))
    parser.add_argument(
        "--rotational-augmentation", action="store_true", help="BEMGroup(rotational_augmentation=True)"
    )
    args = parser.parse_args()
    augmentation = args.rotational_augmentation
    polar = load_polar("NACA_4412")
    hover = rotor_problem(1, polar, augmentation)
    hover.set_val("twist", BASE_TWIST, units="deg")
    hover.set_val("Vx", [0.0])
    hover.run_model()
    v_h = np.sqrt(hover.get_val("thrust")[0] / (2 * 1.225 * np.pi * ROTOR_RADIUS**2))
    windmill = windmilling_speed()
    offsets = np.linspace(-30.0, 40.0, args.points)
    speeds = np.linspace(-3.0 * v_h, windmill, args.points)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        sweeps = {
            "pitch offset, hover (deg)": (offsets, pitch_sweep(polar, offsets, 0.0, augmentation)),
            f"pitch offset, cruise {CRUISE_SPEED:g} m/s (deg)": (
                offsets,
                pitch_sweep(polar, offsets, CRUISE_SPEED, augmentation),
            ),
            f"Vx (m/s), v_h = {v_h:.2f} m/s": (speeds, speed_sweep(polar, speeds, augmentation)),
        }
    fig, axes = plt.subplots(3, 3, figsize=(12, 9))
    for column, (label, (x, values)) in enumerate(sweeps.items()):
        for row, name in enumerate(("thrust", "torque", "phi tip")):
            ratio, at = jump_ratio(values[name])
            print(f"{label:>36} {name:>7}: largest step / median step {ratio:8.1f} at x = {x[at]:.3f}")
            axes[row, column].plot(x, values[name], "-", lw=1.0)
            axes[row, column].set_ylabel(
                {"thrust": "thrust (N)", "torque": "torque (N m)", "phi tip": "tip phi (deg)"}[name]
            )
            axes[row, column].grid(alpha=0.3)
        axes[2, column].set_xlabel(label)
    fig.tight_layout()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "continuity_sweeps.png", dpi=110)
    print("written", out / "continuity_sweeps.png")


if __name__ == "__main__":
    main()
