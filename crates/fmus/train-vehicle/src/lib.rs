//! TrackVehicleTrain.fmu's binary: exactly the fmi2* functions of [`ConfiguredVehicle`], for
//! every exported configuration (each FMU carries its own in resources/).

use trackvehicle_configured::ConfiguredVehicle;

trackvehicle_fmi2::fmi2_exports!(ConfiguredVehicle);
