"""TrackVehicle's inputs through fmpy's FMU2Slave: linear inputs at different communication
steps, the static state under constant loads, directional derivatives against finite
differences of the outputs, output derivatives against the outputs' own differences, and FMU
states that carry the inputs and the forced response."""
import ctypes
import json

import numpy as np
import pytest

from conftest import OK, REPO, WARNING

INPUTS = ["irregularity1.r", "irregularity2.r", "actuator1.F", "actuator2.F", "carbody.F",
          "carbody.M"]
WATCH = ["carbody.z_ddot", "carbody.psi_ddot", "wheelset1.Z_ddot", "contact1.F", "contact2.F",
         "suspension1.F", "contact1.rail_z", "rail.z_probe", "carbody.z", "wheelset2.Z_dot"]


def knots(t):
    """A smooth input history; the master feeds its piecewise-linear interpolant. The
    irregularities stay within 10 um: the contact (2.8e9 N/m) keeps its load."""
    return np.array([1e-5 * np.sin(7 * t), 0.5e-5 * np.cos(5 * t + 1), 2e3 * np.sin(3 * t),
                     -1e3 * t, 5e3 * np.cos(11 * t), 1e4 * np.sin(2 * t)])


def set_derivatives(s, values: dict):
    vrs = [s.vr[n] for n in values]
    arr = (ctypes.c_uint * len(vrs))(*vrs)
    orders = (ctypes.c_int * len(vrs))(*([1] * len(vrs)))
    vals = (ctypes.c_double * len(vrs))(*values.values())
    return s.call("fmi2SetRealInputDerivatives", arr, len(vrs), orders, vals)


def run_linear(slave, h, t_end=0.2, knot=0.01):
    """Knots every 10 ms, the slope set with fmi2SetRealInputDerivatives; the outputs at the
    knots."""
    s = slave()
    s.init()
    per = round(knot / h)
    rows = []
    for k in range(round(t_end / knot)):
        a, b = knots(k * knot), knots((k + 1) * knot)
        assert s.set(dict(zip(INPUTS, a))) == OK, s.log
        assert set_derivatives(s, dict(zip(INPUTS, (b - a) / knot))) == OK, s.log
        for _ in range(per):
            assert s.step(h) == OK, s.log
        rows.append(s.get(WATCH))
    return np.array(rows)


def test_linear_inputs_give_the_same_outputs_at_0_1_1_and_10_ms(slave):
    a, b, c = run_linear(slave, 1e-4), run_linear(slave, 1e-3), run_linear(slave, 1e-2)
    scale = np.abs(a).max(axis=0)
    worst = max(np.abs((a - b) / scale).max(), np.abs((a - c) / scale).max())
    assert worst < 1e-10, worst


def test_constant_loads_settle_to_their_static_state(slave, cf_dir):
    """carbody.F = 10 kN at the mass centre of the symmetric default vehicle: both contact
    forces grow by 5 kN, the suspension forces by 5 kN (a static balance, no model needed)."""
    s = slave()
    s.init()
    before = dict(zip(["contact1.F", "contact2.F", "suspension1.F", "suspension2.F"],
                      s.get(["contact1.F", "contact2.F", "suspension1.F", "suspension2.F"])))
    assert s.set({"carbody.F": 1e4}) == OK
    for _ in range(600):
        assert s.step(0.05) == OK, s.log
    after = dict(zip(before, s.get(list(before))))
    # The free response of the default release (no offsets) is zero: only the load remains.
    for name in before:
        assert abs(after[name] - before[name] - 5e3) < 1e-6 * 5e3, (name, after[name] - before[name])


def test_directional_derivatives_equal_the_outputs_response_to_an_input_change(slave):
    s = slave()
    s.init()
    for _ in range(50):
        assert s.step(1e-3) == OK
    state = s.fmu.getFMUstate()
    y0 = np.array(s.get(WATCH))
    for name in INPUTS:
        delta = 1e-6 if name.startswith("irregularity") else 1.0
        s.fmu.setFMUstate(state)
        assert s.set({name: delta}) == OK
        y1 = np.array(s.get(WATCH))
        dd = np.array(s.fmu.getDirectionalDerivative([s.vr[n] for n in WATCH], [s.vr[name]], [1.0]))
        fd = (y1 - y0) / delta
        scale = np.abs(fd).max() + 1e-300
        assert np.abs(dd - fd).max() <= 1e-7 * scale + 1e-12 * np.abs(y0 / delta).max(), (name, dd, fd)
    s.fmu.freeFMUstate(state)


def test_output_derivatives_are_the_outputs_rates(slave):
    s = slave()
    s.init({"initial.z1": 0.01})
    names = ["carbody.z", "wheelset1.Z", "contact1.F", "rail.z_probe", "rail.z_sensor", "x"]
    assert s.set({"carbody.F": 2e4, "irregularity1.r": 1e-4}) == OK
    assert set_derivatives(s, {"irregularity1.r": 1e-3}) == OK
    for _ in range(30):
        assert s.step(1e-3) == OK
    h = 1e-6
    state = s.fmu.getFMUstate()
    y0 = np.array(s.get(names))
    d1 = np.array(s.fmu.getRealOutputDerivatives([s.vr[n] for n in names], [1] * len(names)))
    d2 = np.array(s.fmu.getRealOutputDerivatives([s.vr[n] for n in names], [2] * len(names)))
    assert s.step(h) == OK
    yp = np.array(s.get(names))
    s.fmu.setFMUstate(state)
    s.t -= h
    fd = (yp - y0) / h
    # Forward difference: error h/2 y''.
    assert np.all(np.abs(fd - d1) <= 0.6 * h * np.abs(d2) + 1e-7 * np.abs(d1) + 1e-12), (fd, d1, d2)
    s.fmu.freeFMUstate(state)


def test_fmu_states_carry_the_inputs_and_the_forced_response(slave):
    s = slave()
    s.init()
    assert s.set({"irregularity1.r": 1e-3, "actuator2.F": 500.0}) == OK
    assert set_derivatives(s, {"carbody.M": 1e3}) == OK
    for _ in range(20):
        assert s.step(1e-3) == OK
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    t0 = s.t
    ref = s.run([1e-3] * 20, WATCH + INPUTS)
    s.fmu.setFMUstate(state)
    s.t = t0
    again = s.run([1e-3] * 20, WATCH + INPUTS)
    assert np.array_equal(ref, again)
    other = slave(name="other")
    other.init()
    st2 = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(st2)
    other.t = t0
    assert np.array_equal(other.run([1e-3] * 20, WATCH + INPUTS), ref)
    s.fmu.freeFMUstate(state)
    other.fmu.freeFMUstate(st2)


def test_input_derivatives_of_order_two_are_refused_and_change_nothing(slave):
    s = slave()
    s.init()
    vr = (ctypes.c_uint * 1)(s.vr["carbody.F"])
    status = s.call("fmi2SetRealInputDerivatives", vr, 1, (ctypes.c_int * 1)(2),
                    (ctypes.c_double * 1)(1.0))
    assert status != OK
    assert any("order 2" in m for m in s.messages()), s.log


def get_bool(s, names):
    return [bool(b) for b in s.fmu.getBoolean([s.vr[n] for n in names])]


def test_a_lost_contact_is_flagged_and_warned_once_per_event(slave):
    """A 0.1 mm step down of the rail surface under the leading wheel: the contact spring
    (2.8e9 N/m) would lose 280 kN of its 160 kN, so the wheel lifts off at once."""
    s = slave()
    s.init()
    assert get_bool(s, ["contact1.lost", "contact2.lost"]) == [False, False]
    assert s.set({"irregularity1.r": 1e-4}) == OK
    assert s.step(1e-4) == 1, s.log                       # fmi2Warning
    assert get_bool(s, ["contact1.lost"]) == [True]
    force = s.get1("contact1.F")
    assert force < 0, force
    statuses = [s.step(1e-4) for _ in range(4)]
    assert all(st in (OK, 1) for st in statuses), (statuses, s.log)
    # One warning per event: a second one only after contact was regained and lost again.
    lost = [m for m in s.messages(category="logStatusWarning") if "contact 1 lost" in m]
    assert 1 <= len(lost) <= 1 + statuses.count(1), s.log
    assert s.set({"irregularity1.r": 0.0}) == OK
    for _ in range(3000):
        s.step(1e-4)
    assert get_bool(s, ["contact1.lost", "contact2.lost"]) == [False, False]


def test_the_physical_release_matches_the_finite_element_solver(slave):
    """initial.rail_static: the rail at rest in its static bowl, the carbody 10 mm below
    equilibrium; contact forces against the converged finite-element values of
    docs/validation.md ("Physical release", errors below 0.4 N there)."""
    fe = {0.01: (191505.482, 191854.589), 0.05: (176942.782, 177271.737),
          0.1: (166737.128, 167067.460), 0.5: (172214.259, 172544.282)}
    s = slave()
    s.fmu.setBoolean([s.vr["initial.rail_static"]], [True])
    s.init({"initial.z1": 0.01, "initial.z2": 0.01})
    got = {}
    for n in range(1, 5001):
        assert s.step(1e-4) == OK, s.log
        t = round(n * 1e-4, 6)
        if t in fe:
            got[t] = s.get(["contact1.F", "contact2.F"])
    for t, ref in fe.items():
        for i in range(2):
            # The forced model's error (fitted continuum): 0.4 % of the 32 kN swing at most.
            assert abs(got[t][i] - ref[i]) < 150.0, (t, i, got[t][i], ref[i])


def test_a_lightly_damped_track_under_a_long_wheelbase_takes_its_inputs(slave):
    """The corner of the documented ranges whose inputs were refused before the fit's
    orthonormal basis (docs/forced.md): track.k 0.3 times, rho and A 2 times and s 3 times the
    defaults (foundation damping ratio 0.028) under l1 = l2 = 9 m, at rest. Initialisation
    returns fmi2OK without a warning, and a constant 10 um dip under the leading wheel settles to
    the static state worked out by hand: the contact and suspension forces as before (the
    vertical and moment balances do not involve r), the leading wheelset r lower, the carbody's
    centre r / 2 lower (its leading end r, its trailing end 0)."""
    s = slave()
    # examples/params/lightly_damped_18m.json (the Rust test's and the benchmark's), by FMU name.
    corner = json.loads((REPO / "examples" / "params" / "lightly_damped_18m.json").read_text())
    start = {f"{group}.{key}": value for group in ["track", "vehicle"]
             for key, value in corner[group].items()}
    start["v"] = corner["v"]
    assert s.init(start) == OK, s.log
    assert not any("not available" in str(m) for m in s.log), s.log
    names = ["contact1.F", "contact2.F", "suspension1.F", "suspension2.F", "wheelset1.Z",
             "wheelset2.Z", "carbody.z"]
    before = dict(zip(names, s.get(names)))
    r = 1e-5
    assert s.set({"irregularity1.r": r}) == OK, s.log
    for _ in range(600):
        assert s.step(0.05) == OK, s.log
    after = dict(zip(names, s.get(names)))
    for name in ["contact1.F", "contact2.F", "suspension1.F", "suspension2.F"]:
        assert abs(after[name] - before[name]) < 1e-6 * abs(before[name]), (name, after, before)
    expect = {"wheelset1.Z": r, "wheelset2.Z": 0.0, "carbody.z": r / 2}
    for name, dz in expect.items():
        assert abs(after[name] - before[name] - dz) < 1e-4 * r, (name, after[name] - before[name])


def test_forced_band_2000_fits_the_continuum_for_2_khz_and_other_bands_are_refused(slave):
    """forced.band (docs/forced.md, "The 2 kHz band"): at 2000 Hz the defaults' continuum is
    fitted with 20 pole pairs instead of 12 (logModel), the inputs work, and a band outside
    500-2000 Hz is refused at initialisation with the parameter named."""
    s = slave()
    s.fmu.setDebugLogging(True, ["logModel"])
    assert s.init({"forced.band": 2000.0}) == OK, s.log
    assert "fitted with 40 poles" in s.messages(category="logModel")[1], s.log
    assert s.set({"irregularity1.r": 1e-5}) == OK
    assert s.step(1e-3) == OK, s.log
    assert all(np.isfinite(s.get(WATCH)))
    for band in [499.0, 2001.0]:
        bad = slave()
        assert bad.init({"forced.band": band}, check=False) not in (OK, WARNING), band
        assert any("forced.band" in str(m) for m in bad.log), (band, bad.log)
