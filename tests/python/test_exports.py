"""Every FMU's binary exports exactly the FMI 2.0 co-simulation functions (nm -D): nothing else
that a loader with RTLD_GLOBAL could let one FMU's symbol override another's (the master-side
`callback_log` of fmi-sys was exported by all three until the bindings were generated in this
project's build)."""

import subprocess
import zipfile

import pytest

from conftest import FMUS, build_fmu

# FMI 2.0.x, sections 2.1 (common) and 4.2 (co-simulation): the functions a co-simulation FMU
# exports.
COMMON = """fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate
fmi2FreeInstance fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode
fmi2Terminate fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative""".split()
CO_SIMULATION = """fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep
fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus
fmi2GetStringStatus""".split()


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_the_binary_exports_exactly_the_fmi2_functions(fmu, tmp_path):
    build_fmu()
    with zipfile.ZipFile(fmu) as z:
        # The FMU's one binary (TrackVehicleTrain.so in every exported configuration).
        [name] = [n for n in z.namelist() if n.startswith("binaries/linux64/")]
        z.extract(name, tmp_path)
    nm = subprocess.run(["nm", "-D", "--defined-only", str(tmp_path / name)],
                        capture_output=True, text=True, check=True)
    exported = sorted(line.split()[-1] for line in nm.stdout.splitlines() if line.strip())
    assert exported == sorted(COMMON + CO_SIMULATION), (
        f"not FMI: {sorted(set(exported) - set(COMMON + CO_SIMULATION))}, "
        f"missing: {sorted(set(COMMON + CO_SIMULATION) - set(exported))}")
