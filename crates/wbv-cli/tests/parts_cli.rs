//! `--vehicle/--seat/--occupant/--mount` on every verb that takes a model (issue 13 point 6):
//! modes, frf, random, equations, simulate and optimize's base model; each swap says what it
//! replaced, on the terminal and in the JSON notes.

mod support;
use support::{json, refused, stderr, stdout, wbv_in as wbv};

const REPLACED_OCCUPANT: &str =
    "Replaced from the command line: the occupant of 'saravanan-half-car' (head, upper_torso, viscera, lower_torso; 60.32 kg) by 'boileau-rakheja-4dof'.";

fn notes(v: &serde_json::Value) -> Vec<String> {
    v["notes"].as_array().map(|a| a.iter().map(|n| n.as_str().unwrap().to_string()).collect()).unwrap_or_default()
}

#[test]
fn modes_takes_an_occupant_and_names_the_new_modes() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["modes", "saravanan-half-car", "--occupant", "boileau-rakheja-4dof", "--json"], d.path()));
    assert_eq!(v["model"], "saravanan-half-car with occupant boileau-rakheja-4dof");
    assert_eq!(notes(&v), [REPLACED_OCCUPANT]);
    let modes = v["modes"].as_array().unwrap();
    let head = modes.iter().find(|m| m["character"] == "occupant head neck").expect("a head mode");
    assert!(head["energy"]["head_neck"].as_f64().unwrap() > 0.8);
    for m in modes {
        let sum: f64 = m["energy"].as_object().unwrap().values().map(|e| e.as_f64().unwrap()).sum();
        assert!((sum - 1.0).abs() < 1e-12, "{sum}");
    }
    // Without a swap there are no notes.
    let plain = json(&wbv(&["modes", "saravanan-half-car", "--json"], d.path()));
    assert!(plain.get("notes").is_none());
    // On the terminal.
    let o = wbv(&["modes", "saravanan-half-car", "--occupant", "boileau-rakheja-4dof"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    for s in [REPLACED_OCCUPANT, "character", "most energy", "occupant head neck", "Kinetic energy per DOF", "rear wheel hop (rear wheel)"] {
        assert!(t.contains(s), "missing {s:?} in\n{t}");
    }
}

#[test]
fn modes_json_names_every_mode_of_the_half_car() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["modes", "saravanan-half-car", "--json"], d.path()));
    let names: Vec<&str> = v["modes"].as_array().unwrap().iter().map(|m| m["character"].as_str().unwrap()).collect();
    assert_eq!(names[..5], ["bounce", "seat", "rear wheel hop (rear wheel)", "front wheel hop (front wheel)", "occupant viscera"]);
    assert!(v["overdamped"][0]["character"].is_string() && v["overdamped"][0]["energy"].is_object());
}

#[test]
fn frf_takes_a_seat_and_says_so() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["frf", "saravanan-half-car", "--seat", "saravanan-seat", "--to", "seat", "--json"], d.path()));
    assert!(notes(&v)[0].starts_with("Replaced from the command line: the seat of 'saravanan-half-car' (seat; 4.537 kg) by 'saravanan-seat'."), "{:?}", notes(&v));
}

#[test]
fn random_takes_an_occupant_and_the_mount() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["random", "saravanan-full-car", "--class", "C", "--occupant", "rigid-occupant", "--mount", "body:0.2,0.3", "--json"], d.path()));
    let n = notes(&v);
    assert!(n.iter().any(|n| n.contains("the occupant of 'saravanan-full-car'") && n.ends_with("by 'rigid-occupant'.")), "{n:?}");
    assert!(n.iter().any(|n| n.contains("the seat's mount of 'saravanan-full-car'") && n.contains("by 'body' at x = 0.2 m, y = 0.3 m")), "{n:?}");
    // A different occupant changes the answer.
    let own = json(&wbv(&["random", "saravanan-full-car", "--class", "C", "--json"], d.path()));
    let z = |v: &serde_json::Value| v["seat_axes"].as_array().unwrap().iter().find(|a| a["axis"] == "z").unwrap()["aw"].as_f64().unwrap();
    assert!((z(&v) - z(&own)).abs() > 1e-6);
    let o = wbv(&["random", "saravanan-full-car", "--class", "C", "--occupant", "rigid-occupant"], d.path());
    assert!(stdout(&o).contains("Note: Replaced from the command line: the occupant"), "{}", stdout(&o));
}

#[test]
fn equations_take_a_vehicle_and_keep_the_springs_apart() {
    let d = tempfile::tempdir().unwrap();
    let o = wbv(&["equations", "saravanan-half-car", "--vehicle", "quarter-car"], d.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert!(t.contains("Note: Replaced from the command line: the vehicle of 'saravanan-half-car' (body, front_wheel, rear_wheel; 2021.55 kg) by 'quarter-car'."), "{t}");
    // Both parts call their spring k_s; printed, each is its link's.
    assert!(t.contains("k_{s,body_wheel}(z_b − z_w)") && t.contains("k_{s,seat_body}(z_b − y5)"), "{t}");
    assert!(!t.contains(" k_s("), "{t}");
    assert!(t.contains("k_{s,seat_body}, C_s = link 'seat-body'"), "{t}");
}

#[test]
fn optimize_takes_parts_for_its_base_model() {
    let d = tempfile::tempdir().unwrap();
    let spec = "model = \"saravanan-half-car\"\n[[scenario]]\nname = \"paper\"\nroad = \"sine\"\n[[variable]]\npath = \"seat-body.k\"\nmin = 1000.0\nmax = 30000.0\nlog = true\n[[objective]]\nmetric = \"seat_aw\"\n[algorithm]\nkind = \"ga\"\npopulation = 8\ngenerations = 2\nseed = 1\n";
    std::fs::write(d.path().join("spec.toml"), spec).unwrap();
    let v = json(&wbv(&["optimize", "spec.toml", "--quiet", "--json", "--occupant", "boileau-rakheja-4dof"], d.path()));
    assert_eq!(notes(&v)[0], REPLACED_OCCUPANT);
    assert!(v["optimised_model"].as_str().unwrap().contains("head_neck"));
}

#[test]
fn simulate_still_takes_parts_from_the_shared_model_options() {
    let d = tempfile::tempdir().unwrap();
    let v = json(&wbv(&["simulate", "saravanan-half-car", "--occupant", "boileau-rakheja-4dof", "--duration", "2", "--json"], d.path()));
    assert!(notes(&v).iter().any(|n| n == REPLACED_OCCUPANT), "{:?}", notes(&v));
}

#[test]
fn an_unknown_part_is_refused_by_every_verb() {
    let d = tempfile::tempdir().unwrap();
    for verb in [
        &["modes", "saravanan-half-car"][..],
        &["equations", "saravanan-half-car"],
        &["random", "saravanan-half-car", "--class", "C"],
        &["frf", "saravanan-half-car", "--to", "seat"],
    ] {
        let mut args = verb.to_vec();
        args.extend(["--occupant", "nope"]);
        refused(&wbv(&args, d.path()), 1, &["occupant part 'nope'", "unknown preset"]);
    }
}

#[test]
fn a_parts_file_swap_names_the_part_it_replaced() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("mine.toml"),
        "[model]\nname = \"mine\"\n[parts]\nvehicle = \"quarter-car\"\nseat = \"saravanan-seat\"\noccupant = \"wan-schimmels-4dof\"\n",
    )
    .unwrap();
    let v = json(&wbv(&["modes", "mine.toml", "--occupant", "rigid-occupant", "--json"], d.path()));
    assert_eq!(notes(&v), ["Replaced from the command line: the occupant 'wan-schimmels-4dof' of parts file mine.toml by 'rigid-occupant'."]);
}
