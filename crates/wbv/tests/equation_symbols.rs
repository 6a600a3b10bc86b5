//! The printed equations give every link its own symbols and no symbol reads as a minus sign
//! (issue 13 point 7), also when parts that name their springs alike are put together.

use wbv::equations::equations;
use wbv::model::{parse_model_with, ModelSource, Swaps};
use wbv::{presets, LinearSystem};

fn composed(preset: &str, swaps: &Swaps) -> LinearSystem {
    let p = presets::find(preset).unwrap();
    let m = parse_model_with(&ModelSource { name: preset.into(), text: p.toml.to_string() }, &[], swaps).unwrap();
    LinearSystem::assemble(&m).unwrap()
}

fn all_symbols(sys: &LinearSystem) -> Vec<String> {
    let mut v: Vec<String> = sys.links.iter().flat_map(|l| [l.k_symbol.clone(), l.c_symbol.clone()]).collect();
    v.extend(sys.dofs.iter().flat_map(|d| [d.symbol.clone(), d.inertia_symbol.clone()]));
    v.extend(sys.contact_symbols.iter().cloned());
    v
}

fn assert_unique_and_no_minus(sys: &LinearSystem, what: &str) {
    let syms = all_symbols(sys);
    for (i, s) in syms.iter().enumerate() {
        assert!(!s.contains('-') && !s.contains('−'), "{what}: symbol '{s}' reads as a minus sign");
        assert!(!syms[..i].contains(s), "{what}: symbol '{s}' is used twice");
    }
}

/// The quarter car's suspension and the half car's seat are both `k_s` in their own files: in the
/// composed model each gets its link's name as a subscript, and the equation of the body shows
/// the two apart.
#[test]
fn two_springs_named_alike_get_their_links_names() {
    let sys = composed("saravanan-half-car", &Swaps { vehicle: Some("quarter-car".into()), ..Default::default() });
    assert_unique_and_no_minus(&sys, "half car on the quarter car");
    let ks: Vec<(&str, &str)> = sys.links.iter().filter(|l| l.k_symbol.starts_with("k_{s,")).map(|l| (l.name.as_str(), l.k_symbol.as_str())).collect();
    assert_eq!(ks.len(), 2, "{ks:?}");
    for (name, sym) in &ks {
        assert_eq!(*sym, format!("k_{{s,{}}}", name.replace('-', "_")));
    }
    let body = equations(&sys).into_iter().find(|e| e.dof == "body").unwrap().to_text();
    for (_, sym) in &ks {
        assert_eq!(body.matches(&format!("{sym}(")).count(), 1, "{body}");
    }
}

/// Symbols the model leaves to wbv come from link names such as `seat-body`: written with '_'.
#[test]
fn default_symbols_have_no_minus_sign() {
    let text = "[[body]]\nname = \"seat\"\nmass = 5.0\n[[body]]\nname = \"body-frame\"\nmass = 500.0\n[[contact]]\nname = \"road\"\n[[link]]\nupper = \"seat\"\nlower = \"body-frame\"\nk = 3000.0\nc = 300.0\n[[link]]\nupper = \"body-frame\"\nlower = \"road\"\nk = 100000.0\n";
    let m = wbv::model::parse_model(&ModelSource { name: "minus".into(), text: text.into() }, &[]).unwrap();
    let sys = LinearSystem::assemble(&m).unwrap();
    assert_unique_and_no_minus(&sys, "default symbols");
    assert_eq!(sys.links[0].k_symbol, "k_seat_body_frame");
    assert_eq!(sys.dofs[1].symbol, "z_body_frame");
    for e in equations(&sys) {
        // The only minus signs left are the brackets' own " − ".
        assert!(!e.to_text().contains('-'), "{}", e.to_text());
    }
}

/// The paper's models keep the paper's symbols (all distinct already), and every preset with
/// every occupant prints distinct symbols.
#[test]
fn paper_symbols_unchanged_and_every_combination_distinct() {
    let sys = composed("saravanan-half-car", &Swaps::default());
    let ks: Vec<&str> = sys.links.iter().map(|l| l.k_symbol.as_str()).collect();
    assert!(ks.contains(&"k_h") && ks.contains(&"k_f") && ks.contains(&"k_r"), "{ks:?}");
    for base in ["saravanan-half-car", "saravanan-full-car"] {
        for occupant in [None, Some("wan-schimmels-4dof"), Some("boileau-rakheja-4dof"), Some("rigid-occupant")] {
            for seat in [None, Some("saravanan-seat")] {
                let sys = composed(base, &Swaps { occupant: occupant.map(str::to_string), seat: seat.map(str::to_string), ..Default::default() });
                assert_unique_and_no_minus(&sys, &format!("{base} with {occupant:?}, {seat:?}"));
            }
        }
    }
}
