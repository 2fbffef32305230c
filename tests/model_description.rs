//! The committed modelDescription/modelDescription.xml is what the variable table generates.

use trackvehicle::description::{instantiation_token, model_description, variables_markdown};
use trackvehicle::track_vehicle::TrackVehicle;
use trackvehicle::variables;

#[test]
fn committed_model_description_is_up_to_date() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml");
    assert!(
        committed == model_description(&TrackVehicle::default()),
        "modelDescription/modelDescription.xml is out of date: regenerate it with\n  \
         cargo run --bin trackvehicle -- model-description > modelDescription/modelDescription.xml"
    );
}

#[test]
fn every_variable_is_described_once_with_its_value_reference() {
    let xml = model_description(&TrackVehicle::default());
    for (i, v) in variables::reals().enumerate() {
        let tag = format!("name=\"{}\" valueReference=\"{i}\"", v.name);
        assert_eq!(xml.matches(&tag).count(), 1, "{}", v.name);
    }
    assert!(xml.contains("name=\"modes.count\" valueReference=\"0\""));
    assert!(xml.contains(&format!(
        "guid=\"{}\"",
        instantiation_token(&TrackVehicle::default())
    )));
    // Structured names for the mode rows.
    assert!(xml.contains("name=\"mode[8].damping_ratio\""));
}

#[test]
fn docs_variables_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/variables.md");
    let committed = std::fs::read_to_string(path).expect("docs/variables.md");
    assert!(
        committed == variables_markdown(&TrackVehicle::default()),
        "docs/variables.md is out of date: regenerate it with\n  \
         cargo run --bin trackvehicle -- variables > docs/variables.md"
    );
}

/// The companion FMUs: each committed description and variables page is what its table
/// generates (the paths are the catalogue's, as scripts/build-fmu uses them).
#[test]
fn committed_companion_descriptions_and_pages_are_up_to_date() {
    for entry in &trackvehicle::catalogue::ENTRIES[1..] {
        let path = format!("{}/{}", env!("CARGO_MANIFEST_DIR"), entry.description_path);
        let committed = std::fs::read_to_string(&path).expect(entry.description_path);
        assert!(
            committed == (entry.model_description)().unwrap(),
            "{} is out of date: regenerate it with\n  \
             cargo run --bin trackvehicle -- model-description {} > {}",
            entry.description_path,
            entry.identifier,
            entry.description_path
        );
        let page = format!("docs/variables-{}.md", entry.identifier);
        let committed = std::fs::read_to_string(format!("{}/{page}", env!("CARGO_MANIFEST_DIR")))
            .expect("the variables page");
        assert!(
            committed == (entry.variables_markdown)().unwrap(),
            "{page} is out of date: regenerate it with\n  \
             cargo run --bin trackvehicle -- variables {} > {page}",
            entry.identifier
        );
    }
}

#[test]
fn the_catalogue_paths_are_the_models_own() {
    use trackvehicle::fmu::FmuModel;
    let entries = &trackvehicle::catalogue::ENTRIES;
    assert_eq!(entries[0].identifier, TrackVehicle::INFO.identifier);
    assert_eq!(
        entries[1].identifier,
        trackvehicle::companions::irregularity::TrackIrregularity::INFO.identifier
    );
    assert_eq!(
        entries[2].identifier,
        trackvehicle::companions::skyhook::SkyhookController::INFO.identifier
    );
    for e in entries.iter() {
        let xml = (e.model_description)().unwrap();
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", e.identifier)));
    }
}

/// FMI 2.0 section 2.2.8: the linear dependency kinds (constant, fixed, tunable, discrete) say
/// that the unknown is a linear function of the known; a Boolean or Integer unknown (a sign
/// test, a count) cannot be, so its dependencies are "dependent", in every FMU's
/// ModelStructure.
#[test]
fn boolean_and_integer_unknowns_declare_no_linear_dependency() {
    use quick_xml::events::Event;
    for e in trackvehicle::catalogue::ENTRIES {
        let xml = (e.model_description)().unwrap();
        let mut reader = quick_xml::Reader::from_str(&xml);
        // The type of each ScalarVariable, in index order.
        let mut types: Vec<String> = Vec::new();
        let mut in_variable = false;
        let mut unknowns: Vec<(usize, String)> = Vec::new();
        loop {
            match reader.read_event().expect("well-formed XML") {
                Event::Start(t) | Event::Empty(t) => {
                    let name = String::from_utf8_lossy(t.name().as_ref()).into_owned();
                    let attr = |key: &str| {
                        t.attributes()
                            .flatten()
                            .find(|a| a.key.as_ref() == key.as_bytes())
                            .map(|a| String::from_utf8_lossy(&a.value).into_owned())
                    };
                    match name.as_str() {
                        "ScalarVariable" => in_variable = true,
                        "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
                            if in_variable =>
                        {
                            types.push(name.clone());
                            in_variable = false;
                        }
                        "Unknown" => {
                            let index: usize =
                                attr("index").expect("index").parse().expect("an integer");
                            if let Some(kinds) = attr("dependenciesKind") {
                                unknowns.push((index, kinds));
                            }
                        }
                        _ => {}
                    }
                }
                Event::Eof => break,
                _ => {}
            }
        }
        for (index, kinds) in unknowns {
            let ty = &types[index - 1];
            if ty == "Real" {
                continue;
            }
            for k in kinds.split_whitespace() {
                assert_eq!(
                    k, "dependent",
                    "{}: the {ty} unknown with index {index} declares dependenciesKind \"{k}\"",
                    e.identifier
                );
            }
        }
    }
}

#[test]
fn token_changes_with_the_content() {
    let t = instantiation_token(&TrackVehicle::default());
    assert_eq!(t.len(), 38);
    assert!(model_description(&TrackVehicle::default()).contains(&format!("guid=\"{t}\"")));
    assert_ne!(
        trackvehicle::description::token_of_model(&TrackVehicle::default()),
        trackvehicle::description::token_of_model(
            &trackvehicle::companions::skyhook::SkyhookController::default()
        )
    );
}
