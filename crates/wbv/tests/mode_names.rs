//! Modes named by their character from where their energy lies (issue 13 point 5): kinetic
//! energy fractions per DOF with the mass matrix (never metres against radians), strain energy
//! fractions per link, and the names a hand look at the shapes gives.

use wbv::freq::modes::{energy_fractions, modal_analysis, mode_name, strain_fractions};
use wbv::freq::C64;
use wbv::{presets, LinearSystem, Model};

struct Named {
    frequency_hz: f64,
    name: String,
    /// (DOF, kinetic energy fraction).
    energy: Vec<(String, f64)>,
}

fn named(m: &Model) -> Vec<Named> {
    let sys = LinearSystem::assemble(m).unwrap();
    let an = modal_analysis(&sys).unwrap();
    an.modes
        .iter()
        .map(|md| Named {
            frequency_hz: md.frequency_hz,
            name: mode_name(m, &sys, &md.shape),
            energy: md.shape.iter().map(|s| (s.dof.clone(), s.energy_fraction)).collect(),
        })
        .collect()
}

fn energy_of(n: &Named, dof: &str) -> f64 {
    n.energy.iter().find(|(d, _)| d == dof).map(|(_, e)| *e).unwrap()
}

fn preset(name: &str) -> Model {
    presets::load(name, &[]).unwrap()
}

#[test]
fn energy_fractions_sum_to_one_in_every_mode_of_every_preset() {
    for p in ["saravanan-half-car", "saravanan-full-car", "quarter-car", "wan-schimmels-4dof", "full-car-boileau-rakheja"] {
        let m = preset(p);
        let sys = LinearSystem::assemble(&m).unwrap();
        let an = modal_analysis(&sys).unwrap();
        for md in &an.modes {
            let sum: f64 = md.shape.iter().map(|s| s.energy_fraction).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{p} at {} Hz: kinetic fractions sum to {sum}", md.frequency_hz);
            assert!(md.shape.iter().all(|s| s.energy_fraction >= -1e-12), "{p}: a negative fraction");
            let q: Vec<C64> = md.shape.iter().map(|s| C64::from_polar(s.amplitude, s.phase_deg.to_radians())).collect();
            let strain: f64 = strain_fractions(&sys, &q).iter().sum();
            assert!((strain - 1.0).abs() < 1e-12, "{p}: strain fractions sum to {strain}");
        }
        for r in &an.overdamped {
            let sum: f64 = r.shape.iter().map(|s| s.energy_fraction).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{p}: overdamped root's fractions sum to {sum}");
        }
    }
}

/// The half car as a hand look at its shapes names it: the body's bounce (body 0.39 of the head's
/// amplitude but 1794 kg against the occupant's 60 kg), the occupant riding the seat suspension,
/// the two wheel hops, and the occupant's own modes.
#[test]
fn half_car_modes_get_their_hand_names() {
    let modes = named(&preset("saravanan-half-car"));
    let names: Vec<&str> = modes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "bounce",
            "seat",
            "rear wheel hop (rear wheel)",
            "front wheel hop (front wheel)",
            "occupant viscera",
            "occupant upper torso, head, lower torso",
            "occupant head, upper torso"
        ]
    );
    // Bounce: most of the energy in the body (hand: 1794·0.388² / (1794·0.388² + ≈60·1²) ≈ 0.8).
    assert!(energy_of(&modes[0], "body") > 0.7, "{}", energy_of(&modes[0], "body"));
    // The wheel hops: > 80 % of the energy in one unsprung mass, the rear (softer suspension,
    // heavier wheel) below the front.
    for (n, wheel) in [(&modes[2], "rear_wheel"), (&modes[3], "front_wheel")] {
        assert!(energy_of(n, wheel) > 0.8, "{}: {wheel} holds {}", n.name, energy_of(n, wheel));
    }
    assert!((modes[2].frequency_hz - 4.64).abs() < 0.01 && (modes[3].frequency_hz - 7.01).abs() < 0.01);
    // Viscera: the light viscera on its soft springs alone.
    assert!(energy_of(&modes[4], "viscera") > 0.9);
}

/// The full car: roll is almost all body roll (the occupant sits on the centre line), and each
/// axle has an in-phase hop and an antiphase tramp of its two wheels.
#[test]
fn full_car_has_roll_axle_hop_and_axle_tramp() {
    let modes = named(&preset("saravanan-full-car"));
    let roll: Vec<&Named> = modes.iter().filter(|n| n.name == "roll").collect();
    assert_eq!(roll.len(), 1);
    assert!(energy_of(roll[0], "body_roll") > 0.95);
    for end in ["front", "rear"] {
        let hop = format!("{end} axle hop ({end} left wheel, {end} right wheel)");
        let tramp = format!("{end} axle tramp ({end} left wheel, {end} right wheel)");
        for want in [&hop, &tramp] {
            let n = modes.iter().find(|n| &n.name == want).unwrap_or_else(|| panic!("no mode named '{want}'"));
            let wheels = energy_of(n, &format!("{end}_left_wheel")) + energy_of(n, &format!("{end}_right_wheel"));
            assert!(wheels > 0.9, "{want}: wheels hold {wheels}");
        }
    }
    assert!(modes.iter().any(|n| n.name.starts_with("pitch")) && modes.iter().any(|n| n.name.starts_with("bounce")));
}

const QUARTER: &str = r#"
[[body]]
name = "body"
mass = 400.0
[[body]]
name = "wheel"
mass = 40.0
[[contact]]
name = "road"
x = 0.0
[[link]]
name = "suspension"
upper = "body"
lower = "wheel"
k = 20000.0
[[link]]
name = "tyre"
upper = "wheel"
lower = "road"
k = 180000.0
"#;

/// An undamped two-mass quarter car against the closed form: ω² from the 2×2 eigenproblem, the
/// wheel/body amplitude ratio r = (k_s − ω² m_b)/k_s, the body's energy fraction
/// m_b / (m_b + m_w r²); named bounce and wheel hop.
#[test]
fn quarter_car_energy_and_names_match_the_closed_form() {
    let m = wbv::model::parse_model(&wbv::model::ModelSource { name: "quarter".into(), text: QUARTER.into() }, &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let an = modal_analysis(&sys).unwrap();
    let (mb, mw, ks, kt) = (400.0f64, 40.0f64, 20000.0f64, 180000.0f64);
    // det([ks − ω²mb, −ks; −ks, ks + kt − ω²mw]) = 0.
    let (a, b, c) = (mb * mw, -(ks * mw + (ks + kt) * mb), ks * kt);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    assert_eq!(an.modes.len(), 2);
    for (md, w2) in an.modes.iter().zip(w2) {
        assert!((md.frequency_hz - w2.sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-9 * md.frequency_hz);
        let r = (ks - w2 * mb) / ks;
        let body = mb / (mb + mw * r * r);
        assert!((md.shape[0].energy_fraction - body).abs() < 1e-9, "{} vs {body}", md.shape[0].energy_fraction);
        assert!((md.shape[1].energy_fraction - (1.0 - body)).abs() < 1e-9);
    }
    let names: Vec<String> = an.modes.iter().map(|md| mode_name(&m, &sys, &md.shape)).collect();
    assert_eq!(names, ["bounce", "wheel hop (wheel)"]);
    // The wheel hop holds > 80 % in the unsprung mass; the bounce > 95 % in the body.
    assert!(an.modes[1].shape[1].energy_fraction > 0.8 && an.modes[0].shape[0].energy_fraction > 0.95);
}

/// Fractions weigh rotations by their inertia: a pure pitch of a body with I = 2 kg·m² and a
/// heave of 1 m per rad (a point 1 m ahead moving like the CG) gives m·1² : I·1² = 100 : 2.
#[test]
fn energy_fractions_weigh_rotations_by_their_inertia() {
    let text = "[[body]]\nname = \"b\"\nmass = 100.0\npitch_inertia = 2.0\n[[contact]]\nname = \"f\"\nx = 1.0\n[[contact]]\nname = \"r\"\nx = -1.0\n[[link]]\nupper = \"b\"\nlower = \"f\"\nupper_at = { x = 1.0, y = 0.0 }\nk = 1000.0\n[[link]]\nupper = \"b\"\nlower = \"r\"\nupper_at = { x = -1.0, y = 0.0 }\nk = 1000.0\n";
    let m = wbv::model::parse_model(&wbv::model::ModelSource { name: "pitch".into(), text: text.into() }, &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    let e = energy_fractions(&sys, &[C64::new(1.0, 0.0), C64::new(1.0, 0.0)]);
    assert!((e[0] - 100.0 / 102.0).abs() < 1e-14 && (e[1] - 2.0 / 102.0).abs() < 1e-14, "{e:?}");
    let names: Vec<String> = modal_analysis(&sys).unwrap().modes.iter().map(|md| mode_name(&m, &sys, &md.shape)).collect();
    assert_eq!(names, ["bounce", "pitch"]);
}

/// An occupant alone on its seat surface: the whole-body mode first, the head last.
#[test]
fn occupant_alone_names_its_whole_body_and_head_modes() {
    let modes = named(&preset("boileau-rakheja-4dof"));
    assert_eq!(modes.len(), 2);
    assert_eq!(modes[0].name, "occupant whole body (chest upper torso)");
    assert_eq!(modes[1].name, "occupant head neck");
    assert!(energy_of(&modes[1], "head_neck") > 0.8);
}

/// Two resonators stacked and tuned alike (a 1000 kg body on 400 kN/m, an 80 kg seat with its
/// rider on 32 kN/m: both 3.18 Hz alone) share their energy, 57 % : 43 % by hand (the 2×2
/// eigenproblem); when the first unit holds less than 60 %, the name says so and gives the second
/// unit's share.
#[test]
fn a_shared_mode_names_the_second_unit_with_its_share() {
    let text = "[model]\nseat = \"seat\"\n[[body]]\nname = \"body\"\nmass = 1000.0\n[[body]]\nname = \"seat\"\nmass = 80.0\n[[contact]]\nname = \"road\"\nx = 0.0\n[[link]]\nupper = \"body\"\nlower = \"road\"\nk = 400000.0\nc = 50.0\n[[link]]\nupper = \"seat\"\nlower = \"body\"\nk = 32000.0\nc = 40.0\n";
    let m = wbv::model::parse_model(&wbv::model::ModelSource { name: "stack".into(), text: text.into() }, &[]).unwrap();
    let modes = named(&m);
    assert_eq!(modes.len(), 2);
    for n in &modes {
        let (body, seat) = (energy_of(n, "body"), energy_of(n, "seat"));
        let (first, second, second_share) = if body >= seat { ("bounce", "seat", seat) } else { ("seat", "bounce", body) };
        assert!((second_share - 0.43).abs() < 0.01, "{second_share}");
        if second_share > 0.4 {
            assert_eq!(n.name, format!("{first}, with {second} {:.0} %", 100.0 * second_share), "{body} {seat}");
        } else {
            assert_eq!(n.name, first);
        }
    }
    assert!(modes.iter().any(|n| n.name.contains(", with ")), "{:?}", modes.iter().map(|n| &n.name).collect::<Vec<_>>());
}
