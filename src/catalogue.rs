//! Every FMU of the workspace, by model identifier, in one place: the command-line tool writes
//! their model descriptions and variables pages and packages them (`trackvehicle fmus` lists
//! them for scripts/build-fmu), the staleness tests check their committed descriptions.

use crate::companions::irregularity::TrackIrregularity;
use crate::companions::skyhook::SkyhookController;
use crate::description::{model_description, variables_markdown};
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
    pub model_description: fn() -> String,
    pub variables_markdown: fn() -> String,
}

/// Every FMU of the crate; the first is the default of the command-line tool.
pub const ENTRIES: &[Entry] = &[
    Entry {
        identifier: "TrackVehicle",
        description_path: "modelDescription/modelDescription.xml",
        crate_dir: ".",
        library: "libtrackvehicle.so",
        template: "fmu-template",
        model_description: model_description::<TrackVehicle>,
        variables_markdown: variables_markdown::<TrackVehicle>,
    },
    Entry {
        identifier: "TrackIrregularity",
        description_path: "modelDescription/TrackIrregularity.xml",
        crate_dir: "crates/fmus/track-irregularity",
        library: "libtrack_irregularity.so",
        template: "crates/fmus/track-irregularity/fmu-template",
        model_description: model_description::<TrackIrregularity>,
        variables_markdown: variables_markdown::<TrackIrregularity>,
    },
    Entry {
        identifier: "SkyhookController",
        description_path: "modelDescription/SkyhookController.xml",
        crate_dir: "crates/fmus/skyhook-controller",
        library: "libskyhook_controller.so",
        template: "crates/fmus/skyhook-controller/fmu-template",
        model_description: model_description::<SkyhookController>,
        variables_markdown: variables_markdown::<SkyhookController>,
    },
];

/// The FMU with identifier `name`.
pub fn find(name: &str) -> Option<&'static Entry> {
    ENTRIES.iter().find(|e| e.identifier == name)
}
