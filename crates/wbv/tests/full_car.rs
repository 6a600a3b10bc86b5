//! The paper's full car (docs/models.md §3): its equations against the corrected eqs. (9)–(20), its
//! symmetry, its statics, its limit to the half car; and models from parts.

use nalgebra::Complex;
use std::collections::BTreeMap;
use wbv::assembly::OutputKind;
use wbv::equations::{equations, TermKind};
use wbv::freq::dof_amplitudes;
use wbv::model::{parts, static_deflection, static_link_deflections, Swaps};
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::road::ProfileRoad;
use wbv::road::{RandomProfile, RoadInput, SineRoad, SineSpec, TrackRelation};
use wbv::sim::Simulator;
use wbv::{presets, LinearSystem, Model};

fn full() -> Model {
    presets::load("saravanan-full-car", &[]).unwrap()
}

/// A deflection (upper point minus lower point) as (coefficient, coordinate) pairs.
type Defl = &'static [(f64, &'static str)];

// The deflections of the corrected full car, written from the geometry of docs/models.md §3 with
// ISO 8855 axes: a body point (x, y) moves z_b − x·θ + y·φ (θ nose down, φ right side down).
// The paper writes pitch nose-up (z_b − aθ at the rear, + bθ at the front) and roll as θ̇
// (docs/errata.md §10–11); these are the same physics in wbv's signs, with only the seat link seeing
// the body's rotations, at its mount (−0.3, 0) (docs/errata.md §12).
const HEAD: Defl = &[(1.0, "z_h"), (-1.0, "z_u")];
const UV: Defl = &[(1.0, "z_u"), (-1.0, "z_v")];
const UL: Defl = &[(1.0, "z_u"), (-1.0, "z_l")];
const VL: Defl = &[(1.0, "z_v"), (-1.0, "z_l")];
const LS: Defl = &[(1.0, "z_l"), (-1.0, "z_s")];
// z_s − (z_b − (−0.3)·θ + 0·φ)
const SEAT: Defl = &[(1.0, "z_s"), (-1.0, "z_b"), (-0.3, "θ_body")];
// z_b − x·θ + y·φ − z_wheel at each corner
const FA: Defl = &[(1.0, "z_b"), (-1.146, "θ_body"), (0.785, "φ_body"), (-1.0, "z_fa")];
const FB: Defl = &[(1.0, "z_b"), (-1.146, "θ_body"), (-0.785, "φ_body"), (-1.0, "z_fb")];
const RA: Defl = &[(1.0, "z_b"), (0.764, "θ_body"), (0.985, "φ_body"), (-1.0, "z_ra")];
const RB: Defl = &[(1.0, "z_b"), (0.764, "θ_body"), (-0.985, "φ_body"), (-1.0, "z_rb")];
const TFA: Defl = &[(1.0, "z_fa")];
const TFB: Defl = &[(1.0, "z_fb")];
const TRA: Defl = &[(1.0, "z_ra")];
const TRB: Defl = &[(1.0, "z_rb")];

/// One link's share of an equation: lever ∂δ/∂q, spring symbol, damper symbol (None: no
/// damper), deflection.
type Share = (f64, &'static str, Option<&'static str>, Defl);

/// The corrected equations (9)–(20): inertia symbol, coordinate, link shares, road inputs
/// (lever, spring, input) on the right-hand side.
#[allow(clippy::type_complexity)]
fn corrected() -> Vec<(&'static str, &'static str, Vec<Share>, Vec<(f64, &'static str, &'static str)>)> {
    let s = |lever, k, c, d| (lever, k, Some(c), d);
    vec![
        // (9)  head
        ("m_h", "z_h", vec![s(1.0, "k_h", "c_h", HEAD)], vec![]),
        // (10) upper torso
        ("m_u", "z_u", vec![s(-1.0, "k_h", "c_h", HEAD), s(1.0, "k_uv", "c_uv", UV), s(1.0, "k_u", "c_u", UL)], vec![]),
        // (11) viscera
        ("m_v", "z_v", vec![s(-1.0, "k_uv", "c_uv", UV), s(1.0, "k_vl", "c_vl", VL)], vec![]),
        // (12) lower torso: no body rotation in the occupant's springs (docs/errata.md §12)
        ("m_l", "z_l", vec![s(-1.0, "k_u", "c_u", UL), s(-1.0, "k_vl", "c_vl", VL), s(1.0, "k_l", "c_l", LS)], vec![]),
        // (13) seat: the body's pitch at the mount
        ("m_s", "z_s", vec![s(-1.0, "k_l", "c_l", LS), s(1.0, "k_s", "c_s", SEAT)], vec![]),
        // (14) body heave: four corners (k_bfa … defined, docs/errata.md §13) and the seat
        (
            "m_b",
            "z_b",
            vec![s(-1.0, "k_s", "c_s", SEAT), s(1.0, "k_bfa", "c_bfa", FA), s(1.0, "k_bfb", "c_bfb", FB), s(1.0, "k_bra", "c_bra", RA), s(1.0, "k_brb", "c_brb", RB)],
            vec![],
        ),
        // (16) pitch: levers −x (front −1.146, rear +0.764, seat −(−0.3)·(−1) = −0.3); the
        // damping moment uses the same lever as the stiffness (docs/errata.md §15)
        (
            "I_yy,body",
            "θ_body",
            vec![
                s(-0.3, "k_s", "c_s", SEAT),
                s(-1.146, "k_bfa", "c_bfa", FA),
                s(-1.146, "k_bfb", "c_bfb", FB),
                s(0.764, "k_bra", "c_bra", RA),
                s(0.764, "k_brb", "c_brb", RB),
            ],
            vec![],
        ),
        // (15) roll φ (not θ, docs/errata.md §10): levers y, left +, right −; the seat on the centre line
        // adds no moment; damping and stiffness moments share their signs (docs/errata.md §14)
        (
            "I_xx,body",
            "φ_body",
            vec![s(0.785, "k_bfa", "c_bfa", FA), s(-0.785, "k_bfb", "c_bfb", FB), s(0.985, "k_bra", "c_bra", RA), s(-0.985, "k_brb", "c_brb", RB)],
            vec![],
        ),
        // (18), (20), (17), (19): wheels, the road through the tyre springs (docs/errata.md §16)
        ("m_fa", "z_fa", vec![s(-1.0, "k_bfa", "c_bfa", FA), (1.0, "k_fa", None, TFA)], vec![(1.0, "k_fa", "u_fa")]),
        ("m_fb", "z_fb", vec![s(-1.0, "k_bfb", "c_bfb", FB), (1.0, "k_fb", None, TFB)], vec![(1.0, "k_fb", "u_fb")]),
        ("m_ra", "z_ra", vec![s(-1.0, "k_bra", "c_bra", RA), (1.0, "k_ra", None, TRA)], vec![(1.0, "k_ra", "u_ra")]),
        ("m_rb", "z_rb", vec![s(-1.0, "k_brb", "c_brb", RB), (1.0, "k_rb", None, TRB)], vec![(1.0, "k_rb", "u_rb")]),
    ]
}

/// Term → its content, lever times bracket, per coordinate: independent of how the printer
/// folds signs into brackets.
type Content = BTreeMap<(bool, String), BTreeMap<String, f64>>;

#[test]
fn full_car_equations_equal_the_corrected_paper_term_by_term() {
    let sys = LinearSystem::assemble(&full()).unwrap();
    let eqs = equations(&sys);
    // DOF order of the preset: occupant, seat, body heave, pitch, roll, wheels.
    let order = ["z_h", "z_u", "z_v", "z_l", "z_s", "z_b", "θ_body", "φ_body", "z_fa", "z_fb", "z_ra", "z_rb"];
    assert_eq!(eqs.iter().map(|e| e.coordinate.as_str()).collect::<Vec<_>>(), order);
    let expected = corrected();
    for (inertia, coord, shares, inputs) in expected {
        let eq = eqs.iter().find(|e| e.coordinate == coord).unwrap();
        assert_eq!(eq.inertia, inertia, "inertia of {coord}");
        let mut want: Content = BTreeMap::new();
        for (lever, k, c, defl) in &shares {
            for (damping, p) in [(false, Some(*k)), (true, *c)] {
                let Some(p) = p else { continue };
                let e = want.entry((damping, p.to_string())).or_default();
                for (coef, q) in defl.iter() {
                    *e.entry(q.to_string()).or_default() += lever * coef;
                }
            }
        }
        let mut got: Content = BTreeMap::new();
        for t in &eq.terms {
            let e = got.entry((t.kind == TermKind::Damping, t.parameter.clone())).or_default();
            for (coef, q) in &t.bracket {
                *e.entry(q.clone()).or_default() += t.factor * coef;
            }
        }
        assert_eq!(got.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>(), "terms of {coord}: {}", eq.to_text());
        for (key, w) in &want {
            let g = &got[key];
            assert_eq!(g.keys().collect::<Vec<_>>(), w.keys().collect::<Vec<_>>(), "{key:?} in {coord}: {}", eq.to_text());
            for (q, v) in w {
                assert!((g[q] - v).abs() < 1e-12, "{key:?} in {coord}: coefficient of {q} is {} not {v}\n{}", g[q], eq.to_text());
            }
        }
        let rhs: Vec<(f64, String, String)> = eq.inputs.iter().map(|i| (i.factor, i.parameter.clone(), i.input.clone())).collect();
        let want_rhs: Vec<(f64, String, String)> = inputs.iter().map(|(f, k, u)| (*f, k.to_string(), u.to_string())).collect();
        assert_eq!(rhs, want_rhs, "right-hand side of {coord}");
    }
    // And as printed, two lines in full: the pitch lever and the roll angle of their own.
    let text: Vec<String> = eqs.iter().map(|e| e.to_text()).collect();
    assert!(text[6].starts_with("I_yy,body·θ̈_body"), "{}", text[6]);
    assert!(text[6].contains(" − 1.146·k_bfa(") && text[6].contains(" + 0.764·k_bra("), "{}", text[6]);
    assert!(text[7].starts_with("I_xx,body·φ̈_body") && text[7].contains(" − 0.985·c_brb("), "{}", text[7]);
    assert!(text[8].ends_with("= k_fa·u_fa(t)"), "{}", text[8]);
}

#[test]
fn full_car_matrices_are_symmetric_and_have_twelve_dofs() {
    let sys = LinearSystem::assemble(&full()).unwrap();
    let names: Vec<&str> = sys.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "head",
            "upper_torso",
            "viscera",
            "lower_torso",
            "seat",
            "body",
            "body_pitch",
            "body_roll",
            "front_left_wheel",
            "front_right_wheel",
            "rear_left_wheel",
            "rear_right_wheel"
        ]
    );
    for m in [&sys.m, &sys.c, &sys.k] {
        assert_eq!((m - m.transpose()).amax(), 0.0);
    }
    assert!(sys.k.clone().cholesky().is_some());
    assert_eq!(sys.m[(6, 6)], 3443.05);
    assert_eq!(sys.m[(7, 7)], 760.0);
}

fn series(sys: &LinearSystem, road: &mut dyn RoadInput, seconds: f64, names: &[&str]) -> Vec<Vec<f64>> {
    let sim = Simulator::new(sys, 500.0);
    let map = sim.output_map();
    let rows: Vec<usize> = names.iter().map(|n| (0..map.names.len()).find(|&r| map.names[r] == *n && map.kinds[r] == OutputKind::Displacement).unwrap()).collect();
    let r = sim.run(road, (seconds * 500.0) as usize, &rows).unwrap();
    (0..rows.len()).map(|i| r.series(i).to_vec()).collect()
}

fn amax(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |a, v| a.max(v.abs()))
}

#[test]
fn identical_tracks_excite_no_roll_and_left_and_right_wheels_move_alike() {
    let model = full();
    let sys = LinearSystem::assemble(&model).unwrap();
    let names = ["body_roll", "body_pitch", "front_left_wheel", "front_right_wheel", "rear_left_wheel", "rear_right_wheel"];
    // The paper's sine on both tracks, and an ISO 8608 class D field with identical tracks.
    let mut sine = SineRoad::new(&model, SineSpec::PAPER_DEFAULT).unwrap();
    let random = RandomProfile::new(Iso8608::class(RoadClass::D), 3, TrackRelation::Identical, 256).unwrap();
    let mut field = ProfileRoad::new(&model, Box::new(random), 3.0, 20.0).unwrap();
    for road in [&mut sine as &mut dyn RoadInput, &mut field] {
        let s = series(&sys, road, 20.0, &names);
        let pitch = amax(&s[1]);
        assert!(pitch > 1e-4, "pitch is excited: {pitch} rad");
        // Symmetric matrices and inputs: roll and left–right differences are rounding only
        // (the modal stepper's eigenvectors leave ~1e-8 of the largest motion).
        assert!(amax(&s[0]) <= 1e-7 * pitch, "roll {} rad against pitch {pitch} rad", amax(&s[0]));
        eprintln!("identical tracks: max roll {:.2e} rad, max pitch {pitch:.3e} rad", amax(&s[0]));
        for (l, r) in [(2, 3), (4, 5)] {
            let d: Vec<f64> = s[l].iter().zip(&s[r]).map(|(a, b)| a - b).collect();
            assert!(amax(&d) <= 1e-7 * amax(&s[l]), "{} vs {}: {}", names[l], names[r], amax(&d));
        }
    }
    // Independent tracks do roll the body.
    let random = RandomProfile::new(Iso8608::class(RoadClass::D), 3, TrackRelation::Independent, 256).unwrap();
    let mut field = ProfileRoad::new(&model, Box::new(random), 3.0, 20.0).unwrap();
    let s = series(&sys, &mut field, 20.0, &names);
    assert!(amax(&s[0]) > 0.1 * amax(&s[1]), "roll {} rad, pitch {} rad", amax(&s[0]), amax(&s[1]));
    eprintln!("independent tracks: max roll {:.3e} rad, max pitch {:.3e} rad", amax(&s[0]), amax(&s[1]));
}

#[test]
fn with_pitch_locked_the_full_car_bounces_like_the_half_car() {
    let locked = presets::load("saravanan-full-car", &["body.pitch_inertia=1e12".into()]).unwrap();
    let fsys = LinearSystem::assemble(&locked).unwrap();
    let hsys = LinearSystem::assemble(&presets::load("saravanan-half-car", &[]).unwrap()).unwrap();
    let tau = 1.910 / 2.0; // wheelbase over the default speed, s
    let mut worst: f64 = 0.0;
    for f in [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0] {
        let w = 2.0 * std::f64::consts::PI * f;
        let rear = Complex::from_polar(1.0, -w * tau);
        let one = Complex::new(1.0, 0.0);
        let qf = dof_amplitudes(&fsys, w, &[one, one, rear, rear]).unwrap();
        let qh = dof_amplitudes(&hsys, w, &[one, rear]).unwrap();
        for (name, fi, hi) in [("seat", 4, 4), ("head", 0, 0), ("body", 5, 5), ("front wheel", 8, 6), ("rear wheel", 10, 7)] {
            let rel = (qf[fi] - qh[hi]).norm() / qh[hi].norm();
            worst = worst.max(rel);
            assert!(rel < 1e-6, "{name} at {f} Hz: full {} vs half {} (relative {rel:e})", qf[fi].norm(), qh[hi].norm());
        }
    }
    eprintln!("pitch locked: worst relative difference to the half car {worst:.2e}");
}

#[test]
fn static_deflections_equal_the_hand_sums_of_the_masses_above() {
    let g = 9.81;
    let sys = LinearSystem::assemble(&full()).unwrap();
    let d: BTreeMap<String, f64> = static_link_deflections(&sys, g).unwrap().into_iter().collect();
    let occupant = 4.17 + 15.0 + 5.15 + 36.0;
    let top = occupant + 4.537; // carried by the seat link, at x = −0.3
                                // Axle loads by moments about the rear axle (x = −0.764; front axle at +1.146).
    let front = g * (1794.0 * 0.764 + top * (-0.3 + 0.764)) / 1.910;
    let rear = g * (1794.0 + top) - front;
    let close = |name: &str, want: f64| {
        let got = d[name];
        assert!((got - want).abs() <= 1e-9 * want.abs(), "{name}: {got} m, hand {want} m");
    };
    close("lower_torso-seat", -occupant * g / 49340.0);
    close("seat-body", -top * g / 2943.0);
    for side in ["left", "right"] {
        close(&format!("body-front_{side}_wheel"), -(front / 2.0) / 33412.2);
        close(&format!("body-rear_{side}_wheel"), -(rear / 2.0) / 9307.5);
        close(&format!("front_{side}_tyre"), -(front / 2.0 + 43.575 * g) / 50557.5);
        close(&format!("rear_{side}_tyre"), -(rear / 2.0 + 70.2 * g) / 50557.5);
    }
    eprintln!(
        "static: front tyre {:.2} mm, rear tyre {:.2} mm, front suspension {:.2} mm, rear suspension {:.2} mm, seat {:.2} mm",
        1e3 * d["front_left_tyre"],
        1e3 * d["rear_left_tyre"],
        1e3 * d["body-front_left_wheel"],
        1e3 * d["body-rear_left_wheel"],
        1e3 * d["seat-body"]
    );
    let q = static_deflection(&sys, g).unwrap();
    assert!(q[7].abs() < 1e-15, "no static roll: {}", q[7]);
}

/// |head/seat| of an occupant preset alone on its base contact, scanned finely.
fn transmissibility_peak(preset: &str, head: &str) -> (f64, f64) {
    let sys = LinearSystem::assemble(&presets::load(preset, &[]).unwrap()).unwrap();
    let h = sys.dof_index(head).unwrap();
    let mut best = (0.0, 0.0);
    for i in 0..=19_000 {
        let f = 1.0 + i as f64 * 0.0005; // 1–10.5 Hz in 0.5 mHz steps
        let q = dof_amplitudes(&sys, 2.0 * std::f64::consts::PI * f, &[Complex::new(1.0, 0.0)]).unwrap();
        if q[h].norm() > best.0 {
            best = (q[h].norm(), f);
        }
    }
    best
}

#[test]
fn occupant_presets_alone_on_a_rigid_seat_give_their_published_transmissibility() {
    // docs/models.md §4.4: Wan & Schimmels ≈ 1.37 at ≈ 4.0 Hz, Boileau & Rakheja ≈ 1.78 at ≈ 4.65 Hz.
    let (t, f) = transmissibility_peak("wan-schimmels-4dof", "head");
    eprintln!("Wan & Schimmels: seat-to-head peak {t:.4} at {f:.4} Hz");
    assert!((t - 1.37).abs() < 0.015 && (f - 4.0).abs() < 0.1, "Wan & Schimmels: {t} at {f} Hz");
    let (t, f) = transmissibility_peak("boileau-rakheja-4dof", "head_neck");
    eprintln!("Boileau & Rakheja: seat-to-head peak {t:.4} at {f:.4} Hz");
    assert!((t - 1.78).abs() < 0.015 && (f - 4.65).abs() < 0.1, "Boileau & Rakheja: {t} at {f} Hz");
}

fn by_name(sys: &LinearSystem) -> BTreeMap<(String, String), (f64, f64, f64)> {
    let mut out = BTreeMap::new();
    for (i, a) in sys.dofs.iter().enumerate() {
        for (j, b) in sys.dofs.iter().enumerate() {
            out.insert((a.name.clone(), b.name.clone()), (sys.m[(i, j)], sys.c[(i, j)], sys.k[(i, j)]));
        }
    }
    out
}

#[test]
fn parts_recompose_the_flat_full_car_exactly() {
    // The full-car vehicle + the paper's seat + Wan & Schimmels with the paper's 5.15 kg viscera
    // is the flat preset, matrix entry by entry (whatever the DOF order).
    let text = "[model]\nname = \"p\"\n[parts]\nvehicle = \"saravanan-full-car-vehicle\"\nseat = \"saravanan-seat\"\noccupant = \"wan-schimmels-4dof\"\n";
    let src = wbv::model::ModelSource { name: "parts".into(), text: text.into() };
    let composed = wbv::model::parse_model(&src, &["viscera.mass=5.15".into()]).unwrap();
    assert_eq!(composed.model.seat.as_deref(), Some("seat"));
    let a = by_name(&LinearSystem::assemble(&composed).unwrap());
    let b = by_name(&LinearSystem::assemble(&full()).unwrap());
    assert_eq!(a, b);
    // Swapping the occupant of the flat preset gives the composed preset.
    let swaps = Swaps { occupant: Some("boileau-rakheja-4dof".into()), ..Default::default() };
    let swapped = parts::resolve("saravanan-full-car", &[], &swaps).unwrap();
    let preset = presets::load("full-car-boileau-rakheja", &[]).unwrap();
    assert_eq!(by_name(&LinearSystem::assemble(&swapped).unwrap()), by_name(&LinearSystem::assemble(&preset).unwrap()));
    assert!(swapped.body_index("head_neck").is_some() && swapped.body_index("viscera").is_none());
}

#[test]
fn a_rigid_occupant_adds_its_mass_to_the_seat() {
    let swaps = Swaps { occupant: Some("rigid-occupant".into()), ..Default::default() };
    let m = parts::resolve("saravanan-full-car", &[], &swaps).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    assert_eq!(sys.n(), 8, "seat, body heave/pitch/roll, four wheels");
    let seat = m.body_index("seat").unwrap();
    assert!((m.bodies[seat].mass - (4.537 + 60.67)).abs() < 1e-12);
}

#[test]
fn bad_parts_are_named() {
    let bad = |swaps: Swaps, needle: &str| {
        let e = parts::resolve("saravanan-full-car", &[], &swaps).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
    };
    bad(Swaps { mount: Some("chassis:-0.3,0".parse().unwrap()), ..Default::default() }, "mount body 'chassis' is not a body of vehicle");
    bad(Swaps { mount: Some("body:5,0".parse().unwrap()), ..Default::default() }, "mount point x = 5 m is not on vehicle body 'body'");
    bad(Swaps { occupant: Some("no-such-occupant".into()), ..Default::default() }, "occupant part 'no-such-occupant'");
    bad(Swaps { seat: Some("wan-schimmels-4dof".into()), ..Default::default() }, "names no seat body");
}
