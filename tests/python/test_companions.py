"""The companion FMUs TrackIrregularity.fmu and SkyhookController.fmu through fmpy: validation,
simulate_fmu with input signals against the formulas (written again here in numpy), input and
output derivatives, directional derivatives, FMU states, the three FMUs of the crate side by
side in one process, and misuse (each misuse in a fresh process, as in test_misuse.py)."""

import ctypes
import math
from ctypes import byref, c_double, c_int, c_uint

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ERROR, OK, Slave

IRREGULARITY, SKYHOOK = "TrackIrregularity", "SkyhookController"

# The default profile: a cosine dip of 1 mm over [20, 25] m.
X0, LENGTH, DEPTH = 20.0, 5.0, 1e-3
V = 30.0


def dip(x):
    """r and r' of the cosine dip (the formula of docs/companions.md)."""
    x = np.asarray(x, dtype=float)
    u = x - X0
    inside = (u >= 0) & (u <= LENGTH)
    k = 2 * math.pi / LENGTH
    r = np.where(inside, DEPTH / 2 * (1 - np.cos(k * u)), 0.0)
    slope = np.where(inside, DEPTH / 2 * k * np.sin(k * u), 0.0)
    return r, slope


def contact_input(t_end=1.5, n=2):
    """The contact points of TrackVehicle at 30 m/s: x = +-4.5 m + v t (linear: exact between
    fmpy's interpolation points)."""
    t = np.linspace(0.0, t_end, n)
    return np.array(list(zip(t, 4.5 + V * t, -4.5 + V * t)),
                    dtype=[("time", float), ("contact1.x", float), ("contact2.x", float)])


@pytest.mark.parametrize("name", [IRREGULARITY, SKYHOOK])
def test_the_companions_pass_fmpy_validation(companion, name):
    assert validate_fmu(str(companion(name).path)) == []


def test_irregularity_follows_the_contact_points_one_step_behind_without_derivatives(companion):
    # fmpy sets the inputs at t_k, steps, and records at t_k+1: the outputs at t_k+1 are the
    # profile at x(t_k) (the inputs are held over the step), the rate the difference of the
    # positions set at t_k and t_k-1 (0 until two are known).
    h = 1e-3
    result = simulate_fmu(str(companion(IRREGULARITY).dir), stop_time=1.5, output_interval=h,
                          input=contact_input())
    t = result["time"]
    held = np.maximum(t - h, 0.0)
    for i, offset in [(1, 4.5), (2, -4.5)]:
        r, slope = dip(offset + V * held)
        np.testing.assert_allclose(result[f"irregularity{i}.r"], r, rtol=0, atol=1e-15)
        rate = np.where(t >= 2 * h - 1e-12, V, 0.0)
        np.testing.assert_allclose(result[f"irregularity{i}.r_dot"], slope * rate, rtol=1e-9,
                                   atol=1e-15)
    # The leading wheel passes the dip between 0.52 s and 0.68 s, 1 mm deep.
    assert result["irregularity1.r"].max() == pytest.approx(DEPTH, rel=1e-6)


def test_irregularity_with_input_derivatives_extrapolates_the_inputs_without_lag(companion):
    # A master that sets the input derivatives at each communication point (fmpy's
    # simulate_fmu(set_input_derivatives=True) fails on its own array shapes here, so the loop
    # is written out): the input is extrapolated over the step (canInterpolateInputs), exact
    # for this linear motion, so the outputs at t are the profile at x(t) itself and the rate
    # is r'(x) v from the first sample on.
    s = companion(IRREGULARITY).slave()
    s.init()
    h, n = 1e-3, 1500
    vrs = (c_uint * 2)(s.vr["contact1.x"], s.vr["contact2.x"])
    rows = []
    for k in range(n + 1):
        if k > 0:
            assert s.step(h) == OK
        rows.append(s.get(["irregularity1.r", "irregularity1.r_dot"]))
        t = k * h
        assert s.set({"contact1.x": 4.5 + V * t, "contact2.x": -4.5 + V * t}) == OK
        assert s.call("fmi2SetRealInputDerivatives", vrs, 2, (c_int * 2)(1, 1),
                      (c_double * 2)(V, V)) == OK
    got = np.array(rows)
    x = 4.5 + V * h * np.arange(n + 1)
    r, slope = dip(x)
    # x is extrapolated as x + v h from the value set: a few ulps of 50 m, 1e-14 m, times
    # r' <= 0.63e-3.
    np.testing.assert_allclose(got[1:, 0], r[1:], rtol=0, atol=1e-16)
    np.testing.assert_allclose(got[1:, 1], slope[1:] * V, rtol=0, atol=1e-13)
    assert got[:, 0].max() == pytest.approx(DEPTH, rel=1e-6)
    s.free()


def test_irregularity_output_derivatives_are_the_chain_rule(companion):
    s = companion(IRREGULARITY).slave()
    s.init()
    x, v, a = 21.0, 30.0, -1.5
    assert s.set({"contact1.x": x}) == OK
    vrs = (c_uint * 2)(s.vr["contact1.x"], s.vr["contact1.x"])
    assert s.call("fmi2SetRealInputDerivatives", vrs, 2, (c_int * 2)(1, 2),
                  (c_double * 2)(v, a)) == OK
    k = 2 * math.pi / LENGTH
    u = x - X0
    r1 = DEPTH / 2 * k * math.sin(k * u)
    r2 = DEPTH / 2 * k * k * math.cos(k * u)
    r3 = -DEPTH / 2 * k ** 3 * math.sin(k * u)
    out = (c_double * 4)()
    r, rd = s.vr["irregularity1.r"], s.vr["irregularity1.r_dot"]
    assert s.call("fmi2GetRealOutputDerivatives", (c_uint * 4)(r, r, rd, rd), 4,
                  (c_int * 4)(1, 2, 1, 2), out) == OK, s.log
    expected = [r1 * v, r2 * v * v + r1 * a, r2 * v * v + r1 * a, r3 * v ** 3 + 3 * r2 * v * a]
    np.testing.assert_allclose(list(out), expected, rtol=1e-12)
    s.free()


def test_irregularity_random_profile_is_reproducible_by_seed_with_the_spectrums_rms(companion):
    d = str(companion(IRREGULARITY).dir)

    def run(seed):
        return simulate_fmu(d, stop_time=1.0, output_interval=1e-3, input=contact_input(1.0),
                            start_values={"profile.kind": 4, "random.seed": seed},
                            output=["irregularity1.r", "irregularity2.r", "random.rms"])

    a, b, c = run(3), run(3), run(4)
    assert a["irregularity1.r"].tobytes() == b["irregularity1.r"].tobytes()
    assert np.abs(a["irregularity1.r"] - c["irregularity1.r"]).max() > 1e-4
    # The trailing wheel meets what the leading one met 9 m earlier: 0.3 s at 30 m/s.
    lag = 300
    np.testing.assert_allclose(a["irregularity2.r"][lag + 1:], a["irregularity1.r"][1:-lag],
                               rtol=0, atol=1e-15)
    # random.rms against the band integral of the German low-disturbance spectrum over 1 to
    # 120 m, in closed form: A_v c^2/(c^2 - r^2) [atan(W/r)/r - atan(W/c)/c] between the band
    # edges. 1000 harmonics sample it with a 1 % standard deviation of the variance
    # (crates/companions/src/irregularity/spectra.rs); 3 % in the rms bounds 6 of them.
    av, oc, orr = 4.032e-7, 0.8246, 0.0206
    f = lambda w: math.atan(w / orr) / orr - math.atan(w / oc) / oc
    variance = av * oc * oc / (oc * oc - orr * orr) * (f(2 * math.pi) - f(2 * math.pi / 120))
    assert a["random.rms"][0] == pytest.approx(math.sqrt(variance), rel=0.03)


def test_skyhook_forces_follow_the_law_with_input_signals(companion):
    h = 1e-3
    t = np.linspace(0.0, 1.0, 1001)
    zd, psid = 0.05 * np.sin(7 * t), 0.01 * np.cos(5 * t)
    w1, w2 = 0.02 * np.sin(30 * t), -0.01 * np.ones_like(t)
    signals = np.array(list(zip(t, zd, psid, w1, w2)),
                       dtype=[("time", float), ("carbody.z_dot", float),
                              ("carbody.psi_dot", float), ("wheelset1.Z_dot", float),
                              ("wheelset2.Z_dot", float)])
    c_sky, c_ground, f_max = 4e4, 1e4, 1500.0
    result = simulate_fmu(str(companion(SKYHOOK).dir), stop_time=1.0, output_interval=h,
                          input=signals,
                          start_values={"c_ground": c_ground, "F_max": f_max})
    # The inputs the FMU held when each sample was taken: those set at the previous point.
    k = np.maximum(np.arange(len(result)) - 1, 0)
    for i, lever, wheel in [(1, 4.5, w1), (2, -4.5, w2)]:
        demanded = c_sky * (zd[k] - lever * psid[k]) - c_ground * wheel[k]
        np.testing.assert_allclose(result[f"actuator{i}.F"], np.clip(demanded, -f_max, f_max),
                                   rtol=1e-12, atol=1e-9)
        np.testing.assert_array_equal(result[f"actuator{i}.saturated"],
                                      np.abs(demanded) > f_max)
    assert result["actuator2.saturated"].any() and not result["actuator2.saturated"].all()


def test_skyhook_directional_derivative_is_the_jacobian(companion):
    s = companion(SKYHOOK).slave()
    s.init({"c_ground": 2e3})
    names = ["carbody.z_dot", "carbody.psi_dot", "wheelset1.Z_dot", "wheelset2.Z_dot"]
    seed = [1.0, 0.5, -2.0, 3.0]
    out = (c_double * 2)()
    status = s.call("fmi2GetDirectionalDerivative",
                    (c_uint * 2)(s.vr["actuator1.F"], s.vr["actuator2.F"]), 2,
                    (c_uint * 4)(*[s.vr[n] for n in names]), 4, (c_double * 4)(*seed), out)
    assert status == OK, s.log
    expected = [4e4 * (1.0 - 4.5 * 0.5) - 2e3 * -2.0, 4e4 * (1.0 + 4.5 * 0.5) - 2e3 * 3.0]
    np.testing.assert_allclose(list(out), expected, rtol=1e-14)
    s.free()


@pytest.mark.parametrize("name", [IRREGULARITY, SKYHOOK])
def test_a_companion_state_restores_bit_identically_in_a_fresh_instance(companion, name):
    c = companion(name)
    inputs = c.md.modelVariables
    names = [v.name for v in inputs if v.causality == "input"]
    outputs = [v.name for v in inputs if v.causality == "output" and v.type == "Real"]

    def drive(s, k):
        s.set({n: 18.0 + 0.031 * k + j for j, n in enumerate(names)})

    a = c.slave()
    a.init()
    for k in range(40):
        drive(a, k)
        assert a.step(1e-3) == OK
    blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    b = c.slave()
    b.fmu.setFMUstate(b.fmu.deSerializeFMUstate(blob))
    b.t = a.t
    for k in range(40, 60):
        drive(a, k)
        drive(b, k)
        assert a.step(1e-3) == OK and b.step(1e-3) == OK
        assert [x.hex() for x in a.get(outputs)] == [x.hex() for x in b.get(outputs)]
    a.free()
    b.free()


def test_the_three_fmus_run_side_by_side_in_one_process(fmu_dir, md, companion):
    # Each library exports the same fmi2* names; loaded side by side (as every master does)
    # each instance reaches its own model. TrackVehicle's outputs drive the companions' inputs.
    tv = Slave(fmu_dir, md)
    tv.init({"initial.z1": 0.01, "initial.z2": 0.005})
    irr = companion(IRREGULARITY).slave()
    irr.init()
    sky = companion(SKYHOOK).slave()
    sky.init()
    for _ in range(700):
        x1, x2, zd, psid, w1, w2 = tv.get(["contact1.x", "contact2.x", "carbody.z_dot",
                                           "carbody.psi_dot", "wheelset1.Z_dot",
                                           "wheelset2.Z_dot"])
        assert irr.set({"contact1.x": x1, "contact2.x": x2}) == OK
        assert sky.set({"carbody.z_dot": zd, "carbody.psi_dot": psid,
                        "wheelset1.Z_dot": w1, "wheelset2.Z_dot": w2}) == OK
        r1 = irr.get1("irregularity1.r")
        f1, f2 = sky.get(["actuator1.F", "actuator2.F"])
        assert r1 == pytest.approx(float(dip(x1)[0]), abs=1e-18)
        assert f1 == pytest.approx(4e4 * (zd - 4.5 * psid), rel=1e-12, abs=1e-9)
        assert f2 == pytest.approx(4e4 * (zd + 4.5 * psid), rel=1e-12, abs=1e-9)
        for s in (tv, irr, sky):
            assert s.step(1e-3) == OK, s.log
    assert tv.get1("contact1.x") == pytest.approx(4.5 + V * 0.7)
    for s in (tv, irr, sky):
        assert s.log == []
        s.free()


# --------------------------------------------------------------------------------------------
# Misuse, each in a fresh process
# --------------------------------------------------------------------------------------------

HELPERS = """
def fresh(init=True, **kwargs):
    s = Slave(FMU_DIR, MD, **kwargs)
    if init:
        s.init()
    return s

def record(label, status, log):
    RESULT.setdefault("cases", []).append([label, status, [m for _, _, m in log]])

def alive():
    s = fresh()
    ok = all(s.step(1e-3) == OK for _ in range(10))
    s.free()
    return ok
"""


def run_misuse(c, code):
    result = c.isolated(HELPERS + code + "\nRESULT['alive'] = alive()\n")
    assert result["alive"], "a fresh instance does not step after the misuse"
    return result


def check_cases(result, expected: dict):
    seen = {label: (status, log) for label, status, log in result["cases"]}
    assert set(seen) == set(expected)
    for label, needles in expected.items():
        status, log = seen[label]
        assert status == ERROR, (label, status, log)
        assert len(log) == 1, (label, log)
        for needle in needles:
            assert needle in log[0], (label, needle, log[0])


def test_irregularity_misuse_returns_errors_with_messages(companion):
    result = run_misuse(companion(IRREGULARITY), """
s = fresh(init=False)
s.fmu.setupExperiment(startTime=0.0)
s.set_int({"profile.kind": 9})
s.fmu.enterInitializationMode()
record("bad kind", s.call("fmi2ExitInitializationMode"), s.log)
s = fresh(init=False)
s.fmu.setupExperiment(startTime=0.0)
s.set_int({"profile.kind": 4})
s.set({"random.lambda_max": 0.5})
s.fmu.enterInitializationMode()
record("bad band", s.call("fmi2ExitInitializationMode"), s.log)
s = fresh()
record("set an output", s.set({"irregularity1.r": 1.0}), s.log)
s = fresh()
record("fixed after init", s.set({"profile.depth": 0.002}), s.log)
s = fresh()
record("set integer after init", s.set_int({"random.seed": 2}), s.log)
s = fresh()
vr = (c_uint * 1)(s.vr["contact1.x"])
record("derivative order 3", s.call("fmi2SetRealInputDerivatives", vr, 1, (c_int * 1)(3), (c_double * 1)(1.0)), s.log)
s = fresh()
record("derivative of an output", s.call("fmi2SetRealInputDerivatives", (c_uint * 1)(s.vr["irregularity1.r"]), 1, (c_int * 1)(1), (c_double * 1)(1.0)), s.log)
s = fresh()
record("output derivative order 3", s.call("fmi2GetRealOutputDerivatives", (c_uint * 1)(s.vr["irregularity1.r"]), 1, (c_int * 1)(3), (c_double * 1)()), s.log)
s = fresh()
record("output derivative of an input", s.call("fmi2GetRealOutputDerivatives", vr, 1, (c_int * 1)(1), (c_double * 1)()), s.log)
s = fresh()
record("null order", s.call("fmi2SetRealInputDerivatives", vr, 1, None, (c_double * 1)(1.0)), s.log)
s = fresh()
record("directional derivative", s.call("fmi2GetDirectionalDerivative", None, 0, None, 0, None, None), s.log)
s = fresh()
record("another model's state", status_of(s.fmu.deSerializeFMUstate, b"TVFMUSTA" + bytes(300)), s.log)
s = fresh()
record("integer vr out of range", s.call("fmi2GetInteger", (c_uint * 1)(4), 1, (c_int * 1)()), s.log)
""")
    check_cases(result, {
        "bad kind": ["profile.kind = 9", "0 (none)", "4 (random)"],
        "bad band": ["random.lambda_max = 0.5", "random.lambda_min"],
        "set an output": ["fmi2SetReal", "irregularity1.r", "is an output, not settable"],
        "fixed after init": ["profile.depth is a fixed parameter", "StepComplete"],
        "set integer after init": ["fmi2SetInteger", "random.seed is a fixed parameter"],
        "derivative order 3": ["fmi2SetRealInputDerivatives", "order 3", "1 or 2"],
        "derivative of an output": ["irregularity1.r", "not an input"],
        "output derivative order 3": ["order 3", "maxOutputDerivativeOrder"],
        "output derivative of an input": ["contact1.x", "not an output"],
        "null order": ["order is a null pointer"],
        "directional derivative": ["fmi2GetDirectionalDerivative is not supported"],
        "another model's state": ["not a TrackIrregularity FMU state"],
        "integer vr out of range": ["unknown value reference 4 of type Integer", "0 to 3"],
    })


def test_skyhook_misuse_returns_errors_with_messages(companion):
    result = run_misuse(companion(SKYHOOK), """
s = fresh()
record("negative gain", s.set({"c_sky": -1.0}), s.log)
RESULT["kept"] = s.get1("c_sky")
s = fresh()
record("fixed lever", s.set({"vehicle.l2": 5.0}), s.log)
s = fresh()
record("input derivatives", s.call("fmi2SetRealInputDerivatives", (c_uint * 1)(s.vr["carbody.z_dot"]), 1, (c_int * 1)(1), (c_double * 1)(1.0)), s.log)
s = fresh()
record("output derivatives", s.call("fmi2GetRealOutputDerivatives", (c_uint * 1)(s.vr["actuator1.F"]), 1, (c_int * 1)(1), (c_double * 1)()), s.log)
s = fresh()
record("set a boolean output", s.call("fmi2SetBoolean", (c_uint * 1)(0), 1, (c_int * 1)(1)), s.log)
s = fresh()
record("boolean vr out of range", s.call("fmi2GetBoolean", (c_uint * 1)(2), 1, (c_int * 1)()), s.log)
s = fresh()
record("derivative by a parameter", s.call("fmi2GetDirectionalDerivative", (c_uint * 1)(s.vr["actuator1.F"]), 1, (c_uint * 1)(s.vr["c_sky"]), 1, (c_double * 1)(1.0), (c_double * 1)()), s.log)
s = fresh()
record("null seed", s.call("fmi2GetDirectionalDerivative", (c_uint * 1)(s.vr["actuator1.F"]), 1, (c_uint * 1)(s.vr["carbody.z_dot"]), 1, None, (c_double * 1)()), s.log)
s = fresh(init=False)
s.fmu.setupExperiment(startTime=0.0)
s.set({"F_max": 0.0})
RESULT["F_max refused early"] = s.messages()
""")
    assert result["kept"] == 4e4
    assert any("F_max = 0" in m for m in result["F_max refused early"])
    check_cases(result, {
        "negative gain": ["fmi2SetReal", "c_sky = -1", "0e0 to 1e7 [N.s/m]"],
        "fixed lever": ["vehicle.l2 is a fixed parameter"],
        "input derivatives": ["fmi2SetRealInputDerivatives is not supported",
                              "canInterpolateInputs = false"],
        "output derivatives": ["fmi2GetRealOutputDerivatives is not supported"],
        "set a boolean output": ["fmi2SetBoolean", "actuator1.saturated", "not settable"],
        "boolean vr out of range": ["fmi2GetBoolean", "value reference 2", "0 to 1"],
        "derivative by a parameter": ["c_sky", "is a parameter"],
        "null seed": ["dvKnown is a null pointer"],
    })
