//! Roads, the full car and parts from the command line (issue 4): the user's journey and every
//! bad input, each a clear message with exit code 1 and no panic.

mod support;
use std::path::Path;
use support::{fails_with, json, stderr, wbv_in as wbv};

fn dof<'a>(v: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    v["dofs"].as_array().unwrap().iter().find(|d| d["name"] == name).unwrap_or_else(|| panic!("no DOF {name}"))
}

#[test]
fn the_full_car_with_any_occupant_over_a_class_d_field_shows_pitch_and_roll() {
    let d = tempfile::tempdir().unwrap();
    let args = ["simulate", "saravanan-full-car", "--road", "iso8608:D", "--speed", "3", "--tracks", "independent", "--seed", "7", "--duration", "20", "--json"];
    let v = json(&wbv(&args, d.path()));
    assert_eq!(v["road"]["kind"], "iso8608");
    let spec = v["road"]["spec"].as_str().unwrap();
    assert!(spec.starts_with("iso8608:D,") && spec.contains("seed=7") && spec.contains("tracks=independent"), "{spec}");
    assert!(v["road"]["description"].as_str().unwrap().contains("class D"));
    for name in ["body_pitch", "body_roll"] {
        assert!(dof(&v, name)["rms_acceleration"].as_f64().unwrap() > 0.01, "{name} moves");
        assert_eq!(dof(&v, name)["acceleration_unit"], "rad/s²");
    }
    assert!(v["iso2631"]["axes"][0]["aw"].as_f64().unwrap() > 0.0);
    // Same seed, same run.
    let again = json(&wbv(&args, d.path()));
    assert_eq!(v["dofs"], again["dofs"]);
    // Any occupant.
    let mut with = args.to_vec();
    with.extend(["--occupant", "boileau-rakheja-4dof"]);
    let b = json(&wbv(&with, d.path()));
    assert!(b["dofs"].as_array().unwrap().iter().any(|x| x["name"] == "head_neck"));
    assert_ne!(dof(&b, "seat")["rms_acceleration"], dof(&v, "seat")["rms_acceleration"]);
    let mut rigid = args.to_vec();
    rigid.extend(["--occupant", "rigid-occupant"]);
    let r = json(&wbv(&rigid, d.path()));
    assert_eq!(r["dofs"].as_array().unwrap().len(), 8);
}

#[test]
fn the_default_road_is_unchanged_and_every_road_kind_runs() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["simulate", "saravanan-half-car", "--duration", "2", "--json"], d.path()));
    assert_eq!(v["road"]["kind"], "sine");
    assert_eq!(v["road"]["is_wbv_default"], true);
    assert_eq!(v["road"]["amplitude_m"], 0.025);
    assert_eq!(v["road"]["spec"], "sine:amplitude=0.025,wavelength=1,phase=0,right_phase=0");
    for (road, kind) in [
        ("sine:amplitude=0.01,wavelength=2+sine:amplitude=0.005,wavelength=0.5", "sum"),
        ("chirp:amplitude=0.01,from=4,to=0.5,length=8", "chirp"),
        ("bump:height=0.05,length=0.5,at=2", "bump"),
        ("pothole:depth=0.04,length=0.6,at=2,track=left", "pothole"),
        ("step:height=0.03,length=0.2,at=2", "step"),
        ("iso8608:gd=1e-4,w=2.5,n_min=0.05,n_max=2,tracks=exponential,rho=2,width=1.8", "iso8608"),
    ] {
        let v = json(&wbv(&["simulate", "saravanan-full-car", "--road", road, "--duration", "5", "--json"], d.path()));
        assert_eq!(v["road"]["kind"], kind, "{road}");
        assert!(dof(&v, "seat")["rms_acceleration"].as_f64().unwrap() > 0.0, "{road}");
    }
    // A measured profile: 30 m, ramps on the left.
    let csv: String = (0..=300).map(|i| format!("{},{},0\n", i as f64 * 0.1, 0.01 * ((i as f64) * 0.3).sin())).collect();
    std::fs::write(d.path().join("p.csv"), format!("distance,left,right\n{csv}")).unwrap();
    let v = json(&wbv(&["simulate", "saravanan-full-car", "--road", "csv:p.csv", "--speed", "2", "--duration", "10", "--json"], d.path()));
    assert_eq!(v["road"]["kind"], "csv");
    assert!(dof(&v, "body_roll")["rms_acceleration"].as_f64().unwrap() > 0.0);
    // A road file.
    std::fs::write(
        d.path().join("road.toml"),
        "[[profile]]\nkind = \"iso8608\"\nclass = \"C\"\nseed = 3\n\n[[profile]]\nkind = \"bump\"\nheight = 0.05\nlength = 0.5\nat = 4\n",
    )
    .unwrap();
    let v = json(&wbv(&["simulate", "saravanan-half-car", "--road", "road.toml", "--duration", "5", "--json"], d.path()));
    assert_eq!(v["road"]["kind"], "sum");
    // wbv run keeps the half car and takes any road.
    let v = json(&wbv(&["run", "--road", "iso8608:C", "--speed", "3", "--duration", "5", "--out", "out", "--json"], d.path()));
    assert_eq!(v["model"], "saravanan-half-car");
    assert_eq!(v["road"]["kind"], "iso8608");
}

#[test]
fn wbv_road_writes_the_profile_its_psd_and_its_rms() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["road", "iso8608:D", "--tracks", "independent", "--seed", "2", "--out", "r", "--json"], d.path()));
    for f in ["profile.csv", "psd.csv", "psd.svg", "profile.svg", "summary.json"] {
        assert!(d.path().join("r").join(f).is_file(), "{f}");
    }
    let expected = v["iso8608_expected_rms_m"].as_f64().unwrap();
    assert!((expected - 8.0 * 3.806e-3).abs() < 0.01e-3, "class D is 8 × class A: {expected}");
    for t in v["tracks"].as_array().unwrap() {
        let rms = t["rms_height_m"].as_f64().unwrap();
        // 2 km holds only ~22 of the longest (91 m) waves: a realisation is within ~20 %.
        assert!((rms / expected - 1.0).abs() < 0.25, "{}: {rms} m against {expected} m", t["track"]);
    }
    assert_ne!(v["tracks"][0]["rms_height_m"], v["tracks"][1]["rms_height_m"], "independent tracks");
    let svg = std::fs::read_to_string(d.path().join("r/psd.svg")).unwrap();
    assert!(svg.contains("class D") && svg.contains("class H"));
    let csv = std::fs::read_to_string(d.path().join("r/profile.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 40_001);
    let o = wbv(&["road", "bump:height=0.05,length=0.5,at=10", "--out", "b"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("r.m.s. height"));
}

#[test]
fn the_full_car_s_equations_and_the_presets_list() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["equations", "saravanan-full-car"], d.path());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("(12 DOF)") && text.contains("I_yy,body·θ̈_body") && text.contains("I_xx,body·φ̈_body"), "{text}");
    let o = wbv(&["presets"], d.path());
    let text = String::from_utf8_lossy(&o.stdout);
    for (name, kind) in [
        ("saravanan-full-car ", "model"),
        ("saravanan-full-car-vehicle", "vehicle"),
        ("quarter-car", "vehicle"),
        ("saravanan-half-car-vehicle", "vehicle"),
        ("saravanan-seat", "seat"),
        ("wan-schimmels-4dof", "occupant"),
        ("boileau-rakheja-4dof", "occupant"),
        ("rigid-occupant", "occupant"),
    ] {
        let line = text.lines().find(|l| l.starts_with(name)).unwrap_or_else(|| panic!("{name} listed: {text}"));
        assert!(line.contains(kind), "{line}");
    }
    // A parts file of the user's, with parts from files and presets.
    std::fs::write(d.path().join("seat.toml"), wbv_preset("saravanan-seat", d.path()).replace("2943.0", "4000.0")).unwrap();
    std::fs::write(d.path().join("mine.toml"), "[model]\nname = \"mine\"\n[parts]\nvehicle = \"quarter-car\"\nseat = \"seat.toml\"\noccupant = \"wan-schimmels-4dof\"\n")
        .unwrap();
    let v = json(&wbv(&["simulate", "mine.toml", "--duration", "2", "--json"], d.path()));
    assert_eq!(v["dofs"].as_array().unwrap().len(), 7);
}

fn wbv_preset(name: &str, cwd: &Path) -> String {
    String::from_utf8(wbv(&["presets", "show", name], cwd).stdout).unwrap()
}

#[test]
fn bad_roads_and_parts_are_named() {
    let d = tempfile::tempdir().unwrap();
    let sim = |extra: &[&str]| {
        let mut a = vec!["simulate", "saravanan-full-car", "--duration", "2"];
        a.extend_from_slice(extra);
        wbv(&a, d.path())
    };
    fails_with(&sim(&["--road", "iso8608:Q"]), &["unknown ISO 8608 road class 'Q'", "A, B, C, D, E, F, G, H"]);
    fails_with(&sim(&["--road", "bump:height=0.05,length=0.5,at=1,track=middle"]), &["unknown track 'middle'", "left, right, both"]);
    fails_with(&sim(&["--road", "iso8608:D", "--tracks", "sideways"]), &["unknown track relation 'sideways'"]);
    fails_with(&sim(&["--speed", "0"]), &["--speed must be positive", "0 m/s"]);
    fails_with(&sim(&["--road", "iso8608:D", "--speed", "-3"]), &["--speed must be positive", "-3 m/s"]);
    fails_with(&sim(&["--road", "iso8608:D", "--tracks", "exponential"]), &["needs both parameters", "missing rho and width"]);
    fails_with(&sim(&["--road", "iso8608:D,tracks=exponential,rho=2"]), &["missing width"]);
    fails_with(&sim(&["--road", "bump:height=0.05,length=50,at=0", "--speed", "2"]), &["bump at 0 m with length 50 m ends at 50 m, beyond the 4 m"]);
    fails_with(&sim(&["--road", "bumpp:height=0.05"]), &["unknown road kind 'bumpp'", "did you mean 'bump'"]);
    fails_with(&sim(&["--seed", "3"]), &["--tracks and --seed apply to random roads"]);
    // Measured profiles.
    std::fs::write(d.path().join("back.csv"), "distance,left,right\n0,0,0\n1,0,0\n0.5,0,0\n").unwrap();
    fails_with(&sim(&["--road", "csv:back.csv"]), &["back.csv", "line 4", "distance 0.5 m is not greater than the previous row's 1 m"]);
    std::fs::write(d.path().join("short.csv"), "0,0,0\n5,0,0\n").unwrap();
    fails_with(&sim(&["--road", "csv:short.csv", "--speed", "3"]), &["short.csv", "covers 5 m but the run needs 7.91", "v·T = 6 m plus the wheelbase 1.91"]);
    // A contact on no track.
    let model = wbv_preset("saravanan-half-car", d.path()).replacen("name = \"front\"\n", "name = \"front\"\ntrack = \"middle\"\n", 1);
    std::fs::write(d.path().join("m.toml"), model).unwrap();
    fails_with(&wbv(&["simulate", "m.toml", "--duration", "1"], d.path()), &["m.toml, line", "unknown variant `middle`", "left", "right"]);
    // Mounting points.
    fails_with(&sim(&["--mount", "chassis:-0.3,0"]), &["mount body 'chassis' is not a body of vehicle", "body, front_left_wheel"]);
    fails_with(&sim(&["--mount", "body:4,0"]), &["mount point x = 4 m is not on vehicle body 'body'"]);
    std::fs::write(
        d.path().join("p.toml"),
        "[model]\nname = \"p\"\n[parts]\nvehicle = \"quarter-car\"\nseat = \"saravanan-seat\"\noccupant = \"wan-schimmels-4dof\"\nmount = { body = \"wheel_hub\" }\n",
    )
    .unwrap();
    fails_with(&wbv(&["simulate", "p.toml", "--duration", "1"], d.path()), &["p.toml", "mount body 'wheel_hub' is not a body of vehicle 'quarter-car'"]);
    fails_with(&sim(&["--occupant", "no-such-person"]), &["occupant part 'no-such-person'", "unknown preset"]);
    // wbv road: bad input leaves no folder behind.
    fails_with(&wbv(&["road", "iso8608:Z", "--out", "x"], d.path()), &["unknown ISO 8608 road class 'Z'"]);
    fails_with(&wbv(&["road", "bump:height=0.05,length=1,at=10", "--length", "5", "--out", "x"], d.path()), &["beyond the 5 m"]);
    assert!(!d.path().join("x").exists());
}
