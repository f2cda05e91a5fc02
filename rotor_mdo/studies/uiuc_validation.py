"""Compare the BEM model with UIUC propeller measurements (paper section VI.A, Fig. 3).

Usage (any UIUC files; the diameter comes from the file names unless ``--diameter`` is given)::

    rotor-mdo validate \
        --geometry DATA/uiuc/apcsp_10x6/apcsp_10x6_geom.txt \
        --performance DATA/uiuc/apcsp_10x6/apcsp_10x6_pg0804_5021.txt \
                      DATA/uiuc/apcsp_10x6/apcsp_10x6_pg0805_5001.txt \
        --static DATA/uiuc/apcsp_10x6/apcsp_10x6_static_pg0802.txt \
        --airfoil NACA_4412_N5 --blades 2 --out output/uiuc_validation

where ``DATA/uiuc/`` holds the files of the UIUC Propeller Data Site (Brandt & Selig, AIAA
2011-1255), one folder per propeller, under their UIUC names. ``python -m
rotor_mdo.studies.uiuc_validation`` is the same tool, and so, in a clone, is ``python
run_scripts/uiuc_validation.py`` (whose default output folder is the repository's
``output/uiuc_validation/``).

``--geometry`` takes a UIUC ``*_geom.txt`` (``r/R c/R beta``; a file of ``rotor-mdo design`` too) or
an APC ``*.PE0`` file; a ``# hub_ratio:`` comment of the geometry file sets the hub. Every measured
point of a performance file, together with a fine J grid for the model line, is one ``num_nodes``
evaluation of :class:`rotor_mdo.BEMGroup` at the file's RPM. The tool writes ``DIR/summary.json``
(per file: J and measured/model CT, CP, eta, the model line, and the mean and max absolute errors;
the same errors over all files; every point is analysed with ``on_failure="report"``, so a point
whose analysis fails is null in the model values, left out of the errors and listed with its status
in ``failed_points``, per file and over all files), ``DIR/<prop>_performance.png`` (CT, CP, eta
against J; measured as markers, model as lines), ``DIR/<prop>_static.png`` with ``--static``, and
prints a table.

Assumptions, stated because UIUC does not give them with the data:
- Hub: the BEM annuli start at the innermost measured station unless ``--hub-ratio`` is given;
  UIUC's geometry tables start at r/R = 0.15 (Brandt & Selig, AIAA 2011-1255), so the default hub
  ratio is 0.15 for every UIUC geometry file.
- Atmosphere: the coefficients are density-normalised, so the air enters only through the Reynolds
  number. The tunnel (Urbana-Champaign) is about 220 m above sea level; the default ``--altitude 0``
  uses the sea-level standard atmosphere, which changes Re by about 2 % against 220 m.
- Airfoil: UIUC does not state it (docs/validation.md gives what APC's geometry files say for each
  propeller); ``--airfoil`` names one of the project's polars for the whole blade: ``NACA_4412``
  etc. are XFOIL at Ncrit 9 (average wind tunnel), ``NACA_4412_N5`` etc. at Ncrit 5 (dirty wind
  tunnel, the XFOIL 6.9 User Primer's 4-8; the validation's choice, made a priori, see
  docs/validation.md). ``--reynolds-floor 1e5``
  evaluates the polar at Re >= 1e5 (rotor_mdo/airfoil/reynolds_floor_polar.py says why this
  matters for small propellers, whose blades run at Re 3e4-1.2e5 at 0.75 R).

Expected result for the APC Sport 10x6 near 5000 RPM with NACA 4412 and tip loss (docs/validation.md):
with ``NACA_4412_N5``, mean |dCT| about 0.006, mean |dCP| about 0.007 (low near the peak, so eta is
high by about 0.06) and the peak-efficiency J within 0.035; with the Ncrit-9 ``NACA_4412``, mean
|dCT| about 0.02 and mean |dCP| about 0.013 (the XFOIL data below Re 1e5 lose lift to laminar
separation, so the model's thrust is low) and the peak J within 0.02; with ``NACA_4412`` and
``--reynolds-floor 1e5``, mean |dCT| about 0.004 and |dCP| about 0.005, peak J within 0.04.
"""

import argparse
import functools
import json
import sys
from pathlib import Path

import numpy as np

from rotor_mdo.airfoil import ReynoldsFloorPolar, load_thickness_family
from rotor_mdo.analysis import RotorModel, station_radii
from rotor_mdo.bem.station_residual import SOLVED, STATUS_CODES
from rotor_mdo.validation import (
    diameter_from_name,
    propeller_name,
    read_apc_pe0,
    read_uiuc_geometry,
    read_uiuc_performance,
    read_uiuc_static,
)
from rotor_mdo.validation.apc_pe0 import SECTION_DRAG_FACTOR, SECTION_NCRIT, section_polar
from rotor_mdo.validation.error_metrics import (
    absolute_errors,
    loaded_points,
    near_peak_points,
    peak_efficiency_advance_ratio,
)

DEFAULT_OUT = Path("output") / "uiuc_validation"  # relative to the working directory
DEFAULT_NUM_RADIAL = 40  # above the 25 the paper asks for; run_scripts/mesh_refinement.py measures it
LINE_POINTS = 60  # model-line resolution in J
LINE_J_MARGIN = 1.05  # the model line runs to 5 % beyond the largest measured J
STATIC_LINE_POINTS = 30


def build_parser(default_out=DEFAULT_OUT, prog=None):
    """The command-line interface of the tool; ``prog``: the program name of its usage line."""
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--geometry",
        type=Path,
        default=None,
        help="UIUC *_geom.txt or APC *.PE0 file (with --pe0: a UIUC geometry run beside the PE0 model)",
    )
    parser.add_argument(
        "--pe0",
        type=Path,
        default=None,
        help="APC *-PERF.PE0 file: geometry, spanwise sections and thickness ratios from it "
        "(the thickness families at --ncrit; --airfoil is then not used)",
    )
    parser.add_argument("--performance", required=True, nargs="+", type=Path, help="UIUC J CT CP eta files")
    parser.add_argument("--static", type=Path, default=None, help="UIUC RPM CT CP static file")
    parser.add_argument(
        "--drag-factor",
        type=float,
        default=SECTION_DRAG_FACTOR,
        help=f"factor on the PE0 sections' Cd (default {SECTION_DRAG_FACTOR}, the calibrated value)",
    )
    parser.add_argument(
        "--ncrit",
        type=float,
        default=SECTION_NCRIT,
        help=f"Ncrit of the PE0 sections' families (default {SECTION_NCRIT:g}, the calibrated value)",
    )
    parser.add_argument(
        "--airfoil",
        default=None,
        help="library airfoil name (rotor_mdo.airfoil.load_polar) or ANALYTIC, one for the whole blade",
    )
    parser.add_argument(
        "--rotational-augmentation",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="the rotating blade's section lift (BEMGroup's rotational_augmentation; default on with "
        "--pe0, the calibrated model, off with --airfoil)",
    )
    parser.add_argument("--blades", required=True, type=int, help="number of blades")
    parser.add_argument(
        "--hub-ratio",
        type=float,
        default=None,
        help="hub radius / tip radius (default: the file's hub_ratio, else the innermost station; "
        "0.15 for UIUC files)",
    )
    parser.add_argument(
        "--tip-loss",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="Prandtl tip-loss factor (default on, as in analyse)",
    )
    parser.add_argument(
        "--num-radial",
        type=int,
        default=DEFAULT_NUM_RADIAL,
        help=f"BEM stations (default {DEFAULT_NUM_RADIAL})",
    )
    parser.add_argument("--diameter", type=float, default=None, help="diameter in m (default: file name)")
    parser.add_argument("--altitude", type=float, default=0.0, help="ISA altitude (m), default 0")
    parser.add_argument(
        "--reynolds-floor",
        type=float,
        default=None,
        help="evaluate the polar at Re no lower than this (default: the Re-dependent polar as is)",
    )
    parser.add_argument(
        "--out", type=Path, default=default_out, help=f"output folder (default {default_out})"
    )
    parser.add_argument("--no-plots", action="store_true", help="write summary.json only")
    return parser


def load_geometry(path):
    """Blade geometry and, for a PE0 file, its tip radius (m; None for UIUC files)."""
    if path.suffix.upper() == ".PE0":
        apc = read_apc_pe0(path)
        return apc.blade_geometry(), apc.radius
    return read_uiuc_geometry(path), None


def geometry_name(path):
    """The propeller of a UIUC file name (``apcsp_10x6``), else the file's stem (a design file)."""
    try:
        return propeller_name(path)
    except ValueError:
        return Path(path).stem


def resolve_diameter(args, pe0_radius):
    """Diameter (m) from ``--diameter``, the PE0 radius, or the UIUC file names (which must agree)."""
    if args.diameter is not None:
        if not args.diameter > 0.0:
            raise ValueError(f"--diameter must be positive, got {args.diameter!r}")
        return args.diameter
    if pe0_radius is not None:
        return 2.0 * pe0_radius
    diameters = {diameter_from_name(path) for path in [args.geometry, *args.performance]}
    if len(diameters) != 1:
        raise ValueError(f"the file names give different diameters {sorted(diameters)} m; use --diameter")
    return diameters.pop()


def model_line_grid(measured_advance_ratio):
    """Advance ratios of the model line: from 0 to a little beyond the largest measured J."""
    return np.linspace(0.0, LINE_J_MARGIN * np.max(measured_advance_ratio), LINE_POINTS)


def model_values(values):
    """A model result as a JSON list: None (null) at the points that failed (NaN)."""
    return [float(value) if np.isfinite(value) else None for value in values]


def failed_points(status, **coordinates):
    """The points whose analysis failed (``status`` not 0): each with its coordinates (name:
    array), its status and what it means (the codes of BEMGroup's ``on_failure="report"``)."""
    return [
        {
            **{name: float(values[i]) for name, values in coordinates.items()},
            "status": int(status[i]),
            "reason": STATUS_CODES[int(status[i])],
        }
        for i in np.flatnonzero(status != SOLVED)
    ]


def errors_at(measured, model, counted):
    """absolute_errors over the ``counted`` points (those analysed); count 0 and no means if none."""
    if not np.any(counted):
        return {"mean_abs": None, "max_abs": None, "count": 0}
    return absolute_errors(np.asarray(measured)[counted], np.asarray(model)[counted])


def compare_sweep(model, sweep, altitude):
    """One performance file against the model, measured points and line in one evaluation; the
    errors over the points that were analysed, the others listed in ``failed_points``."""
    line_j = model_line_grid(sweep.J)
    advance_ratio = np.concatenate((sweep.J, line_j))
    result = model.evaluate_advance_ratios(sweep.rpm, advance_ratio, altitude)
    count = sweep.J.size
    at_points = {key: result[key][:count] for key in ("CT", "CP", "eta")}
    line = {key: result[key][count:] for key in ("CT", "CP", "eta")}
    solved = result["status"][:count] == SOLVED
    loaded = loaded_points(sweep.CT) & solved
    near_peak = near_peak_points(sweep.eta) & solved
    in_range = (line_j >= sweep.J.min()) & (line_j <= sweep.J.max())
    return {
        "file": sweep.source.name,
        "rpm": sweep.rpm,
        "J": sweep.J.tolist(),
        "CT_meas": sweep.CT.tolist(),
        "CT_model": model_values(at_points["CT"]),
        "CP_meas": sweep.CP.tolist(),
        "CP_model": model_values(at_points["CP"]),
        "eta_meas": sweep.eta.tolist(),
        "eta_model": model_values(at_points["eta"]),
        "model_line": {"J": line_j.tolist(), **{key: model_values(value) for key, value in line.items()}},
        "errors": {
            "CT": errors_at(sweep.CT, at_points["CT"], solved),
            "CP": errors_at(sweep.CP, at_points["CP"], solved),
            "eta": errors_at(sweep.eta, at_points["eta"], solved),
            "eta_loaded": errors_at(sweep.eta, at_points["eta"], loaded),
            "eta_near_peak": errors_at(sweep.eta, at_points["eta"], near_peak),
        },
        "peak_eta_J_meas": peak_efficiency_advance_ratio(sweep.J, sweep.eta),
        "peak_eta_J_model": peak_efficiency_advance_ratio(
            line_j[in_range], line["eta"][in_range], line["CT"][in_range], line["CP"][in_range]
        ),
        "failed_points": failed_points(result["status"][:count], J=sweep.J),
        "failed_line_points": int(np.count_nonzero(result["status"][count:] != SOLVED)),
    }


def overall_errors(files):
    """Mean and max absolute errors over every analysed point of every file."""

    def stacked(key):
        return np.concatenate([np.asarray(entry[key], dtype=float) for entry in files])

    solved = np.isfinite(stacked("CT_model"))
    loaded = np.concatenate([loaded_points(entry["CT_meas"]) for entry in files]) & solved
    near_peak = np.concatenate([near_peak_points(entry["eta_meas"]) for entry in files]) & solved
    return {
        "CT": errors_at(stacked("CT_meas"), stacked("CT_model"), solved),
        "CP": errors_at(stacked("CP_meas"), stacked("CP_model"), solved),
        "eta": errors_at(stacked("eta_meas"), stacked("eta_model"), solved),
        "eta_loaded": errors_at(stacked("eta_meas"), stacked("eta_model"), loaded),
        "eta_near_peak": errors_at(stacked("eta_meas"), stacked("eta_model"), near_peak),
    }


def compare_static(model, static, altitude):
    """Static (J = 0) sweep against the model: measured RPMs and a line, one evaluation."""
    line_rpm = np.linspace(static.rpm.min(), static.rpm.max(), STATIC_LINE_POINTS)
    rpm = np.concatenate((static.rpm, line_rpm))
    result = model.evaluate(rpm, np.zeros_like(rpm), altitude)
    count = static.rpm.size
    solved = result["status"][:count] == SOLVED
    figure_of_merit = result["CT"] ** 1.5 / (result["CP"] * np.sqrt(0.5 * np.pi))
    return {
        "file": static.source.name,
        "rpm": static.rpm.tolist(),
        "CT_meas": static.CT.tolist(),
        "CT_model": model_values(result["CT"][:count]),
        "CP_meas": static.CP.tolist(),
        "CP_model": model_values(result["CP"][:count]),
        "FM_meas": static.figure_of_merit.tolist(),
        "FM_model": model_values(figure_of_merit[:count]),
        "model_line": {
            "rpm": line_rpm.tolist(),
            "CT": model_values(result["CT"][count:]),
            "CP": model_values(result["CP"][count:]),
            "FM": model_values(figure_of_merit[count:]),
        },
        "errors": {
            "CT": errors_at(static.CT, result["CT"][:count], solved),
            "CP": errors_at(static.CP, result["CP"][:count], solved),
            "FM": errors_at(static.figure_of_merit, figure_of_merit[:count], solved),
        },
        "failed_points": failed_points(result["status"][:count], rpm=static.rpm),
        "failed_line_points": int(np.count_nonzero(result["status"][count:] != SOLVED)),
    }


@functools.cache
def family(name, ncrit=SECTION_NCRIT):
    """The thickness family ``name`` at ``ncrit``, loaded once per process."""
    return load_thickness_family(name, ncrit=ncrit)


def check_arguments(args):
    """ValueError for a combination of options that names no model."""
    if args.pe0 is None and (args.geometry is None or args.airfoil is None):
        raise ValueError("give --geometry and --airfoil (one airfoil for the blade), or --pe0")
    if args.pe0 is not None and args.geometry is not None and args.geometry.suffix.upper() == ".PE0":
        raise ValueError("with --pe0, --geometry names the UIUC geometry to run beside it")


def uses_augmentation(args):
    """Whether the model has rotational augmentation: as ``--rotational-augmentation`` says, by
    default with ``--pe0`` (the calibrated spanwise-section model) and not with ``--airfoil``."""
    if args.rotational_augmentation is None:
        return args.pe0 is not None
    return args.rotational_augmentation


def measured_model(geometry, args, diameter, hub_ratio, polar):
    """The RotorModel of a measured ``geometry`` at ``diameter`` (m) with the tool's options."""
    return RotorModel.from_measured(
        geometry,
        radius=0.5 * diameter,
        hub_ratio=hub_ratio,
        num_radial=args.num_radial,
        num_blades=args.blades,
        airfoil=polar,
        tip_loss=args.tip_loss,
        on_failure="report",
        rotational_augmentation=uses_augmentation(args),
    )


def pe0_model(args, sweeps):
    """The model of ``--pe0`` (its geometry, sections and thickness) and its SpanwisePolar."""
    apc = read_apc_pe0(args.pe0)
    geometry = apc.blade_geometry()
    hub_ratio = geometry.default_hub_ratio if args.hub_ratio is None else args.hub_ratio
    diameter = args.diameter if args.diameter is not None else 2.0 * apc.radius
    stations = station_radii(1.0, hub_ratio, args.num_radial)
    polar = section_polar(
        apc, stations, load_family=functools.partial(family, ncrit=args.ncrit), drag_factor=args.drag_factor
    )
    model = measured_model(geometry, args, diameter, hub_ratio, polar)
    return model, polar, hub_ratio, diameter


def run(args):
    """Run the comparison described by parsed ``args``; returns the summary dictionary."""
    from rotor_mdo.airfoil import load_polar

    check_arguments(args)
    sweeps = [read_uiuc_performance(path) for path in args.performance]
    static = read_uiuc_static(args.static) if args.static is not None else None
    beside = None
    if args.pe0 is not None:
        model, polar, hub_ratio, diameter = pe0_model(args, sweeps)
        name, geometry_file, airfoil = args.pe0.stem, args.pe0.name, polar.name
        if args.geometry is not None:
            uiuc = read_uiuc_geometry(args.geometry)
            uiuc_model = measured_model(uiuc, args, diameter, hub_ratio, polar)
            uiuc_files = [compare_sweep(uiuc_model, sweep, args.altitude) for sweep in sweeps]
            beside = {
                "geometry": args.geometry.name,
                "files": uiuc_files,
                "overall": overall_errors(uiuc_files),
            }
    else:
        geometry, pe0_radius = load_geometry(args.geometry)
        diameter = resolve_diameter(args, pe0_radius)
        hub_ratio = geometry.default_hub_ratio if args.hub_ratio is None else args.hub_ratio
        polar = load_polar(args.airfoil)
        if args.reynolds_floor is not None:
            polar = ReynoldsFloorPolar(polar, args.reynolds_floor)
        model = measured_model(geometry, args, diameter, hub_ratio, polar)
        name = geometry_name(args.geometry) if pe0_radius is None else args.geometry.stem
        geometry_file, airfoil = args.geometry.name, args.airfoil
    files = [compare_sweep(model, sweep, args.altitude) for sweep in sweeps]
    summary = {
        "propeller": name,
        "geometry": geometry_file,
        "airfoil": airfoil,
        "blades": args.blades,
        "diameter_m": diameter,
        "hub_ratio": hub_ratio,
        "tip_loss": args.tip_loss,
        "num_radial": args.num_radial,
        "altitude_m": args.altitude,
        "reynolds_floor": args.reynolds_floor,
        "drag_factor": args.drag_factor if args.pe0 is not None else None,
        "rotational_augmentation": uses_augmentation(args),
        "files": files,
        "overall": overall_errors(files),
    }
    if static is not None:
        summary["static"] = compare_static(model, static, args.altitude)
    if beside is not None:
        summary["uiuc_geometry"] = beside
    summary["failed_points"] = [
        {"file": entry["file"], **point}
        for entry in [*files, *([summary["static"]] if static is not None else [])]
        for point in entry["failed_points"]
    ]
    return summary


def write_outputs(summary, out, plots=True):
    """Write ``summary.json`` and the figures into ``out``; returns the written paths."""
    out.mkdir(parents=True, exist_ok=True)
    summary_path = out / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=1))
    written = [summary_path]
    if plots:
        written.append(plot_performance(summary, out / f"{summary['propeller']}_performance.png"))
        if "static" in summary:
            written.append(plot_static(summary, out / f"{summary['propeller']}_static.png"))
    return written


def masked_efficiency_line(line):
    """A model line whose eta is NaN (not drawn) where CT or CP is not positive.

    Beyond the zero-thrust advance ratio eta = J CT / CP changes sign through a pole; a plot of it
    there says nothing, so only the plotted copy is masked (summary.json keeps every value).
    """
    line = {key: np.asarray(value, dtype=float) for key, value in line.items()}  # null: NaN
    thrust, power = line["CT"], line["CP"]
    line["eta"] = np.where((thrust > 0.0) & (power > 0.0), line["eta"], np.nan)
    return line


def plot_performance(summary, path):
    """CT, CP and eta against J: measured markers and model lines, one colour per file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, 3, figsize=(13, 4))
    for index, entry in enumerate(summary["files"]):
        colour = f"C{index % 10}"
        label = f"{entry['rpm']:.0f} rpm"
        line = masked_efficiency_line(entry["model_line"])
        for axis, key in zip(axes, ("CT", "CP", "eta"), strict=True):
            axis.plot(entry["J"], entry[f"{key}_meas"], "o", color=colour, markersize=4, label=label)
            axis.plot(line["J"], line[key], "-", color=colour)
    for axis, key in zip(axes, ("$C_T$", "$C_P$", r"$\eta$"), strict=True):
        axis.set_xlabel("J")
        axis.set_ylabel(key)
        axis.grid(alpha=0.3)
    axes[2].set_ylim(0.0, 1.0)
    axes[0].legend(fontsize=8)
    loss = "tip loss" if summary["tip_loss"] else "no tip loss"
    figure.suptitle(
        f"{summary['propeller']}, {summary['airfoil']}, {loss}: UIUC measured (markers), BEM (lines)"
    )
    figure.tight_layout()
    figure.savefig(path, dpi=90)
    plt.close(figure)
    return path


def plot_static(summary, path):
    """Static CT, CP and FM against RPM: measured markers, model lines."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    static = summary["static"]
    figure, axes = plt.subplots(1, 3, figsize=(13, 4))
    for axis, key in zip(axes, ("CT", "CP", "FM"), strict=True):
        axis.plot(static["rpm"], static[f"{key}_meas"], "o", markersize=4, label="UIUC static")
        model_line = np.asarray(static["model_line"][key], dtype=float)  # null (failed): NaN
        axis.plot(static["model_line"]["rpm"], model_line, "-", label="BEM")
        axis.set_xlabel("RPM")
        axis.set_ylabel(key)
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle(f"{summary['propeller']} static, {summary['airfoil']}")
    figure.tight_layout()
    figure.savefig(path, dpi=90)
    plt.close(figure)
    return path


def table_errors(errors):
    """The errors of errors_at with NaN for the means over no point, for the table."""
    return {
        key: {name: np.nan if v is None else v for name, v in entry.items()} for key, entry in errors.items()
    }


def format_table(summary):
    """The per-file error table as text (nan where no point of a file was analysed)."""
    header = (
        f"{'file':<34} {'rpm':>6} {'n':>3} {'mean|dCT|':>10} {'max|dCT|':>9} {'mean|dCP|':>10} "
        f"{'max|dCP|':>9} {'mean|deta|':>10} {'loaded':>7} {'nearpk':>7} {'Jpk meas':>8} {'Jpk model':>9}"
    )
    rows = [header, "-" * len(header)]
    for entry in summary["files"]:
        errors = table_errors(entry["errors"])
        rows.append(
            f"{entry['file']:<34} {entry['rpm']:>6.0f} {errors['CT']['count']:>3} "
            f"{errors['CT']['mean_abs']:>10.4f} {errors['CT']['max_abs']:>9.4f} "
            f"{errors['CP']['mean_abs']:>10.4f} {errors['CP']['max_abs']:>9.4f} "
            f"{errors['eta']['mean_abs']:>10.3f} {errors['eta_loaded']['mean_abs']:>7.3f} "
            f"{errors['eta_near_peak']['mean_abs']:>7.3f} "
            f"{entry['peak_eta_J_meas']:>8.3f} {entry['peak_eta_J_model']:>9.3f}"
        )
    overall = table_errors(summary["overall"])
    rows.append(
        f"{'overall':<34} {'':>6} {overall['CT']['count']:>3} {overall['CT']['mean_abs']:>10.4f} "
        f"{overall['CT']['max_abs']:>9.4f} {overall['CP']['mean_abs']:>10.4f} "
        f"{overall['CP']['max_abs']:>9.4f} "
        f"{overall['eta']['mean_abs']:>10.3f} {overall['eta_loaded']['mean_abs']:>7.3f} "
        f"{overall['eta_near_peak']['mean_abs']:>7.3f}"
    )
    if "static" in summary:
        errors = table_errors(summary["static"]["errors"])
        rows.append(
            f"{summary['static']['file']:<34} {'static':>6} {errors['CT']['count']:>3} "
            f"{errors['CT']['mean_abs']:>10.4f} {errors['CT']['max_abs']:>9.4f} "
            f"{errors['CP']['mean_abs']:>10.4f} {errors['CP']['max_abs']:>9.4f}  mean|dFM| "
            f"{errors['FM']['mean_abs']:.3f}"
        )
    return "\n".join(rows)


def main(argv=None, default_out=DEFAULT_OUT, prog=None):
    """Parse ``argv``, run, write the outputs and print the table; returns the summary.

    ``default_out``: the output folder without ``--out``; ``prog``: the usage line's program name.
    A bad input file or option ends the program through ``argparse`` (exit status 2) with the
    message, which for a bad file names the file and the line.
    """
    parser = build_parser(default_out, prog)
    args = parser.parse_args(argv)
    try:
        summary = run(args)
    except ValueError as error:  # bad files (DataFileError names file and line) and bad options
        parser.error(str(error))
    write_outputs(summary, args.out, plots=not args.no_plots)
    floor = "" if args.reynolds_floor is None else f" (Re >= {args.reynolds_floor:g})"
    print(
        f"{summary['propeller']}: airfoil {summary['airfoil']}{floor}, {summary['blades']} blades, "
        f"D = {summary['diameter_m']:.4f} m, hub ratio {summary['hub_ratio']:.3f}, "
        f"tip loss {'on' if summary['tip_loss'] else 'off'}, {summary['num_radial']} stations"
    )
    print(format_table(summary))
    for point in summary["failed_points"]:
        where = f"J = {point['J']:.4f}" if "J" in point else f"rpm = {point['rpm']:.0f}"
        print(f"not analysed: {point['file']} at {where}: {point['reason']} (status {point['status']})")
    print(f"wrote {args.out / 'summary.json'}")
    return summary


if __name__ == "__main__":
    main(sys.argv[1:])
