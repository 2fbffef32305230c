"""The FMU through fmpy's high-level API: validation, simulate_fmu against the core library's
closed form (`trackvehicle simulate`), and the independent reference case of
shared/paper/default-case.json."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import (PAPER_RELEASE, THREE_LAYERS, TWO_LAYERS, assert_matches, closed_form,
                      closed_form_at)

# The FMU and the command-line tool run the same closed form (the same modal amplitudes, the
# same exact double-double stepping); they differ only in the last bits of the step sizes
# (fmpy computes each step as t_{n+1} - t_n in floating point, the CLI adds one fixed dt), so
# their outputs agree to a few 1e-16. 1e-9 is the bound and leaves six orders of margin.
RTOL = 1e-9

ASYMMETRIC_RELEASE = {
    "vehicle.l1": 5.2, "vehicle.l2": 3.8, "vehicle.m2": 1700.0,
    "initial.z1": 0.004, "initial.z2": -0.002, "initial.Z1": 2e-4, "initial.Z2": -1e-4,
    "initial.z1_dot": 0.05, "initial.z2_dot": -0.03, "initial.Z1_dot": 0.02,
    "initial.Z2_dot": -0.01,
}

NON_DEFAULT_CASES = {
    "v=80": {"v": 80.0, **PAPER_RELEASE},
    "asymmetric vehicle, release with velocities": ASYMMETRIC_RELEASE,
    "v=80, asymmetric, softer track": {"v": 80.0, "track.s": 5e7, "track.k": 4e4,
                                       "contact.kH": 2e3, **ASYMMETRIC_RELEASE},
    # The foundation's FMU parameters reach the model as the parameter file's object does.
    "two layers, v=80": {"v": 80.0, **TWO_LAYERS, **PAPER_RELEASE},
    "three layers, asymmetric": {**THREE_LAYERS, **ASYMMETRIC_RELEASE},
}


def default_experiment(md) -> tuple[float, float, float]:
    exp = md.defaultExperiment
    return float(exp.startTime), float(exp.stopTime), float(exp.stepSize)


def test_validate_fmu_reports_no_problems(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_every_output_but_the_rail_probes_is_a_closed_form_column(fmu_dir, cf_dir, cli,
                                                                  output_names):
    # The comparisons below cover every output the closed form writes; the two rail probes are
    # checked in test_parameters.py.
    table = closed_form(cf_dir, {}, t_end=1e-3, dt=1e-3, cli=cli)
    assert set(output_names) - set(table) == {"rail.z_probe", "rail.z_sensor"}
    assert set(table) - set(output_names) == {"time"}


@pytest.mark.parametrize("output_interval", [None, "stepSize"],
                         ids=["fmpy's interval", "the default experiment's step"])
def test_simulate_fmu_default_experiment_equals_the_closed_form(fmu_dir, md, cf_dir, cli,
                                                                cli_output_names,
                                                                output_interval):
    start, stop, step = default_experiment(md)
    interval = step if output_interval == "stepSize" else None
    result = simulate_fmu(str(fmu_dir), output_interval=interval)
    times = result["time"]
    assert times[0] == start and times[-1] == pytest.approx(stop, abs=1e-12)
    dt = times[1] - times[0]
    if interval is not None:
        assert dt == pytest.approx(interval, rel=1e-12)
    ref = closed_form(cf_dir, {}, t_end=stop, dt=float(dt), cli=cli)
    # fmpy's communication points start + n * interval equal the CLI's to rounding.
    np.testing.assert_allclose(times, ref["time"], rtol=0, atol=1e-12)
    assert_matches(result, ref, cli_output_names, RTOL)


def test_simulate_fmu_paper_release_over_the_default_experiment_equals_the_closed_form(
        fmu_dir, md, cf_dir, cli, cli_output_names):
    _, stop, step = default_experiment(md)
    result = simulate_fmu(str(fmu_dir), start_values=PAPER_RELEASE, output_interval=step)
    ref = closed_form(cf_dir, PAPER_RELEASE, t_end=stop, dt=step, cli=cli)
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    assert_matches(result, ref, cli_output_names, RTOL)
    # Not trivially satisfied: the release moves every body.
    assert np.ptp(result["carbody.z"]) > 5e-3 and np.ptp(result["contact1.F"]) > 1e4


def test_simulate_fmu_with_a_variable_output_interval_equals_the_closed_form(
        fmu_dir, cf_dir, cli, cli_output_names):
    # 0.7 ms does not divide 1 s: fmpy steps 1428 times by 0.7 ms, then once by 0.4 ms to land
    # on the stop time (canHandleVariableCommunicationStepSize = true).
    interval, stop = 7e-4, 1.0
    result = simulate_fmu(str(fmu_dir), start_values=PAPER_RELEASE, stop_time=stop,
                          output_interval=interval)
    times = result["time"]
    steps = np.diff(times)
    assert steps.min() < 0.6 * interval and times[-1] == stop
    regular = len(times) - 1
    ref = closed_form(cf_dir, PAPER_RELEASE, t_end=(regular - 1) * interval, dt=interval,
                      cli=cli)
    assert len(ref["time"]) == regular
    head = {k: result[k][:regular] for k in result.dtype.names}
    np.testing.assert_allclose(head["time"], ref["time"], rtol=0, atol=1e-12)
    assert_matches(head, ref, cli_output_names, RTOL)
    # The last, shorter step against one direct evaluation at t = 1 s; the scale of each
    # channel is taken from the regular samples (zero crossings, as above).
    last = closed_form_at(cf_dir, stop, PAPER_RELEASE, cli=cli)
    for name in cli_output_names:
        series = ref[name]
        scale = np.max(np.abs(series)) if series.min() <= 0 <= series.max() else abs(last[name])
        assert abs(result[name][-1] - last[name]) <= RTOL * scale, name


@pytest.mark.parametrize("start_values", list(NON_DEFAULT_CASES.values()),
                         ids=list(NON_DEFAULT_CASES))
def test_simulate_fmu_with_non_default_start_values_equals_the_closed_form(
        fmu_dir, cf_dir, cli, cli_output_names, start_values):
    result = simulate_fmu(str(fmu_dir), start_values=start_values, stop_time=1.0,
                          output_interval=1e-3)
    ref = closed_form(cf_dir, start_values, t_end=1.0, dt=1e-3, cli=cli)
    np.testing.assert_allclose(result["time"], ref["time"], rtol=0, atol=1e-12)
    assert_matches(result, ref, cli_output_names, RTOL)
    # The parameters reached the model: the contact points sit at +l1 and -l2.
    l1 = start_values.get("vehicle.l1", 4.5)
    l2 = start_values.get("vehicle.l2", 4.5)
    v = start_values.get("v", 30.0)
    np.testing.assert_allclose(result["contact1.x"] - result["x"], l1, atol=1e-9)
    np.testing.assert_allclose(result["contact2.x"] - result["x"], -l2, atol=1e-9)
    np.testing.assert_allclose(result["x"], v * result["time"], rtol=1e-12, atol=1e-12)


def test_model_description_start_values_are_the_reference_case_parameters(md, reference_case):
    # The reference case is computed for the default parameters: the FMU's start values.
    start = {v.name: float(v.start) for v in md.modelVariables
             if v.causality == "parameter" and v.type == "Real"}
    groups = {"track": "rho A I E s k", "vehicle": "l1 l2 h m1 m2 m Theta s1 s2 k1 k2 a",
              "contact": "sH kH"}
    names = {key: f"{group}.{key}" for group, keys in groups.items() for key in keys.split()}
    names["v"] = "v"
    assert set(reference_case["params"]) == set(names)
    for key, value in reference_case["params"].items():
        assert start[names[key]] == value, names[key]
    assert all(start[f"initial.{k}"] == 0.0 for k in
               "z1 z2 Z1 Z2 z1_dot z2_dot Z1_dot Z2_dot".split())


def test_paper_reference_case_is_reproduced_through_the_fmu(fmu_dir, reference_case):
    """shared/paper/default-case.json: an independent computation (frequencies to 25 digits) of
    the release z1 = +10 mm, z2 = +5 mm. 1e-9: the issue's bound; the reference and the FMU agree
    to 2.5e-12 (measured; the FMU's modal fit in double precision against the reference's 25
    digits)."""
    samples = reference_case["free_response"]
    result = simulate_fmu(str(fmu_dir), start_values=PAPER_RELEASE,
                          stop_time=max(s["t"] for s in samples), output_interval=1e-3)
    l1 = l2 = 4.5
    rows = []
    for s in samples:
        k = int(np.argmin(np.abs(result["time"] - s["t"])))
        assert abs(result["time"][k] - s["t"]) < 1e-12
        r = {n: result[n][k] for n in result.dtype.names}
        got_state = [r["carbody.z1"], r["carbody.z2"], r["wheelset1.Z"], r["wheelset2.Z"],
                     r["carbody.z_dot"] - l1 * r["carbody.psi_dot"],
                     r["carbody.z_dot"] + l2 * r["carbody.psi_dot"],
                     r["wheelset1.Z_dot"], r["wheelset2.Z_dot"]]
        rows.append((s, got_state, [r["contact1.F"], r["contact2.F"]],
                     [r["contact1.rail_z"], r["contact2.rail_z"]]))
    # The velocities start at zero: each is compared relative to the largest magnitude of the
    # same velocity over the samples; displacements, forces and rail deflections to themselves.
    vscale = [max(abs(s["state"][k]) for s in samples) for k in range(8)]
    for s, state, force, rail in rows:
        for k in range(8):
            scale = abs(s["state"][k]) if k < 4 else vscale[k]
            assert abs(state[k] - s["state"][k]) <= RTOL * scale, (s["t"], k, state[k])
        for i in range(2):
            assert abs(force[i] - s["contact_force"][i]) <= RTOL * abs(s["contact_force"][i])
            assert abs(rail[i] - s["rail_under_wheels"][i]) <= RTOL * abs(
                s["rail_under_wheels"][i])
    # The initial state is the reference's (absolute positions: static + offsets).
    first = rows[0][1]
    for k in range(4):
        assert abs(first[k] - reference_case["initial_state"][k]) <= RTOL * abs(
            reference_case["initial_state"][k])


def test_a_measured_profile_set_as_a_string_start_value_equals_the_built_in_joint(fmu_dir,
                                                                                  tmp_path):
    """fmpy sets `geometry.file` (a String parameter) from start_values: a dipped joint's three
    samples as a CSV give the contact forces of the same joint built in (`geometry.joint.*`),
    within 1e-9 of the force swing the joint causes."""
    csv = tmp_path / "joint.csv"
    csv.write_text("x,r\n7.5,0\n8,0.0025\n8.5,0\n")
    joint = {"geometry.joint.x": 8.0, "geometry.joint.angle": 0.01,
             "geometry.joint.half_length": 0.5}
    runs = [simulate_fmu(str(fmu_dir), start_values=values, stop_time=0.5, step_size=1e-3,
                         output_interval=1e-3, output=["contact1.F", "contact2.F"])
            for values in ({"geometry.file": str(csv)}, joint, {})]
    measured, built_in, flat = ([np.asarray(r[n]) for n in ("contact1.F", "contact2.F")]
                                for r in runs)
    swing = max(np.max(np.abs(b - f)) for b, f in zip(built_in, flat))
    worst = max(np.max(np.abs(m - b)) for m, b in zip(measured, built_in))
    assert swing > 1e4 and worst < 1e-9 * swing, (worst, swing)


def test_wheel_defects_set_as_start_values_are_independent_of_the_communication_step(fmu_dir):
    """fmpy sets a wheel flat (Reals) and an out-of-roundness whose order is an Integer
    parameter: the contact forces at 1 ms communication steps equal those at 0.05 ms at every
    millisecond, to 0.1 % of the peak dynamic force (the FMU steps through every breakpoint of
    every revolution itself)."""
    defects = {"wheelset1.flat.depth": 2e-5, "wheelset1.flat.length": 0.05,
               "wheelset2.oor.order": 8, "wheelset2.oor.amplitude": 1e-5}
    md = read_model_description(str(fmu_dir))
    kinds = {v.name: v.type for v in md.modelVariables}
    assert kinds["wheelset2.oor.order"] == "Integer"
    outputs = ["contact1.F", "contact2.F"]
    runs = [simulate_fmu(str(fmu_dir), start_values=values, stop_time=0.3,
                         output_interval=h, output=outputs)
            for values, h in ((defects, 1e-3), (defects, 5e-5), ({}, 1e-3))]
    coarse, fine, smooth = runs
    keep = np.isin(np.round(fine["time"] * 1e3, 6), np.round(coarse["time"] * 1e3, 6))
    for name in outputs:
        a, b = np.asarray(coarse[name]), np.asarray(fine[name])[keep]
        peak = np.max(np.abs(a - np.asarray(smooth[name])))
        assert len(a) == len(b) and peak > 1e3, (name, peak)
        assert np.max(np.abs(a - b)) <= 1e-3 * peak, (name, np.max(np.abs(a - b)), peak)
