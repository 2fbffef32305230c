//! The `trackvehicle` command line, run as a user runs it.

mod common;

use std::process::Command;

use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_trackvehicle"))
}

/// A shipped configuration's path.
fn shipped(name: &str) -> String {
    format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

/// The JSON a successful command prints.
fn json(args: &[&str]) -> serde_json::Value {
    let out = bin().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("trackvehicle-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn modes_json_has_the_documented_keys() {
    let out = bin().args(["modes", "--json"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let v_cr = v["critical_velocity"].as_f64().unwrap();
    assert!((v_cr - Params::default().critical_velocity()).abs() < 1e-9);
    let freqs = v["frequencies"].as_array().unwrap();
    assert_eq!(freqs.len(), 8);
    for f in freqs {
        for key in ["re", "im", "hz", "damping_ratio"] {
            assert!(f[key].is_f64(), "{key}");
        }
        assert_eq!(f["kind"], "vehicle");
        let hz = f["im"].as_f64().unwrap().abs() / (2.0 * std::f64::consts::PI);
        assert!((f["hz"].as_f64().unwrap() - hz).abs() < 1e-12);
    }
    for key in ["contact_force", "rail_deflection", "wheelset", "carbody"] {
        assert_eq!(v["static"][key].as_array().unwrap().len(), 2, "{key}");
    }
}

#[test]
fn modes_text_lists_every_frequency_and_the_statics() {
    let params = temp("fast.json", r#"{"v": 450}"#);
    let out = bin()
        .args(["modes", "--params"])
        .arg(&params)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("critical velocity"));
    let kinds: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.split_whitespace().count() == 5 && l.split_whitespace().all(|w| !w.contains('['))
        })
        .filter_map(|l| l.split_whitespace().last())
        .collect();
    assert_eq!(kinds.iter().filter(|k| **k == "track").count(), 4, "{text}");
    assert_eq!(
        kinds.iter().filter(|k| **k == "vehicle").count(),
        8,
        "{text}"
    );
    assert!(text.contains("contact force [N]"));
}

#[test]
fn simulate_writes_the_closed_form_with_the_output_names() {
    let init = temp("init.json", r#"{"z1": 0.01, "Z2_dot": -0.05}"#);
    let csv = std::env::temp_dir().join(format!("trackvehicle-cli-{}-out.csv", std::process::id()));
    let out = bin()
        .args(["simulate", "--t-end", "0.5", "--dt", "0.001", "--initial"])
        .arg(&init)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time");
    let names: Vec<&str> = Channel::ALL.iter().map(|c| c.name()).collect();
    assert_eq!(&header[1..], &names[..]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 501);
    let r = FreeResponse::new(
        &Params::default(),
        &InitialOffsets {
            z1: 0.01,
            wheelset_z2_dot: -0.05,
            ..Default::default()
        },
    )
    .unwrap();
    for row in [&rows[0], &rows[123], &rows[500]] {
        let o = r.outputs(&r.state_at(row[0]));
        for (j, c) in Channel::ALL.iter().enumerate() {
            let (got, want) = (row[j + 1], o.get(*c));
            // The CSV holds 17 significant digits; stepping and direct evaluation agree to 1e-12
            // of each channel's largest value over the run (accelerations pass through zero).
            let scale = rows.iter().map(|r| r[j + 1].abs()).fold(1e-9, f64::max);
            assert!(
                (got - want).abs() <= 1e-11 * scale,
                "{} t={}: {got} vs {want}",
                c.name(),
                row[0]
            );
        }
    }
}

#[test]
fn errors_name_the_problem_and_exit_non_zero() {
    // (arguments, parameter file written and appended, exit code, text the message contains)
    type Case<'a> = (&'a [&'a str], Option<(&'a str, &'a str)>, i32, &'a str);
    let cases: [Case; 5] = [
        (
            &["modes", "--params"],
            Some(("neg.json", r#"{"vehicle": {"m1": -3}}"#)),
            1,
            "vehicle.m1",
        ),
        (
            &["modes", "--params"],
            Some(("typo.json", r#"{"track": {"EI": 1}}"#)),
            1,
            "unknown field",
        ),
        (&["simulate", "--t-end", "1", "--dt", "0"], None, 2, "--dt"),
        (
            &["simulate", "--t-end", "1", "--dt", "0.01"],
            None,
            2,
            "--csv",
        ),
        (
            &["frobnicate"],
            None,
            2,
            "unrecognized subcommand 'frobnicate'",
        ),
    ];
    for (args, file, code, needle) in cases {
        let mut cmd = bin();
        cmd.args(args);
        if let Some((name, text)) = file {
            cmd.arg(temp(name, text));
        }
        let out = cmd.output().unwrap();
        assert_eq!(out.status.code(), Some(code), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn model_description_and_variables_name_the_model_or_say_which_exist() {
    for (model, identifier) in [
        (None, "TrackVehicle"),
        (Some("TrackIrregularity"), "TrackIrregularity"),
        (Some("SkyhookController"), "SkyhookController"),
    ] {
        for command in ["model-description", "variables"] {
            let mut c = bin();
            c.arg(command);
            if let Some(m) = model {
                c.arg(m);
            }
            let out = c.output().unwrap();
            assert!(out.status.success(), "{command} {model:?}");
            let text = String::from_utf8_lossy(&out.stdout);
            let mark = if command == "variables" {
                format!("# Variables of {identifier}.fmu")
            } else {
                format!("modelIdentifier=\"{identifier}\"")
            };
            assert!(text.contains(&mark), "{command} {model:?}");
        }
    }
    let out = bin().args(["model-description", "Tram"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("invalid value 'Tram'") && err.contains("SkyhookController"),
        "{err}"
    );
}

#[test]
fn frf_writes_log_spaced_exact_and_model_columns() {
    let csv = temp("frf.csv", "");
    let out = bin()
        .args([
            "frf",
            "--input",
            "irregularity1.r",
            "--output",
            "contact1.F",
            "--f-min",
            "1",
            "--f-max",
            "100",
            "--points",
            "3",
            "--model",
            "--csv",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("f_hz,exact_re,exact_im,model_re,model_im")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for (row, f) in rows.iter().zip([1.0, 10.0, 100.0]) {
        assert!((row[0] - f).abs() < 1e-12 * f);
        let (e, m) = ((row[1], row[2]), (row[3], row[4]));
        let mag = (e.0 * e.0 + e.1 * e.1).sqrt();
        let diff = ((e.0 - m.0).powi(2) + (e.1 - m.1).powi(2)).sqrt();
        assert!(diff < 0.01 * mag, "{f} Hz: {e:?} vs {m:?}");
    }
    let bad = bin()
        .args([
            "frf",
            "--input",
            "nope",
            "--output",
            "contact1.F",
            "--f-min",
            "1",
            "--f-max",
            "2",
            "--points",
            "2",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("--input nope: not an input") && err.contains("actuator1.F"),
        "{err}"
    );
}

/// `--config` (issue 10's interface): the paper's wagon from configs/wagon.json gives today's
/// output to the byte, for modes, simulate and frf; the track and speed still come from
/// --params; any other configuration simulates its free response and gives its frequency
/// responses under its own names; a vehicle given twice, an invalid configuration and an input
/// the configuration does not have are refused with what to change.
#[test]
fn config_gives_the_wagon_and_the_free_response_of_others() {
    let repo = env!("CARGO_MANIFEST_DIR");
    let wagon = format!("{repo}/configs/wagon.json");
    let run = |args: &[&str]| bin().args(args).output().unwrap();
    let same = |args: &[&str]| {
        let plain = run(args);
        let mut with = args.to_vec();
        with.extend(["--config", wagon.as_str()]);
        let config = run(&with);
        assert!(
            plain.status.success() && config.status.success(),
            "{args:?}"
        );
        assert_eq!(plain.stdout, config.stdout, "{args:?}");
    };
    let fast = temp("fast-track.json", r#"{"v": 90, "track": {"s": 1e8}}"#);
    let fast = fast.to_str().unwrap();
    same(&["modes", "--json"]);
    same(&["modes", "--json", "--params", fast]);
    same(&[
        "frf",
        "--input",
        "irregularity1.r",
        "--output",
        "contact1.F",
        "--f-min",
        "1",
        "--f-max",
        "100",
        "--points",
        "5",
    ]);
    let csv = |name: &str| {
        std::env::temp_dir()
            .join(format!("trackvehicle-cli-{}-{name}", std::process::id()))
            .to_str()
            .unwrap()
            .to_string()
    };
    let (a, b) = (csv("plain.csv"), csv("config.csv"));
    let offsets = temp("offsets.json", r#"{"z1": 0.01}"#);
    let offsets = offsets.to_str().unwrap();
    let sim = [
        "simulate",
        "--t-end",
        "0.05",
        "--dt",
        "0.001",
        "--initial",
        offsets,
        "--csv",
    ];
    assert!(run(&[&sim[..], &[a.as_str()]].concat()).status.success());
    assert!(
        run(&[&sim[..], &[b.as_str(), "--config", wagon.as_str()]].concat())
            .status
            .success()
    );
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let refused = |args: &[&str], needles: &[&str]| {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: {err}");
        }
    };
    // Other configurations: the free response (every channel of the configuration) and the
    // forced response under the configuration's names.
    let coach = format!("{repo}/configs/coach.json");
    assert!(
        run(&["simulate", "--config", &coach, "--t-end", "0.1", "--dt", "0.01", "--csv", &a,])
            .status
            .success()
    );
    let header = std::fs::read_to_string(&a).unwrap();
    let header = header.lines().next().unwrap();
    for name in [
        "time",
        "coach.bogie1.z",
        "coach.wheelset3.Z_dot",
        "contact4.F",
    ] {
        assert!(header.split(',').any(|h| h == name), "{name} in {header}");
    }
    let coach_frf = temp("coach-frf.csv", "");
    let out = run(&[
        "frf",
        "--config",
        &coach,
        "--input",
        "coach.bogie2.M",
        "--output",
        "contact1.F",
        "--f-min",
        "1",
        "--f-max",
        "100",
        "--points",
        "3",
        "--model",
        "--csv",
        coach_frf.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&coach_frf).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("f_hz,exact_re,exact_im,model_re,model_im")
    );
    assert_eq!(text.lines().count(), 4);
    refused(
        &[
            "frf",
            "--config",
            &coach,
            "--input",
            "carbody.F",
            "--output",
            "contact1.F",
            "--f-min",
            "1",
            "--f-max",
            "10",
            "--points",
            "3",
        ],
        &["--input carbody.F", "coach.carbody.F", "irregularity4.r"],
    );
    let twice = temp("twice.json", r#"{"vehicle": {"m": 1e4}}"#);
    refused(
        &[
            "modes",
            "--params",
            twice.to_str().unwrap(),
            "--config",
            &wagon,
        ],
        &["\"vehicle\" is given by the configuration"],
    );
    let text = std::fs::read_to_string(&wagon)
        .unwrap()
        .replace("\"to\": \"wheelset2\"", "\"to\": \"wheelset9\"");
    let bad = temp("bad-wagon.json", &text);
    refused(
        &["modes", "--config", bad.to_str().unwrap()],
        &[
            "vehicles[0].suspensions[1].to",
            "no body or wheelset \"wheelset9\"",
        ],
    );
}

/// `statics` for any configuration: the coach's four wheels each carry a quarter of the
/// carbody, half a bogie and a wheelset (statically determinate: the closed form), as JSON; the
/// wagon's by default equals `modes --json`'s static contact forces.
#[test]
fn statics_gives_every_wheel_of_any_configuration() {
    let v = json(&["statics", "--json", "--config", &shipped("coach")]);
    let wheels = v["wheels"].as_array().unwrap();
    assert_eq!(wheels.len(), 4);
    let expected = 9.81 * (32000.0 / 4.0 + 2615.0 / 2.0 + 1813.0);
    for w in wheels {
        let f = w["contact_force"].as_f64().unwrap();
        assert!((f - expected).abs() < 1e-9 * expected, "{w}");
    }
    assert_eq!(v["elements"].as_array().unwrap().len(), 6);
    let (a, b) = (json(&["statics", "--json"]), json(&["modes", "--json"]));
    for i in 0..2 {
        let (x, y) = (
            a["wheels"][i]["contact_force"].as_f64().unwrap(),
            b["static"]["contact_force"][i].as_f64().unwrap(),
        );
        assert!((x - y).abs() < 1e-9 * y, "{x} vs {y}");
    }
}

/// `modes --rigid-track` for any configuration: the coach's ten modes, its carbody's bounce and
/// pitch first, the wheelsets on their contacts last; the wagon's without --config.
#[test]
fn rigid_track_modes_of_any_configuration() {
    let v = json(&[
        "modes",
        "--rigid-track",
        "--json",
        "--config",
        &shipped("coach"),
    ]);
    let modes = v["rigid_track_modes"].as_array().unwrap();
    assert_eq!(modes.len(), 10);
    assert_eq!(modes[0]["dominant"], "coach.carbody");
    assert!(modes[9]["dominant"].as_str().unwrap().contains("wheelset"));
    let wagon = bin().args(["modes", "--rigid-track"]).output().unwrap();
    assert!(String::from_utf8_lossy(&wagon.stdout).contains("wagon.carbody"));
}

/// `modes --config` for a bogie vehicle: every zero of the search region (the count equals the
/// list), the kind and the body that dominates each, the static part per wheel.
#[test]
fn modes_of_a_bogie_coach() {
    let v = json(&["modes", "--json", "--config", &shipped("coach")]);
    let f = v["frequencies"].as_array().unwrap();
    assert_eq!(v["count"].as_u64().unwrap() as usize, f.len());
    assert_eq!(f.len(), 24);
    let vehicle = f.iter().filter(|m| m["kind"] == "vehicle").count();
    assert_eq!(vehicle, 20);
    let lowest = f
        .iter()
        .min_by(|a, b| {
            a["hz"]
                .as_f64()
                .unwrap()
                .total_cmp(&b["hz"].as_f64().unwrap())
        })
        .unwrap();
    assert_eq!(lowest["dominant"], "coach.carbody");
    assert_eq!(v["static"]["contact_force"].as_array().unwrap().len(), 4);
    assert_eq!(v["static"]["wheelset"].as_array().unwrap().len(), 4);
    // The layout of the wagon's `modes --json`: every top-level key it has.
    let wagon = json(&["modes", "--json"]);
    for key in wagon.as_object().unwrap().keys() {
        assert!(v.get(key).is_some(), "{key}");
    }
}

/// `simulate --geometry FILE` (issue 11's interface): a measured profile of a dipped joint (its
/// three samples) gives the contact forces of the same joint built into the model
/// (geometry.rs), to 1e-9 of their swing; a bogie coach runs over it too; a train of several
/// coaches, which has no forced response yet, is refused saying so.
#[test]
fn simulate_runs_the_wheels_over_a_measured_profile() {
    use trackvehicle::model::forced::stepper::Inputs;
    use trackvehicle::model::forced::{ForcedResponse, Input};
    use trackvehicle::model::geometry::{Profile, WheelPath};
    let joint = 8.0;
    let profile = temp(
        "joint.csv",
        &format!(
            "x,r\n{},0\n{joint},0.0025\n{},0\n",
            joint - 0.5,
            joint + 0.5
        ),
    );
    let out = temp("joint-out.csv", "");
    let status = bin()
        .args(["simulate", "--t-end", "0.4", "--dt", "0.001", "--csv"])
        .arg(&out)
        .arg("--geometry")
        .arg(&profile)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "contact1.F").unwrap();
    let cli: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    let p = Params::default();
    let free = FreeResponse::new(&p, &InitialOffsets::default()).unwrap();
    let forced = ForcedResponse::new(&p, 0.0, false).unwrap();
    let path = WheelPath {
        profile: Profile::dipped_joint("joint", joint, 0.01, 0.5).unwrap(),
        wheel_x: p.oriented_lengths().to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v: p.v,
        ..Default::default()
    };
    let none: Inputs = Inputs::default();
    let mut s = forced.model.quiet();
    let static_force = free.outputs(&free.state_at(0.0)).0[Channel::Contact1F.index()];
    let (mut worst, mut swing) = (0.0f64, 0.0f64);
    for (n, got) in cli.iter().enumerate() {
        let t = n as f64 * 1e-3;
        if n > 0 {
            path.step(&forced.model, &mut s, &none, t - 1e-3, 1e-3)
                .unwrap();
        }
        let u = path.inputs_at(&none, t);
        let f = static_force + forced.model.output(&s, &u, Channel::Contact1F.index());
        worst = worst.max((got - f).abs());
        swing = swing.max((f - static_force).abs());
    }
    assert_eq!(cli.len(), 401);
    assert!(swing > 1e4 && worst < 1e-9 * swing, "{worst} of {swing}");
    let coach = temp("coach-out.csv", "");
    let ok = bin()
        .args([
            "simulate",
            "--config",
            &shipped("coach"),
            "--t-end",
            "0.05",
            "--dt",
            "0.001",
        ])
        .arg("--csv")
        .arg(&coach)
        .arg("--geometry")
        .arg(&profile)
        .status()
        .unwrap();
    assert!(ok.success());
    let refused = bin()
        .args([
            "simulate",
            "--config",
            &shipped("train4"),
            "--t-end",
            "0.01",
            "--dt",
            "0.001",
        ])
        .arg("--csv")
        .arg(&coach)
        .arg("--geometry")
        .arg(&profile)
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success());
    assert!(
        message.contains("--geometry needs the forced response"),
        "{message}"
    );
    let bad = temp("bad.csv", "x,r\n0,0\n0,1e-3\n");
    let refused = bin()
        .args(["simulate", "--t-end", "0.01", "--dt", "0.001", "--csv"])
        .arg(&coach)
        .arg("--geometry")
        .arg(&bad)
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains("line 3") && message.contains("greater"),
        "{message}"
    );
}

/// `simulate --defects FILE`: the FMUs' defect parameters as JSON. A flat on wheelset 1 and an
/// out-of-roundness on wheelset 2 give the contact forces of TrackVehicle.fmu with the same
/// parameters (C API, 1 ms steps) to 1e-9 of their swing; with `--geometry` they add; an unknown
/// key and a value out of range are refused naming them; a coach takes its wheelsets' names.
#[test]
fn simulate_rolls_wheel_defects_given_as_the_fmus_parameters() {
    use trackvehicle::exports::*;
    let set = [
        ("wheelset1.flat.depth", 2e-5),
        ("wheelset1.flat.length", 0.05),
        ("wheelset2.oor.order", 8.0),
        ("wheelset2.oor.amplitude", 1e-5),
    ];
    let json = format!(
        "{{{}}}",
        set.iter()
            .map(|(k, v)| format!("\"{k}\": {v:e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let defects = temp("defects.json", &json);
    let out = temp("defects-out.csv", "");
    let status = bin()
        .args(["simulate", "--t-end", "0.3", "--dt", "0.001", "--csv"])
        .arg(&out)
        .arg("--defects")
        .arg(&defects)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&out).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let cols = ["contact1.F", "contact2.F"].map(|n| header.iter().position(|h| *h == n).unwrap());
    let cli: Vec<[f64; 2]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            cols.map(|c| f[c].parse().unwrap())
        })
        .collect();
    let cb = common::c_api::callbacks();
    let c = common::c_api::with(&cb, &set).expect("valid");
    let (mut worst, mut lo, mut hi) = (0.0f64, f64::MAX, f64::MIN);
    for (n, row) in cli.iter().enumerate() {
        if n > 0 {
            // SAFETY: a live instance.
            let status = unsafe { fmi2DoStep(c, (n - 1) as f64 * 1e-3, 1e-3, 1) };
            assert!(status == 0 || status == 1, "{status}");
        }
        for (i, name) in ["contact1.F", "contact2.F"].iter().enumerate() {
            let fmu = common::c_api::get(c, name);
            worst = worst.max((row[i] - fmu).abs());
            lo = lo.min(row[i]);
            hi = hi.max(row[i]);
        }
    }
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
    println!("contact forces {lo:.0} to {hi:.0} N; CLI against the FMU {worst:.2e} N");
    assert_eq!(cli.len(), 301);
    assert!(
        hi - lo > 1e4 && worst < 1e-9 * (hi - lo),
        "{worst} of {}",
        hi - lo
    );
    // Refusals, by name.
    for (text, what) in [
        (r#"{"wheelset3.flat.depth": 1e-5}"#, "wheelset3.flat.depth"),
        (r#"{"wheelset1.flat.width": 1e-5}"#, "wheelset1.flat.width"),
        (
            r#"{"wheelset1.flat.depth": 1.0}"#,
            "wheelset1.flat.depth = 1",
        ),
    ] {
        let bad = temp("bad-defects.json", text);
        let run = bin()
            .args(["simulate", "--t-end", "0.01", "--dt", "0.001", "--csv"])
            .arg(temp("bad-out.csv", ""))
            .arg("--defects")
            .arg(&bad)
            .output()
            .unwrap();
        let message = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && message.contains(what), "{message}");
    }
    // A configured vehicle names its wheelsets as its FMU does.
    let coach = temp(
        "coach-defects.json",
        r#"{"coach.wheelset3.flat.depth": 2e-5}"#,
    );
    let run = bin()
        .args([
            "simulate",
            "--config",
            &shipped("coach"),
            "--t-end",
            "0.05",
            "--dt",
            "0.001",
            "--csv",
        ])
        .arg(temp("coach-defects-out.csv", ""))
        .arg("--defects")
        .arg(&coach)
        .output()
        .unwrap();
    let message = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{message}");
}

/// A configuration that names its own track runs on it: `modes` and `statics` of the wagon
/// with a three-layer track inside its configuration equal those of the shipped wagon with the
/// same track in a parameter file (and differ from the default track's); a parameter file's
/// own "track" wins over the configuration's.
#[test]
fn a_configuration_runs_on_its_own_track() {
    let track = serde_json::json!({"rho": 7850.0, "foundation": {"type": "three_layer",
        "sp": 2.17e8, "kp": 2.5e5, "ms": 418.0, "sb": 4.59e8, "kb": 1.96e5,
        "mb": 1771.0, "sg": 2.58e8, "kg": 1.04e5}});
    let mut wagon: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shipped("wagon")).unwrap()).unwrap();
    wagon["track"] = track.clone();
    let own = temp("wagon_on_three_layers.json", &wagon.to_string());
    let own = own.to_str().unwrap();
    let file = temp(
        "three_layers.json",
        &serde_json::json!({ "track": track }).to_string(),
    );
    let file = file.to_str().unwrap();
    let default = temp("default_track.json", r#"{"track": {}}"#);
    let default = default.to_str().unwrap();
    for command in ["modes", "statics"] {
        let a = json(&[command, "--json", "--config", own]);
        let b = json(&[
            command,
            "--json",
            "--config",
            &shipped("wagon"),
            "--params",
            file,
        ]);
        let c = json(&[command, "--json", "--config", &shipped("wagon")]);
        let d = json(&[command, "--json", "--config", own, "--params", default]);
        assert_eq!(a, b, "{command}");
        assert_ne!(a, c, "{command}");
        assert_eq!(c, d, "{command}: the file's track wins");
    }
}

/// A reader that closes the pipe early (`trackvehicle modes | head -1`) ends the command
/// quietly: no panic, exit 0 (print! panicked on the broken pipe).
#[test]
fn a_closed_pipe_is_not_a_panic() {
    for args in [
        vec!["modes"],
        vec!["modes", "--config", "CONFIG"],
        vec!["variables"],
    ] {
        let coach = shipped("coach");
        let args: Vec<&str> = args
            .iter()
            .map(|a| if *a == "CONFIG" { coach.as_str() } else { a })
            .collect();
        let mut child = bin()
            .args(&args)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // The read end closed before the command writes.
        drop(child.stdout.take());
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(out.status.success(), "{args:?}: {:?} {stderr}", out.status);
    }
}
