//! The command line as a user meets it: the main job, JSON, and every bad input of issue 2.

mod support;
use approx::{assert_abs_diff_eq, relative_eq};
use std::path::Path;
use std::process::Output;
use support::{fails_with, stderr, wbv_in as wbv};

/// No output folder and no temporary leftovers in `dir`.
fn nothing_written(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".wbv-tmp") || n == "out")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

const SINGLE: &str = "[model]\nname = \"one\"\nseat = \"mass\"\n\n[[body]]\nname = \"mass\"\nmass = 10.0\n\n[[contact]]\nname = \"ground\"\n\n[[link]]\nupper = \"mass\"\nlower = \"ground\"\nk = 4000.0\nc = 40.0\n";

fn model_file(dir: &Path, text: &str) -> String {
    let p = dir.join("model.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn simulate_file(text: &str, extra: &[&str]) -> (Output, tempfile::TempDir) {
    let d = tempfile::tempdir().unwrap();
    let f = model_file(d.path(), text);
    let mut args = vec!["simulate", f.as_str(), "--duration", "2", "--out", "out"];
    args.extend_from_slice(extra);
    (wbv(&args, d.path()), d)
}

#[test]
fn run_prints_the_table_beside_table_2_and_writes_its_folder() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["run", "--timeseries"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for s in ["paper Table 2", "head", "rear_wheel", "A(8)", "action value", "cannot be reproduced", "Assumption (wbv)"] {
        assert!(text.contains(s), "missing {s:?} in\n{text}");
    }
    let out = d.path().join("wbv-out");
    for f in ["timeseries.csv", "summary.json", "acceleration_head.svg", "acceleration_seat_zoom.svg"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("time [s],head displacement [m]"), "{header}");
    assert!(header.contains("seat acceleration [m/s²]") && header.contains("rear_tyre force [N]"), "{header}");
    assert_eq!(csv.lines().count(), 120_000 + 1);
    // A second run replaces wbv's own folder; without --timeseries it writes no time series.
    assert!(wbv(&["run"], d.path()).status.success());
    assert!(out.join("summary.json").exists() && !out.join("timeseries.csv").exists());
}

#[test]
fn simulate_json_has_the_documented_fields_in_si_units() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["simulate", "saravanan-half-car", "--duration", "10", "--json"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["model"], "saravanan-half-car");
    assert_eq!(v["duration_s"], 10.0);
    assert_eq!(v["rate_hz"], 1000.0);
    let dofs = v["dofs"].as_array().unwrap();
    assert_eq!(dofs.len(), 8);
    for dof in dofs {
        for k in ["name", "rms_acceleration", "peak_acceleration", "rms_displacement"] {
            assert!(!dof[k].is_null(), "{k}");
        }
        assert!(dof["peak_acceleration"].as_f64().unwrap() >= dof["rms_acceleration"].as_f64().unwrap());
    }
    assert!(v["iso2631"]["axes"][0]["aw"].as_f64().unwrap() > 0.0);
    assert!(v["iso2631"]["exposure"]["hours_to_action_a8"].as_f64().unwrap() > 0.0);
    // no --hours: no day is assumed, so no A(8)
    assert!(v["iso2631"]["exposure"]["a8"].is_null());
}

#[test]
fn set_changes_the_result_and_presets_show_round_trips() {
    let d = tempfile::tempdir().unwrap();
    let soft = wbv(&["simulate", "saravanan-half-car", "--duration", "10", "--json", "--set", "seat-body.k=1500"], d.path());
    let base = wbv(&["simulate", "saravanan-half-car", "--duration", "10", "--json"], d.path());
    let get = |o: &Output| serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()["dofs"][4]["rms_acceleration"].as_f64().unwrap();
    assert_ne!(get(&soft), get(&base));
    let shown = wbv(&["presets", "show", "saravanan-half-car"], d.path());
    let f = model_file(d.path(), &String::from_utf8_lossy(&shown.stdout));
    let from_file = wbv(&["simulate", &f, "--duration", "10", "--json"], d.path());
    assert_eq!(get(&from_file), get(&base));
    let list = wbv(&["presets"], d.path());
    assert!(String::from_utf8_lossy(&list.stdout).contains("saravanan-half-car"));
}

#[test]
fn equations_print_the_paper_form_and_the_matrices() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["equations", "saravanan-half-car", "--matrices"], d.path());
    assert!(o.status.success());
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(t.contains("k_r·u_r(t)"), "{t}");
    assert!(t.contains("K, stiffness matrix (N/m)"), "{t}");
}

#[test]
fn help_on_every_verb_has_an_example() {
    let d = tempfile::tempdir().unwrap();
    // Every verb `wbv --help` lists, and the one sub-verb.
    let help = support::stdout(&wbv(&["--help"], d.path()));
    let listed = &help[help.find("Commands:").expect("a list of verbs")..help.find("Options:").expect("options")];
    let mut verbs: Vec<Vec<&str>> = listed.lines().skip(1).filter_map(|l| l.split_whitespace().next()).filter(|v| *v != "help").map(|v| vec![v]).collect();
    assert!(verbs.len() >= 13, "{listed}");
    verbs.push(vec!["presets", "show"]);
    for verb in verbs {
        let o = wbv(&[verb.as_slice(), &["--help"]].concat(), d.path());
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stdout).contains("Example"), "{verb:?}");
    }
    assert_eq!(wbv(&["simulate"], d.path()).status.code(), Some(2), "missing MODEL is a usage error");
    assert_eq!(wbv(&["simulate", "x", "--no-such-flag"], d.path()).status.code(), Some(2));
    // What a verb needs besides its model, and a malformed operation, are usage errors too.
    for args in [
        &["random", "saravanan-half-car"][..],
        &["frf", "saravanan-half-car"],
        &["exposure"],
        &["exposure", "--op", "0.8"],
        &["exposure", "--vdv", "12.5:30min"],
        &["exposure", "--summary", "ride/summary.json:3"],
    ] {
        let o = wbv(args, d.path());
        support::refused(&o, 2, &[]);
    }
}

#[test]
fn unknown_preset_lists_the_known_ones() {
    let d = tempfile::tempdir().unwrap();
    fails_with(&wbv(&["simulate", "saravanan-half-cat"], d.path()), &["unknown preset 'saravanan-half-cat'", "saravanan-half-car"]);
}

#[test]
fn unreadable_file_is_named() {
    let d = tempfile::tempdir().unwrap();
    fails_with(&wbv(&["simulate", "missing.toml"], d.path()), &["cannot read model file 'missing.toml'"]);
}

#[test]
fn toml_syntax_error_gives_file_line_and_column() {
    let (o, d) = simulate_file("[[body]]\nname = \"a\"\nmass = = 3\n", &[]);
    fails_with(&o, &["model.toml, line 3, column"]);
    nothing_written(d.path());
}

#[test]
fn unknown_field_suggests_the_nearest() {
    let (o, d) = simulate_file(&SINGLE.replace("mass = 10.0", "mas = 10.0"), &[]);
    fails_with(&o, &["unknown field `mas`", "did you mean `mass`?", "line 7"]);
    nothing_written(d.path());
}

#[test]
fn missing_field_is_named() {
    let (o, _d) = simulate_file(&SINGLE.replace("k = 4000.0\n", ""), &[]);
    fails_with(&o, &["missing field `k`"]);
}

#[test]
fn mass_must_be_positive_and_finite() {
    for bad in ["-1.0", "0.0", "nan", "inf"] {
        let (o, d) = simulate_file(&SINGLE.replace("mass = 10.0", &format!("mass = {bad}")), &[]);
        fails_with(&o, &["body 'mass': mass must be positive and finite", "line 6"]);
        nothing_written(d.path());
    }
    let (o, _d) = simulate_file(&SINGLE.replace("mass = 10.0", "mass = 10.0\npitch_inertia = -3.0"), &[]);
    fails_with(&o, &["pitch_inertia must be positive"]);
}

#[test]
fn negative_stiffness_or_damping_is_refused() {
    let (o, _d) = simulate_file(&SINGLE.replace("k = 4000.0", "k = -4000.0"), &[]);
    fails_with(&o, &["link 'mass-ground': k must be finite and not negative, got -4000 N/m"]);
    let (o, _d) = simulate_file(&SINGLE.replace("c = 40.0", "c = -1.0"), &[]);
    fails_with(&o, &["link 'mass-ground': c must be finite and not negative"]);
}

#[test]
fn link_to_unknown_body_or_contact() {
    let (o, _d) = simulate_file(&SINGLE.replace("lower = \"ground\"", "lower = \"grund\""), &[]);
    fails_with(&o, &["lower 'grund' is neither a body nor a contact", "known: mass, ground"]);
    let (o, _d) = simulate_file(&SINGLE.replace("upper = \"mass\"", "upper = \"nobody\""), &[]);
    fails_with(&o, &["upper 'nobody' is not a body"]);
}

#[test]
fn duplicate_names_are_refused() {
    let (o, _d) = simulate_file(&format!("{SINGLE}\n[[body]]\nname = \"mass\"\nmass = 1.0\n"), &[]);
    fails_with(&o, &["body 'mass': the name is used twice"]);
}

#[test]
fn body_without_ground_path_is_named() {
    let text = format!("{SINGLE}\n[[body]]\nname = \"floating\"\nmass = 1.0\n\n[[link]]\nupper = \"floating\"\nlower = \"mass\"\nk = 0.0\nc = 5.0\n");
    let (o, _d) = simulate_file(&text, &[]);
    fails_with(&o, &["body 'floating' has no path through springs to a road contact"]);
    // A rotation with no lever arm: pitch inertia but every link on the centre of gravity.
    let (o, _d) = simulate_file(&SINGLE.replace("mass = 10.0", "mass = 10.0\npitch_inertia = 2.0"), &[]);
    fails_with(&o, &["DOF 'mass_pitch' has no elastic path to the road"]);
}

#[test]
fn duration_and_rate_must_be_positive() {
    let d = tempfile::tempdir().unwrap();
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--duration", "0"], d.path()), &["duration must be positive", "0 s"]);
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--duration", "-5"], d.path()), &["duration must be positive"]);
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--rate", "-1"], d.path()), &["rate must be positive"]);
}

#[test]
fn rate_too_low_for_the_highest_mode_says_the_figure() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["simulate", "saravanan-half-car", "--rate", "200", "--out", "out"], d.path());
    fails_with(&o, &["rate 200 Hz is too low", "highest mode is at 33.4 Hz", "at least 335 Hz"]);
    nothing_written(d.path());
}

#[test]
fn set_to_a_path_that_does_not_exist() {
    let d = tempfile::tempdir().unwrap();
    fails_with(
        &wbv(&["simulate", "saravanan-half-car", "--set", "seat-bdy.k=3000"], d.path()),
        &["--set seat-bdy.k", "no body, link or contact is named 'seat-bdy'", "did you mean 'seat-body'"],
    );
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--set", "seat-body.stiffness=3000"], d.path()), &["has no field 'stiffness'"]);
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--set", "seat-body.k"], d.path()), &["expected PATH=VALUE"]);
    fails_with(&wbv(&["simulate", "saravanan-half-car", "--set", "seat-body.k=-3"], d.path()), &["k must be finite and not negative"]);
}

#[test]
fn output_folder_that_cannot_be_written() {
    let d = tempfile::tempdir().unwrap();
    fails_with(&wbv(&["run", "--out", "no/such/parent/out"], d.path()), &["cannot write output folder 'no/such/parent/out'"]);
    std::fs::write(d.path().join("afile"), "x").unwrap();
    fails_with(&wbv(&["run", "--out", "afile"], d.path()), &["exists and is not a folder"]);
    // Someone else's folder is not overwritten without --force.
    std::fs::create_dir(d.path().join("theirs")).unwrap();
    std::fs::write(d.path().join("theirs/precious.txt"), "keep").unwrap();
    fails_with(&wbv(&["run", "--out", "theirs"], d.path()), &["was not written by wbv", "--force"]);
    assert_eq!(std::fs::read_to_string(d.path().join("theirs/precious.txt")).unwrap(), "keep");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = d.path().join("ro");
        std::fs::create_dir(&ro).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        // root ignores permissions; only assert when the folder really is read-only.
        if std::fs::write(ro.join("probe"), "x").is_err() {
            fails_with(&wbv(&["run", "--out", "ro/out"], d.path()), &["cannot write output folder"]);
        }
    }
}

#[test]
fn steady_response_agrees_with_a_long_time_run() {
    // Two independent routes: the frequency response (no transient) and the exact time
    // stepping over 300 s, whose start-up transient still adds about 0.5 % to the r.m.s.
    let d = tempfile::tempdir().unwrap();
    let json = |extra: &[&str]| {
        let mut args = vec!["simulate", "saravanan-half-car", "--duration", "300", "--json"];
        args.extend_from_slice(extra);
        let o = wbv(&args, d.path());
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let (steady, time) = (json(&["--steady"]), json(&[]));
    assert!(steady["stepper"].as_str().unwrap().starts_with("steady"));
    for i in 0..8 {
        let (a, b) = (steady["dofs"][i]["rms_acceleration"].as_f64().unwrap(), time["dofs"][i]["rms_acceleration"].as_f64().unwrap());
        assert!((a - b).abs() < 0.015 * b, "{}: steady {a} vs time {b}", steady["dofs"][i]["name"]);
    }
    let (a, b) = (steady["iso2631"]["axes"][0]["aw"].as_f64().unwrap(), time["iso2631"]["axes"][0]["aw"].as_f64().unwrap());
    assert!(relative_eq!(a, b, max_relative = 0.015), "seat a_w: steady {a} vs time {b}");
    let crest = steady["iso2631"]["axes"][0]["crest_factor"].as_f64().unwrap();
    assert_abs_diff_eq!(crest, 2f64.sqrt(), epsilon = 1e-12);
    // A one-term sine --road is the same sine as the options: the same steady answer.
    let by_road = json(&["--steady", "--road", "sine:amplitude=0.025,wavelength=1"]);
    assert_eq!(by_road["dofs"], steady["dofs"]);
    // --steady with a random road is refused, naming what it takes; with a folder it is a usage error.
    let o = wbv(&["simulate", "saravanan-half-car", "--steady", "--road", "iso8608:D"], d.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--steady takes a sine road of one term"), "{}", stderr(&o));
    assert_eq!(wbv(&["simulate", "saravanan-half-car", "--steady", "--out", "x"], d.path()).status.code(), Some(2));
}

/// Ctrl-C in a verb that writes a folder (here a 600 s simulation, whose time series take
/// seconds to write): the process ends at once, as killed by the interrupt (so that a shell
/// loop stops too), and neither the folder nor its temporary sibling is left behind. The
/// signal is sent once the temporary folder exists, i.e. mid-run.
#[cfg(unix)]
#[test]
fn ctrl_c_leaves_no_folder_behind() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_wbv"))
        .args(["simulate", "saravanan-half-car", "--duration", "600", "--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let temps = || std::fs::read_dir(dir.path()).unwrap().filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().starts_with(".wbv-tmp-")).count();
    let start = std::time::Instant::now();
    while temps() == 0 {
        assert!(start.elapsed().as_secs() < 60, "no temporary folder appeared");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // SAFETY: signalling a child process we started and still own.
    unsafe {
        libc::kill(child.id() as libc::pid_t, libc::SIGINT);
    }
    let o = child.wait_with_output().unwrap();
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(o.status.signal(), Some(libc::SIGINT), "{:?}: {}", o.status, stderr(&o));
    assert!(stderr(&o).contains("interrupted") && !stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert_eq!(temps(), 0, "a temporary folder was left behind");
    assert!(!out.exists(), "a half-written output folder appeared");
}

/// Without --out the series no output needs are streamed through their r.m.s. and peak, not
/// kept: the summary is the one of the run that keeps them all.
#[test]
fn a_run_without_a_folder_streams_and_reports_the_same_numbers() {
    let d = tempfile::tempdir().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["simulate", "saravanan-full-car", "--road", "iso8608:D", "--speed", "3", "--duration", "20", "--json"];
        args.extend_from_slice(extra);
        let o = wbv(&args, d.path());
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let (streamed, kept) = (run(&[]), run(&["--out", "kept"]));
    for part in ["dofs", "links"] {
        let (a, b) = (streamed[part].as_array().unwrap(), kept[part].as_array().unwrap());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            for (k, v) in x.as_object().unwrap() {
                if let (Some(p), Some(q)) = (v.as_f64(), y[k].as_f64()) {
                    assert!(relative_eq!(p, q, max_relative = 1e-12, epsilon = 1e-300), "{part} {} {k}: {p} vs {q}", x["name"]);
                }
            }
        }
    }
    assert_eq!(streamed["iso2631"]["axes"], kept["iso2631"]["axes"]);
    assert_eq!(streamed["linear_validity"], kept["linear_validity"]);
}

/// The model files the README shows (its section "Model files") load and run as printed.
#[test]
fn the_readme_model_files_load() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let section = &readme[readme.find("## Model files").expect("the section")..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |i| i + 3)];
    let blocks: Vec<&str> = section.split("```toml\n").skip(1).map(|b| &b[..b.find("```").expect("a closed block")]).collect();
    assert_eq!(blocks.len(), 2, "a flat model and a parts file");
    for text in blocks {
        let d = tempfile::tempdir().unwrap();
        let f = model_file(d.path(), text);
        let o = wbv(&["modes", &f, "--json"], d.path());
        assert!(o.status.success(), "{text}\n{}", stderr(&o));
    }
}

/// A body whose pitch no link restrains (one tyre at its centre) is refused when the file is
/// read, naming the file and the body's line, not only "model".
#[test]
fn an_unrestrained_freedom_names_the_file_and_line() {
    let d = tempfile::tempdir().unwrap();
    let text = "[model]\nname = \"tipsy\"\n\n[[body]]\nname = \"body\"\nmass = 400.0\npitch_inertia = 500.0\n\n[[contact]]\nname = \"front\"\n\n[[link]]\nupper = \"body\"\nlower = \"front\"\nk = 1.8e5\n";
    let f = model_file(d.path(), text);
    for verb in ["modes", "statics", "simulate"] {
        let o = wbv(&[verb, &f], d.path());
        fails_with(&o, &["model.toml, line 5:", "the pitch of body 'body' is restrained by no link"]);
    }
    // Both tyres under one point of the body: it pitches about that point and carries its
    // seat (behind it, so the seat moves more than the body's angle in radians). The body is
    // blamed, not the seat, with the point.
    let text = "[model]\nname = \"same-point\"\nseat = \"seat\"\n\n[[body]]\nname = \"body\"\nmass = 400.0\npitch_inertia = 500.0\n\n\
                [[body]]\nname = \"seat\"\nmass = 5.0\n\n[[contact]]\nname = \"front\"\n\n[[contact]]\nname = \"rear\"\nx = -1.3\n\n\
                [[link]]\nupper = \"seat\"\nlower = \"body\"\nlower_at = { x = -1.5 }\nk = 3000.0\n\n\
                [[link]]\nupper = \"body\"\nlower = \"front\"\nupper_at = { x = 0.8 }\nk = 1.8e5\n\n\
                [[link]]\nupper = \"body\"\nlower = \"rear\"\nupper_at = { x = 0.8 }\nk = 1.8e5\n";
    let f = model_file(d.path(), text);
    fails_with(&wbv(&["modes", &f], d.path()), &["model.toml, line 6:", "the pitch of body 'body' about x = 0.800 m is restrained by no link"]);
}
