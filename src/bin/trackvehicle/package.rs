//! `trackvehicle package`: an FMU's .fmu archive (the zip crate; no Python, no zip tool):
//! modelDescription.xml generated from the model's variable table, the shared library as
//! binaries/linux64/<identifier>.so and the static content of its template directory.
//!
//! The archive is reproducible: entries sorted by path, every time stamp 1980-01-01 (the zip
//! format's epoch), so the same build gives the same bytes.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use trackvehicle::catalogue::Entry;
use trackvehicle::configured::{ConfiguredVehicle, CONFIGURATION_FILE};
use trackvehicle::description::model_description;
use trackvehicle::fmu::FmuModel;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Every regular file below `dir`, as (path inside the archive, path on disk), sorted.
fn files_below(dir: &Path) -> std::io::Result<Vec<(String, PathBuf)>> {
    let mut out = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d)? {
            let path = entry?.path();
            if path.is_dir() {
                pending.push(path);
            } else {
                let inside = path.strip_prefix(dir).expect("below dir");
                let name = inside
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect::<Vec<_>>()
                    .join("/");
                out.push((name, path));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// The file name of TrackVehicleTrain's shared library, the binary of every exported
/// configuration (crates/fmus/train-vehicle).
pub const CONFIGURED_LIBRARY: &str = "libtrack_vehicle_train.so";

/// Writes `entry`'s FMU to `out`: its generated model description, `binary` and its template
/// (relative paths are taken from `root`, the repository).
pub fn write_fmu(entry: &Entry, root: &Path, binary: &Path, out: &Path) -> Result<(), String> {
    let description =
        (entry.model_description)().map_err(|e| format!("{}: {e}", entry.identifier))?;
    let members = vec![("modelDescription.xml".to_string(), description.into_bytes())];
    write_archive(
        members,
        entry.identifier,
        binary,
        &root.join(entry.template),
        out,
    )
}

/// Writes the FMU of a configured vehicle to `out`: its model description, `binary` (the
/// TrackVehicleTrain library), the configuration `text` as resources/configuration.json and
/// the shared documentation (embedded: the command works from any directory).
pub fn write_configured(
    model: &ConfiguredVehicle,
    text: &str,
    binary: &Path,
    out: &Path,
) -> Result<(), String> {
    let members = vec![
        (
            "modelDescription.xml".to_string(),
            model_description(model).into_bytes(),
        ),
        (
            format!("resources/{CONFIGURATION_FILE}"),
            text.as_bytes().to_vec(),
        ),
        (
            "documentation/index.html".to_string(),
            include_bytes!(
                "../../../crates/fmus/train-vehicle/fmu-template/documentation/index.html"
            )
            .to_vec(),
        ),
    ];
    write_archive(
        members,
        <ConfiguredVehicle as FmuModel>::INFO.identifier,
        binary,
        Path::new(""),
        out,
    )
}

/// Writes the archive: `members`, `binary` as binaries/linux64/<identifier>.so and the files
/// below `template` (none if it is empty), sorted by path.
fn write_archive(
    mut members: Vec<(String, Vec<u8>)>,
    identifier: &str,
    binary: &Path,
    template: &Path,
    out: &Path,
) -> Result<(), String> {
    let io = |what: &str, e: &dyn std::fmt::Display| format!("{what}: {e}");
    let library = std::fs::read(binary).map_err(|e| io(&binary.display().to_string(), &e))?;
    members.push((format!("binaries/linux64/{identifier}.so"), library));
    if !template.as_os_str().is_empty() {
        for (name, path) in
            files_below(template).map_err(|e| io(&template.display().to_string(), &e))?
        {
            let bytes = std::fs::read(&path).map_err(|e| io(&path.display().to_string(), &e))?;
            members.push((name, bytes));
        }
    }
    members.sort_by(|a, b| a.0.cmp(&b.0));

    let file = File::create(out).map_err(|e| io(&out.display().to_string(), &e))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in &members {
        zip.start_file(name.as_str(), options)
            .and_then(|()| zip.write_all(bytes).map_err(Into::into))
            .map_err(|e| io(name, &e))?;
    }
    zip.finish()
        .map_err(|e| io(&out.display().to_string(), &e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    /// A packaged FMU holds exactly the model description (the committed one), the binary
    /// under the identifier's name and the template's files, and packaging twice gives the
    /// same bytes.
    #[test]
    fn package_holds_description_binary_and_template_reproducibly() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = std::env::temp_dir().join(format!("tv-package-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let binary = dir.join("lib.so");
        std::fs::write(&binary, b"not really a library").unwrap();
        for entry in trackvehicle::catalogue::ENTRIES {
            let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
            write_fmu(entry, root, &binary, &a).unwrap();
            write_fmu(entry, root, &binary, &b).unwrap();
            assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());

            let mut zip = zip::ZipArchive::new(File::open(&a).unwrap()).unwrap();
            let mut names: Vec<String> =
                zip.file_names().map(|n| n.unwrap().into_owned()).collect();
            names.sort();
            let so = format!("binaries/linux64/{}.so", entry.identifier);
            assert!(
                names.contains(&"modelDescription.xml".to_string()),
                "{names:?}"
            );
            assert!(names.contains(&so), "{names:?}");
            assert!(
                names.contains(&"documentation/index.html".to_string()),
                "{names:?}"
            );
            assert_eq!(
                names.len(),
                2 + files_below(&root.join(entry.template)).unwrap().len()
            );

            let mut xml = String::new();
            zip.by_name("modelDescription.xml")
                .unwrap()
                .read_to_string(&mut xml)
                .unwrap();
            let committed = std::fs::read_to_string(root.join(entry.description_path)).unwrap();
            assert_eq!(xml, committed, "{}", entry.identifier);
            let mut lib = Vec::new();
            zip.by_name(&so).unwrap().read_to_end(&mut lib).unwrap();
            assert_eq!(lib, b"not really a library");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An exported configuration's FMU holds its generated description (named after the
    /// configuration's parts), the configuration verbatim in resources/, the binary under
    /// TrackVehicleTrain's name and the documentation, reproducibly.
    #[test]
    fn an_exported_configuration_holds_its_description_resources_and_binary() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let dir = std::env::temp_dir().join(format!("tv-export-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let binary = dir.join("lib.so");
        std::fs::write(&binary, b"one binary for every configuration").unwrap();
        let text = std::fs::read_to_string(root.join("configs/coach.json")).unwrap();
        let model = ConfiguredVehicle::from_text(&text).unwrap();
        let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
        write_configured(&model, &text, &binary, &a).unwrap();
        write_configured(&model, &text, &binary, &b).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        let mut zip = zip::ZipArchive::new(File::open(&a).unwrap()).unwrap();
        let mut names: Vec<String> = zip.file_names().map(|n| n.unwrap().into_owned()).collect();
        names.sort();
        assert_eq!(
            names,
            [
                "binaries/linux64/TrackVehicleTrain.so",
                "documentation/index.html",
                "modelDescription.xml",
                "resources/configuration.json"
            ]
        );
        let read = |zip: &mut zip::ZipArchive<File>, name: &str| {
            let mut s = String::new();
            zip.by_name(name).unwrap().read_to_string(&mut s).unwrap();
            s
        };
        assert_eq!(read(&mut zip, "resources/configuration.json"), text);
        let xml = read(&mut zip, "modelDescription.xml");
        for needle in [
            "modelName=\"coach\"",
            "modelIdentifier=\"TrackVehicleTrain\"",
            "name=\"coach.bogie1.z\"",
            "name=\"coach.wheelset3.Z\"",
            "name=\"contact4.F\"",
            "name=\"coach.secondary1.stiffness\"",
        ] {
            assert!(xml.contains(needle), "{needle}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
