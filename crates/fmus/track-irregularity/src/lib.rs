//! TrackIrregularity.fmu's binary: exactly the fmi2* functions of [`TrackIrregularity`].

use trackvehicle_companions::irregularity::TrackIrregularity;

trackvehicle_fmi2::fmi2_exports!(TrackIrregularity);
