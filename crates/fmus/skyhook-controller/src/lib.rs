//! SkyhookController.fmu's binary: exactly the fmi2* functions of [`SkyhookController`].

use trackvehicle_companions::skyhook::SkyhookController;

trackvehicle_fmi2::fmi2_exports!(SkyhookController);
