"""The three FMUs coupled (scripts/coupled.py, docs/coupling.md): TrackIrregularity ->
TrackVehicle <-> SkyhookController through the small fmpy master and through libcosim.

- the vehicle in the coupled run is TrackVehicle alone fed the inputs recorded from it;
- the irregularity's outputs are the profile formula (written again here) at the contact points;
- without the controller, the coupled contact forces are those of the vehicle fed the profile
  at v t + L_i directly, and the coupling converges to the vehicle fed the exact profile;
- the controller's forces are the skyhook law of the velocities one step before (Jacobi);
- the skyhook reduces the carbody's acceleration after the joint;
- libcosim's fixed-step run is the fmpy master's held Jacobi scheme, bit for bit on libcosim's
  nanosecond clock, and the interpolated scheme shifted by 1.5 steps for the slow channels."""

import ctypes
import math
import sys

import numpy as np
import pytest

from conftest import OK, REPO, assert_matches

sys.path.insert(0, str(REPO / "scripts"))
import coupled  # noqa: E402

V, L1, L2 = 30.0, 4.5, 4.5                 # TrackVehicle's defaults
# The default scenario's dipped joint (coupled.DEFAULT_PROFILE, restated).
X0, LENGTH, DEPTH = 7.5, 1.0, 1.5e-3
C_SKY = 4e4                                 # SkyhookController's default gain
STEP = 5e-4


def dipped_joint(x, x0=X0, length=LENGTH, depth=DEPTH, direction=1.0):
    """r and r' of the dipped joint of docs/companions.md: r = d (1 - |x - x_j|/a)^2 over
    [x0, x0 + L], x_j = x0 + L/2, a = L/2; at the joint itself r' is the slope of the side a
    wheel moving in `direction` (its sign) moves into."""
    x = np.asarray(x, dtype=float)
    a = length / 2
    s = x - (x0 + a)
    inside = (x >= x0) & (x <= x0 + length)
    r = np.where(inside, depth * (1 - np.abs(s) / a) ** 2, 0.0)
    side = np.where(s == 0, np.sign(direction), np.sign(s))
    slope = np.where(inside, -2 * depth / a * (1 - np.abs(s) / a) * side, 0.0)
    return r, slope


def cosine_dip(x, x0=X0, length=LENGTH, depth=DEPTH):
    """r and r' of the cosine dip: r = d/2 (1 - cos(2 pi (x - x0)/L)) over [x0, x0 + L]."""
    x = np.asarray(x, dtype=float)
    k = 2 * math.pi / length
    inside = (x >= x0) & (x <= x0 + length)
    return (np.where(inside, depth / 2 * (1 - np.cos(k * (x - x0))), 0.0),
            np.where(inside, depth / 2 * k * np.sin(k * (x - x0)), 0.0))


PROFILE_FORMULA = {1: cosine_dip, 2: dipped_joint}


@pytest.fixture(scope="module")
def built(fmu_path):
    """scripts/build-fmu has run (conftest's fmu_path rebuilds stale FMUs)."""
    return fmu_path.parent


@pytest.fixture(scope="module")
def coupled_on(built):
    return coupled.run_fmpy(step=STEP, t_end=3.0, dist=built)


@pytest.fixture(scope="module")
def coupled_off(built):
    return coupled.run_fmpy(step=STEP, t_end=3.0, controller=False, dist=built)


def set_rates(s, values: dict):
    """First-order input derivatives through fmi2SetRealInputDerivatives; its status."""
    vrs = (ctypes.c_uint * len(values))(*[s.vr[n] for n in values])
    orders = (ctypes.c_int * len(values))(*([1] * len(values)))
    vals = (ctypes.c_double * len(values))(*[float(x) for x in values.values()])
    return s.call("fmi2SetRealInputDerivatives", vrs, len(values), orders, vals)


def replay(slave, times, inputs: dict, rates: dict, start_values=None, step=STEP):
    """TrackVehicle alone: the inputs of row k (and their first-order derivatives) set at t_k,
    steps of `step` (the master's: every step the same number, not t_k+1 - t_k), the outputs of
    coupled.VEHICLE_OUTPUTS read after each step before the next inputs are set, as the master
    reads them. The inputs of row 0 are set before initialisation ends."""
    s = slave()
    first = {n: v[0] for n, v in inputs.items()}
    s.init({**(start_values or {}), **first})
    rows = []
    for k in range(len(times)):
        rows.append(s.get(coupled.VEHICLE_OUTPUTS))
        if k == len(times) - 1:
            break
        assert s.set({n: v[k] for n, v in inputs.items()}) == OK, s.log
        if rates:
            assert set_rates(s, {n: v[k] for n, v in rates.items()}) == OK, s.log
        assert s.call("fmi2DoStep", times[k], step, 1) == OK, s.log
    out = np.array(rows)
    return {n: out[:, j] for j, n in enumerate(coupled.VEHICLE_OUTPUTS)}


# --------------------------------------------------------------------------------------------
# (a) the vehicle given its inputs
# --------------------------------------------------------------------------------------------


def test_the_coupled_vehicle_is_the_vehicle_alone_fed_the_recorded_inputs(slave, coupled_on):
    run = coupled_on
    inputs = {n: run[n] for n in coupled.IRREGULARITIES + coupled.FORCES}
    rates = {"irregularity1.r": run["irregularity1.r_dot"],
             "irregularity2.r": run["irregularity2.r_dot"]}
    alone = replay(slave, run["time"], inputs, rates)
    assert_matches(alone, run, coupled.VEHICLE_OUTPUTS, rtol=1e-12, what="replay ")
    # In fact identical (measured): the same binary given the same inputs and steps; setting
    # the inputs in one call or several, reading output derivatives in between, changes
    # nothing.
    assert all(np.array_equal(alone[n], run[n]) for n in coupled.VEHICLE_OUTPUTS)
    # The run did see the joint and the controller.
    assert run["irregularity1.r"].max() > 0.9 * DEPTH and np.abs(run["actuator1.F"]).max() > 100


# --------------------------------------------------------------------------------------------
# (b) the irregularity at the contact points
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", [1, 2])
@pytest.mark.parametrize("scheme", ["interpolated", "held"])
def test_the_irregularity_is_the_profile_at_the_contact_points(built, kind, scheme):
    # x0 = 7.25: the joint (or the dip's middle) at 7.75 m, the leading wheel there at 0.1083 s,
    # between communication points.
    profile = {"profile.kind": kind, "profile.x0": 7.25}
    run = coupled.run_fmpy(step=STEP, t_end=0.5, controller=False, profile=profile,
                           scheme=scheme, dist=built)
    formula = PROFILE_FORMULA[kind]
    for i in (1, 2):
        x = run[f"contact{i}.x"]
        if scheme == "interpolated":
            # Set at t_k with the rate v: the profile at x(t_k), the rate r'(x) v.
            r, slope = formula(x, x0=7.25)
            rate = slope * V
        else:
            # Held and one step behind: the profile at x(t_k-1); the rate is the difference of
            # the last two positions set, (x_k-1 - x_k-2)/h = v from the second step on (0
            # before: the positions were set at t_0 only).
            r, slope = formula(np.concatenate([x[:1], x[:-1]]), x0=7.25)
            rate = np.concatenate([[0.0, 0.0], slope[2:] * V])
        np.testing.assert_allclose(run[f"irregularity{i}.r"], r, rtol=0, atol=1e-12 * DEPTH,
                                   err_msg=f"r{i}")
        scale = np.abs(rate).max()
        np.testing.assert_allclose(run[f"irregularity{i}.r_dot"], rate, rtol=0,
                                   atol=1e-12 * scale, err_msg=f"r_dot{i}")
        # The samples come within v h = 15 mm of the deepest point: (1 - 0.015/0.5)^2 = 0.94 d.
        assert 0.94 * DEPTH < r.max() <= DEPTH
        assert scale > 0.5 * (2 * DEPTH / (LENGTH / 2) * V if kind == 2 else
                              DEPTH / 2 * 2 * math.pi / LENGTH * V)


# --------------------------------------------------------------------------------------------
# (c) without the controller: the profile fed directly
# --------------------------------------------------------------------------------------------


def test_without_the_controller_the_contact_forces_are_the_vehicle_fed_the_profile(slave,
                                                                                   built):
    # An asymmetric vehicle at another speed, so that L_1 = l1, L_2 = -l2 and v are tested.
    v, l1, l2 = 40.0, 5.2, 3.8
    vehicle = {"v": v, "vehicle.l1": l1, "vehicle.l2": l2}
    run = coupled.run_fmpy(step=STEP, t_end=0.5, controller=False, vehicle=vehicle,
                           dist=built)
    t = run["time"]
    # TrackVehicle's contact points: x = v t (released at t = 0) plus L_i.
    np.testing.assert_allclose(run["contact1.x"], v * t + l1, rtol=1e-14, atol=1e-13)
    np.testing.assert_allclose(run["contact2.x"], v * t - l2, rtol=1e-14, atol=1e-13)
    inputs, rates = {}, {}
    for i, lever in ((1, l1), (2, -l2)):
        r, slope = dipped_joint(v * t + lever)
        inputs[f"irregularity{i}.r"], rates[f"irregularity{i}.r"] = r, slope * v
    # A communication point falls on the leading wheel's joint here: the profile's slope there
    # is the side ahead (the one that holds over the next step).
    assert np.any(v * t + l1 == X0 + LENGTH / 2)
    alone = replay(slave, t, inputs, rates, start_values=vehicle)
    assert_matches(alone, run, ["contact1.F", "contact2.F", "carbody.z_ddot", "wheelset1.Z",
                                "wheelset2.Z_dot"], rtol=1e-12, what="profile fed directly ")
    assert np.ptp(run["contact1.F"]) > 1e5 and np.ptp(run["contact2.F"]) > 1e5
    assert not run["actuator1.F"].any() and not run["actuator2.F"].any()


def exact_reference(slave, t_end, h, fine=1e-5):
    """The vehicle alone (default vehicle, no controller) fed the dipped joint as a chord
    interpolation on knots every `fine` seconds over each wheel's passage, with the ends and
    the joint as knots (the chord error r'' (v fine)^2 / 8 = 1.4e-12 m), and on the grid
    k h; the outputs at the grid points."""
    grid = [k * h for k in range(round(t_end / h) + 1)]
    knots = list(grid)
    for lever in (L1, -L2):
        ta, tj, tb = ((x - lever) / V for x in (X0, X0 + LENGTH / 2, X0 + LENGTH))
        if ta < t_end:
            knots += list(np.arange(ta, min(tb, t_end), fine)) + [ta, tj, tb]
    knots = np.unique(np.round(np.array([k for k in knots if k <= t_end]), 14))
    r = {f"irregularity{i}.r": dipped_joint(V * knots + lever)[0]
         for i, lever in ((1, L1), (2, -L2))}
    s = slave()
    s.init()
    at = {}
    for j, tk in enumerate(knots):
        k = tk / h
        if abs(k - round(k)) < 1e-6:
            at[round(k)] = s.get(coupled.VEHICLE_OUTPUTS)
        if j == len(knots) - 1:
            break
        dt = knots[j + 1] - tk
        assert s.set({n: x[j] for n, x in r.items()}) == OK
        assert set_rates(s, {n: (x[j + 1] - x[j]) / dt for n, x in r.items()}) == OK
        assert s.call("fmi2DoStep", tk, dt, 1) == OK, s.log
    out = np.array([at[k] for k in sorted(at)])
    assert len(out) == len(grid)
    return {n: out[:, j] for j, n in enumerate(coupled.VEHICLE_OUTPUTS)}


def test_the_interpolated_coupling_converges_to_the_vehicle_fed_the_exact_profile(slave,
                                                                                  built):
    """Over the leading wheel's passage of the joint (0.1 to 0.2 s), sampled every 0.5 ms. The
    master's linear inputs extrapolate the slope of t_k: over the step that contains the
    joint's cusp (slope change 4 d/a = 12 mrad, 0.36 m/s at 30 m/s) the input runs on past the
    rail for the time s from the cusp (at 0.11667 s) to the end of that step, into a contact
    spring of 2.8 GN/m. The wheel has no time to follow; the error is an impulse ~ s^2, its
    largest effect at the end of the step: s = 0.333 ms at 0.5 ms steps (0.12 mm too deep,
    139 kN too little force), 0.083 ms at 0.25 ms (10.6 kN), 0.033 ms at 0.1 ms (1.4 kN).
    Elsewhere the profile is smooth and the error second order in h. The bounds are these
    measured errors (docs/coupling.md) with ~20 % added."""
    t_end = 0.2
    ref = exact_reference(slave, t_end, STEP)
    dynamic = np.ptp(ref["contact1.F"])
    errors = {}
    for h in (5e-4, 2.5e-4, 1e-4):
        run = coupled.run_fmpy(step=h, t_end=t_end, controller=False, dist=built)
        every = round(STEP / h)
        errors[h] = {n: np.abs(run[n][::every] - ref[n]).max()
                     for n in ("contact1.F", "carbody.z_ddot", "wheelset1.Z")}
    held = coupled.run_fmpy(step=STEP, t_end=t_end, controller=False, scheme="held",
                            dist=built)
    held_error = np.abs(held["contact1.F"] - ref["contact1.F"]).max()
    # The exact response on this grid: the P1 peak 283 kN (287 kN sampled finer), 73 kN at the
    # least, on the static 159.7 kN.
    assert 2.8e5 < ref["contact1.F"].max() < 2.95e5 and 7e4 < ref["contact1.F"].min() < 7.6e4
    f = [errors[h]["contact1.F"] for h in (5e-4, 2.5e-4, 1e-4)]
    assert f[0] < 0.8 * dynamic and f[1] < 0.06 * dynamic and f[2] < 0.008 * dynamic, \
        (f, dynamic)
    assert f[0] > 5 * f[1] > 25 * f[2]
    # The carbody hardly notices: 0.5 ms gives its acceleration to 10 % of its peak (the
    # wheel's short error impulse), 0.1 ms to 1e-4.
    peak = np.abs(ref["carbody.z_ddot"]).max()
    assert errors[5e-4]["carbody.z_ddot"] < 0.1 * peak
    assert errors[1e-4]["carbody.z_ddot"] < 1.5e-4 * peak
    # Held inputs (libcosim): a staircase into the stiff contact; every sample, at the end of a
    # hold, sees the wheel moved on and the rail not: wrong by ~0.5 of the range at 0.5 ms.
    assert held_error > 0.3 * dynamic


# --------------------------------------------------------------------------------------------
# The controller: one step behind, and what it does
# --------------------------------------------------------------------------------------------


def test_the_actuator_forces_are_the_skyhook_law_of_the_velocities_one_step_before(coupled_on):
    run = coupled_on
    for i, lever in ((1, L1), (2, -L2)):
        law = C_SKY * (run["carbody.z_dot"] - lever * run["carbody.psi_dot"])
        # Row k carries the forces applied over [t_k, t_k+1]: the law of the velocities of
        # t_k-1 (of t_0 in the first step).
        expected = np.concatenate([law[:1], law[:-1]])
        scale = np.abs(law).max()
        np.testing.assert_allclose(run[f"actuator{i}.F"], expected, rtol=0, atol=1e-12 * scale)
        assert scale > 100.0


def test_the_skyhook_reduces_the_carbody_acceleration_after_the_joint(coupled_on, coupled_off):
    """RMS of carbody.z_ddot (and psi_ddot) from the leading wheel's arrival at the dip (x0,
    0.1 s) to 3 s, and from 1 s to 3 s, when only the carbody's suspension modes are left.

    Over the passage the acceleration is the wheelsets' ringing on the track (40 to 60 Hz,
    0.2 m/s2 peaks) carried through the passive dampers; the skyhook, a force on the carbody's
    absolute velocity of at most 0.17 kN here, leaves it nearly as it is (measured ratio
    0.998). From 1 s on, the bounce and pitch modes decay with the skyhook's damping added
    (docs/companions.md: bounce 0.058 -> 0.173 of critical, 0.129 added in pitch): measured 0.457
    in bounce acceleration, 0.19 in pitch. The bounds 0.6 and 0.3 say "clearly reduced"."""
    on, off = coupled.summary(coupled_on), coupled.summary(coupled_off)
    ratio = {k: on[k] / off[k] for k in on if "rms" in k}
    assert ratio["z_ddot rms passage"] < 1.0, ratio
    assert ratio["psi_ddot rms passage"] < 1.0, ratio
    assert ratio["z_ddot rms settled"] < 0.6, ratio
    assert ratio["psi_ddot rms settled"] < 0.3, ratio
    assert off["z_ddot rms settled"] > 5e-4            # there is a motion to reduce
    print("\nskyhook / passive RMS:", {k: round(v, 4) for k, v in ratio.items()})


# --------------------------------------------------------------------------------------------
# (e) libcosim
# --------------------------------------------------------------------------------------------

LIBCOSIM_RUNS = """
sys.path.insert(0, {scripts!r})
import coupled
# The configuration file as it is (the default scenario), then one derived from it without
# the controller (osp_config: the controller and its connections left out).
for label, kwargs in (("file", dict(config=coupled.OSP_CONFIG, t_end=1.0)),
                      ("off", dict(controller=False, t_end=1.0))):
    r = coupled.run_libcosim(**kwargs)
    RESULT[label] = {{k: [float(x) for x in v] for k, v in r.items()}}
"""


@pytest.fixture(scope="module")
def libcosim_runs(built, fmu_dir):
    pytest.importorskip("libcosimpy")
    from conftest import run_isolated
    # libcosim ends the process with std::terminate when an FMU call fails: a fresh process
    # (its preamble reads TrackVehicle's extracted description, unused here).
    result = run_isolated(LIBCOSIM_RUNS.format(scripts=str(REPO / "scripts")), fmu_dir,
                          timeout=120)
    return {label: {k: np.array(v) for k, v in result[label].items()}
            for label in ("file", "off")}


def test_libcosim_is_the_held_jacobi_scheme_bit_for_bit(libcosim_runs, built):
    """libcosim's fixed-step algorithm steps every unit from t_k with the inputs transferred
    after the step to t_k (outputs as they were right after that step), sets no input
    derivatives, and passes the step as t_k+1 - t_k of its nanosecond clock. The fmpy master's
    "held" scheme with that clock is the same computation: identical to the last bit."""
    for label, controller, t_end in (("file", True, 1.0), ("off", False, 1.0)):
        cosim = libcosim_runs[label]
        mine = coupled.run_fmpy(step=STEP, t_end=t_end, controller=controller, scheme="held",
                                clock="ns", dist=built)
        for name in coupled.COLUMNS:
            assert np.array_equal(cosim[name], mine[name]), (label, name)
        # With the float clock (every step exactly 5e-4) only the steps' last bits differ.
        floating = coupled.run_fmpy(step=STEP, t_end=t_end, controller=controller,
                                    scheme="held", dist=built)
        assert_matches(cosim, floating, coupled.COLUMNS[1:], rtol=1e-12, what=f"{label} ")
    assert np.abs(libcosim_runs["file"]["actuator1.F"]).max() > 100
    assert not libcosim_runs["off"]["actuator1.F"].any()


def test_libcosim_lags_the_interpolated_master_by_one_and_a_half_steps(libcosim_runs,
                                                                      coupled_on):
    """libcosim holds the irregularity the vehicle sees over [t_k, t_k+1] at the profile of
    x(t_k-1); the interpolated master gives it the profile at x(t) itself (to first order): on
    average the vehicle in libcosim meets the rail 1.5 steps (0.75 ms, 22 mm at 30 m/s) late.
    The controller is one step behind in both. So the slow channels of libcosim are those of
    the interpolated master delayed by 0.75 ms, to the second order in h; not delayed they
    differ by 1.5 h times their rate (the measured numbers of docs/coupling.md). The contact
    forces compare in neither way at 0.5 ms (the test of the convergence above)."""
    cosim = libcosim_runs["file"]
    n = len(cosim["time"])                              # 1 s of coupled_on's 3 s
    mine = {k: v[:n] for k, v in coupled_on.items()}
    t = mine["time"]
    slow = ["carbody.z", "carbody.psi", "carbody.z_dot", "wheelset1.Z", "actuator1.F"]
    for name in slow:
        scale = np.ptp(mine[name])
        direct = np.abs(cosim[name] - mine[name]).max() / scale
        shifted = np.abs(cosim[name] - np.interp(t - 1.5 * STEP, t, mine[name])).max() / scale
        rate = np.abs(np.gradient(mine[name], t)).max()
        # Undelayed: the lag times the rate, within 20 %.
        assert direct == pytest.approx(1.5 * STEP * rate / scale, rel=0.2), (name, direct)
        # Delayed by 1.5 steps: ten times closer at least (measured 0.03 to 0.13 % of the range).
        assert shifted < 0.1 * direct and shifted < 2e-3, (name, shifted, direct)


# --------------------------------------------------------------------------------------------
# The command line
# --------------------------------------------------------------------------------------------


def test_the_script_writes_its_csv(built, tmp_path, capsys):
    # (The figure, --plot, is made by scripts/docs-plots; matplotlib alone takes seconds.)
    csv = tmp_path / "c.csv"
    assert coupled.main(["--t-end", "0.45", "--settled", "0.3", "--csv", str(csv)]) == 0
    header = csv.read_text().split("\n", 1)[0].split(",")
    assert header == coupled.COLUMNS
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (901, len(coupled.COLUMNS))
    ref = coupled.run_fmpy(t_end=0.45, dist=built)
    # Written with 17 significant digits: the run itself.
    for j, name in enumerate(coupled.COLUMNS):
        assert np.array_equal(data[:, j], ref[name]), name
    out = capsys.readouterr().out
    assert "skyhook " in out and "carbody.z_ddot rms" in out and "wrote" in out
