"""Every measured rotor in validation_data/ against the BEM model, written up in docs/validation.md.

- UIUC propellers (Brandt & Selig, AIAA 2011-1255), all wind-tunnel and static files, for the
  airfoils validation_data/SOURCE.md gives (the APC PE0 files where known), including the paper's
  Fig. 3 (APC Sport 10x6 with NACA 4412, Clark-Y and E63). The reference model uses the Ncrit-5 polars
  (``<NAME>_N5``, chosen a priori for a disturbed wind-tunnel environment; see :data:`CHOSEN_NCRIT`),
  with tip loss and without; the Ncrit-9 polars (``<NAME>``) are run too, with tip loss, without, and
  with tip loss and the polar floored at Re 1e5, so the table shows what the transition setting does;
- the Ramasamy hover rotor (ERF 2010 paper 836, as modelled in the CCBlade.jl docs): FM against
  CT/sigma and CT/sigma against CQ/sigma, rotorcraft-normalised;
- the T-motor 28 in hover (University of Stavanger): thrust and power against RPM;
- the mesh refinement study (run_scripts/mesh_refinement.py) and the parameter sweeps
  (:mod:`rotor_mdo.studies.parameter_sweeps`), unless ``--skip-studies``.

Usage::

    python run_scripts/validate_all.py [--data validation_data] [--docs docs] [--out DIR]
        [--skip-studies] [--no-progress]

``--data DIR`` is the folder of the measured data, laid out as the tools read it: ``uiuc/<prop>/``
(the UIUC files under their own names), ``apc_pe0/`` (APC's ``*-PERF.PE0`` geometry files),
``hover/`` (the Ramasamy tables with the NACA 0012 polar of the CCBlade.jl example, and
``tmotor28/`` with the T-motor's data, geometry and section polars).
Writes ``<docs>/validation.md`` and its figures under ``<docs>/images/`` (small PNGs), and every
tool summary under ``DIR`` (default ``output/validate_all/``). Airfoils whose polar data are not in
the repository are skipped and listed in the document. A text progress bar of the runs goes to
standard error, redrawn on a terminal and written once, when complete, into a file or pipe;
``--no-progress`` turns it off, and so does the environment variable ``CI=true``. The whole run
takes a few minutes on one core.
"""

import argparse
import contextlib
import importlib.util
import io
import json
import os
import re
import sys
import warnings
from pathlib import Path

import numpy as np

from rotor_mdo.airfoil.reynolds_floor_polar import XFOIL_RELIABLE_REYNOLDS
from rotor_mdo.analysis import RotorModel
from rotor_mdo.studies import parameter_sweeps, uiuc_validation
from rotor_mdo.utils.progress import ProgressBar
from rotor_mdo.validation import (
    BladeGeometry,
    read_ramasamy_figure_of_merit,
    read_ramasamy_torque,
    read_tmotor_data,
    read_tmotor_geometry,
)
from rotor_mdo.validation.error_metrics import absolute_errors, combined_peak_advance_ratios, group_by_rpm
from rotor_mdo.validation.hover_rotor import (
    CCBLADE_DRAG_INCREMENT,
    RAMASAMY_HUB_RATIO,
    RAMASAMY_MAX_COLLECTIVE,
    RAMASAMY_MIN_COLLECTIVE,
    compare_with_measurements,
    ramasamy_solidity,
    ramasamy_sweep,
)

SCRIPT_DIR = Path(__file__).resolve().parent
REPO_ROOT = SCRIPT_DIR.parent
DEFAULT_DATA = REPO_ROOT / "validation_data"
DEFAULT_OUT = REPO_ROOT / "output" / "validate_all"
DEFAULT_DOCS = REPO_ROOT / "docs"
NUM_RADIAL = 40
RAMASAMY_NUM_RADIAL = 30  # as CCBlade.jl's example
RAMASAMY_COLLECTIVES = 41
TMOTOR_AIRFOILS = ("NACA_4412", "CLARK_Y")
# XFOIL's transition amplification of the reference model, chosen before any comparison from the XFOIL
# 6.9 User Primer's table (VPAR/N: average wind tunnel 9, dirty wind tunnel 4-8) for a small rotor
# in a wind tunnel; Mack's correlation Ncrit = -8.43 - 2.4 ln(Tu) gives 5.5 at Tu = 0.3 %. The
# measurements are never used to choose it.
CHOSEN_NCRIT = 5
CHOSEN_SUFFIX = f"_N{CHOSEN_NCRIT}"  # data set <NAME>_N5 of run_scripts/generate_polars.py --ncrit 5
FIGURE_DPI = 70
PALETTE_COLOURS = 64
FIG3_RPM = 5000.0  # the APC Sport 10x6 sweep of the paper-style Fig. 3

# (propeller, geometry file under the data folder, airfoils, where the airfoil choice comes from);
# the first word of the propeller label names its UIUC data folder
UIUC_CASES = (
    (
        "apcsp_10x6",
        "uiuc/apcsp_10x6/apcsp_10x6_geom.txt",
        ("NACA_4412", "CLARK_Y", "E63"),
        "paper Fig. 3; APC says its propellers blend NACA 4412, Clark-Y and E63",
    ),
    (
        "apcsf_10x7",
        "uiuc/apcsf_10x7/apcsf_10x7_geom.txt",
        ("E63", "NACA_4412"),
        "PE0: E63 to r = 4.90 in, blending to APC12 (= NACA 4412) at the 5.00 in tip",
    ),
    (
        "apcsf_10x7 (PE0 geometry)",
        "apc_pe0/10x7SF-PERF.PE0",
        ("E63",),
        "as above, with APC's PE0 geometry: its blade angle is 2 deg above UIUC's at 0.75 R",
    ),
    (
        "apce_16x8",
        "apc_pe0/16x8E-PERF.PE0",
        ("NACA_4412", "E63"),
        "PE0 geometry (UIUC has none); E63 at 1.40 in blending to APC12 (= NACA 4412) at 5.12 of 8 in",
    ),
    (
        "apcff_4.2x4",
        "uiuc/apcff_4.2x4/apcff_4.2x4_geom.txt",
        ("CLARK_Y", "NACA_4412"),
        "PE0: Clark-Y throughout",
    ),
    (
        "apcff_4.2x4 (PE0 geometry)",
        "apc_pe0/42x4-PERF.PE0",
        ("CLARK_Y",),
        "as above, with APC's PE0 geometry",
    ),
    ("apce_10x5", "uiuc/apce_10x5/apce_10x5_geom.txt", ("NACA_4412", "CLARK_Y"), "not stated"),
    ("apce_9x4.5", "uiuc/apce_9x4.5/apce_9x4.5_geom.txt", ("NACA_4412", "CLARK_Y"), "not stated"),
    ("apce_9x6", "uiuc/apce_9x6/apce_9x6_geom.txt", ("NACA_4412", "CLARK_Y"), "not stated"),
    ("apce_11x7", "uiuc/apce_11x7/apce_11x7_geom.txt", ("NACA_4412", "CLARK_Y"), "not stated"),
    ("apce_11x10", "uiuc/apce_11x10/apce_11x10_geom.txt", ("NACA_4412", "CLARK_Y"), "not stated"),
)
# (label, polar data-set suffix, tip loss, Reynolds floor or None); the first is the reference model
UIUC_VARIANTS = (
    (f"Ncrit {CHOSEN_NCRIT}, tip loss", CHOSEN_SUFFIX, True, None),
    (f"Ncrit {CHOSEN_NCRIT}, no tip loss", CHOSEN_SUFFIX, False, None),
    ("Ncrit 9, tip loss", "", True, None),
    ("Ncrit 9, no tip loss", "", False, None),
    (f"Ncrit 9, tip loss, Re >= {XFOIL_RELIABLE_REYNOLDS:.0e}", "", True, XFOIL_RELIABLE_REYNOLDS),
)


def load_script(name):
    """Import ``run_scripts/<name>.py`` as a module: the mesh study, which is a script, not package code."""
    spec = importlib.util.spec_from_file_location(name, SCRIPT_DIR / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def file_stem(label):
    """A file-name-safe version of a label: runs of other characters become one underscore."""
    return re.sub(r"[^A-Za-z0-9.+-]+", "_", label).strip("_")


def uiuc_files(folder):
    """Performance files and the static file (or None) of one UIUC propeller folder."""
    texts = sorted(folder.glob("*.txt"))
    performance = [p for p in texts if not p.name.endswith("_geom.txt") and "_static_" not in p.name]
    static = [p for p in texts if "_static_" in p.name]
    return performance, (static[0] if static else None)


def run_uiuc(tool, data, out, airfoils_available, progress):
    """All UIUC cases, available airfoils and variants; returns the list of summaries.

    Each summary's ``airfoil`` is the airfoil's name (e.g. 'NACA_4412'), ``polar_data`` the data set
    the variant used (e.g. 'NACA_4412_N5').
    """
    summaries = []
    for propeller, geometry, airfoils, _ in UIUC_CASES:
        performance, static = uiuc_files(data / "uiuc" / propeller.split()[0])
        for airfoil in airfoils:
            for label, suffix, tip_loss, floor in UIUC_VARIANTS:
                progress.step()
                if airfoil + suffix not in airfoils_available:
                    continue
                folder = out / "uiuc" / file_stem(f"{propeller}_{airfoil}_{label}")
                argv = [
                    "--geometry",
                    str(data / geometry),
                    "--performance",
                    *map(str, performance),
                    "--airfoil",
                    airfoil + suffix,
                    "--blades",
                    "2",
                    "--num-radial",
                    str(NUM_RADIAL),
                    "--tip-loss" if tip_loss else "--no-tip-loss",
                    "--out",
                    str(folder),
                ]
                if static is not None:
                    argv += ["--static", str(static)]
                if floor is not None:
                    argv += ["--reynolds-floor", str(floor)]
                args = tool.build_parser().parse_args(argv)
                summary = tool.run(args)
                summary["propeller"] = propeller
                summary["variant"] = label
                summary["airfoil"] = airfoil
                summary["polar_data"] = airfoil + suffix
                tool.write_outputs(summary, args.out, plots=False)
                summaries.append(summary)
    return summaries


def peak_shift(summary):
    """Largest |J_peak model - J_peak measured| over the RPM groups of a summary."""
    shifts = [
        abs(model - measured)
        for measured, model in (
            combined_peak_advance_ratios(group) for group in group_by_rpm(summary["files"])
        )
    ]
    return max(shifts)


def pyplot():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(figure, path):
    """Save a small PNG (reduced to a 64-colour palette, a third of the size) and close the figure."""
    from PIL import Image  # Pillow comes with matplotlib

    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    figure.savefig(buffer, dpi=FIGURE_DPI, format="png")
    pyplot().close(figure)
    buffer.seek(0)
    with Image.open(buffer) as image:
        image.convert("RGB").quantize(colors=PALETTE_COLOURS).save(path, optimize=True)
    return path


def shrink_png(path):
    """Reduce a PNG written elsewhere to the same 64-colour palette, in place."""
    from PIL import Image

    with Image.open(path) as image:
        reduced = image.convert("RGB").quantize(colors=PALETTE_COLOURS)
    reduced.save(path, optimize=True)
    return path


def plot_uiuc_propeller(tool, summary, path):
    """CT, CP, eta against J for every RPM of a propeller, and the static FM, in one figure."""
    plt = pyplot()
    has_static = "static" in summary
    figure, axes = plt.subplots(1, 4 if has_static else 3, figsize=(15 if has_static else 11.5, 3.4))
    for index, entry in enumerate(sorted(summary["files"], key=lambda item: item["rpm"])):
        colour = f"C{index % 10}"
        line = tool.masked_efficiency_line(entry["model_line"])
        for axis, key in zip(axes[:3], ("CT", "CP", "eta"), strict=True):
            axis.plot(
                entry["J"], entry[f"{key}_meas"], "o", color=colour, markersize=3, label=f"{entry['rpm']:.0f}"
            )
            axis.plot(line["J"], line[key], "-", color=colour, linewidth=1)
    for axis, label in zip(axes[:3], ("CT", "CP", "eta"), strict=True):
        axis.set_xlabel("J")
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
    axes[2].set_ylim(0.0, 0.9)
    axes[0].legend(fontsize=6, title="rpm", title_fontsize=6)
    if has_static:
        static = summary["static"]
        axes[3].plot(static["rpm"], static["FM_meas"], "ko", markersize=3, label="static, measured")
        axes[3].plot(static["model_line"]["rpm"], static["model_line"]["FM"], "k-", label="BEM")
        axes[3].set_xlabel("rpm")
        axes[3].set_ylabel("FM (static)")
        axes[3].grid(alpha=0.3)
        axes[3].legend(fontsize=6)
    figure.suptitle(
        f"{summary['propeller']}, {summary['airfoil']}, {summary['variant']}: markers UIUC, lines BEM",
        fontsize=10,
    )
    figure.tight_layout()
    return save_figure(figure, path)


def plot_fig3(tool, summaries, path):
    """Paper Fig. 3: APC Sport 10x6 near 5000 rpm with each airfoil; one row per polar treatment."""
    plt = pyplot()
    variants = [label for label, _, tip_loss, _ in UIUC_VARIANTS if tip_loss]
    figure, axes = plt.subplots(len(variants), 3, figsize=(11.5, 3.2 * len(variants)), squeeze=False)
    for row, variant in zip(axes, variants, strict=True):
        chosen = [s for s in summaries if s["propeller"] == "apcsp_10x6" and s["variant"] == variant]
        groups = group_by_rpm(chosen[0]["files"])
        group_index = int(np.argmin([abs(group[0]["rpm"] - FIG3_RPM) for group in groups]))
        measured = groups[group_index]
        for axis, key in zip(row, ("CT", "CP", "eta"), strict=True):
            for entry in measured:
                axis.plot(entry["J"], entry[f"{key}_meas"], "ko", markersize=3)
            for index, summary in enumerate(chosen):
                group = group_by_rpm(summary["files"])[group_index]
                lines = [tool.masked_efficiency_line(entry["model_line"]) for entry in group]
                line_j = np.concatenate([line["J"] for line in lines])
                values = np.concatenate([line[key] for line in lines])
                order = np.argsort(line_j)
                axis.plot(line_j[order], values[order], "-", color=f"C{index}", label=summary["airfoil"])
            axis.set_xlabel("J")
            axis.set_ylabel(key)
            axis.set_title(variant, fontsize=8)
            axis.grid(alpha=0.3)
        row[2].set_ylim(0.0, 0.9)
        row[0].legend(fontsize=7)
    rpms = " and ".join(f"{entry['rpm']:.0f}" for entry in measured)
    figure.suptitle(f"Fig. 3: APC Sport 10x6 at {rpms} rpm, UIUC (markers) and BEM (lines)", fontsize=10)
    figure.tight_layout()
    return save_figure(figure, path)


def ramasamy_polars(data, airfoils_available):
    """(label, Polar) of the NACA 0012 sources: the project's XFOIL polars if present, CCBlade's table."""
    from rotor_mdo.airfoil import ReynoldsFloorPolar, load_polar
    from rotor_mdo.validation import read_ccblade_polar

    sources = []
    if "NACA_0012" + CHOSEN_SUFFIX in airfoils_available:
        # Used as is: at Ncrit 5 the lift at small positive alpha is positive from Re 5e4 up (Cl(0.5 deg)
        # = 0.13 at 5e4), which covers this blade (Re 0.5e5-2.2e5); only at 3e4 is it still -0.009.
        sources.append(
            (f"XFOIL NACA 0012 Ncrit {CHOSEN_NCRIT} (project)", load_polar("NACA_0012" + CHOSEN_SUFFIX))
        )
    if "NACA_0012" in airfoils_available:
        # Below Re 1e5 the Ncrit-9 NACA 0012 lift is negative at small positive alpha (laminar-bubble
        # reversal: Cl(1 deg) = -0.037 at Re 5e4), so at low collective the inboard stations break the
        # theorem's bracket condition Cl(twist) > 0 and the solve stops there; hence the floor.
        floored = ReynoldsFloorPolar(load_polar("NACA_0012"), XFOIL_RELIABLE_REYNOLDS)
        sources.append(("XFOIL NACA 0012 Ncrit 9 (project), Re >= 1e5", floored))
    sources.append(("CCBlade.jl NACA 0012 table", read_ccblade_polar(data / "hover" / "naca0012.txt")))
    return sources


def run_ramasamy(data, sources, progress):
    """Ramasamy rotor per polar source: tip loss on/off, without/with CCBlade's drag increment."""
    from rotor_mdo.airfoil import DragIncrementPolar

    fm = read_ramasamy_figure_of_merit(data / "hover" / "howto_hover_ramasamy_CTsigma_FM_exp.txt")
    torque = read_ramasamy_torque(data / "hover" / "howto_hover_ramasamy_CTsigma_CQsigma_exp.txt")
    collectives = np.linspace(RAMASAMY_MIN_COLLECTIVE, RAMASAMY_MAX_COLLECTIVE, RAMASAMY_COLLECTIVES)
    cases = []
    for source, polar in sources:
        for delta_cd in (0.0, CCBLADE_DRAG_INCREMENT):
            section = polar if delta_cd == 0.0 else DragIncrementPolar(polar, delta_cd)
            for tip_loss in (True, False):
                sweep = ramasamy_sweep(
                    section, collectives, tip_loss=tip_loss, num_radial=RAMASAMY_NUM_RADIAL
                )
                _, fm_errors = compare_with_measurements(sweep, fm.ct_over_sigma, fm.value, "FM")
                _, cq_errors = compare_with_measurements(
                    sweep, torque.ct_over_sigma, torque.value, "CQ_sigma"
                )
                cases.append(
                    {
                        "source": source,
                        "delta_cd": delta_cd,
                        "tip_loss": tip_loss,
                        "sweep": sweep,
                        "FM_errors": fm_errors,
                        "CQ_sigma_errors": cq_errors,
                    }
                )
                progress.step()
    return fm, torque, cases


def plot_ramasamy(fm, torque, cases, path):
    """FM against CT/sigma and CQ/sigma against CT/sigma, measured and modelled (tip loss on)."""
    plt = pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    axes[0].plot(fm.ct_over_sigma, fm.value, "ko", label="Ramasamy et al. (measured)")
    axes[1].plot(torque.ct_over_sigma, torque.value, "ko", label="Ramasamy et al. (measured)")
    shown = [case for case in cases if case["tip_loss"]]
    for index, case in enumerate(shown):
        label = case["source"] + (f", Cd + {case['delta_cd']:g}" if case["delta_cd"] else "")
        style = "-" if case["delta_cd"] else "--"
        sweep = case["sweep"]
        axes[0].plot(sweep["CT_sigma"], sweep["FM"], style, color=f"C{index // 2}", label=label)
        axes[1].plot(sweep["CT_sigma"], sweep["CQ_sigma"], style, color=f"C{index // 2}", label=label)
    for axis, label, top in ((axes[0], "FM", 0.8), (axes[1], "CQ/sigma", 0.025)):
        axis.set_xlabel("CT/sigma")
        axis.set_ylabel(label)
        axis.set_xlim(0.0, 0.15)
        axis.set_ylim(0.0, top)
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=6)
    figure.suptitle(
        "Ramasamy hover rotor (3 blades, R = 0.656 m, c = 0.06 m, untwisted, 800 rpm), BEM with tip loss",
        fontsize=10,
    )
    figure.tight_layout()
    return save_figure(figure, path)


def tmotor_data_sets():
    """Polar data sets of the T-motor runs: each airfoil at the chosen Ncrit, then at Ncrit 9."""
    return [airfoil + suffix for suffix in (CHOSEN_SUFFIX, "") for airfoil in TMOTOR_AIRFOILS]


def run_tmotor(data, airfoils_available, progress):
    """T-motor 28 in hover, measured RPMs as one evaluation per airfoil and tip-loss setting."""
    from rotor_mdo.airfoil import load_polar

    folder = data / "hover" / "tmotor28"
    measured = read_tmotor_data(folder / "tmotor28_data.csv")
    rotor = read_tmotor_geometry(folder / "tmotor28.ini")
    geometry = BladeGeometry(
        rotor.station_radius / rotor.radius, rotor.chord / rotor.radius, rotor.twist, rotor.source
    )
    hub_ratio = rotor.station_radius[0] / rotor.radius
    cases = []
    for airfoil in tmotor_data_sets():
        polar = load_polar(airfoil) if airfoil in airfoils_available else None
        for tip_loss in (True, False):
            progress.step()
            if polar is None:
                continue
            model = RotorModel.from_measured(
                geometry,
                rotor.radius,
                hub_ratio,
                NUM_RADIAL,
                extrapolate=True,
                num_blades=rotor.num_blades,
                airfoil=polar,
                tip_loss=tip_loss,
            )
            result = model.evaluate(measured.rpm, np.zeros_like(measured.rpm))
            ones = np.ones_like(measured.rpm)
            cases.append(
                {
                    "airfoil": airfoil,
                    "tip_loss": tip_loss,
                    "thrust": result["thrust"],
                    "power": result["power"],
                    "thrust_relative": absolute_errors(ones, result["thrust"] / measured.thrust),
                    "power_relative": absolute_errors(ones, result["power"] / measured.power),
                }
            )
    return measured, rotor, cases


def plot_tmotor(measured, cases, path):
    """Thrust and power against RPM, measured and modelled."""
    plt = pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.4))
    axes[0].plot(measured.rpm, measured.thrust, "ko", markersize=3, label="measured")
    axes[1].plot(measured.rpm, measured.power, "ko", markersize=3, label="measured")
    for index, case in enumerate(cases):
        style = "-" if case["tip_loss"] else "--"
        label = f"{case['airfoil']}, {'tip loss' if case['tip_loss'] else 'no tip loss'}"
        axes[0].plot(measured.rpm, case["thrust"], style, color=f"C{index // 2}", label=label)
        axes[1].plot(measured.rpm, case["power"], style, color=f"C{index // 2}", label=label)
    axes[0].set_ylabel("thrust [N]")
    axes[1].set_ylabel("power [W]")
    for axis in axes:
        axis.set_xlabel("rpm")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    figure.suptitle(
        "T-motor 28 in hover (University of Stavanger data): markers measured, lines BEM", fontsize=10
    )
    figure.tight_layout()
    return save_figure(figure, path)


def run_studies(image_dir, progress):
    """Mesh refinement (tip loss off and on) and the Fig. 7 / Fig. 8 sweeps; returns their text."""
    from rotor_mdo.airfoil import load_polar

    mesh = load_script("mesh_refinement")
    sweeps = parameter_sweeps
    reports, images = {}, {}
    for tip_loss in (False, True):
        study = mesh.mesh_study(tip_loss=tip_loss, show_progress=False)
        key = "mesh_tip_loss" if tip_loss else "mesh_no_tip_loss"
        reports[key] = mesh.format_report(study)
        images[key] = mesh.plot_study(study, image_dir / f"{key}.png")
        progress.step()
    polar = load_polar("NACA_4412")
    hub = sweeps.hub_ratio_sweep(polar, show_progress=False)
    images["fig7"] = sweeps.plot_sweep(hub, "R_hub/R", image_dir / "fig7_hub_ratio.png", "Fig. 7: eta vs J")
    progress.step()
    side = sweeps.sideslip_sweep(polar, show_progress=False)
    title = f"Fig. 8: eta vs J with {sweeps.SIDESLIP_SPEED:g} m/s sideslip at angle gamma"
    images["fig8"] = sweeps.plot_sweep(side, "gamma [deg]", image_dir / "fig8_sideslip.png", title)
    progress.step()
    for image in images.values():
        shrink_png(image)
    reports["fig7"] = sweeps.peak_table(hub, "R_hub/R")
    reports["fig8"] = sweeps.peak_table(side, "gamma deg")
    return reports, images


def uiuc_table(summaries):
    """Markdown table of the UIUC comparisons."""
    lines = [
        "| propeller | airfoil | model | files / points | mean abs dCT | max abs dCT | mean abs dCP | "
        "max abs dCP | mean abs d eta near peak | max abs dJ of peak eta | static mean abs dCT / dCP / dFM |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for summary in summaries:
        overall = summary["overall"]
        static = "-"
        if "static" in summary:
            errors = summary["static"]["errors"]
            static = (
                f"{errors['CT']['mean_abs']:.4f} / {errors['CP']['mean_abs']:.4f} / "
                f"{errors['FM']['mean_abs']:.3f}"
            )
        lines.append(
            f"| {summary['propeller']} | {summary['airfoil']} | {summary['variant']} | "
            f"{len(summary['files'])} / {overall['CT']['count']} | {overall['CT']['mean_abs']:.4f} | "
            f"{overall['CT']['max_abs']:.4f} | {overall['CP']['mean_abs']:.4f} | "
            f"{overall['CP']['max_abs']:.4f} | {overall['eta_near_peak']['mean_abs']:.3f} | "
            f"{peak_shift(summary):.3f} | {static} |"
        )
    return "\n".join(lines)


def variant_overview(summaries):
    """Mean over propellers of each variant's mean errors, first listed airfoil of each propeller.

    The extra PE0-geometry cases (labels with a space) are left out, so each propeller counts once.
    """
    first = {propeller: airfoils for propeller, _, airfoils, _ in UIUC_CASES if " " not in propeller}
    lines = [
        "| model | propellers | mean of mean abs dCT | mean of mean abs dCP | mean of near-peak abs d eta |",
        "|---|---|---|---|---|",
    ]
    for label, _, _, _ in UIUC_VARIANTS:
        chosen = []
        for propeller, airfoils in first.items():
            for airfoil in airfoils:
                match = [
                    s
                    for s in summaries
                    if s["propeller"] == propeller and s["airfoil"] == airfoil and s["variant"] == label
                ]
                if match:
                    chosen.append(match[0])
                    break
        if not chosen:
            continue
        mean = {
            key: np.mean([s["overall"][key]["mean_abs"] for s in chosen])
            for key in ("CT", "CP", "eta_near_peak")
        }
        lines.append(
            f"| {label} | {len(chosen)} | {mean['CT']:.4f} | {mean['CP']:.4f} | {mean['eta_near_peak']:.3f} |"
        )
    return "\n".join(lines)


def ramasamy_section(ramasamy, relative, image):
    """Markdown of the Ramasamy comparison, or a note that the NACA 0012 polar is missing."""
    fm, torque, cases = ramasamy
    rows = "\n".join(
        f"| {case['source']} | {'on' if case['tip_loss'] else 'off'} | {case['delta_cd']:g} | "
        f"{case['FM_errors']['mean_abs']:.3f} | "
        f"{case['FM_errors']['max_abs']:.3f} | {case['CQ_sigma_errors']['mean_abs']:.5f} | "
        f"{case['CQ_sigma_errors']['max_abs']:.5f} |"
        for case in cases
    )
    return f"""Rotor as modelled there: 3 blades, R = 0.656 m, hub {RAMASAMY_HUB_RATIO} R, c = 0.06 m,
untwisted, NACA 0012, 800 rpm, collective 1e-4 rad to 20 deg in {RAMASAMY_COLLECTIVES} steps,
{RAMASAMY_NUM_RADIAL} stations; rotorcraft-normalised, sigma = B c / (pi R) = {ramasamy_solidity():.4f}.
Three NACA 0012 polars: the project's XFOIL polar at Ncrit {CHOSEN_NCRIT} (`NACA_0012{CHOSEN_SUFFIX}`,
the reference, as is: its lift at small positive alpha is positive from Re 5e4 up, which covers the
blade), the project's Ncrit-9 XFOIL polar floored at Re 1e5 (the blade runs at Re 0.5e5-2.2e5;
below 1e5 the Ncrit-9 lift is negative at small positive alpha, Cl(1 deg) = -0.037 at Re 5e4, a
laminar-bubble reversal, so at low collective the inboard stations break the bracket condition
Cl(twist) > 0 of the paper's theorem and the solve stops with
an AnalysisError naming them), and the table CCBlade.jl uses (`validation_data/hover/naca0012.txt`, read
by `rotor_mdo/validation/ccblade_polar.py`; Re-independent, Cd 0.0072 at zero lift). CCBlade.jl
adds {CCBLADE_DRAG_INCREMENT} to the section drag "per report for Reynolds number adjustment"; both
variants are shown. Errors: the model curve (up to its largest CT/sigma, where the blade stalls)
interpolated at the measured CT/sigma ({fm.value.size} FM points, {torque.value.size} CQ/sigma
points). `tests/validation/test_hover_rotor.py` bounds the cases with the increment and tip loss,
for all three polars: mean |dFM| < 0.035, mean |d CQ/sigma| < 0.0009; and the Ncrit-{CHOSEN_NCRIT} polar
with tip loss and without the increment: mean |dFM| < 0.12, mean |d CQ/sigma| < 0.0022. Earlier
transition alone does not give the rotor the profile drag the measurements show: without the
increment FM comes out high whichever polar is used.

| polar | tip loss | Cd increment | mean abs dFM | max abs dFM | mean abs d(CQ/sigma) | max abs d(CQ/sigma) |
|---|---|---|---|---|---|---|
{rows}

![Ramasamy]({relative(image)})
"""


def tmotor_section(tmotor, relative, image):
    """Markdown of the T-motor comparison."""
    measured, rotor, cases = tmotor
    if not cases:
        return "Not run: none of the polars it would use is in the repository yet.\n"
    rows = "\n".join(
        f"| {case['airfoil']} | {'on' if case['tip_loss'] else 'off'} | "
        f"{100 * case['thrust_relative']['mean_abs']:.1f} % | "
        f"{100 * case['thrust_relative']['max_abs']:.1f} % | "
        f"{100 * case['power_relative']['mean_abs']:.1f} % | "
        f"{100 * case['power_relative']['max_abs']:.1f} % |"
        for case in cases
    )
    return f"""University of Stavanger measurements, {measured.rpm.size} speeds from {measured.rpm.min():.0f}
to {measured.rpm.max():.0f} rpm; geometry from `tmotor28.ini` ({rotor.num_blades} blades,
R = {rotor.radius:.4f} m, stations {rotor.station_radius[0]:.4f}..{rotor.station_radius[-1]:.4f} m). The BEM
span starts at the first station ({rotor.station_radius[0] / rotor.radius:.2f} R); chord and pitch
beyond the last station ({rotor.station_radius[-1] / rotor.radius:.2f} R) are held at its values. The
ini names NACA 4412 at the
root and GOE 450 / GOE 408 outboard, whose polars the project does not have: the whole blade uses
NACA 4412 (the root section, cambered like the GOE sections) or Clark-Y instead, each at Ncrit
{CHOSEN_NCRIT} (`_N{CHOSEN_NCRIT}`) and at Ncrit 9. Sea-level standard
air (the ini gives rho = {rotor.density} kg/m^3, mu = {rotor.viscosity} Pa s). Errors are relative,
|model / measured - 1|.

| polar data | tip loss | mean thrust error | max thrust error | mean power error | max power error |
|---|---|---|---|---|---|
{rows}

![T-motor 28]({relative(image)})
"""


def studies_section(studies, relative):
    """Markdown of the mesh study and the sweeps, or a note that they were skipped."""
    if studies is None:
        return "Skipped (`--skip-studies`).\n"
    reports, images = studies
    return f"""### Mesh refinement (paper Fig. 5)

`python run_scripts/mesh_refinement.py [--tip-loss]`: study rotor of `rotor_mdo/validation/study_rotor.py`
(R = 0.75 m, 3 blades, hub 0.2 R, 2:1 linear taper, 25 deg constant-pitch helix at 0.75 R,
1500 rpm, NACA 4412), J = 0.2, 0.5, 0.8, sigma = 0.05, 0.10, 0.15; relative errors against 1000
stations. The paper says "at least 25 nodes are necessary". With cell-centred stations (midpoint
sums) and no tip loss (the paper's equations) the error falls at second order and 25 stations are far
more than needed; with the Prandtl tip loss (a square-root zero of F at the tip) it falls at order
about 1.1-1.5, and 25 stations are within half a percent.

```
{reports["mesh_no_tip_loss"]}
```

```
{reports["mesh_tip_loss"]}
```

![mesh, no tip loss]({relative(images["mesh_no_tip_loss"])})

![mesh, tip loss]({relative(images["mesh_tip_loss"])})

### Parameter sweeps (paper Figs. 7 and 8)

`python run_scripts/parameter_sweeps.py`: the same rotor without tip loss; pitch theta is the blade
angle at 0.75 R. Fig. 8 puts a 10 m/s sideslip at angle gamma (0 deg in the rotor plane, 90 deg along
the axis, adding to the inflow) on a 16-point azimuthal grid; eta = V T / P with V the flight speed.
BEM does not model the in-plane (H) force, so at gamma = 0 the energy exchanged with the in-plane
stream is not in P and V T / P can exceed the no-sideslip value.

![Fig. 7]({relative(images["fig7"])})

![Fig. 8]({relative(images["fig8"])})
"""


def tested_case_table(tool, summaries):
    """Markdown table of the APC Sport 10x6 with NACA 4412 at the speed nearest FIG3_RPM, per variant."""
    lines = [
        "| model | points | mean abs dCT | mean abs dCP | mean abs d eta near peak "
        "| peak-eta J measured / model |",
        "|---|---|---|---|---|---|",
    ]
    for summary in summaries:
        if summary["propeller"] != "apcsp_10x6" or summary["airfoil"] != "NACA_4412":
            continue
        groups = group_by_rpm(summary["files"])
        group = groups[int(np.argmin([abs(group[0]["rpm"] - FIG3_RPM) for group in groups]))]
        errors = tool.overall_errors(group)
        measured, model = combined_peak_advance_ratios(group)
        lines.append(
            f"| {summary['variant']} | {errors['CT']['count']} | {errors['CT']['mean_abs']:.4f} | "
            f"{errors['CP']['mean_abs']:.4f} | {errors['eta_near_peak']['mean_abs']:.3f} | "
            f"{measured:.3f} / {model:.3f} |"
        )
    return "\n".join(lines)


def write_markdown(path, summaries, missing_airfoils, ramasamy, tmotor, studies, images, tested_case):
    """docs/validation.md: what was compared, how, the tables and the figures.

    ``tested_case`` is the Markdown table of :func:`tested_case_table`.
    """

    def relative(target):
        return Path(target).relative_to(path.parent).as_posix()

    notes = "\n".join(f"- `{propeller}`: {note}" for propeller, _, _, note in UIUC_CASES)
    missing = ", ".join(sorted(missing_airfoils)) or "none"
    propeller_images = "\n\n".join(f"![{name}]({relative(image)})" for name, image in images["propellers"])
    fig3 = f"![Fig. 3]({relative(images['fig3'])})" if images["fig3"] else "Not drawn (no 10x6 results)."
    tested_case_table = tested_case
    text = f"""# Validation against measurements

Generated by `python run_scripts/validate_all.py`; do not edit by hand. The measured data are in
`validation_data/` (its SOURCE.md names every origin and licence). Every comparison uses `BEMGroup` with
{NUM_RADIAL} radial stations (cell centres of equal annuli; the mesh study below shows why that is
ample), the project's XFOIL-based polars (`rotor_mdo.airfoil.load_polar`; the reference model
uses the Ncrit-{CHOSEN_NCRIT} data sets `<NAME>{CHOSEN_SUFFIX}`, see the next section, the Ncrit-9 sets
`<NAME>` are shown alongside) and the sea-level standard atmosphere. Below the lowest Re of its
data a polar is evaluated at that Re (the library's documented clamp; the smallest propellers'
inboard stations reach Re 1e4). One propeller at a time: `rotor-mdo validate --help`. Airfoils
without polar data in the repository when this page was generated (skipped): {missing}.

## The transition setting of the polars (Ncrit)

The UIUC blades run at Re 3e4-1.2e5 at 0.75 R (down to 3e3 at the hub), where free-transition XFOIL
depends strongly on Ncrit, the e^N amplification ratio at which the boundary layer turns turbulent.
At Ncrit 9 a laminar separation bubble destroys much of the lift at low Re (NACA 4412 at Re 5e4,
alpha 0: Cl 0.088, Cd 0.0335); at Ncrit 5 transition comes earlier and the bubble is short (Cl
0.332, Cd 0.0239; `airfoil_data/README.md`). Ncrit is an input describing the flow's disturbance
level, not a fitting parameter. The XFOIL 6.9 User Primer (Drela & Youngren, section VPAR/N) lists
sailplane 12-14, motorglider 11-13, clean wind tunnel 10-12, average wind tunnel 9 (XFOIL's default)
and dirty wind tunnel 4-8. A small propeller in a wind tunnel runs in disturbed flow (the motor, its
own rotation, the tunnel's turbulence; Mack's correlation Ncrit = -8.43 - 2.4 ln(Tu) gives 5.5 at a
turbulence level Tu = 0.3 %), so Ncrit {CHOSEN_NCRIT}, the low middle of the dirty-tunnel range, was chosen
**a priori**, from that table, before any comparison. The measurements below are never used to fit
this model: no other Ncrit was tried to reduce its errors; the Ncrit-9 results are there only to make
the effect of the setting visible. The Ramasamy rotor (Re 0.5e5-2.2e5) and the T-motor use the same choice.
The spanwise-section model further down is calibrated, and there Ncrit is its second constant:
examined against Ncrit 9 and kept at 5 ([calibration.md](calibration.md)).

## UIUC propellers

Brandt & Selig, "Propeller performance data at low Reynolds numbers", AIAA 2011-1255 (the paper's
ref. 32); all 2-bladed; the BEM hub is the innermost measured station (r/R = 0.15 for UIUC geometry
files, the first PE0 station, 0.175 R, for the 16x8). All measured points of a file are one
`num_nodes` evaluation. Errors are absolute differences of the propeller-normalised coefficients;
"near peak" counts the points with measured eta at least 90 % of the file's largest (eta = J CT / CP
means little where the thrust goes to zero; all-point and loaded-point eta errors are in each run's
`summary.json`). The peak column is the largest shift, over the speeds of a propeller, between the
measured point of highest eta and the model's peak.

Five models per airfoil: the Ncrit-{CHOSEN_NCRIT} polars with Prandtl tip loss (the reference) and without;
the Ncrit-9 polars with tip loss, without, and with tip loss and the polar evaluated at Re no lower
than 1e5 (the earlier workaround for the Ncrit-9 lift loss at low Re). For comparison, established
BEM codes reach mean |dCT| and |dCP| of a few thousandths and a mean |d eta| of about 0.02-0.04 near
the peak on UIUC data (the project's mark for this comparison).

Airfoils (UIUC does not state them):
{notes}

Mean over the nine propellers (first listed airfoil of each; UIUC geometry where UIUC has one):

{variant_overview(summaries)}

What the table shows (read the numbers there; these remarks held when the page was written):
- Ncrit 5 against Ncrit 9 (tip loss, mean over the nine propellers): mean |dCT| 0.0092 against
  0.0170, mean |dCP| 0.0067 against 0.0102, near-peak |d eta| 0.067 against 0.099. The thrust is no
  longer low everywhere; the power now is, near the peak, so eta comes out high. No variant reaches
  the 0.02-0.04 near-peak eta error of established BEM codes on average; several propellers do.
- APC E series (airfoil not stated): with Ncrit 5 and NACA 4412 or Clark-Y the 10x5, 9x4.5, 9x6 and
  11x7 give mean |dCT| 0.003-0.005, |dCP| 0.002-0.004 and near-peak |d eta| 0.040-0.061 (Ncrit 9:
  |dCT| 0.007-0.017, |d eta| 0.035-0.124); the 16x8 (PE0 geometry) 0.023 with NACA 4412, 0.043 with
  E63; the 11x10 has a large peak-J shift (0.16-0.18 at Ncrit 5, 0.10-0.13 at Ncrit 9).
- APC Sport 10x6 (Fig. 3): with Ncrit 5 all three airfoils give mean |dCT| 0.005-0.008 (Ncrit 9:
  0.004 for E63, 0.016-0.020 for NACA 4412 and Clark-Y), but CP stays low (mean |dCP| 0.007-0.009
  with NACA 4412 and Clark-Y), so near-peak |d eta| is 0.05-0.06. With Ncrit 9 thrust and power
  were both low and their errors partly cancelled in eta (0.045 and 0.020): a smaller eta error
  for a worse model.
- APC 10x7 slow flyer: with UIUC's digitised geometry the thrust is far too low for every airfoil
  and Ncrit; APC's own PE0 geometry (2 deg more blade angle at 0.75 R) cuts the CT error to a third
  (Ncrit 9) or less than half (Ncrit 5) and, with E63 at Ncrit 5, gives a near-peak |d eta| of 0.015.
- APC 4.2x4, the smallest, whose blades run at the lowest Re: errors stay large at either Ncrit
  (mean |dCT| 0.010-0.028, |dCP| 0.014-0.025), and its near-peak eta error is larger with Ncrit 5
  (0.10-0.13 against 0.02-0.09).
- Tip loss: with Ncrit 5 it lowers the near-peak eta error (0.067 against 0.080 without, in the
  mean) and changes the CT and CP errors little.
- Static (hover) thrust with NACA 4412 and Clark-Y is much closer with Ncrit 5 on the APC 10x5,
  9x4.5, 9x6 and 11x7 (mean |dCT| 0.002-0.010 against 0.010-0.025 with Ncrit 9), where the static
  blades run at their lowest Re; the 11x10 with NACA 4412 is the exception (0.022 against 0.013).

All runs:

{uiuc_table(summaries)}

### Paper Fig. 3

{fig3}

### Every propeller (first airfoil of its row, Ncrit {CHOSEN_NCRIT}, tip loss)

{propeller_images}

### The tested case: APC Sport 10x6 near {FIG3_RPM:.0f} rpm

The two files (29 points) that `tests/validation/test_uiuc_validation.py` uses, with NACA 4412 as
published (trailing edge 0.25 % chord thick; the tests run the three models with tip loss):

{tested_case_table}

What the tests check: with the Ncrit-{CHOSEN_NCRIT} polar mean |dCT| < 0.0045, mean |dCP| < 0.006
and near-peak mean |d eta| < 0.08; with the Ncrit-9 polar mean |dCT| < 0.018, mean |dCP| < 0.011 and
near-peak mean |d eta| < 0.022; with the Ncrit-9 polar floored at Re 1e5 mean |dCT| < 0.004, mean
|dCP| < 0.0042 and near-peak mean |d eta| < 0.11; the model's peak-efficiency J within 0.05 of the
measured 0.542 with the Ncrit-{CHOSEN_NCRIT} and the Re-dependent Ncrit-9 polars. The floored polar
misses that by 0.001 (0.593, also where a parabola through the model line's three points around its
peak puts it, so not the line's sampling) and the test records it as an expected failure: the floor
takes the drag of Re 1e5 at the blade's Re 3e4-9e4, and the missing drag matters most at high J,
where the loading is low, so the floored eta peaks late (0.050 later than the Re-dependent model's,
which a test asserts). With the data of the closed-trailing-edge section the same variant peaked at
0.579; the published section's higher lift at 8-10 deg moved it. The thresholds sit 15-35 % above
what the model gives, so that they catch a change of the model but not a refit of the polars.
Against what established BEM codes reach: the mean |dCT| and |dCP| are of a few thousandths, as
theirs, with Ncrit {CHOSEN_NCRIT}; the near-peak eta error is in their 0.02-0.04 only with the
Re-dependent Ncrit-9 polar, whose thrust is low by 0.015 on average.

## Spanwise sections from APC's PE0 files (the calibrated model)

`run_scripts/uiuc_validation.py --pe0 FILE`: APC's geometry (chord and `TWIST`), the sections the
file names (AIRFOIL1 inboard of its station, AIRFOIL2 outboard of its own, a C1 smoothstep between
them; APC12 = NACA 4412) at the file's thickness ratio at every station, each from its thickness
family at Ncrit 5 (`rotor_mdo.airfoil.ThicknessFamily`: XFOIL runs of the section scaled to 4-25 %,
interpolated in thickness by a cubic spline), tip loss, rotational augmentation (Chaviaropoulos &
Hansen's published correction of the lift for the rotating blade, docs/theory.md; no constant of
its own), 40 stations, and two global constants. The first is a factor on the section drag,
`SECTION_DRAG_FACTOR = 1.32`, found by `run_scripts/calibrate_sections.py` on these nine
development propellers only (every wind-tunnel sweep), minimising the mean over the propellers of
mean |dCT| / 0.005 + mean |dCP| / 0.004 + near-peak mean |d eta| / 0.03 (golden section on [0.8,
2.0]; 4.185 at 1, 3.694 at 1.32; without the rotational augmentation the search ended at 1.32 too,
4.291). The second is the families' Ncrit, a choice of 5 or 9 (`SECTION_NCRIT`, each with its own
golden section on the drag factor, the lower objective kept): examined on the two propellers with
Clark-Y sections, the one family with Ncrit-9 members, it stays at 5. The factor is of the size the
UIUC tunnel measured on Clark-Y: 1.38-1.53 times XFOIL's drag at Ncrit 5, equal Cl, Re 6e4-1e5.
Below the families' lowest Re (2e4) the drag follows Cd ~ Re^-0.7 (the exponent measured in
`docs/section_data.md`) instead of being clamped.

Mean over the nine propellers:

| model | mean of mean abs dCT | mean of mean abs dCP | mean of near-peak abs d eta |
|---|---|---|---|
| one airfoil at nominal thickness, UIUC geometry (the reference above) | 0.0092 | 0.0067 | 0.067 |
| PE0 geometry, sections, thickness, XFOIL drag as is, no rotational augmentation | 0.0088 | 0.0068 | 0.037 |
| PE0 geometry, sections, thickness, drag x 1.32, no rotational augmentation | 0.0090 | 0.0057 | 0.032 |
| PE0 geometry, sections, thickness, drag x 1.32, rotational augmentation (frozen) | 0.0075 | 0.0045 | 0.032 |
| targets | 0.005 | 0.004 | 0.03 |

Against the single airfoil on UIUC's geometry the frozen model cuts the CT error by 18 %, the CP
error by a third and the near-peak eta error by half; the targets are not reached (the eta error
0.0318 against 0.03). The CT error is largest on the 4.2x4 (0.014, the smallest blades at the
lowest Re), the Sport 10x6 (0.010) and the slow flyer (0.009); it has a sign of its own per
propeller, which no global constant removes ([calibration.md](calibration.md)).

| propeller | PE0 | mean abs dCT | mean abs dCP | near-peak abs d eta | drag as is: dCT / dCP / d eta |
|---|---|---|---|---|---|
| apcsp_10x6 | 10x6 | 0.0098 | 0.0071 | 0.009 | 0.0094 / 0.0088 / 0.042 |
| apcsf_10x7 | 10x7SF | 0.0094 | 0.0050 | 0.054 | 0.0090 / 0.0070 / 0.019 |
| apce_10x5 | 10x5E | 0.0080 | 0.0045 | 0.041 | 0.0077 / 0.0061 / 0.042 |
| apce_9x4.5 | 9x45E | 0.0035 | 0.0013 | 0.036 | 0.0035 / 0.0025 / 0.058 |
| apce_9x6 | 9x6E | 0.0053 | 0.0031 | 0.019 | 0.0055 / 0.0022 / 0.050 |
| apce_11x7 | 11x7E | 0.0038 | 0.0022 | 0.014 | 0.0036 / 0.0033 / 0.038 |
| apce_11x10 | 11x10E | 0.0061 | 0.0047 | 0.024 | 0.0066 / 0.0042 / 0.046 |
| apce_16x8 | 16x8E | 0.0079 | 0.0023 | 0.040 | 0.0078 / 0.0025 / 0.022 |
| apcff_4.2x4 | 42x4 | 0.0140 | 0.0105 | 0.049 | 0.0125 / 0.0171 / 0.015 |

`tests/validation/test_section_calibration.py` asserts the frozen model's figures (0.0076, 0.0046,
0.0319 at most: the reached values rounded up) and those without the rotational augmentation
(0.0091, 0.0058, 0.0325).

How the two constants were chosen, with the command that gives each figure, is on its own page,
[calibration.md](calibration.md): the rotational augmentation against the model without it and
two other published corrections, the second constant (Ncrit 5 or 9), where the thrust error lies
by advance ratio, why there is no lift constant, and what the per-propeller errors point to.

### Blade angle: UIUC against APC on the slow flyer

A PE0 file gives four angles per station. `TWIST` is the angle of the line through the (mold)
leading- and trailing-edge parting lines, i.e. the chord line, the reference of XFOIL's alpha and of
the model's twist; arctan(P / (2 pi r)) of the `PITCH (LE-TE)` column reproduces it to 0.003 deg in
all nine files. `PITCH (QUOTED)` is the flat-bottom measure and `PITCH (PRATHER)` that of a gauge
resting on the lower surface. On the Sport 10x6 (Clark-Y, flat lower surface) the flat-bottom angle is
1.2-1.5 deg below the chord line's (0.5-0.9 R), and UIUC's beta follows the chord line (15.7 deg
against APC's 15.5 at 0.75 R; flat bottom 14.3). On the 10x7 slow flyer (E63, 4.5 % thick outboard,
concave lower surface) APC's flat-bottom angle equals the chord line's and the Prather angle is
within 0.2 deg of it outboard of 0.5 R; UIUC's beta is 1.2 deg lower at 0.5 R, 2.2 at 0.75 R and
3.3 at 0.9 R (22.8, 14.4, 10.7 deg against 24.0, 16.6, 13.9). That is more than any two of APC's
definitions differ there, so it is not a choice of reference line: UIUC measured the blade it tested
(the reference line is not stated with the data; the volume-1 geometries were digitised
approximately, UIUC notes), APC gives the design of the mold, and on this thin blade the two differ
most toward the tip. The performance data side with APC's angle: the zero-thrust J of the four
sweeps that reach it is 0.83-0.87 measured, 0.78-0.80 with the PE0 model and 0.69-0.71 with UIUC's
geometry and the same sections; mean |dCT| 0.0114 against 0.0266, near-peak |d eta| 0.014 against
0.168 (sections at the PE0 thickness, drag as XFOIL gives it, no rotational augmentation).

## Ramasamy hover rotor

Ramasamy et al., NASA, ERF 2010 paper 836, digitised in the CCBlade.jl documentation ("helicopter
operation").

{ramasamy_section(ramasamy, relative, images.get("ramasamy"))}
## T-motor 28 in hover

{tmotor_section(tmotor, relative, images.get("tmotor"))}
## Verification studies

{studies_section(studies, relative)}"""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def main(argv=None):
    """Run every comparison, write the summaries, figures and docs/validation.md."""
    from rotor_mdo.airfoil import available_airfoils

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA, help="the folder of measured data")
    parser.add_argument("--docs", type=Path, default=DEFAULT_DOCS, help="docs folder to write into")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="folder for the tool summaries")
    parser.add_argument("--skip-studies", action="store_true", help="skip the mesh study and the sweeps")
    parser.add_argument(
        "--no-progress", action="store_true", help="no progress bar (there is none either when CI is true)"
    )
    args = parser.parse_args(argv)
    show_progress = not args.no_progress and os.environ.get("CI", "").lower() not in ("true", "1")
    if not args.data.is_dir():
        raise SystemExit(f"validation data folder {args.data} not found (use --data)")
    available = set(available_airfoils())
    wanted = {
        airfoil + suffix
        for _, _, airfoils, _ in UIUC_CASES
        for airfoil in airfoils
        for _, suffix, _, _ in UIUC_VARIANTS
    }
    wanted |= set(tmotor_data_sets()) | {"NACA_0012", "NACA_0012" + CHOSEN_SUFFIX}
    tool = uiuc_validation
    num_uiuc = sum(len(UIUC_VARIANTS) * len(airfoils) for _, _, airfoils, _ in UIUC_CASES)
    num_ramasamy = 4 * (1 + len({"NACA_0012", "NACA_0012" + CHOSEN_SUFFIX} & available))
    num_steps = num_uiuc + num_ramasamy + 2 * len(tmotor_data_sets()) + (0 if args.skip_studies else 4)
    progress = ProgressBar(num_steps, "validate_all", stream=None if show_progress else io.StringIO())
    # The polars warn once each when asked below their data's Re (they clamp, as documented); the
    # small propellers always are, so the warnings would only repeat what the text says.
    warnings.filterwarnings("ignore", message=".*lies outside the data range.*", category=RuntimeWarning)
    with contextlib.redirect_stdout(io.StringIO()):
        summaries = run_uiuc(tool, args.data, args.out, available, progress)
    ramasamy = run_ramasamy(args.data, ramasamy_polars(args.data, available), progress)
    tmotor = run_tmotor(args.data, available, progress)
    studies = None if args.skip_studies else run_studies(args.docs / "images", progress)
    image_dir = args.docs / "images"
    images = {"propellers": [], "fig3": None}
    if any(s["propeller"] == "apcsp_10x6" for s in summaries):
        images["fig3"] = plot_fig3(tool, summaries, image_dir / "fig3_apcsp_10x6_airfoils.png")
    images["ramasamy"] = plot_ramasamy(*ramasamy, image_dir / "ramasamy_hover.png")
    if tmotor[2]:
        images["tmotor"] = plot_tmotor(tmotor[0], tmotor[2], image_dir / "tmotor28_hover.png")
    shown = set()
    for summary in summaries:
        if summary["variant"] == UIUC_VARIANTS[0][0] and summary["propeller"] not in shown:
            shown.add(summary["propeller"])
            image_path = image_dir / f"uiuc_{file_stem(summary['propeller'])}.png"
            image = plot_uiuc_propeller(tool, summary, image_path)
            images["propellers"].append((summary["propeller"], image))
    markdown = write_markdown(
        args.docs / "validation.md",
        summaries,
        wanted - available,
        ramasamy,
        tmotor,
        studies,
        images,
        tested_case_table(tool, summaries),
    )
    overview = [{key: s[key] for key in ("propeller", "airfoil", "variant", "overall")} for s in summaries]
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "overview.json").write_text(json.dumps(overview, indent=1))
    print(variant_overview(summaries))
    print(uiuc_table(summaries))
    for case in ramasamy[2]:
        print(
            f"Ramasamy {case['source']}, tip loss {case['tip_loss']}, Cd + {case['delta_cd']}: mean |dFM| "
            f"{case['FM_errors']['mean_abs']:.4f}, "
            f"mean |d CQ/sigma| {case['CQ_sigma_errors']['mean_abs']:.5f}"
        )
    for case in tmotor[2]:
        print(
            f"T-motor {case['airfoil']} tip loss {case['tip_loss']}: mean thrust error "
            f"{100 * case['thrust_relative']['mean_abs']:.1f} %, "
            f"power {100 * case['power_relative']['mean_abs']:.1f} %"
        )
    if studies is not None:
        print(studies[0]["mesh_no_tip_loss"])
        print(studies[0]["mesh_tip_loss"])
    print(f"wrote {markdown}")


if __name__ == "__main__":
    main(sys.argv[1:])
