"""Exported vehicle configurations (`trackvehicle export`, TrackVehicleTrain.fmu): the shipped
coach, freight wagon and four-coach train as FMUs of their own, checked through fmpy and
libcosim against what does not come from the FMI layer: the command line's closed form
(`simulate --config`), TrackVehicle.fmu itself for the paper's wagon exported the same way,
the train's weight, and the configuration's own numbers.
"""

import json
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu

from conftest import (EXPORTED, FMU, OK, ERROR, WARNING, REPO, Slave, assert_matches, build_fmu,
                      read_csv, run_isolated)

FMU_CLI = REPO / "target" / "fmu" / "trackvehicle"


@pytest.fixture(scope="session")
def exported(tmp_path_factory):
    """exported(name) -> (path, extracted dir, model description) of dist/<name>.fmu."""
    build_fmu()
    made = {}

    def get(name):
        if name not in made:
            path = REPO / "dist" / f"{name}.fmu"
            d = Path(extract(str(path), unzipdir=str(tmp_path_factory.mktemp(name))))
            made[name] = (path, d, read_model_description(str(d)))
        return made[name]

    return get


def config(name):
    return json.loads((REPO / "configs" / f"{name}.json").read_text())


def test_exported_fmus_validate_and_name_the_parts_of_their_configuration(exported):
    guids, binaries = set(), set()
    for name in EXPORTED:
        path, _, _ = exported(name)
        md = read_model_description(str(path), validate=True)
        assert md.coSimulation.modelIdentifier == "TrackVehicleTrain"
        assert md.modelName == name
        names = {v.name for v in md.modelVariables}
        c = config(name)
        wheels = sum(len(v["wheelsets"]) for v in c["vehicles"])
        for k in range(1, wheels + 1):
            assert {f"contact{k}.F", f"contact{k}.rail_z", f"contact{k}.lost"} <= names
        assert f"contact{wheels + 1}.F" not in names
        for v in c["vehicles"]:
            for b in v["bodies"]:
                assert f"{v['name']}.{b['name']}.z" in names
                assert f"{v['name']}.{b['name']}.mass" in names
            for w in v["wheelsets"]:
                assert f"{v['name']}.{w['name']}.Z_ddot" in names
            for s in v["suspensions"]:
                assert f"{v['name']}.{s['name']}.F" in names
                assert f"{v['name']}.{s['name']}.stiffness" in names
        assert {"v", "v_critical", "modes.count", "track.s", "x"} <= names
        # Every Real parameter but a vehicle's position along the train carries its documented
        # range as min and max, and its start value lies in it.
        for v in md.modelVariables:
            if v.causality == "parameter" and v.type == "Real":
                if v.name.endswith(".position"):
                    assert v.min is None and v.max is None, v.name
                    continue
                assert v.min is not None and v.max is not None, v.name
                assert float(v.min) <= float(v.start) <= float(v.max), v.name
        guids.add(md.guid)
        with zipfile.ZipFile(path) as z:
            binaries.add(z.read("binaries/linux64/TrackVehicleTrain.so"))
            assert json.loads(z.read("resources/configuration.json")) == c
    # One binary for every configuration, a GUID of its own for each.
    assert len(binaries) == 1 and len(guids) == len(EXPORTED)


def test_the_coach_fmu_steps_the_closed_form(exported, tmp_path):
    """Through fmpy, 1 s at 1 ms from offsets of the carbody and a bogie: every degree of
    freedom and contact force equals the closed form of `trackvehicle simulate --config`
    (the same core, without the FMI layer) to 1e-12."""
    _, d, md = exported("coach")
    offsets = {"coach.carbody.z": 0.01, "coach.bogie1.psi": 0.002,
               "coach.wheelset2.Z_dot": 0.05}
    initial = tmp_path / "initial.json"
    initial.write_text(json.dumps(offsets))
    csv = tmp_path / "coach.csv"
    run = subprocess.run([str(FMU_CLI), "simulate", "--config", str(REPO / "configs/coach.json"),
                          "--initial", str(initial), "--t-end", "1", "--dt", "0.001",
                          "--csv", str(csv)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    ref = read_csv(csv)
    names = ["coach.carbody.z", "coach.carbody.psi_dot", "coach.bogie1.z", "coach.bogie2.psi",
             "coach.wheelset1.Z", "coach.wheelset4.Z_ddot", "coach.secondary1.F",
             "contact1.F", "contact2.rail_z", "contact4.F"]
    result = simulate_fmu(str(d), stop_time=1.0, output_interval=1e-3, output=names,
                          start_values={f"initial.{k}": v for k, v in offsets.items()})
    assert len(result) == 1001
    assert_matches({n: result[n] for n in names}, ref, names, rtol=1e-12)


def test_the_exported_wagon_is_trackvehicle(tmp_path):
    """configs/wagon.json exported is TrackVehicle.fmu through the general vehicle: the paper's
    release (carbody points 10 and 5 mm) over 1 s, every shared output within 3e-11 of its
    dynamic swing (what the wagon's near-double wheelset roots allow, tests/train_response.rs)."""
    build_fmu()
    wagon = tmp_path / "wagon.fmu"
    run = subprocess.run([str(FMU_CLI), "export", str(REPO / "configs/wagon.json"), "-o",
                          str(wagon)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    l1 = l2 = 4.5
    z1, z2 = 0.01, 0.005
    start = {"initial.wagon.carbody.z": (l2 * z1 + l1 * z2) / (l1 + l2),
             "initial.wagon.carbody.psi": (z2 - z1) / (l1 + l2)}
    pairs = {"carbody.z": "wagon.carbody.z", "carbody.psi_dot": "wagon.carbody.psi_dot",
             "wheelset1.Z": "wagon.wheelset1.Z", "wheelset2.Z_ddot": "wagon.wheelset2.Z_ddot",
             "suspension1.F": "wagon.suspension1.F", "contact1.F": "contact1.F",
             "contact2.F": "contact2.F", "contact1.rail_z": "contact1.rail_z"}
    paper = simulate_fmu(str(FMU), stop_time=1.0, output_interval=1e-3, output=list(pairs),
                         start_values={"initial.z1": z1, "initial.z2": z2})
    general = simulate_fmu(str(wagon), stop_time=1.0, output_interval=1e-3,
                           output=list(pairs.values()), start_values=start)
    for a, b in pairs.items():
        x, y = paper[a], general[b]
        swing = np.max(np.abs(x - x[-1])) + np.max(np.abs(x - x[0]))
        assert np.max(np.abs(x - y)) <= 3e-11 * swing + 1e-13 * np.max(np.abs(x)), a


def dip_signal(times, wheel_x, v=30.0, depth=1e-3, length=1.0, delay=0.1):
    """The 1 mm x 1 m cosine dip under each wheel (train position X_j, front first), reached by
    the front wheel `delay` s after the release: r_j(t) = dip(v t + X_j)."""
    x0 = v * delay + max(wheel_x)
    def under(x):
        u = (x - x0) / length
        return np.where((u >= 0) & (u <= 1), 0.5 * depth * (1 - np.cos(2 * np.pi * u)), 0.0)
    return [under(v * times + x) for x in wheel_x]


def test_the_exported_wagon_takes_trackvehicles_inputs(tmp_path):
    """Both wagons over the dip, fed the same irregularity signals through fmpy's input: the
    exported configuration's forced model (its own fit of the receptances, checked against the
    general exact transfer) and TrackVehicle.fmu's (the paper's closed form, checked against the
    finite-element solver) give the same contact forces and carbody acceleration, within 0.2 %
    of their largest dynamic swing (two fits of one physics, each within 1 % of its transfers)."""
    build_fmu()
    wagon = tmp_path / "wagon.fmu"
    run = subprocess.run([str(FMU_CLI), "export", str(REPO / "configs/wagon.json"), "-o",
                          str(wagon)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    dt, t_end = 1e-4, 0.6
    t = np.arange(0.0, t_end + dt / 2, dt)
    r1, r2 = dip_signal(t, [4.5, -4.5])
    signal = np.array(list(zip(t, r1, r2)),
                      dtype=[("time", float), ("irregularity1.r", float),
                             ("irregularity2.r", float)])
    pairs = {"contact1.F": "contact1.F", "contact2.F": "contact2.F",
             "carbody.z_ddot": "wagon.carbody.z_ddot", "wheelset2.Z": "wagon.wheelset2.Z"}
    paper = simulate_fmu(str(FMU), stop_time=t_end, step_size=dt, output_interval=dt,
                         output=list(pairs), input=signal)
    general = simulate_fmu(str(wagon), stop_time=t_end, step_size=dt, output_interval=dt,
                           output=list(pairs.values()), input=signal)
    for a, b in pairs.items():
        x, y = paper[a], general[b]
        swing = np.max(np.abs(x - x[0]))
        assert swing > 0, a
        assert np.max(np.abs(x - y)) <= 1e-3 * swing, (a, np.max(np.abs(x - y)) / swing)


def test_a_load_on_the_coach_carbody_shares_out_over_its_wheels(exported):
    """A force held on the coach's carbody from the release: after 30 s each of the four contact
    forces has grown by a quarter of it (the coach is statically determinate and symmetric), to
    1e-6, and the forces still carry the weight plus the load."""
    _, d, md = exported("coach")
    s = Slave(d, md)
    s.init({"coach.carbody.F": 2e4})
    before = s.get([f"contact{k}.F" for k in range(1, 5)])
    s.run([0.01] * 3000, [])
    after = s.get([f"contact{k}.F" for k in range(1, 5)])
    c = config("coach")
    weight = sum(b["mass"] for v in c["vehicles"] for b in v["bodies"] + v["wheelsets"]) * 9.81
    assert abs(sum(before) - weight) <= 1e-9 * weight
    for a, b in zip(before, after):
        assert abs((b - a) - 5e3) <= 1e-6 * 5e3, (a, b)
    s.free()


def test_the_four_coach_train_carries_its_weight_and_steps(exported):
    """The 16-wheel train: at rest its contact forces sum to its weight (the configuration's
    masses times g), every zero of the region is counted (at least its 80 vehicle modes), and
    it steps."""
    _, d, md = exported("train4")
    s = Slave(d, md)
    s.init()
    c = config("train4")
    mass = sum(b["mass"] for v in c["vehicles"] for b in v["bodies"] + v["wheelsets"])
    forces = s.get([f"contact{k}.F" for k in range(1, 17)])
    assert abs(sum(forces) - mass * 9.81) <= 1e-9 * mass * 9.81
    assert s.get_int("modes.count") >= 80
    rows = s.run([1e-3] * 100, ["contact1.F", "coach4.carbody.z"])
    assert np.all(np.isfinite(rows))
    # At rest it stays at rest.
    assert np.max(np.abs(rows[:, 0] - rows[0, 0])) <= 1e-6 * rows[0, 0]
    s.free()


def test_misuse_of_an_exported_fmu_is_refused_with_what_to_change(exported, tmp_path):
    _, d, md = exported("coach")
    # An invalid number: named by its parameter and its place in the configuration.
    s = Slave(d, md)
    assert s.init({"coach.bogie1.mass": -1.0}, check=False) == ERROR
    text = " ".join(s.messages())
    assert "coach.bogie1.mass" in text and "vehicles[0].bodies[1].mass" in text, text
    s.free()
    # Positions that reorder the wheels change the FMU's structure.
    s = Slave(d, md)
    assert s.init({"coach.wheelset1.x": -10.0}, check=False) == ERROR
    assert any("reorder the wheels" in m for m in s.messages()), s.messages()
    s.free()
    # A track parameter out of its range.
    s = Slave(d, md)
    assert s.init({"track.s": -1.0}, check=False) == ERROR
    assert any("track.s" in m for m in s.messages()), s.messages()
    s.free()
    # No configuration in the resources: fmi2Instantiate refuses, saying where it looked.
    broken = Path(extract(str(exported("coach")[0]), unzipdir=str(tmp_path / "broken")))
    (broken / "resources" / "configuration.json").unlink()
    result = run_isolated("""
        s = Slave(FMU_DIR, MD, instantiate=False)
        try:
            s.fmu.instantiate(callbacks=s.callbacks)
            RESULT["component"] = bool(s.fmu.component)
        except Exception as e:
            RESULT["error"] = str(e)
        RESULT["log"] = s.messages()
    """, broken)
    assert "error" in result or not result.get("component"), result
    assert any("configuration.json" in m for m in result["log"]), result


def test_fmu_states_of_an_exported_fmu_round_trip_and_stay_with_their_configuration(exported):
    _, d, md = exported("coach")
    s = Slave(d, md)
    s.init({"initial.coach.carbody.z": 0.01})
    s.run([1e-3] * 50, ["contact1.F"])
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    t = s.t
    after = s.run([1e-3] * 50, ["contact1.F", "coach.bogie2.z"])
    s.fmu.setFMUstate(state)
    s.t = t
    again = s.run([1e-3] * 50, ["contact1.F", "coach.bogie2.z"])
    assert np.array_equal(after, again)
    restored = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(restored)
    s.t = t
    assert np.array_equal(s.run([1e-3] * 50, ["contact1.F", "coach.bogie2.z"]), after)
    # Another configuration's instance refuses the coach's state.
    _, df, mdf = exported("freight")
    f = Slave(df, mdf)
    f.init()
    ptr = ctypes_state_of(f, blob)
    assert ptr is None or f.call("fmi2SetFMUstate", ptr) == ERROR
    assert any("state" in m.lower() for m in f.messages()), f.messages()
    s.free()
    f.free()


def ctypes_state_of(slave, blob):
    """fmi2DeSerializeFMUstate of `blob` by `slave` without fmpy's exception: the state, or
    None when refused."""
    import ctypes
    from fmpy.fmi2 import fmi2FMUstate
    state = fmi2FMUstate()
    buf = ctypes.create_string_buffer(bytes(blob), len(blob))
    status = slave.call("fmi2DeSerializeFMUstate", buf, ctypes.c_size_t(len(blob)),
                        ctypes.byref(state))
    return state if status == OK else None


@pytest.mark.parametrize("name, observed, start_values", [
    ("coach", ["contact1.F", "coach.carbody.z", "coach.bogie2.psi"],
     {"initial.coach.carbody.z": 0.01, "initial.coach.bogie1.psi": 0.002}),
    ("train4", ["contact16.F", "coach1.carbody.z", "coach4.wheelset4.Z"],
     {"initial.coach1.carbody.z": 0.01, "initial.coach4.bogie2.z_dot": 0.05}),
])
def test_exported_fmus_run_in_libcosim_as_in_fmpy(exported, name, observed, start_values):
    """The Open Simulation Platform's libcosim (libcosimpy) runs the exported coach and
    four-coach train 1 s at 1 ms with start values set through its initial-value API; its
    outputs equal fmpy's to 1e-12 (the step sizes differ in their last bits, test_libcosim.py)."""
    pytest.importorskip("libcosimpy")
    from test_libcosim import COSIM_RUN, END_NS, N, RTOL, STEP_NS
    path, d, md = exported(name)
    result = run_isolated(COSIM_RUN.format(names=observed, extra=[], step=STEP_NS,
                                           fmu=str(path), start_values=start_values,
                                           end=END_NS, n_steps=N), d, timeout=300)
    assert result["simulated"] and result["state"] == "STOPPED", result["__output__"]
    reference = simulate_fmu(str(d), stop_time=1.0, output_interval=1e-3, output=observed,
                             start_values=start_values)
    got = {}
    for n in observed:
        _, steps, values = result["samples"][n]
        assert steps == list(range(N)), n
        got[n] = np.array(values + [result["last"][n]])
    assert_matches(got, {n: reference[n] for n in observed}, observed, rtol=RTOL,
                   what=f"{name} libcosim vs fmpy: ")


def test_states_of_two_copies_of_the_binary_do_not_collide(exported):
    """coach.fmu and freight.fmu, each unzipped apart, load two copies of the one binary into
    one process; a state taken by one is refused by the other (a red team found the two
    copies numbering their states alike: the coach then restored its own state)."""
    _, dc, mdc = exported("coach")
    _, df, mdf = exported("freight")
    coach, freight = Slave(dc, mdc), Slave(df, mdf)
    early = coach.fmu.getFMUstate()
    coach.init({"initial.coach.carbody.z": 0.01})
    coach.run([1e-3] * 10, ["contact1.F"])
    theirs = freight.fmu.getFMUstate()
    assert theirs.value != early.value
    assert coach.call("fmi2SetFMUstate", theirs) == ERROR
    assert coach.get1("coach.carbody.z") != 0.0
    coach.free()
    freight.free()


def test_exported_fmus_warn_as_trackvehicle_does(exported):
    """A growing mode above the critical velocity initialises with fmi2Warning, and a wheel
    that leaves the rail is reported once with fmi2Warning (TrackVehicle.fmu's behaviour)."""
    _, d, md = exported("coach")
    s = Slave(d, md)
    assert s.init({"v": 1000.0, "initial.coach.carbody.z": 0.001}) == WARNING
    assert any("unstable configuration" in m for m in s.messages(WARNING)), s.messages()
    s.free()
    s = Slave(d, md)
    statuses = [s.init({"initial.coach.wheelset1.Z_dot": -2.0})]
    lost = [s.fmu.getBoolean([s.vr["contact1.lost"]])[0]]
    for _ in range(100):
        statuses.append(s.step(1e-4))
        lost.append(s.fmu.getBoolean([s.vr["contact1.lost"]])[0])
    losses = [k for k in range(len(lost)) if lost[k] and (k == 0 or not lost[k - 1])]
    assert losses, "the wheel leaves the rail"
    # Each new loss, and only that, comes with fmi2Warning and one message.
    assert [k for k, st in enumerate(statuses) if st == WARNING] == losses
    assert sum("contact 1 (coach.wheelset1) lost" in m for m in s.messages(WARNING)) == len(losses)
    s.free()


def test_output_derivatives_of_an_exported_fmu_are_its_rates(exported):
    """fmi2GetRealOutputDerivatives through fmpy: the first and second derivatives of the
    carbody's bounce are its _dot and _ddot outputs, of x the speed."""
    _, d, md = exported("coach")
    assert md.coSimulation.maxOutputDerivativeOrder == 2
    s = Slave(d, md)
    s.init({"initial.coach.carbody.z": 0.01, "initial.coach.bogie1.psi": 0.002})
    s.run([1e-3] * 20, ["x"])
    z = s.vr["coach.carbody.z"]
    d1, d2 = s.fmu.getRealOutputDerivatives([z, z], [1, 2])
    dot, ddot = s.get(["coach.carbody.z_dot", "coach.carbody.z_ddot"])
    assert abs(d1 - dot) <= 1e-12 * abs(dot) and abs(d2 - ddot) <= 1e-10 * abs(ddot)
    assert s.fmu.getRealOutputDerivatives([s.vr["x"]], [1])[0] == 30.0
    s.free()
