"""Calibrate the two global constants of the spanwise-section model on the development propellers.

The model: APC's PE0 geometry, sections and thickness ratios (``uiuc_validation.py --pe0``), the
thickness families, Prandtl tip loss, rotational augmentation (Chaviaropoulos & Hansen's published
correction, docs/theory.md; no constant of its own is fitted), 40 stations. The constants, the
same for every propeller and every station: the transition setting Ncrit of the families' XFOIL
polars, a discrete choice of NCRIT_CHOICES (5: a small rotor in a turbulent tunnel, chosen a
priori before the Ncrit-9 families existed; 9: XFOIL's default, at which the UIUC tunnel's Clark-Y
drag is nearest XFOIL's), and a factor k on every section's XFOIL drag
(:data:`rotor_mdo.validation.apc_pe0.SECTION_NCRIT` and
:data:`~rotor_mdo.validation.apc_pe0.SECTION_DRAG_FACTOR`). Nothing else is fitted.

Development propellers: the nine UIUC propellers of ``validation_data/uiuc`` (APC Sport 10x6, slow
flyer 10x7, thin electric 10x5, 9x4.5, 9x6, 11x7, 11x10, 16x8 and the 4.2x4), all their wind-tunnel
sweeps, each with its PE0 file. Other propellers are never used.

Objective, stated before the search: the mean over the propellers of

    mean |dCT| / 0.005 + mean |dCP| / 0.004 + near-peak mean |d eta| / 0.03,

each error scaled by the target the validation sets for it, so that no one of the three dominates
by its units. For each Ncrit, k is searched by golden section on [K_LOW, K_HIGH] to a bracket of
K_TOLERANCE (the objective is smooth in k and, over this range, has one minimum: ``--grid`` prints
it on a coarse grid), then rounded to two decimals; the Ncrit whose rounded k gives the lower
objective is chosen, and both are frozen.

``--breakdown`` prints the signed errors (model minus measured) of the frozen model by band of J
for every propeller. A lift constant was considered and is not used: ``--second-constant`` prints the
signed mean errors at the frozen constants and the objective with trial lift changes on every
section's Cl (a factor on Cl and a shift of the zero-lift angle, each jointly with a few drag
factors). These trials are a check of this script only, not part of the model.

Three diagnoses of the remaining thrust error, none a model setting: ``--rotational-augmentation``
prints the errors without rotational augmentation and with each of three published corrections of
the 2-D lift for the rotating blade (:class:`TrialRotationalAugmentation`, on the model without its
own; the second is the model's), and the drag factor the search would choose with each;
``--blade-angle`` the change of each propeller's PE0 blade angle that would zero its signed thrust
error; ``--repeatability`` the measured differences between repeat sweeps at the same rpm.

Usage: ``python run_scripts/calibrate_sections.py [--data validation_data] [--ncrit 5 9] [--grid]
[--breakdown] [--second-constant] [--rotational-augmentation] [--blade-angle] [--repeatability]
[--propellers NAME ...]``; ``--propellers`` runs the same search on a subset of the nine, a check and
not the calibration.
"""

import argparse
import contextlib
import io
import warnings
from pathlib import Path
from unittest import mock

import numpy as np

from rotor_mdo.airfoil.spanwise_polar import SpanwisePolar
from rotor_mdo.bem.rotational_augmentation import ZeroLiftAngle, corrected_evaluation, saturated_factor
from rotor_mdo.studies import uiuc_validation
from rotor_mdo.validation.apc_pe0 import SECTION_DRAG_FACTOR, SECTION_NCRIT
from rotor_mdo.validation.uiuc_geometry import read_uiuc_geometry

SCRIPT_DIR = Path(__file__).resolve().parent
DEFAULT_DATA = SCRIPT_DIR.parent / "validation_data"
# (UIUC folder, PE0 file): the development propellers.
DEVELOPMENT = (
    ("apcsp_10x6", "10x6-PERF.PE0"),
    ("apcsf_10x7", "10x7SF-PERF.PE0"),
    ("apce_10x5", "10x5E-PERF.PE0"),
    ("apce_9x4.5", "9x45E-PERF.PE0"),
    ("apce_9x6", "9x6E-PERF.PE0"),
    ("apce_11x7", "11x7E-PERF.PE0"),
    ("apce_11x10", "11x10E-PERF.PE0"),
    ("apce_16x8", "16x8E-PERF.PE0"),
    ("apcff_4.2x4", "42x4-PERF.PE0"),
)
TARGETS = {"CT": 0.005, "CP": 0.004, "eta_near_peak": 0.03}
K_LOW, K_HIGH, K_TOLERANCE = 0.8, 2.0, 0.01
GOLDEN = 0.5 * (np.sqrt(5.0) - 1.0)
# The second constant: the transition setting of the thickness families, a discrete choice.
NCRIT_CHOICES = (5.0, 9.0)
# Bands of J / Jmax in the --breakdown table.
BREAKDOWN_BINS = 3
# Trial second constants (--second-constant): (lift factor on Cl, zero-lift angle shift in deg, drag
# factor). A positive shift lowers Cl at every angle, as the tunnel's lift offset would.
LIFT_TRIALS = (
    (1.0, 0.0, SECTION_DRAG_FACTOR),
    (0.95, 0.0, SECTION_DRAG_FACTOR),
    (0.90, 0.0, SECTION_DRAG_FACTOR),
    (0.95, 0.0, 1.1),
    (0.95, 0.0, 1.5),
    (1.05, 0.0, SECTION_DRAG_FACTOR),
    (1.0, 0.5, SECTION_DRAG_FACTOR),
    (1.0, 1.0, SECTION_DRAG_FACTOR),
    (1.0, 0.5, 1.1),
    (1.0, 0.5, 1.5),
    (1.0, -0.5, SECTION_DRAG_FACTOR),
    (1.0, -1.0, SECTION_DRAG_FACTOR),
)


# Rotational-augmentation trials (--rotational-augmentation): published corrections of the 2-D lift
# for the rotating blade, f = a (c/r)^h cos^n(blade angle) (Omega r / W)^m with their authors'
# (a, h, n, m): Snel, Houwink & Bosschers, ECN-C--93-052 (1994); Chaviaropoulos & Hansen, J. Fluids
# Eng. 122 (2000) 330-336; Lindenburg, ECN-RX--04-131 (2004).
AUGMENTATION_TRIALS = {
    "Snel et al. 1994": (3.0, 2.0, 0.0, 0.0),
    "Chaviaropoulos & Hansen 2000": (2.2, 1.0, 4.0, 0.0),
    "Lindenburg 2004": (3.1, 2.0, 0.0, 2.0),
}


class TrialLiftSections(SpanwisePolar):
    """The PE0 sections with Cl(alpha) replaced by ``lift_factor`` Cl(alpha - ``alpha_shift``) (rad),
    with the partials that follow; for the ``--second-constant`` trials only."""

    lift_factor = 1.0
    alpha_shift = 0.0

    @classmethod
    def wrap(cls, polar, lift_factor, alpha_shift):
        trial = cls.__new__(cls)
        trial.__dict__.update(polar.__dict__)
        trial.lift_factor, trial.alpha_shift = float(lift_factor), float(alpha_shift)
        return trial

    def evaluate(self, alpha, Re):
        result = super().evaluate(np.asarray(alpha, dtype=float) - self.alpha_shift, Re)
        factor = self.lift_factor
        return result._replace(
            cl=factor * result.cl,
            dcl_dalpha=factor * result.dcl_dalpha,
            dcl_dre=factor * result.dcl_dre,
            dcl_dt=factor * result.dcl_dt,
        )


class TrialRotationalAugmentation(SpanwisePolar):
    """The PE0 sections with a published rotational augmentation, for the
    ``--rotational-augmentation`` trials only, on the model without its own correction.

    The model's correction (:mod:`rotor_mdo.bem.rotational_augmentation`: Cl = Cl_2D + f (Cl_inv -
    Cl_2D) with Cl_inv = pi sin 2(alpha - alpha_0), alpha_0 the section's own at the station's Re,
    f saturated below 1) with each author's f = a (c/r)^h cos^n(theta) cos^m(phi) (theta the blade
    angle, phi = theta - alpha the inflow angle, cos phi = Omega r / W). With Chaviaropoulos &
    Hansen's (a, h, n, m) it is the model's own correction. Partials follow.
    """

    @classmethod
    def wrap(cls, polar, apc, r_over_radius, coefficients):
        a, h, n, m = coefficients
        trial = cls.__new__(cls)
        trial.__dict__.update(polar.__dict__)
        stations = np.asarray(r_over_radius, dtype=float)
        chord = np.interp(stations, apc.station_radius / apc.radius, apc.chord / apc.radius)
        trial.station_twist = np.interp(stations, apc.station_radius / apc.radius, apc.twist)
        trial.station_factor = a * (chord / stations) ** h * np.cos(trial.station_twist) ** n
        trial.inflow_power = m
        trial.zero_lift = ZeroLiftAngle(polar)
        return trial

    def evaluate(self, alpha, Re):
        result = super().evaluate(alpha, Re)
        alpha = np.broadcast_to(np.asarray(alpha, dtype=float), result.cl.shape)
        Re = np.broadcast_to(np.asarray(Re, dtype=float), result.cl.shape)
        radial = self._radial_stations(alpha.shape) if self._radial_index is None else self._radial_index
        radial = radial.reshape(alpha.shape)
        inflow = np.cos(self.station_twist[radial] - alpha)
        m = self.inflow_power
        raw = self.station_factor[radial] * inflow**m
        # d cos^m(theta - alpha) / d alpha = m cos^(m-1)(theta - alpha) sin(theta - alpha)
        raw_slope = (
            self.station_factor[radial] * m * inflow ** (m - 1) * np.sin(self.station_twist[radial] - alpha)
        )
        factor, saturation_slope = saturated_factor(raw)
        corrected, gain = corrected_evaluation(result, alpha, self.zero_lift.at(Re, radial), factor)
        # This f depends on alpha too (through the inflow angle): its share of dCl/dalpha.
        return corrected._replace(dcl_dalpha=corrected.dcl_dalpha + saturation_slope * raw_slope * gain)


def load_tool():
    """The UIUC validation tool (``rotor-mdo validate``, ``run_scripts/uiuc_validation.py``)."""
    return uiuc_validation


def sweeps(folder):
    """The wind-tunnel sweeps of a UIUC folder (not the geometry or static files)."""
    return sorted(
        path
        for path in folder.glob("*.txt")
        if not path.name.endswith("_geom.txt") and "_static_" not in path.name
    )


def propeller_summaries(tool, data, drag_factor, ncrit=SECTION_NCRIT, propellers=None, augmentation=True):
    """{propeller: the validation tool's summary} of the PE0 model with this drag factor and the
    thickness families at this Ncrit, for the development propellers (or those named);
    ``augmentation`` False: without the model's rotational augmentation."""
    summaries = {}
    for folder, pe0 in DEVELOPMENT:
        if propellers is not None and folder not in propellers:
            continue
        performance = [str(path) for path in sweeps(data / "uiuc" / folder)]
        flag = "--rotational-augmentation" if augmentation else "--no-rotational-augmentation"
        argv = ["--pe0", str(data / "apc_pe0" / pe0), "--performance", *performance,
                "--blades", "2", "--drag-factor", repr(float(drag_factor)), "--ncrit", repr(float(ncrit)),
                "--no-plots", flag]  # fmt: skip
        args = tool.build_parser().parse_args(argv)
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore", RuntimeWarning)
            summaries[folder] = tool.run(args)
    return summaries


def propeller_errors(tool, data, drag_factor, ncrit=SECTION_NCRIT, propellers=None):
    """{propeller: {metric: mean absolute error}} of the PE0 model with this drag factor and Ncrit."""
    summaries = propeller_summaries(tool, data, drag_factor, ncrit, propellers)
    return {
        folder: {key: summary["overall"][key]["mean_abs"] for key in TARGETS}
        for folder, summary in summaries.items()
    }


def signed_errors(summary):
    """Mean of model minus measured CT and CP over all points of a propeller, and over the points
    below and above half its largest measured J: {metric: (all, low J, high J)}."""
    files = summary["files"]
    advance = np.concatenate([entry["J"] for entry in files])
    low = advance < 0.5 * advance.max()
    signed = {}
    for key in ("CT", "CP"):
        error = np.concatenate([np.subtract(entry[f"{key}_model"], entry[f"{key}_meas"]) for entry in files])
        signed[key] = (float(error.mean()), float(error[low].mean()), float(error[~low].mean()))
    return signed


def advance_ratio_breakdown(summary, bins=BREAKDOWN_BINS):
    """Model minus measured CT and CP of a propeller in ``bins`` equal bands of J / (its largest
    measured J), lowest first: {'CT' or 'CP': (signed mean, mean absolute) per band, 'points': count
    per band}. The lowest band is the propeller's highest blade angles of attack."""
    files = summary["files"]
    advance = np.concatenate([entry["J"] for entry in files])
    band = np.minimum((bins * advance / advance.max()).astype(int), bins - 1)
    result = {"points": [int(np.sum(band == k)) for k in range(bins)]}
    for key in ("CT", "CP"):
        error = np.concatenate([np.subtract(entry[f"{key}_model"], entry[f"{key}_meas"]) for entry in files])
        result[key] = [
            (float(error[band == k].mean()), float(np.abs(error[band == k]).mean())) for k in range(bins)
        ]
    return result


def breakdown_report(tool, data, drag_factor, ncrit):
    """Print :func:`advance_ratio_breakdown` of every development propeller and the mean over them."""
    summaries = propeller_summaries(tool, data, drag_factor, ncrit)
    print(
        f"model - measured by band of J / Jmax (thirds, lowest first), drag factor {drag_factor:.2f}, "
        f"Ncrit {ncrit:g}: signed mean dCT, dCP [mean |dCT|]"
    )
    table = {folder: advance_ratio_breakdown(summary) for folder, summary in summaries.items()}
    for folder, entry in table.items():
        bands = [
            f"{ct[0]:+.4f} {cp[0]:+.4f} [{ct[1]:.4f}]"
            for ct, cp in zip(entry["CT"], entry["CP"], strict=True)
        ]
        print(f"    {folder:12s} " + "   ".join(bands))
    for key in ("CT", "CP"):
        signed = np.mean([[band[0] for band in entry[key]] for entry in table.values()], axis=0)
        absolute = np.mean([[band[1] for band in entry[key]] for entry in table.values()], axis=0)
        print(
            f"    mean d{key}: signed "
            + " / ".join(f"{value:+.4f}" for value in signed)
            + "; mean abs "
            + " / ".join(f"{value:.4f}" for value in absolute)
        )


def trial_errors(tool, data, lift_factor, alpha_shift_deg, drag_factor):
    """:func:`propeller_errors` with every section's lift changed as :class:`TrialLiftSections`."""
    build = uiuc_validation.section_polar

    def trial_polar(*args, **kwargs):
        return TrialLiftSections.wrap(build(*args, **kwargs), lift_factor, np.radians(alpha_shift_deg))

    with mock.patch.object(uiuc_validation, "section_polar", trial_polar):
        return propeller_errors(tool, data, drag_factor)


def second_constant_report(tool, data):
    """Print the signed errors at the frozen factor and the objective of the lift trials."""
    print(
        f"signed mean error, model - measured, drag factor {SECTION_DRAG_FACTOR} (all / J < Jmax/2 / above):"
    )
    summaries = propeller_summaries(tool, data, SECTION_DRAG_FACTOR)
    signed = {folder: signed_errors(summary) for folder, summary in summaries.items()}
    for folder, entry in signed.items():
        columns = [f"d{key} " + " / ".join(f"{value:+.4f}" for value in entry[key]) for key in entry]
        print(f"    {folder:12s} " + "  ".join(columns))
    for key in ("CT", "CP"):
        means = [entry[key][0] for entry in signed.values()]
        under = sum(value < 0 for value in means)
        print(
            f"    mean over the propellers d{key} {np.mean(means):+.4f}; "
            f"under-predicted on {under} of {len(means)}"
        )
    for lift_factor, shift, drag_factor in LIFT_TRIALS:
        errors = trial_errors(tool, data, lift_factor, shift, drag_factor)
        figures = ", ".join(f"{key} {value:.4f}" for key, value in mean_errors(errors).items())
        print(
            f"  trial Cl x {lift_factor:.2f}, zero-lift shift {shift:+.1f} deg, drag x {drag_factor:.2f}: "
            f"objective {objective(errors):.4f}; {figures}",
            flush=True,
        )


def augmented_summaries(tool, data, coefficients, drag_factor=SECTION_DRAG_FACTOR):
    """:func:`propeller_summaries` with every section's lift augmented as
    :class:`TrialRotationalAugmentation` with ``coefficients`` (a, h, n, m)."""
    build = uiuc_validation.section_polar

    def trial_polar(apc, r_over_radius, *args, **kwargs):
        polar = build(apc, r_over_radius, *args, **kwargs)
        return TrialRotationalAugmentation.wrap(polar, apc, r_over_radius, coefficients)

    with mock.patch.object(uiuc_validation, "section_polar", trial_polar):
        return propeller_summaries(tool, data, drag_factor, augmentation=False)


def summary_errors(summaries):
    """{propeller: {metric: mean absolute error}} of the validation tool's summaries."""
    return {
        folder: {key: s["overall"][key]["mean_abs"] for key in TARGETS} for folder, s in summaries.items()
    }


def augmentation_report(tool, data):
    """Print, for each published rotational augmentation, the errors and the signed thrust error by
    band of J at the frozen drag factor, then the drag factor the calibration would choose with it."""
    without = summary_errors(propeller_summaries(tool, data, SECTION_DRAG_FACTOR, augmentation=False))
    print_errors(f"no rotational augmentation, k = {SECTION_DRAG_FACTOR:.2f}", without)
    for label, coefficients in AUGMENTATION_TRIALS.items():
        summaries = augmented_summaries(tool, data, coefficients)
        print_errors(
            f"{label} (a, h, n, m = {coefficients}), k = {SECTION_DRAG_FACTOR:.2f}", summary_errors(summaries)
        )
        for folder, summary in summaries.items():
            bands = " ".join(f"{ct[0]:+.4f}" for ct in advance_ratio_breakdown(summary)["CT"])
            print(f"    {folder:12s} signed dCT by third of J / Jmax: {bands}")
        best = calibrate_drag_factor(
            lambda k, coefficients=coefficients: summary_errors(
                augmented_summaries(tool, data, coefficients, k)
            )
        )
        errors = summary_errors(augmented_summaries(tool, data, coefficients, best))
        print_errors(f"{label}, k = {best:.2f} (the drag factor calibrated with it)", errors)


def blade_angle_change(tool, data, folder, offset_deg=1.0):
    """The uniform change (deg) of a propeller's PE0 blade angle that would zero its signed mean
    thrust error, from the errors at -``offset_deg``, 0 and +``offset_deg``; returns (change, signed
    mean dCT, its slope per deg). A diagnosis, never a model setting."""
    read = uiuc_validation.read_apc_pe0

    def signed_thrust_error(offset):
        def turned(path):
            apc = read(path)
            return apc._replace(twist=apc.twist + np.radians(offset))

        with mock.patch.object(uiuc_validation, "read_apc_pe0", turned):
            summary = propeller_summaries(tool, data, SECTION_DRAG_FACTOR, propellers=[folder])[folder]
        return signed_errors(summary)["CT"][0]

    low, mid, high = (signed_thrust_error(offset) for offset in (-offset_deg, 0.0, offset_deg))
    slope = (high - low) / (2.0 * offset_deg)
    return -mid / slope, mid, slope


def blade_angle_report(tool, data, plot=None):
    """Print per propeller the blade angle at 0.75 R of the PE0 file and of UIUC's digitised geometry
    and :func:`blade_angle_change`; with ``plot`` (a path) also draw the change against the
    UIUC-minus-PE0 difference."""
    print(
        f"blade angle at 0.75 R (deg) and the PE0 blade-angle change zeroing the mean dCT, "
        f"k = {SECTION_DRAG_FACTOR}:"
    )
    rows = []
    for folder, pe0 in DEVELOPMENT:
        apc = uiuc_validation.read_apc_pe0(data / "apc_pe0" / pe0)
        pe0_angle = np.degrees(np.interp(0.75, apc.station_radius / apc.radius, apc.twist))
        measured = sorted((data / "uiuc" / folder).glob("*_geom.txt"))
        uiuc = read_uiuc_geometry(measured[0]) if measured else None
        uiuc_angle = np.degrees(np.interp(0.75, uiuc.r_over_radius, uiuc.beta)) if uiuc else float("nan")
        change, signed, slope = blade_angle_change(tool, data, folder)
        rows.append((folder, pe0_angle, uiuc_angle, change))
        print(
            f"    {folder:12s} PE0 {pe0_angle:6.2f}  UIUC {uiuc_angle:6.2f}  signed dCT {signed:+.4f}, "
            f"d(dCT)/d(angle) {slope:+.4f} per deg, change to zero it {change:+.2f} deg",
            flush=True,
        )
    if plot is not None:
        plot_blade_angle_changes(rows, plot)
        print(f"wrote {plot}")


def plot_blade_angle_changes(rows, path):
    """The blade-angle change that zeroes each propeller's thrust error against UIUC's digitised
    angle less APC's at 0.75 R, thin-electric propellers (one family of sections) apart."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    for folder, pe0_angle, uiuc_angle, change in rows:
        if not np.isfinite(uiuc_angle):
            continue
        thin_electric = folder.startswith("apce_")
        axes.plot(
            uiuc_angle - pe0_angle,
            change,
            "o" if thin_electric else "s",
            color="C0" if thin_electric else "C1",
        )
        axes.annotate(folder.split("_", 1)[1], (uiuc_angle - pe0_angle, change), textcoords="offset points",
                      xytext=(5, 4), fontsize=8)  # fmt: skip
    axes.plot([], [], "o", color="C0", label="thin electric (E63 to NACA 4412)")
    axes.plot([], [], "s", color="C1", label="Sport, slow flyer, 4.2x4")
    axes.axhline(0.0, color="0.6", lw=0.8)
    axes.set_xlabel("UIUC digitised minus APC PE0 blade angle at 0.75 R (deg)")
    axes.set_ylabel("PE0 blade-angle change zeroing the mean dCT (deg)")
    axes.set_title("The frozen model's thrust error as a blade-angle difference", fontsize=10)
    axes.legend(fontsize=8, loc="upper left")
    axes.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def repeat_differences(data, rpm_tolerance=0.03, points=20):
    """The measured differences between sweeps of a propeller at the same rpm (within
    ``rpm_tolerance``) over the advance ratios they share, the measurement's own scatter: a list of
    (propeller, rpm, rpm, J low, J high, mean dCT, mean dCP, mean |dCT|)."""
    from rotor_mdo.validation.uiuc_performance import read_uiuc_performance

    pairs = []
    for folder, _ in DEVELOPMENT:
        runs = [read_uiuc_performance(path) for path in sweeps(data / "uiuc" / folder)]
        for index, first in enumerate(runs):
            for second in runs[index + 1 :]:
                low, high = max(first.J.min(), second.J.min()), min(first.J.max(), second.J.max())
                if abs(first.rpm - second.rpm) > rpm_tolerance * first.rpm or high <= low:
                    continue
                advance = np.linspace(low, high, points)
                thrust, power = (
                    np.interp(advance, first.J, getattr(first, key))
                    - np.interp(advance, second.J, getattr(second, key))
                    for key in ("CT", "CP")
                )
                pairs.append(
                    (
                        folder,
                        first.rpm,
                        second.rpm,
                        low,
                        high,
                        thrust.mean(),
                        power.mean(),
                        np.abs(thrust).mean(),
                    )
                )
    return pairs


def repeatability_report(data):
    """Print :func:`repeat_differences` and their mean and median |dCT|."""
    print("measured repeat sweeps (rpm within 3 %), over their shared J: mean CT / CP difference")
    pairs = repeat_differences(data)
    for folder, first, second, low, high, thrust, power, _ in pairs:
        print(
            f"    {folder:12s} {first:6.0f} / {second:6.0f} rpm, J {low:.2f}-{high:.2f}: "
            f"dCT {thrust:+.4f}, dCP {power:+.4f}"
        )
    spread = [pair[-1] for pair in pairs]
    print(f"    mean |dCT| over the {len(pairs)} pairs {np.mean(spread):.4f}, median {np.median(spread):.4f}")


def mean_errors(errors):
    """The mean over the propellers of each metric."""
    return {key: float(np.mean([entry[key] for entry in errors.values()])) for key in TARGETS}


def objective(errors):
    """The stated objective: the mean over propellers of the target-scaled errors' sum."""
    return float(np.mean([sum(entry[key] / TARGETS[key] for key in TARGETS) for entry in errors.values()]))


def golden_section(function, low, high, tolerance):
    """Minimise a unimodal ``function`` on [low, high]; returns the evaluated (x, f) pairs."""
    evaluated = {}

    def f(x):
        if x not in evaluated:
            evaluated[x] = function(x)
            print(f"  k = {x:.4f}: objective {evaluated[x]:.4f}", flush=True)
        return evaluated[x]

    a, b = low, high
    c, d = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    while b - a > tolerance:
        if f(c) < f(d):
            b, d = d, c
            c = b - GOLDEN * (b - a)
        else:
            a, c = c, d
            d = a + GOLDEN * (b - a)
    return evaluated


def calibrate_drag_factor(errors_at, grid=False):
    """Golden section on the drag factor for one Ncrit (``errors_at(k)`` -> propeller errors); prints
    every evaluation and returns the factor rounded to two decimals."""
    if grid:
        for k in np.linspace(K_LOW, K_HIGH, 7):
            print(f"  grid k = {k:.2f}: objective {objective(errors_at(float(k))):.4f}", flush=True)
    evaluated = golden_section(lambda k: objective(errors_at(k)), K_LOW, K_HIGH, K_TOLERANCE)
    return round(min(evaluated, key=evaluated.get), 2)


def print_errors(label, errors):
    """One line of the objective and the means over the propellers, then a line per propeller."""
    means = mean_errors(errors)
    figures = ", ".join(f"{key} {value:.4f}" for key, value in means.items())
    print(f"{label}: objective {objective(errors):.4f}; mean over the propellers: {figures}")
    for name, entry in errors.items():
        print(f"    {name:12s} " + "  ".join(f"{key} {value:.4f}" for key, value in entry.items()))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="the validation data folder")
    parser.add_argument("--grid", action="store_true", help="also print the objective on a grid of k")
    parser.add_argument(
        "--ncrit",
        type=float,
        nargs="+",
        choices=NCRIT_CHOICES,
        default=list(NCRIT_CHOICES),
        help="the Ncrit settings to calibrate a drag factor for (default both)",
    )
    parser.add_argument(
        "--propellers",
        nargs="+",
        choices=[folder for folder, _ in DEVELOPMENT],
        default=None,
        help="a subset of the development propellers, for checks only (the calibration uses all nine)",
    )
    parser.add_argument(
        "--second-constant",
        action="store_true",
        help="print the signed errors and the lift trials of a lift constant, then stop",
    )
    parser.add_argument(
        "--rotational-augmentation",
        action="store_true",
        help="print the errors with the published rotational-augmentation trials, then stop",
    )
    parser.add_argument(
        "--blade-angle",
        action="store_true",
        help="print the blade-angle change that would zero each propeller's thrust error, then stop",
    )
    parser.add_argument(
        "--plot", type=Path, default=None, help="with --blade-angle: also draw it into this PNG file"
    )
    parser.add_argument(
        "--repeatability",
        action="store_true",
        help="print the measured differences between repeat sweeps, then stop",
    )
    parser.add_argument(
        "--breakdown",
        action="store_true",
        help="print the signed CT and CP errors of the frozen model by band of J, then stop",
    )
    args = parser.parse_args(argv)
    tool = load_tool()
    if args.second_constant:
        second_constant_report(tool, args.data)
        return
    if args.breakdown:
        breakdown_report(tool, args.data, SECTION_DRAG_FACTOR, SECTION_NCRIT)
        return
    if args.rotational_augmentation:
        augmentation_report(tool, args.data)
        return
    if args.blade_angle:
        blade_angle_report(tool, args.data, args.plot)
        return
    if args.repeatability:
        repeatability_report(args.data)
        return
    cache = {}

    def errors_at(k, ncrit):
        if (k, ncrit) not in cache:
            cache[k, ncrit] = propeller_errors(tool, args.data, k, ncrit, args.propellers)
        return cache[k, ncrit]

    best = {}
    for ncrit in args.ncrit:
        print(f"Ncrit {ncrit:g}: golden section on the drag factor", flush=True)
        best[ncrit] = calibrate_drag_factor(lambda k, ncrit=ncrit: errors_at(k, ncrit), args.grid)
        print_errors(f"Ncrit {ncrit:g}, k = 1.00 (XFOIL drag as is)", errors_at(1.0, ncrit))
        print_errors(f"Ncrit {ncrit:g}, k = {best[ncrit]:.2f} (calibrated)", errors_at(best[ncrit], ncrit))
    ncrit = min(best, key=lambda n: objective(errors_at(best[n], n)))
    print(
        f"lowest objective: Ncrit {ncrit:g}, k = {best[ncrit]:.2f}: "
        + ", ".join(f"Ncrit {n:g} {objective(errors_at(best[n], n)):.4f}" for n in best)
    )
    if args.propellers is not None:
        print("a subset of the development propellers: a check, nothing to freeze")
        return
    print(
        f"freeze SECTION_NCRIT = {ncrit:.1f} and SECTION_DRAG_FACTOR = {best[ncrit]:.2f} "
        "in rotor_mdo/validation/apc_pe0.py"
    )


if __name__ == "__main__":
    main()
