//! Property tests over random mass–spring–damper networks: the invariants every assembled model
//! must keep, and nothing panics.

use nalgebra::{Complex, DVector};
use proptest::prelude::*;
use wbv::model::{parse_model, ModelSource};
use wbv::road::{SineRoad, SineSpec};
use wbv::sim::{peak, Simulator};
use wbv::{freq, LinearSystem};

/// A random tree of bodies hanging from two road contacts, some with pitch, plus extra links.
fn network() -> impl Strategy<Value = String> {
    (1usize..6)
        .prop_flat_map(|n| {
            (
                Just(n),
                prop::collection::vec((1.0f64..500.0, prop::bool::ANY, 0.5f64..50.0), n),
                prop::collection::vec((0usize..100, 1e3f64..2e5, 0.0f64..2e3, -1.0f64..1.0), n),
                prop::collection::vec((0usize..100, 0usize..100, 0.0f64..5e4, 0.0f64..5e2), 0..3),
            )
        })
        .prop_map(|(n, bodies, tree, extra)| {
            let mut t = String::from("[[contact]]\nname = \"front\"\nx = 1.0\n\n[[contact]]\nname = \"rear\"\nx = -1.0\n\n");
            for (i, (m, pitch, inertia)) in bodies.iter().enumerate() {
                t += &format!("[[body]]\nname = \"b{i}\"\nmass = {m}\n");
                if *pitch {
                    t += &format!("pitch_inertia = {inertia}\n");
                }
                t += "\n";
            }
            for (i, (parent, k, c, x)) in tree.iter().enumerate() {
                // Each body hangs from an earlier body or the road, at two points so a pitching
                // body is held in rotation too.
                let lower = if i == 0 || parent % (i + 1) == i {
                    if parent % 2 == 0 {
                        "front".to_string()
                    } else {
                        "rear".to_string()
                    }
                } else {
                    format!("b{}", parent % i)
                };
                for (side, xs) in [("a", *x), ("b", -x - 0.5)] {
                    t += &format!("[[link]]\nname = \"l{i}{side}\"\nupper = \"b{i}\"\nlower = \"{lower}\"\nupper_at = {{ x = {xs}, y = 0.0 }}\nk = {k}\nc = {c}\n\n");
                }
            }
            for (j, (a, b, k, c)) in extra.iter().enumerate() {
                let (a, b) = (a % n, b % n);
                if a != b {
                    t += &format!("[[link]]\nname = \"e{j}\"\nupper = \"b{a}\"\nlower = \"b{b}\"\nk = {k}\nc = {c}\n\n");
                }
            }
            t
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn assembled_networks_keep_their_invariants(text in network()) {
        invariants_hold(&text)?;
    }
}

/// Networks proptest once found at the edge of the modal-vs-dense comparison (undamped links,
/// a body riding a much heavier one), kept so they are checked on every run.
#[test]
fn networks_found_at_the_edge_keep_their_invariants() {
    for file in ["edge-undamped-stack.toml", "edge-light-on-heavy.toml", "edge-undamped-pitch.toml"] {
        let path = format!("{}/tests/data/networks/{file}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        if let Err(e) = invariants_hold(&text) {
            panic!("{file}: {e}");
        }
    }
}

/// Every invariant of an assembled network, and that nothing panics.
fn invariants_hold(text: &str) -> Result<(), TestCaseError> {
    {
        // A random network may leave a rotation free: reading it is then an error (the file
        // is checked to assemble), not a panic.
        let model = match parse_model(&ModelSource { name: "random".into(), text: text.to_string() }, &[]) {
            Ok(m) => m,
            Err(e) => {
                prop_assert!(e.to_string().contains("no elastic path"), "{e}");
                return Ok(());
            }
        };
        let sys = LinearSystem::assemble(&model).map_err(|e| TestCaseError::fail(format!("read, but does not assemble: {e}")))?;
        let n = sys.n();
        for m in [&sys.m, &sys.c, &sys.k] {
            prop_assert!((m - m.transpose()).amax() <= 1e-12 * m.amax().max(1.0));
        }
        prop_assert!(sys.m.clone().cholesky().is_some());
        prop_assert!(sys.k.clone().cholesky().is_some(), "grounded K is positive definite");
        let ceig = nalgebra::SymmetricEigen::new(sys.c.clone()).eigenvalues;
        prop_assert!(ceig.min() >= -1e-9 * sys.c.amax().max(1.0));
        // Lifting the whole vehicle with the road by 1 m strains no spring: K r = B_k 1.
        let r = DVector::from_fn(n, |i, _| if sys.dofs[i].unit() == "m" { 1.0 } else { 0.0 });
        let ones = DVector::from_element(sys.contacts.len(), 1.0);
        prop_assert!((&sys.k * &r - &sys.bk * &ones).amax() <= 1e-9 * sys.k.amax());
        // And quasi-statically everything follows the road.
        let q = freq::dof_amplitudes(&sys, 1e-9, &[Complex::new(1.0, 0.0); 2]).unwrap();
        for i in 0..n {
            prop_assert!((q[i] - r[i]).norm() < 1e-6, "{}: {}", sys.dofs[i].name, q[i]);
        }
        // Simulation: finite, and the modal and dense steppers agree.
        let rate = (20.0 * wbv::sim::highest_mode_hz(&sys)).max(200.0);
        let rows: Vec<usize> = (0..sys.outputs().names.len()).collect();
        let spec = SineSpec { amplitude_m: 0.01, wavelength_m: 1.0, speed_mps: 2.0, right_phase_rad: 0.0 };
        let steps = 2000;
        let a = Simulator::new(&sys, rate).run(&mut SineRoad::new(&model, spec).unwrap(), steps, &rows).unwrap();
        let b = Simulator::new_dense(&sys, rate).run(&mut SineRoad::new(&model, spec).unwrap(), steps, &rows).unwrap();
        // Both steppers are exact and differ by rounding, which is relative to the largest
        // motions in the model, not to each output: a link that barely deflects while its ends
        // follow the road is a small difference of large terms, and a barely excited pitch
        // shares the state with a large heave. So the error of an output is measured against
        // the largest peak among outputs of its kind (m and rad alike: the state mixes them, and
        // these networks' lever arms are about 1 m) and against its road feed-through
        // (D u + E u̇).
        let map = sys.outputs();
        let (amp, omega) = (spec.amplitude_m, 2.0 * std::f64::consts::PI * spec.frequency_hz());
        let kind_peak = |i: usize| (0..rows.len()).filter(|&j| a.kinds[j] == a.kinds[i]).map(|j| peak(b.series(j))).fold(0.0, f64::max);
        for i in 0..rows.len() {
            prop_assert!(a.series(i).iter().all(|v| v.is_finite()));
            let feed: f64 = (0..sys.contacts.len()).map(|j| map.d[(i, j)].abs() * amp + map.e[(i, j)].abs() * amp * omega).sum();
            let scale = (kind_peak(i) + feed).max(1e-12);
            let err = a.series(i).iter().zip(b.series(i)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            prop_assert!(err <= 1e-6 * scale, "{}: modal vs dense {err} of {scale}", a.names[i]);
        }
    }
    Ok(())
}
