"""The calibrated spanwise-section model on the development propellers (run_scripts/calibrate_sections.py).

APC's PE0 geometry, sections and thickness ratios of the nine UIUC propellers in validation_data/,
every wind-tunnel sweep, the frozen drag factor. The figures asserted are those the calibration
reached (docs/validation.md; the second constant and the lift trials in docs/calibration.md),
rounded up in their last printed digit: mean over the propellers of mean |dCT| 0.0090, |dCP|
0.0057 and near-peak |d eta| 0.0324 (the single airfoil at its nominal thickness on UIUC's geometry
gives 0.0092, 0.0067 and 0.067). The second constant, Ncrit, stays at 5: on the two propellers with
Clark-Y sections (the one family with Ncrit-9 members) Ncrit 9 more than doubles the objective at
any drag factor of the search bracket. The script's ``--second-constant`` evidence against a lift
constant: the signed thrust error and a trial lift factor; its ``--breakdown`` bands, checked by hand.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from rotor_mdo.validation.apc_pe0 import SECTION_DRAG_FACTOR, SECTION_NCRIT

SCRIPT = Path(__file__).resolve().parents[2] / "run_scripts" / "calibrate_sections.py"
REACHED = {"CT": 0.0076, "CP": 0.0046, "eta_near_peak": 0.0319}
# The same model without rotational augmentation (the frozen constants are those of both).
REACHED_WITHOUT_AUGMENTATION = {"CT": 0.0091, "CP": 0.0058, "eta_near_peak": 0.0325}
CLARK_Y_PROPELLERS = ("apcsp_10x6", "apcff_4.2x4")


@pytest.fixture(scope="module")
def calibration():
    spec = importlib.util.spec_from_file_location("calibrate_sections", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_frozen_model_reaches_the_calibrated_figures(calibration):
    assert SECTION_DRAG_FACTOR == 1.32 and SECTION_NCRIT == 5.0
    errors = calibration.propeller_errors(
        calibration.load_tool(), calibration.DEFAULT_DATA, SECTION_DRAG_FACTOR
    )
    assert len(errors) == 9
    means = calibration.mean_errors(errors)
    for key, reached in REACHED.items():
        assert means[key] <= reached, key
    # The objective at the frozen factor (3.694 when calibrated; 4.185 with the XFOIL drag as is).
    assert calibration.objective(errors) < 3.70


def test_rotational_augmentation_lowers_every_error(calibration):
    """Without its rotational augmentation the frozen model gives 0.0090, 0.0057 and 0.0324
    (objective 4.291), with it 0.0075, 0.0045 and 0.0318 (3.694): each mean error falls."""
    tool, data = calibration.load_tool(), calibration.DEFAULT_DATA
    without = calibration.summary_errors(
        calibration.propeller_summaries(tool, data, SECTION_DRAG_FACTOR, augmentation=False)
    )
    means = calibration.mean_errors(without)
    for key, reached in REACHED_WITHOUT_AUGMENTATION.items():
        assert REACHED[key] < means[key] <= reached, key
    assert calibration.objective(without) > 4.29


def test_thrust_is_under_predicted_where_the_errors_are_largest(calibration):
    """The signed errors say why no second constant lowers the lift (the tunnel's lift offset would):
    at the frozen factor the model's thrust is low, not high, on seven of the nine propellers, among
    them the 4.2x4, the 10x6 and the 10x5 (the largest CT errors); a global lift reduction moves
    those further off."""
    summaries = calibration.propeller_summaries(
        calibration.load_tool(), calibration.DEFAULT_DATA, SECTION_DRAG_FACTOR
    )
    signed = {folder: calibration.signed_errors(summary)["CT"][0] for folder, summary in summaries.items()}
    assert sum(value < 0.0 for value in signed.values()) == 7
    assert sum(signed.values()) / len(signed) < -0.004
    for folder in ("apcff_4.2x4", "apcsp_10x6", "apce_10x5"):
        assert signed[folder] < -0.006, folder


def test_a_lift_factor_below_one_makes_the_objective_worse(calibration):
    """Cl x 0.95 on every section at the frozen drag factor: 3.815 against 3.694."""
    errors = calibration.trial_errors(
        calibration.load_tool(), calibration.DEFAULT_DATA, 0.95, 0.0, SECTION_DRAG_FACTOR
    )
    assert calibration.objective(errors) > 3.80
    assert calibration.mean_errors(errors)["CT"] > REACHED["CT"]


def test_the_breakdown_bands_j_by_thirds_of_its_largest_value(calibration):
    """Two sweeps, J 0.1 .. 0.9: bands J / 0.9 below 1/3, 1/3 .. 2/3 and from 2/3 (0.9 itself in the
    last); the errors are chosen so that each band's mean is known by hand."""
    summary = {
        "files": [
            {"J": [0.1, 0.25, 0.5], "CT_model": [0.10, 0.09, 0.07], "CT_meas": [0.11, 0.08, 0.07],
             "CP_model": [0.05, 0.05, 0.04], "CP_meas": [0.05, 0.04, 0.05]},
            {"J": [0.55, 0.7, 0.9], "CT_model": [0.06, 0.05, 0.02], "CT_meas": [0.04, 0.05, 0.03],
             "CP_model": [0.04, 0.03, 0.02], "CP_meas": [0.04, 0.03, 0.02]},
        ]
    }  # fmt: skip
    result = calibration.advance_ratio_breakdown(summary)
    assert result["points"] == [2, 2, 2]
    # CT errors -0.01, +0.01 | 0, +0.02 | 0, -0.01; CP errors 0, +0.01 | -0.01, 0 | 0, 0.
    expected_ct = [(0.0, 0.01), (0.01, 0.01), (-0.005, 0.005)]
    expected_cp = [(0.005, 0.005), (-0.005, 0.005), (0.0, 0.0)]
    for band, (ct, cp) in enumerate(zip(expected_ct, expected_cp, strict=True)):
        assert result["CT"][band] == pytest.approx(ct, abs=1e-12)
        assert result["CP"][band] == pytest.approx(cp, abs=1e-12)


def test_ncrit_9_more_than_doubles_the_objective_on_the_clark_y_propellers(calibration):
    """``calibrate_sections.py --propellers apcsp_10x6 apcff_4.2x4`` (the two propellers with Clark-Y
    sections, the only family with Ncrit-9 members): at Ncrit 5 the search ends at k = 1.37,
    objective 5.501; at Ncrit 9 at the lower end of its bracket, k = 0.81, objective 15.446 (16.168
    at k = 1), the thrust low on both by 0.02-0.04."""
    tool, data = calibration.load_tool(), calibration.DEFAULT_DATA
    five = calibration.propeller_errors(tool, data, 1.37, 5.0, CLARK_Y_PROPELLERS)
    nine = calibration.propeller_errors(tool, data, 0.81, 9.0, CLARK_Y_PROPELLERS)
    assert set(nine) == set(CLARK_Y_PROPELLERS)
    assert calibration.objective(five) < 5.502
    assert calibration.objective(nine) > 15.44
    summaries = calibration.propeller_summaries(tool, data, 0.81, 9.0, CLARK_Y_PROPELLERS)
    for folder, summary in summaries.items():
        assert calibration.signed_errors(summary)["CT"][0] < -0.02, folder


def test_the_scripts_trial_of_the_models_correction_gives_the_models_errors(calibration):
    """``calibrate_sections.py --rotational-augmentation``: Chaviaropoulos & Hansen's (a, h, n, m)
    applied by the script's own trial sections (c/r and the blade angle from the PE0 file, on the
    model without its correction) give the model's errors: two routes to the same correction, one
    through the sections, the other through the BEM's sigma and blade angle."""
    tool, data = calibration.load_tool(), calibration.DEFAULT_DATA
    coefficients = calibration.AUGMENTATION_TRIALS["Chaviaropoulos & Hansen 2000"]
    trial = calibration.summary_errors(calibration.augmented_summaries(tool, data, coefficients))
    model = calibration.propeller_errors(tool, data, SECTION_DRAG_FACTOR)
    for folder, errors in model.items():
        for key, value in errors.items():
            assert trial[folder][key] == pytest.approx(value, rel=1e-6, abs=1e-9), (folder, key)


@pytest.mark.parametrize("inflow_power", [0.0, 2.0])
def test_the_augmentation_trial_partials_match_central_differences(calibration, inflow_power):
    """dCl/dalpha and dCl/dRe of the trial sections against central differences of its own Cl, on
    the 4.2x4's stations at angles from negative stall to 40 deg (the cap f = 1 included: a = 8)."""
    from rotor_mdo.validation.apc_pe0 import read_apc_pe0, section_polar

    apc = read_apc_pe0(calibration.DEFAULT_DATA / "apc_pe0" / "42x4-PERF.PE0")
    stations = np.linspace(0.2, 0.95, 6)
    trial = calibration.TrialRotationalAugmentation.wrap(
        section_polar(apc, stations), apc, stations, (8.0, 1.0, 4.0, inflow_power)
    )
    assert trial.station_factor.max() > 1.0 > trial.station_factor.min()
    rng = np.random.default_rng(3)
    alpha = np.radians(rng.uniform(-15.0, 40.0, (5, stations.size)))
    reynolds = 10.0 ** rng.uniform(4.5, 5.5, (5, stations.size))
    result = trial.evaluate(alpha, reynolds)
    step = 1e-6
    slope = (trial.evaluate(alpha + step, reynolds).cl - trial.evaluate(alpha - step, reynolds).cl) / (
        2 * step
    )
    re_step = 1e-6 * reynolds
    re_slope = (
        trial.evaluate(alpha, reynolds + re_step).cl - trial.evaluate(alpha, reynolds - re_step).cl
    ) / (2 * re_step)
    np.testing.assert_allclose(result.dcl_dalpha, slope, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(result.dcl_dre, re_slope, rtol=1e-4, atol=1e-11)
    # With a = 0 the trial is the 2-D section, value and partials.
    plain = calibration.TrialRotationalAugmentation.wrap(
        section_polar(apc, stations), apc, stations, (0.0, 1.0, 4.0, inflow_power)
    ).evaluate(alpha, reynolds)
    for name, value in section_polar(apc, stations).evaluate(alpha, reynolds)._asdict().items():
        np.testing.assert_array_equal(getattr(plain, name), value)


def test_thin_electric_propellers_with_the_same_sections_need_blade_angle_changes_of_opposite_sign(
    calibration,
):
    """``calibrate_sections.py --blade-angle``: on the 9x6 the PE0 blade angle would have to fall by
    0.46 deg and on the 10x5 rise by 1.00 deg to zero their signed thrust errors; both have E63 to
    NACA 4412 sections, so no global section constant removes both errors."""
    tool, data = calibration.load_tool(), calibration.DEFAULT_DATA
    nine_by_six = calibration.blade_angle_change(tool, data, "apce_9x6")[0]
    ten_by_five = calibration.blade_angle_change(tool, data, "apce_10x5")[0]
    assert nine_by_six < -0.4 and ten_by_five > 0.9


def test_repeat_sweeps_agree_far_closer_than_the_model(calibration):
    """``calibrate_sections.py --repeatability``: the measured sweeps at the same rpm differ in CT by
    0.0006 on average over their shared J (median 0.0003), a tenth of the model's error; the one
    exception is a 9x4.5 pair at 6015-6018 rpm, 0.0102 apart in CT at equal CP."""
    pairs = calibration.repeat_differences(calibration.DEFAULT_DATA)
    spread = np.array([pair[-1] for pair in pairs])
    assert len(pairs) == 26
    assert spread.mean() < 0.0007 and np.median(spread) < 0.0004
    outliers = [pair[:3] for pair in pairs if pair[-1] > 0.002]
    assert [(folder, round(first), round(second)) for folder, first, second in outliers] == [
        ("apce_9x4.5", 6018, 6015)
    ]
