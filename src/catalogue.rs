//! Every FMU of the workspace, by model identifier, in one place: the command-line tool writes
//! their model descriptions and variables pages and packages them (`trackvehicle fmus` lists
//! them for scripts/build-fmu), the staleness tests check their committed descriptions.

use crate::companions::irregularity::TrackIrregularity;
use crate::companions::skyhook::SkyhookController;
use crate::description::{model_description, variables_markdown};
use crate::fmu::{FmuError, FmuModel};
use crate::track_vehicle::TrackVehicle;

/// One FMU: its identifier, committed modelDescription.xml path, and generators.
pub struct Entry {
    pub identifier: &'static str,
    /// Where the generated modelDescription.xml is committed (relative to the repository).
    pub description_path: &'static str,
    /// The cdylib crate that exports it (its crate directory, relative to the repository).
    pub crate_dir: &'static str,
    /// The file name of that crate's shared library (in target/<profile>/).
    pub library: &'static str,
    /// Its static content (documentation/, ...), relative to the repository.
    pub template: &'static str,
    /// Its modelDescription.xml (of the instance fmi2Instantiate builds without resources).
    pub model_description: fn() -> Result<String, FmuError>,
    /// Its variables page (docs/variables*.md).
    pub variables_markdown: fn() -> Result<String, FmuError>,
}

/// modelDescription.xml of `M` as instantiated without resources: every model of the catalogue
/// has one definition and needs nothing from its resources directory.
fn description_of<M: FmuModel>() -> Result<String, FmuError> {
    M::instantiate(None).map(|m| model_description(&m))
}

/// The variables page of `M` as instantiated without resources.
fn variables_of<M: FmuModel>() -> Result<String, FmuError> {
    M::instantiate(None).map(|m| variables_markdown(&m))
}

/// Every FMU of the crate; the first is the default of the command-line tool.
pub const ENTRIES: &[Entry] = &[
    Entry {
        identifier: "TrackVehicle",
        description_path: "modelDescription/modelDescription.xml",
        crate_dir: ".",
        library: "libtrackvehicle.so",
        template: "fmu-template",
        model_description: description_of::<TrackVehicle>,
        variables_markdown: variables_of::<TrackVehicle>,
    },
    Entry {
        identifier: "TrackIrregularity",
        description_path: "modelDescription/TrackIrregularity.xml",
        crate_dir: "crates/fmus/track-irregularity",
        library: "libtrack_irregularity.so",
        template: "crates/fmus/track-irregularity/fmu-template",
        model_description: description_of::<TrackIrregularity>,
        variables_markdown: variables_of::<TrackIrregularity>,
    },
    Entry {
        identifier: "SkyhookController",
        description_path: "modelDescription/SkyhookController.xml",
        crate_dir: "crates/fmus/skyhook-controller",
        library: "libskyhook_controller.so",
        template: "crates/fmus/skyhook-controller/fmu-template",
        model_description: description_of::<SkyhookController>,
        variables_markdown: variables_of::<SkyhookController>,
    },
];

/// The FMU with identifier `name`.
pub fn find(name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.identifier == name)
}
