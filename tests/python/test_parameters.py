"""Parameters and calculated parameters: the spectrum (v_critical, mode[k].*, modes.count)
against `trackvehicle modes --json`, the logModel report, bad and unstable configurations, and
the rail probes rail.z_probe and rail.z_sensor."""

import re

import numpy as np
import pytest

from conftest import (ERROR, OK, PAPER_RELEASE, THREE_LAYERS, TWO_LAYERS, WARNING, assert_matches,
                      closed_form, modes_json)

CASES = {
    "default": {},
    "v=80, asymmetric": {"v": 80.0, "vehicle.l1": 5.2, "vehicle.l2": 3.8, "vehicle.m2": 1700.0},
    "soft track, light damping": {"track.s": 4e7, "track.k": 1e3, "contact.kH": 0.0},
    "v=1000 (unstable)": {"v": 1000.0},
    "two layers": TWO_LAYERS,
    "three layers, v=80": {"v": 80.0, **THREE_LAYERS},
}

# The FMU and `trackvehicle modes` run the same spectrum solver on the same parameters, in two
# builds of the same code (profile fmu and profile release: both optimised, no fast-math), so
# the values are expected to be identical; 4 ulp of slack keeps the test about the numbers and
# not about the code generation of either build.
SAME_CODE = 4 * np.finfo(float).eps


def same(a: float, b: float) -> bool:
    return abs(a - b) <= SAME_CODE * max(abs(a), abs(b))


def initialised(slave, start_values, **kwargs):
    s = slave(**kwargs)
    status = s.init(start_values, check=False)
    return s, status


@pytest.mark.parametrize("start_values", list(CASES.values()), ids=list(CASES))
def test_calculated_parameters_equal_the_spectrum_of_the_core_library(slave, cf_dir, cli,
                                                                      start_values):
    expected = modes_json(cf_dir, start_values, cli=cli)
    s, status = initialised(slave, start_values)
    assert status == (WARNING if expected["unstable"] else OK), s.log
    # v_critical
    assert same(s.get1("v_critical"), expected["critical_velocity"])
    # mode[k].re/im/hz/damping_ratio: the vehicle modes, in the order the core lists them.
    vehicle = [f for f in expected["frequencies"] if f["kind"] == "vehicle"]
    assert len(vehicle) == 8
    for k, mode in enumerate(vehicle, start=1):
        for what in ("re", "im", "hz", "damping_ratio"):
            got = s.get1(f"mode[{k}].{what}")
            assert same(got, mode[what]), (k, what, got, mode[what])
    # modes.count: every zero in the search region, vehicle and track modes.
    assert s.get_int("modes.count") == expected["count"] == len(expected["frequencies"])


def test_calculated_parameters_follow_parameters_changed_in_initialization_mode(
        slave, cf_dir, cli):
    at_80 = modes_json(cf_dir, {"v": 80.0}, cli=cli)
    at_30 = modes_json(cf_dir, {}, cli=cli)
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    assert s.set({"v": 80.0}) == OK
    assert same(s.get1("mode[5].re"), [f for f in at_80["frequencies"]
                                       if f["kind"] == "vehicle"][4]["re"])
    assert s.set({"v": 30.0}) == OK        # changed after the model was solved once
    s.fmu.exitInitializationMode()
    assert same(s.get1("mode[5].re"), [f for f in at_30["frequencies"]
                                       if f["kind"] == "vehicle"][4]["re"])


def test_parameters_read_back_their_start_values_and_what_was_set(slave, md):
    start = {v.name: float(v.start) for v in md.modelVariables
             if v.causality == "parameter" and v.type == "Real"}
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    assert s.get(list(start)) == list(start.values())
    changed = {n: x * 1.25 + 0.5 for n, x in start.items()}
    assert s.set(changed) == OK
    assert s.get(list(changed)) == list(changed.values())


@pytest.mark.parametrize("start_values", [{}, {"v": 1000.0}], ids=["default", "v=1000"])
def test_logModel_logs_the_spectrum_at_initialisation(slave, cf_dir, cli, start_values):
    expected = modes_json(cf_dir, start_values, cli=cli)
    s = slave()
    s.fmu.setDebugLogging(True, ["logModel"])
    s.init(start_values)
    reports = s.messages(category="logModel")
    # The spectrum, then the forced response's fit.
    assert len(reports) == 2, s.log
    assert "forced response: beam receptances fitted with 24 poles" in reports[1]
    text = reports[0]
    assert f"v_cr = {expected['critical_velocity']:.6f} m/s" in text
    assert f"{expected['count']} zeros" in text
    lines = [ln for ln in text.splitlines() if ln.strip().startswith("w = ")]
    assert len(lines) == len(expected["frequencies"])
    for line, f in zip(lines, expected["frequencies"]):
        assert f"w = {f['re']:+.10f} {f['im']:+.10f}i 1/s" in line, (line, f)
        assert f"{f['kind']} mode" in line
        assert f"{f['hz']:.4f} Hz" in line
    # logModel is a debug category: the other categories stay quiet on a good initialisation.
    # At v = 1000 m/s the leading wheel's static contact force is negative (drag moment
    # h a v^2 on a linear contact): that, and the growing modes, are warnings.
    lost = sum(f < 0 for f in expected["static"]["contact_force"])
    warnings = int(expected["unstable"]) + lost
    assert sorted(c for _, c, _ in s.log) == sorted(["logModel", "logModel"]
                                                    + ["logStatusWarning"] * warnings)


def test_without_logModel_the_spectrum_is_not_logged(slave):
    s = slave(logging_on=False)
    s.init()
    assert s.log == []
    s = slave(logging_on=True)
    s.fmu.setDebugLogging(False, ["logModel"])
    s.init()
    assert s.messages(category="logModel") == []


@pytest.mark.parametrize("start_values, names", [
    ({"vehicle.m": -30000.0}, ["vehicle.m"]),
    ({"vehicle.m1": 0.0}, ["vehicle.m1"]),
    ({"track.E": -2.1e11}, ["track.E"]),
    ({"vehicle.k2": -1.0}, ["vehicle.k2"]),
    ({"track.k": 0.0, "v": 800.0}, ["v", "track.k", "v_cr"]),
], ids=["negative carbody mass", "zero wheelset mass", "negative Young's modulus",
        "negative damping", "undamped foundation above v_critical"])
def test_a_bad_parameter_fails_initialisation_naming_it(slave, start_values, names):
    s, status = initialised(slave, start_values)
    assert status == ERROR
    errors = s.messages(status=ERROR, category="logStatusError")
    assert len(errors) == 1, s.log
    for name in names:
        assert re.search(rf"(?<![\w.]){re.escape(name)}(?![\w\[])", errors[0]), (name, errors[0])
    assert "cannot be initialised" in errors[0]
    # Nothing to simulate: outputs and steps are refused.
    assert s.step(1e-3) == ERROR


@pytest.mark.parametrize("name, value", [("vehicle.m", float("nan")), ("v", float("inf")),
                                         ("initial.z1", float("nan")),
                                         ("sensor.x", float("-inf"))])
@pytest.mark.parametrize("when", ["instantiated", "initialization mode"])
def test_a_non_finite_parameter_is_refused_naming_it(slave, name, value, when):
    # Refused already by fmi2SetReal (the value never reaches the model), before or during
    # initialisation.
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    if when == "initialization mode":
        s.fmu.enterInitializationMode()
    assert s.set({name: value}) == ERROR
    (message,) = s.messages(status=ERROR)
    assert name in message and "finite" in message, message


def test_an_unstable_configuration_initialises_with_a_warning(slave, cf_dir, cli,
                                                              cli_output_names):
    start_values = {"v": 1000.0, **PAPER_RELEASE}
    expected = modes_json(cf_dir, start_values, cli=cli)
    assert expected["unstable"]
    growing = [f for f in expected["frequencies"] if f["re"] > 0]
    s, status = initialised(slave, start_values)
    assert status == WARNING
    warnings = [m for m in s.messages(status=WARNING, category="logStatusWarning")
                if "unstable" in m]
    assert len(warnings) == 1, s.log
    for f in growing:                    # the growing modes are named
        assert f"{f['re']:.6f}{f['im']:+.6f}i" in warnings[0], (f, warnings[0])
    # It is a warning, not an error: the instance simulates, and the response grows as the
    # closed form says (1e-9 as in test_fmpy.py).
    # The growing response unloads the wheels: contact-loss warnings, not errors.
    rows = s.run([1e-3] * 200, cli_output_names, allow_warning=True)
    ref = closed_form(cf_dir, start_values, t_end=0.2, dt=1e-3, cli=cli)
    got = {n: rows[:, i] for i, n in enumerate(cli_output_names)}
    assert_matches(got, ref, cli_output_names, 1e-9)
    assert s.messages(status=ERROR) == []


# Two evaluations of the same modal sum (rail_value at xi = L_i and the contact channel): they
# agree to rounding, a few 1e-16; 1e-13 relative.
SAME_SUM = 1e-13


@pytest.mark.parametrize("start_values, wheel", [
    ({"probe.xi": 4.5, **PAPER_RELEASE}, 1),
    ({"probe.xi": -3.8, "vehicle.l1": 5.2, "vehicle.l2": 3.8, "vehicle.m2": 1700.0,
      **PAPER_RELEASE}, 2),
], ids=["probe at +l1, wheel 1", "probe at -l2, wheel 2 (asymmetric vehicle)"])
def test_rail_probe_under_a_wheel_equals_the_rail_under_that_wheel(slave, start_values, wheel):
    s = slave()
    s.init(start_values)
    rows = s.run([1e-3] * 1000, ["rail.z_probe", f"contact{wheel}.rail_z"])
    np.testing.assert_allclose(rows[:, 0], rows[:, 1], rtol=SAME_SUM, atol=0)
    assert np.ptp(rows[:, 1]) > 1e-5      # the rail moves under the released vehicle


def test_rail_probe_between_the_wheels_lifts_slightly(slave):
    # At the mass centre, 4.5 m from both wheels, the static beam on its foundation bends up:
    # z = 2 P beta/(2 s) e^{-beta l} (cos beta l + sin beta l) < 0 (z down), about -1.6e-5 m.
    s = slave()
    s.init({"probe.xi": 0.0})
    z = s.get1("rail.z_probe")
    assert -3e-5 < z < -0.5e-5


@pytest.mark.parametrize("start_values", [{}, PAPER_RELEASE], ids=["static", "released"])
def test_rail_sensor_sees_the_vehicle_pass(slave, cf_dir, cli, start_values):
    static = modes_json(cf_dir, start_values, cli=cli)["static"]["rail_deflection"]
    x_sensor, l1, l2, v = 50.0, 4.5, 4.5, 30.0
    # Before the vehicle arrives: the rail 45.5 m ahead of the leading wheel is at rest (the
    # deflection decays like e^{-1.08 x}; 1e-12 m is 1e-9 of the static deflection).
    s = slave()
    s.init(start_values)
    assert abs(s.get1("rail.z_sensor")) < 1e-12
    # Wheel 1 over the sensor at x = v t + l1, wheel 2 at x = v t - l2: the sensor reads the
    # rail under that wheel.
    for wheel, t_pass in ((1, (x_sensor - l1) / v), (2, (x_sensor + l2) / v)):
        s = slave()
        s.init(start_values)
        assert s.step(t_pass) == OK
        sensor, under, x = s.get(["rail.z_sensor", f"contact{wheel}.rail_z",
                                  f"contact{wheel}.x"])
        assert x == pytest.approx(x_sensor, rel=1e-15)
        assert sensor == pytest.approx(under, rel=SAME_SUM)
        if not start_values:           # at rest: exactly the static rail deflection
            assert sensor == pytest.approx(static[wheel - 1], rel=SAME_SUM)
        else:                          # released: within 2 % of it (the carbody bounces)
            assert sensor == pytest.approx(static[wheel - 1], rel=0.02)
    # Over a run, the sensor's peak is the static deflection level (1.2e-3 m) and it is
    # reached while the wheels are over the sensor.
    s = slave()
    s.init(start_values)
    rows = s.run([1e-3] * 2500, ["rail.z_sensor"])[:, 0]
    t = np.arange(len(rows)) * 1e-3
    peak = int(np.argmax(rows))
    assert rows[peak] == pytest.approx(max(static), rel=0.02)
    assert (x_sensor - l1) / v - 0.01 <= t[peak] <= (x_sensor + l2) / v + 0.01
    # x = 75 m: the last wheel is 20.5 m past the sensor, the rail there is at rest again.
    assert abs(rows[-1]) < 1e-6
