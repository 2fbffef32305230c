"""Misuse of the FMI 2.0 interface: every call returns an error status (or NULL), logs what was
wrong, and the process survives. Each test runs in a fresh Python process (the `isolated`
fixture), so a crash fails that test instead of ending the run; each also checks that a fresh
instance still simulates afterwards (`alive`)."""

import pytest

from conftest import DISCARD, ERROR, OK

# Shared by the snippets: a fresh initialised instance, and whether the library still works.
HELPERS = """
def fresh(init=True, **kwargs):
    s = Slave(FMU_DIR, MD, **kwargs)
    if init:
        s.init()
    return s

def alive():
    s = Slave(FMU_DIR, MD)
    s.init(PAPER_RELEASE)
    ok = all(s.step(1e-3) == OK for _ in range(10))
    value = s.get1("carbody.z")
    s.free()
    return ok and 0.07 < value < 0.09

def record(label, status, log):
    RESULT.setdefault("cases", []).append([label, status, [m for _, _, m in log]])
"""


def run(isolated, code, timeout=60.0):
    result = isolated(HELPERS + code + "\nRESULT['alive'] = alive()\n", timeout)
    assert result["alive"], "a fresh instance does not simulate after the misuse"
    return result


def check_cases(result, expected: dict):
    """Each case returned `status` and logged exactly one message containing every string of
    `expected[label]`."""
    seen = {label: (status, log) for label, status, log in result["cases"]}
    assert set(seen) == set(expected)
    for label, needles in expected.items():
        status, log = seen[label]
        assert status == ERROR, (label, status, log)
        assert len(log) == 1, (label, log)
        for needle in needles:
            assert needle in log[0], (label, needle, log[0])


def test_a_crash_in_an_isolated_run_fails_the_test_and_not_the_run(isolated):
    # The harness itself: a process that dies (here by SIGSEGV, reading address 0) is reported
    # as a failure of the test that ran it.
    with pytest.raises(AssertionError, match="killed by signal 11"):
        isolated("import ctypes\nctypes.string_at(0)\n")


def test_freeing_an_instance_twice_is_harmless_and_the_freed_instance_is_refused(isolated):
    result = run(isolated, """
s = fresh()
s.step(1e-3)
c = s.component
s.raw("fmi2FreeInstance", c)
s.raw("fmi2FreeInstance", c)          # twice
RESULT["after"] = [
    s.raw("fmi2DoStep", c, 1e-3, 1e-3, 1),
    s.raw("fmi2GetReal", c, (c_uint * 1)(66), 1, (c_double * 1)()),
    s.raw("fmi2SetReal", c, (c_uint * 1)(0), 1, (c_double * 1)(1.0)),
    s.raw("fmi2Reset", c),
    s.raw("fmi2Terminate", c),
    s.raw("fmi2GetFMUstate", c, byref(c_void_p())),
]
RESULT["log"] = s.log
s.freed = True
""")
    assert result["after"] == [ERROR] * 6
    assert result["log"] == []          # no instance left to log with


def test_terminate_after_reset_is_an_illegal_call_sequence(isolated):
    result = run(isolated, """
s = fresh()
s.step(1e-3)
RESULT["reset"] = s.call("fmi2Reset")
record("terminate after reset", s.call("fmi2Terminate"), s.log)
""")
    assert result["reset"] == OK
    check_cases(result, {"terminate after reset": ["fmi2Terminate", "illegal call sequence",
                                                   "Instantiated"]})


def test_a_null_instance_is_refused_by_every_function(isolated):
    result = run(isolated, """
s = fresh(init=False)
n = None
calls = {
    "fmi2SetDebugLogging": (n, 1, 0, None),
    "fmi2SetupExperiment": (n, 0, 0.0, 0.0, 0, 0.0),
    "fmi2EnterInitializationMode": (n,), "fmi2ExitInitializationMode": (n,),
    "fmi2Terminate": (n,), "fmi2Reset": (n,),
    "fmi2GetReal": (n, (c_uint * 1)(0), 1, (c_double * 1)()),
    "fmi2GetInteger": (n, (c_uint * 1)(0), 1, (c_int * 1)()),
    "fmi2GetBoolean": (n, None, 0, None), "fmi2GetString": (n, None, 0, None),
    "fmi2SetReal": (n, (c_uint * 1)(0), 1, (c_double * 1)(1.0)),
    "fmi2SetInteger": (n, None, 0, None), "fmi2SetBoolean": (n, None, 0, None),
    "fmi2SetString": (n, None, 0, None),
    "fmi2GetFMUstate": (n, byref(c_void_p())), "fmi2SetFMUstate": (n, None),
    "fmi2FreeFMUstate": (n, byref(c_void_p())),
    "fmi2SerializedFMUstateSize": (n, None, byref(c_size_t())),
    "fmi2SerializeFMUstate": (n, None, None, 0),
    "fmi2DeSerializeFMUstate": (n, None, 0, byref(c_void_p())),
    "fmi2GetDirectionalDerivative": (n, None, 0, None, 0, None, None),
    "fmi2SetRealInputDerivatives": (n, None, 0, None, None),
    "fmi2GetRealOutputDerivatives": (n, None, 0, None, None),
    "fmi2DoStep": (n, 0.0, 1e-3, 1), "fmi2CancelStep": (n,),
    "fmi2GetStatus": (n, 0, byref(c_int())), "fmi2GetRealStatus": (n, 2, byref(c_double())),
    "fmi2GetIntegerStatus": (n, 0, byref(c_int())),
    "fmi2GetBooleanStatus": (n, 3, byref(c_int())),
    "fmi2GetStringStatus": (n, 1, byref(c_char_p())),
}
RESULT["status"] = {name: s.raw(name, *args) for name, args in calls.items()}
s.raw("fmi2FreeInstance", None)       # void: must simply return
RESULT["log"] = s.log + UNROUTED
""")
    assert result["status"] == {name: ERROR for name in result["status"]}
    assert len(result["status"]) == 30
    assert result["log"] == []


def test_null_pointer_arguments_are_refused_with_a_message(isolated):
    result = run(isolated, """
one_vr, one_real = (c_uint * 1)(66), (c_double * 1)()
def blob(s):
    return s.fmu.serializeFMUstate(s.fmu.getFMUstate())
def size(s):
    return len(blob(s))
cases = {
    "getReal vr": ("fmi2GetReal", lambda s: (None, 1, one_real)),
    "getReal value": ("fmi2GetReal", lambda s: (one_vr, 1, None)),
    "getInteger value": ("fmi2GetInteger", lambda s: ((c_uint * 1)(0), 1, None)),
    "setReal vr": ("fmi2SetReal", lambda s: (None, 1, one_real)),
    "setReal value": ("fmi2SetReal", lambda s: ((c_uint * 1)(0), 1, None)),
    "categories": ("fmi2SetDebugLogging", lambda s: (1, 2, None)),
    "a category": ("fmi2SetDebugLogging", lambda s: (1, 1, (c_char_p * 1)(None))),
    "getFMUstate": ("fmi2GetFMUstate", lambda s: (None,)),
    "setFMUstate": ("fmi2SetFMUstate", lambda s: (None,)),
    "freeFMUstate": ("fmi2FreeFMUstate", lambda s: (None,)),
    "state size of null state": ("fmi2SerializedFMUstateSize", lambda s: (None, byref(c_size_t()))),
    "state size": ("fmi2SerializedFMUstateSize", lambda s: (s.fmu.getFMUstate(), None)),
    "serialize buffer": ("fmi2SerializeFMUstate", lambda s: (s.fmu.getFMUstate(), None, size(s))),
    "deserialize bytes": ("fmi2DeSerializeFMUstate", lambda s: (None, size(s), byref(c_void_p()))),
    "deserialize state": ("fmi2DeSerializeFMUstate", lambda s: (
        create_string_buffer(blob(s), size(s)), size(s), None)),
    "getStatus": ("fmi2GetStatus", lambda s: (0, None)),
    "getRealStatus": ("fmi2GetRealStatus", lambda s: (2, None)),
    "getBooleanStatus": ("fmi2GetBooleanStatus", lambda s: (3, None)),
}
for label, (name, args) in cases.items():
    s = fresh()
    a = args(s)
    record(label, s.call(name, *a), s.log)
""")
    check_cases(result, {
        "getReal vr": ["vr is a null pointer"], "getReal value": ["value is a null pointer"],
        "getInteger value": ["value is a null pointer"],
        "setReal vr": ["vr is a null pointer"], "setReal value": ["value is a null pointer"],
        "categories": ["categories is a null pointer"], "a category": ["null pointer"],
        "getFMUstate": ["fmi2GetFMUstate", "null pointer"],
        "setFMUstate": ["fmi2SetFMUstate", "not one this FMU created"],
        "freeFMUstate": ["fmi2FreeFMUstate", "null pointer"],
        "state size of null state": ["not one this FMU created"],
        "state size": ["size is a null pointer"],
        "serialize buffer": ["serializedState is a null pointer"],
        "deserialize bytes": ["serializedState is a null pointer"],
        "deserialize state": ["fmi2DeSerializeFMUstate", "FMUstate is a null pointer"],
        "getStatus": ["fmi2GetStatus", "null pointer"],
        "getRealStatus": ["fmi2GetRealStatus", "null pointer"],
        "getBooleanStatus": ["fmi2GetBooleanStatus", "null pointer"],
    })


def test_zero_length_arrays_may_be_null(isolated):
    result = run(isolated, """
s = fresh()
names = ["fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
         "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString"]
RESULT["status"] = {n: s.call(n, None, 0, None) for n in names}
RESULT["status"]["fmi2SetRealInputDerivatives"] = s.call("fmi2SetRealInputDerivatives", None, 0, None, None)
RESULT["status"]["fmi2GetRealOutputDerivatives"] = s.call("fmi2GetRealOutputDerivatives", None, 0, None, None)
RESULT["status"]["fmi2SetDebugLogging"] = s.call("fmi2SetDebugLogging", 0, 0, None)
RESULT["step"] = s.step(1e-3)         # still usable
RESULT["log"] = s.log
""")
    assert result["status"] == {n: OK for n in result["status"]}
    assert result["step"] == OK and result["log"] == []


def test_unknown_value_references_are_refused(isolated, md):
    last = max(v.valueReference for v in md.modelVariables if v.type == "Real")
    # The first Integer value reference past the last one (the Integers grow with the
    # parameters: the defects' orders, the foundation, the random profile).
    past = 1 + max(v.valueReference for v in md.modelVariables if v.type == "Integer")
    result = run(isolated, f"""
real, integer, string = (c_double * 1)(), (c_int * 1)(), (c_char_p * 1)()
text = (c_char_p * 1)(b"profile.csv")
cases = [("getReal 999", "fmi2GetReal", 999, real),
         ("getReal last + 1", "fmi2GetReal", {last + 1}, real),
         ("setReal 999", "fmi2SetReal", 999, real),
         ("getInteger past", "fmi2GetInteger", {past}, integer),
         ("getBoolean 3", "fmi2GetBoolean", 3, integer),
         ("getString 1", "fmi2GetString", 1, string),
         ("setInteger past + 1", "fmi2SetInteger", {past + 1}, integer),
         ("setBoolean 3", "fmi2SetBoolean", 3, integer),
         ("setString 1", "fmi2SetString", 1, text),
         ("setString null", "fmi2SetString", 0, string)]
for label, name, vr, buf in cases:
    s = fresh()
    record(label, s.call(name, (c_uint * 1)(vr), 1, buf), s.log)
""")
    check_cases(result, {
        "getReal 999": ["unknown", "value reference 999", f"0 to {last}"],
        "getReal last + 1": ["unknown", f"value reference {last + 1}"],
        "setReal 999": ["unknown", "value reference 999"],
        "getInteger past": ["unknown", f"value reference {past}"],
        "getBoolean 3": ["fmi2GetBoolean", "unknown value reference 3"],
        "getString 1": ["fmi2GetString", "unknown value reference 1", "0 to 0"],
        "setInteger past + 1": ["fmi2SetInteger", f"unknown value reference {past + 1}"],
        "setBoolean 3": ["fmi2SetBoolean", "unknown value reference 3"],
        "setString 1": ["fmi2SetString", "unknown value reference 1"],
        "setString null": ["fmi2SetString", "value[0] is a null pointer"],
    })


def test_a_refused_set_real_changes_nothing(isolated):
    # fmi2SetReal is all or nothing: v (vr 20) is listed first, the bad entry second.
    result = run(isolated, """
for label, vrs, values in [("unknown second", (20, 999), (50.0, 1.0)),
                           ("NaN second", (20, 0), (50.0, float("nan"))),
                           ("output second", (20, 66), (50.0, 1.0))]:
    s = fresh(init=False)
    s.fmu.setupExperiment(startTime=0.0)
    record(label, s.call("fmi2SetReal", (c_uint * 2)(*vrs), 2, (c_double * 2)(*values)), s.log)
    RESULT.setdefault("v", []).append(s.get1("v"))    # readable in the Error state
""")
    assert result["v"] == [30.0, 30.0, 30.0]
    check_cases(result, {"unknown second": ["value reference 999"],
                         "NaN second": ["track.rho", "finite"],
                         "output second": ["carbody.z", "not settable"]})


@pytest.mark.parametrize("fmu_type", [0, 2, -1], ids=["model exchange", "2", "-1"])
def test_an_fmu_type_other_than_co_simulation_is_refused_at_instantiation(isolated, fmu_type):
    result = run(isolated, f"""
s = fresh(init=False, instantiate=False)
c = s.raw("fmi2Instantiate", b"tv", {fmu_type}, MD.guid.encode(), b"", byref(s.callbacks), 0, 0)
RESULT["component"] = c
RESULT["log"] = [m for _, _, m in s.log]
""")
    assert result["component"] is None
    assert len(result["log"]) == 1
    # The C enum fmi2Type is unsigned here (gcc: no negative enumerators): -1 arrives as 2^32 - 1.
    assert f"fmuType = {fmu_type & 0xFFFFFFFF}" in result["log"][0]
    assert "co-simulation" in result["log"][0]


def test_status_kinds_out_of_range_are_refused(isolated):
    result = run(isolated, """
for name, ctype in [("fmi2GetStatus", c_int), ("fmi2GetRealStatus", c_double),
                    ("fmi2GetBooleanStatus", c_int), ("fmi2GetIntegerStatus", c_int),
                    ("fmi2GetStringStatus", c_char_p)]:
    for kind in (4, 42, -1):
        s = fresh()
        s.step(1e-3)
        record(f"{name} {kind}", s.call(name, kind, byref(ctype())), s.log)
""")
    expected = {}
    for name in ["fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetBooleanStatus",
                 "fmi2GetIntegerStatus", "fmi2GetStringStatus"]:
        for kind in (4, 42, -1):
            # fmi2StatusKind is an unsigned C enum here: -1 arrives as 2^32 - 1.
            expected[f"{name} {kind}"] = [name, f"status kind {kind & 0xFFFFFFFF}"]
    check_cases(result, expected)


def test_a_status_the_slave_cannot_give_is_reported_as_discard(isolated):
    """FMI 2.0, 4.2.3: "If a status is required which can not be retrieved by the slave it
    returns fmi2Discard." These are valid fmi2StatusKind values this slave does not answer; the
    instance must stay usable."""
    result = run(isolated, """
from fmpy.fmi2 import fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime
cases = [("fmi2GetStatus", fmi2PendingStatus, c_int),
         ("fmi2GetRealStatus", fmi2DoStepStatus, c_double),
         ("fmi2GetBooleanStatus", fmi2LastSuccessfulTime, c_int),
         ("fmi2GetIntegerStatus", fmi2DoStepStatus, c_int),
         ("fmi2GetStringStatus", fmi2PendingStatus, c_char_p)]
RESULT["cases"] = []
for name, kind, ctype in cases:
    s = fresh()
    status = s.call(name, kind, byref(ctype()))
    RESULT["cases"].append([name, kind, status, s.step(1e-3)])
""")
    wrong = [f"{name}(kind {kind}) returned {status}, the next fmi2DoStep {step_after}"
             for name, kind, status, step_after in result["cases"]
             if (status, step_after) != (DISCARD, OK)]
    assert not wrong, f"expected fmi2Discard ({DISCARD}) and a usable instance: {wrong}"


# label: (how the instance is prepared, the call, its arguments, the state it is refused in)
ILLEGAL = {
    "doStep before initialisation": ("instantiated", "fmi2DoStep", "(0.0, 1e-3, 1)",
                                     "Instantiated"),
    "doStep in initialisation mode": ("in_init", "fmi2DoStep", "(0.0, 1e-3, 1)",
                                      "InitializationMode"),
    "exitInitializationMode twice": ("running", "fmi2ExitInitializationMode", "()",
                                     "StepComplete"),
    "exitInitializationMode before enter": ("instantiated", "fmi2ExitInitializationMode", "()",
                                            "Instantiated"),
    "enterInitializationMode twice": ("in_init", "fmi2EnterInitializationMode", "()",
                                      "InitializationMode"),
    "setupExperiment after initialisation": ("running", "fmi2SetupExperiment",
                                             "(0, 0.0, 0.0, 0, 0.0)", "StepComplete"),
    "terminate before initialisation": ("instantiated", "fmi2Terminate", "()", "Instantiated"),
    "terminate twice": ("terminated", "fmi2Terminate", "()", "Terminated"),
    "doStep after terminate": ("terminated", "fmi2DoStep", "(1e-3, 1e-3, 1)", "Terminated"),
    "getReal before initialisation": ("instantiated", "fmi2GetReal",
                                      "((c_uint * 1)(66), 1, (c_double * 1)())", "Instantiated"),
    "getStatus in initialisation mode": ("in_init", "fmi2GetStatus", "(0, byref(c_int()))",
                                         "InitializationMode"),
    "cancelStep": ("running", "fmi2CancelStep", "()", "StepComplete"),
}


def test_illegal_call_sequences_are_refused(isolated):
    cases = "\n".join(f"    {label!r}: ({make}, {name!r}, {args}),"
                      for label, (make, name, args, _) in ILLEGAL.items())
    result = run(isolated, f"""
def instantiated():
    return fresh(init=False)
def in_init():
    s = fresh(init=False)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    return s
def running():
    s = fresh()
    s.step(1e-3)
    return s
def terminated():
    s = fresh()
    s.fmu.terminate()
    return s
cases = {{
{cases}
}}
for label, (make, name, args) in cases.items():
    s = make()
    record(label, s.call(name, *args), s.log)
""")
    check_cases(result, {label: [name, "illegal call sequence", f"called in state {state}"]
                         for label, (_, name, _, state) in ILLEGAL.items()})


def test_setting_an_output_or_a_calculated_parameter_is_refused(isolated):
    result = run(isolated, """
for label, state in [("instantiated", False), ("running", True)]:
    for name in ["carbody.z", "rail.z_sensor", "v_critical", "mode[3].im"]:
        s = fresh(init=state)
        if not state:
            s.fmu.setupExperiment(startTime=0.0)
        record(f"{name} {label}", s.set({name: 1.0}), s.log)
s = fresh()
record("modes.count", s.call("fmi2SetInteger", (c_uint * 1)(0), 1, (c_int * 1)(3)), s.log)
""")
    expected = {"modes.count": ["fmi2SetInteger", "modes.count", "not settable"]}
    for label in ("instantiated", "running"):
        for name, what in [("carbody.z", "output"), ("rail.z_sensor", "output"),
                           ("v_critical", "calculated parameter"),
                           ("mode[3].im", "calculated parameter")]:
            expected[f"{name} {label}"] = ["fmi2SetReal", name, what, "not settable"]
    check_cases(result, expected)


def test_setting_a_parameter_after_initialisation_is_refused_naming_it(isolated):
    result = run(isolated, """
for name in ["v", "vehicle.m", "initial.z1", "sensor.x"]:
    s = fresh()
    s.step(1e-3)
    before = s.get1(name)
    record(name, s.set({name: 2.0 * before + 1.0}), s.log)
    RESULT.setdefault("kept", []).append(s.get1(name) == before)
s = fresh(); s.fmu.terminate()
record("after terminate", s.set({"v": 40.0}), s.log)
""")
    assert all(result["kept"])
    expected = {name: ["fmi2SetReal", name, "fixed parameter", "StepComplete"]
                for name in ["v", "vehicle.m", "initial.z1", "sensor.x"]}
    expected["after terminate"] = ["illegal call sequence", "Terminated"]
    check_cases(result, expected)


def test_instantiation_with_a_wrong_guid_or_name_returns_null(isolated):
    result = run(isolated, """
s = fresh(init=False, instantiate=False)
guid = MD.guid.encode()
cb = byref(s.callbacks)
cases = {
    "wrong guid": (b"tv", 1, b"{00000000-0000-0000-0000-000000000000}", b"", cb, 0, 0),
    "guid without braces": (b"tv", 1, MD.guid.strip("{}").encode(), b"", cb, 0, 0),
    "null guid": (b"tv", 1, None, b"", cb, 0, 0),
    "null name": (None, 1, guid, b"", cb, 0, 0),
    "empty name": (b"", 1, guid, b"", cb, 0, 0),
    "null callbacks": (b"tv", 1, guid, b"", None, 0, 0),
}
RESULT["cases"] = []
for label, args in cases.items():
    before = len(s.log)
    c = s.raw("fmi2Instantiate", *args)
    RESULT["cases"].append([label, c, [m for _, _, m in s.log[before:]]])
# The right GUID works (a null resource location is fine: the FMU has no resources).
c = s.raw("fmi2Instantiate", b"tv", 1, guid, None, cb, 0, 0)
RESULT["good"] = c is not None
s.raw("fmi2FreeInstance", c)
""")
    assert result["good"]
    seen = {label: (c, log) for label, c, log in result["cases"]}
    for label, (component, log) in seen.items():
        assert component is None, label
    for label in ["wrong guid", "guid without braces", "null guid"]:
        assert len(seen[label][1]) == 1 and "fmuGUID" in seen[label][1][0], seen[label]
    for label in ["wrong guid", "guid without braces"]:
        assert "instantiation token" in seen[label][1][0]
    assert "null pointer" in seen["null guid"][1][0]
    assert "00000000-0000" in seen["wrong guid"][1][0]
    for label in ["null name", "empty name"]:
        assert len(seen[label][1]) == 1 and "instanceName" in seen[label][1][0], seen[label]


def test_an_instance_without_a_logger_runs_and_refuses_quietly(isolated):
    result = run(isolated, """
s = fresh(init=False, with_logger=False)
s.init(PAPER_RELEASE)
RESULT["steps"] = [s.step(1e-3) for _ in range(5)]
RESULT["bad"] = [s.step(-1.0), s.call("fmi2ExitInitializationMode"), s.set({"carbody.z": 1.0})]
u = fresh(init=False, with_logger=False)
u.fmu.setupExperiment(startTime=0.0)
u.set({"vehicle.m": -1.0})
u.fmu.enterInitializationMode()
RESULT["bad init"] = u.call("fmi2ExitInitializationMode")
RESULT["log"] = s.log + u.log + UNROUTED
""")
    assert result["steps"] == [OK] * 5
    assert result["bad"] == [ERROR] * 3 and result["bad init"] == ERROR
    assert result["log"] == []


def test_do_step_with_a_non_positive_or_non_finite_step_is_refused(isolated):
    result = run(isolated, """
for h in [0.0, -0.0, -1e-3, float("nan"), float("inf"), float("-inf")]:
    s = fresh()
    record(repr(h), s.step(h), s.log)
""")
    check_cases(result, {h: ["fmi2DoStep", "communicationStepSize", "> 0"]
                         for h in ["0.0", "-0.0", "-0.001", "nan", "inf", "-inf"]})


def test_do_step_at_a_wrong_communication_point_is_refused(isolated):
    result = run(isolated, """
def at(point):
    s = fresh()
    for _ in range(10):
        s.step(1e-3)              # the FMU is at t = 0.01 s
    return s, s.call("fmi2DoStep", point, 1e-3, 1)
for point in [0.0, 0.009, 0.011, 1.0, -0.01, float("nan"), float("inf")]:
    s, status = at(point)
    record(repr(point), status, s.log)
# Within rounding of the FMU's time: accepted.
RESULT["rounding"] = [at(0.01 * (1 + 1e-13))[1], at(0.01 * (1 - 1e-13))[1]]
""")
    assert result["rounding"] == [OK, OK]
    check_cases(result, {p: ["fmi2DoStep", "currentCommunicationPoint", "t = 0.01"]
                         for p in ["0.0", "0.009", "0.011", "1.0", "-0.01", "nan", "inf"]})


def test_do_step_past_the_stop_time_is_refused(isolated):
    result = run(isolated, """
s = fresh(init=False)
s.init(PAPER_RELEASE, stop_time=0.0105)
RESULT["steps"] = [s.step(1e-3) for _ in range(10)]
record("past the stop time", s.step(1e-3), s.log)
t = fresh(init=False)
t.init(PAPER_RELEASE, stop_time=0.01)
RESULT["to the stop time"] = [t.step(1e-3) for _ in range(10)]
u = fresh(init=False)
RESULT["stop before start"] = u.call("fmi2SetupExperiment", 0, 0.0, 1.0, 1, 0.5)
RESULT["stop before start log"] = [m for _, _, m in u.log]
w = fresh(init=False)
record("NaN start time", w.call("fmi2SetupExperiment", 0, 0.0, float("nan"), 0, 0.0), w.log)
""")
    assert result["steps"] == [OK] * 10 and result["to the stop time"] == [OK] * 10
    check_cases(result, {"past the stop time": ["fmi2DoStep", "stop time 0.0105"],
                         "NaN start time": ["fmi2SetupExperiment", "startTime = NaN"]})
    assert result["stop before start"] == ERROR
    assert "stopTime = 0.5" in result["stop before start log"][0]


def test_an_unknown_log_category_is_refused_naming_it(isolated):
    result = run(isolated, """
s = fresh(init=False)
record("unknown", s.call("fmi2SetDebugLogging", 1, 2, (c_char_p * 2)(b"logModel", b"logEverything")), s.log)
t = fresh(init=False)
RESULT["known"] = t.call("fmi2SetDebugLogging", 1, 4, (c_char_p * 4)(b"logStatusWarning", b"logStatusError", b"logAll", b"logModel"))
""")
    assert result["known"] == OK
    check_cases(result, {"unknown": ["fmi2SetDebugLogging", "'logEverything'", "logModel",
                                     "logStatusWarning"]})


# The reasons crates/fmi2/src/c_api/snapshot.rs gives for bytes it refuses.
REFUSALS = ("checksum", "another model", "not a TrackVehicle FMU state", "format version",
            "truncated", "too few", "trailing bytes", "malformed")

STATE_SETUP = """
good = fresh()
for _ in range(100):
    good.step(1e-3)
st = good.fmu.getFMUstate()
blob = good.fmu.serializeFMUstate(st)
expected = good.run([1e-3] * 20, good.outputs).ravel().tolist()
victim = fresh()

def refused(data):
    before = len(victim.log)
    status = status_of(victim.fmu.deSerializeFMUstate, data)
    return [status, [m for _, _, m in victim.log[before:]]]

def recovers():
    # After every refusal the good bytes still restore, and the victim continues exactly as the
    # original did (the Error state allows fmi2DeSerializeFMUstate and fmi2SetFMUstate).
    state = victim.fmu.deSerializeFMUstate(blob)
    victim.fmu.setFMUstate(state)
    victim.t = 0.1
    return victim.run([1e-3] * 20, victim.outputs).ravel().tolist() == expected
"""


def assert_refused(outcomes, needles=REFUSALS):
    for where, (status, log) in outcomes.items():
        assert status == ERROR, (where, status, log)
        assert len(log) == 1 and "fmi2DeSerializeFMUstate" in log[0], (where, log)
        assert any(n in log[0] for n in needles), (where, log[0])


def test_corrupted_serialized_states_are_refused(isolated):
    # Every byte of a serialised state, flipped in its lowest and in its highest bit.
    result = run(isolated, STATE_SETUP + """
outcomes = {}
for i in range(len(blob)):
    for bit in (0x01, 0x80):
        bad = bytearray(blob)
        bad[i] ^= bit
        outcomes[f"byte {i} ^ {bit:#x}"] = refused(bytes(bad))
RESULT["outcomes"] = outcomes
RESULT["size"] = len(blob)
RESULT["recovers"] = recovers()
""", timeout=120)
    assert len(result["outcomes"]) == 2 * result["size"]
    assert_refused(result["outcomes"])
    assert result["recovers"]


def test_truncated_or_extended_serialized_states_are_refused(isolated):
    result = run(isolated, STATE_SETUP + """
outcomes = {f"first {n} bytes": refused(blob[:n]) for n in range(len(blob))}
outcomes["one byte more"] = refused(blob + b"\\x00")
outcomes["one byte more, checksum fixed"] = refused(with_checksum(blob[:-CHECKSUM] + b"\\x00"))
outcomes["twice"] = refused(blob + blob)
RESULT["outcomes"] = outcomes
RESULT["recovers"] = recovers()
""", timeout=120)
    assert_refused(result["outcomes"])
    assert "trailing bytes" in result["outcomes"]["one byte more, checksum fixed"][1][0]
    assert result["recovers"]


def test_a_serialized_state_of_another_model_or_format_is_refused(isolated):
    result = run(isolated, STATE_SETUP + """
a, b = token_span(blob)
body = bytearray(blob[:-CHECKSUM])
other = bytearray(body)
other[a + 1] = ord("f") if other[a + 1] != ord("f") else ord("e")     # another GUID
longer = bytes(body[:12]) + bytes([b - a + 1]) + bytes(body[a:b]) + b"0" + bytes(body[b:])
version = bytearray(body)
version[8:12] = (3).to_bytes(4, "little")    # the hand-written format before serde
newer = bytearray(body)
newer[8:12] = (5).to_bytes(4, "little")
RESULT["outcomes"] = {
    "token changed": refused(bytes(other) + blob[-CHECKSUM:]),
    "token changed, checksum fixed": refused(with_checksum(bytes(other))),
    "token longer, checksum fixed": refused(with_checksum(longer)),
    "version 3, checksum fixed": refused(with_checksum(bytes(version))),
    "version 5, checksum fixed": refused(with_checksum(bytes(newer))),
    "not a state": refused(b"TVFMUSTA" + bytes(300)),
    "zip file": refused(open(FMU_DIR + "/modelDescription.xml", "rb").read()),
}
RESULT["recovers"] = recovers()
""")
    out = result["outcomes"]
    assert_refused(out)
    for key in ["token changed", "token changed, checksum fixed", "token longer, checksum fixed"]:
        assert "another model" in out[key][1][0], out[key]
    assert "format version 3" in out["version 3, checksum fixed"][1][0]
    assert "format version 5" in out["version 5, checksum fixed"][1][0]
    assert "not a TrackVehicle FMU state" in out["zip file"][1][0]
    assert result["recovers"]


def test_a_forged_state_with_a_valid_checksum_is_checked_for_consistency(isolated):
    """A well-formed state (right token, version and checksum) that cannot belong to any
    instance: a parameter is NaN (which fmi2SetReal refuses), or the FMI state byte is not one
    of FMI's. fmi2DeSerializeFMUstate or fmi2SetFMUstate must refuse it. (Forgeries that need
    the whole layout, a StepComplete state without its modal state, out-of-range inputs, are
    made in Rust: tests/fmi_instance.rs.)"""
    result = run(isolated, STATE_SETUP + """
a, b = token_span(blob)
assert blob[b] == 2                       # StepComplete
assert blob[b + 2] == 0                   # track.rho: Value::Real, then its f64
assert struct.unpack("<d", blob[b + 3:b + 11])[0] == 7850.0
forged = bytearray(blob[:-CHECKSUM])
forged[b + 3:b + 11] = struct.pack("<d", float("nan"))
state = bytearray(blob[:-CHECKSUM])
state[b] = 9
RESULT["outcomes"] = {}
for name, data in (("NaN parameter", forged), ("FMI state 9", state)):
    s = fresh(init=False)
    status = status_of(s.fmu.deSerializeFMUstate, with_checksum(bytes(data)))
    outcome = {"deserialize": status}
    if status == OK:
        outcome["set"] = s.call("fmi2SetFMUstate", s.fmu.deSerializeFMUstate(with_checksum(bytes(data))))
    outcome["log"] = [m for _, _, m in s.log]
    RESULT["outcomes"][name] = outcome
""")
    for name, outcome in result["outcomes"].items():
        assert outcome["deserialize"] == ERROR or outcome.get("set") == ERROR, (name, outcome)
    assert any("track.rho is not finite" in m for m in result["outcomes"]["NaN parameter"]["log"])
    assert any("invalid FMI state 9" in m for m in result["outcomes"]["FMI state 9"]["log"])


def test_a_freed_fmu_state_is_refused(isolated):
    result = run(isolated, """
s = fresh()
st = s.fmu.getFMUstate()
raw = st.value
s.fmu.freeFMUstate(st)                 # fmpy sets st to NULL; keep the old address
RESULT["free null"] = s.call("fmi2FreeFMUstate", byref(c_void_p()))   # *FMUstate == NULL: nothing to do
record("set freed", s.call("fmi2SetFMUstate", c_void_p(raw)), s.log)
t = fresh()
record("free twice", t.call("fmi2FreeFMUstate", byref(c_void_p(raw))), t.log)
u = fresh()
record("serialize freed", u.call("fmi2SerializedFMUstateSize", c_void_p(raw), byref(c_size_t())), u.log)
w = fresh()
record("foreign pointer", w.call("fmi2SetFMUstate", c_void_p(w.component)), w.log)
x = fresh()
record("get into freed", x.call("fmi2GetFMUstate", byref(c_void_p(raw))), x.log)
""")
    assert result["free null"] == OK
    check_cases(result, {"set freed": ["fmi2SetFMUstate", "not one this FMU created"],
                         "free twice": ["fmi2FreeFMUstate", "not one this FMU created"],
                         "serialize freed": ["not one this FMU created"],
                         "foreign pointer": ["fmi2SetFMUstate", "not one this FMU created"],
                         "get into freed": ["not one this FMU created"]})


def test_set_fmu_state_recovers_an_instance_from_the_error_state(isolated):
    # FMI 2.0: after fmi2Error "it can be tried to restart the simulation from a formerly
    # stored FMU state by calling fmi2SetFMUstate".
    result = run(isolated, """
s = fresh()
for _ in range(50):
    s.step(1e-3)
st = s.fmu.getFMUstate()
t_saved = s.t
expected = s.run([1e-3] * 20, ["carbody.z", "contact1.F"]).ravel().tolist()
RESULT["error"] = s.step(-1.0)
RESULT["refused in Error"] = s.call("fmi2DoStep", s.t, 1e-3, 1)
RESULT["readable in Error"] = s.call("fmi2GetReal", (c_uint * 1)(66), 1, (c_double * 1)())
RESULT["set"] = s.call("fmi2SetFMUstate", st)
s.t = t_saved
RESULT["same"] = s.run([1e-3] * 20, ["carbody.z", "contact1.F"]).ravel().tolist() == expected
RESULT["log"] = [m for _, _, m in s.log]
""")
    assert result["error"] == ERROR and result["refused in Error"] == ERROR
    assert "called in state Error" in result["log"][1]
    assert result["readable in Error"] == OK and result["set"] == OK and result["same"]


def test_optional_functions_refuse_what_they_do_not_take(isolated):
    result = run(isolated, """
cases = {
    "directional derivative": ("fmi2GetDirectionalDerivative", ((c_uint * 1)(66), 1, (c_uint * 1)(0), 1, (c_double * 1)(1.0), (c_double * 1)())),
    "input derivatives": ("fmi2SetRealInputDerivatives", ((c_uint * 1)(0), 1, (c_int * 1)(1), (c_double * 1)(1.0))),
    "output derivatives": ("fmi2GetRealOutputDerivatives", ((c_uint * 1)(66), 1, (c_int * 1)(3), (c_double * 1)())),
}
for label, (name, args) in cases.items():
    s = fresh()
    record(label, s.call(name, *args), s.log)
""")
    # Value reference 0 is the parameter track.rho: not an input; order 3 is above
    # maxOutputDerivativeOrder = 2.
    check_cases(result, {
        "directional derivative": ["fmi2GetDirectionalDerivative", "track.rho", "the knowns inputs"],
        "input derivatives": ["fmi2SetRealInputDerivatives", "track.rho"],
        "output derivatives": ["fmi2GetRealOutputDerivatives", "order 3", "allowed is 1 to 2"],
    })
