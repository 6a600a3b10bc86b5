//! Roads: ISO 8608 random profiles against their class lines, reproducibility, tracks,
//! obstacles, measured profiles, and the geometry of contacts on tracks.

use wbv::model::Track;
use wbv::road::iso8608::{Iso8608, RoadClass};
use wbv::road::spectrum::welch;
use wbv::road::{Profile, RandomProfile, RoadDefaults, RoadInput, RoadSpec, SineRoad, SineSpec, TrackRelation};
use wbv::{presets, Model};

/// `len` samples of one track every `ds` metres from s = 0, in blocks of 1024 as a run does.
fn sample(p: &mut dyn Profile, track: Track, ds: f64, len: usize) -> Vec<f64> {
    let mut h = vec![0.0; len];
    let mut slope = vec![0.0; len];
    for start in (0..len).step_by(1024) {
        let end = (start + 1024).min(len);
        p.fill(track, start as f64 * ds, ds, &mut h[start..end], &mut slope[start..end]);
    }
    h
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn iso8608_profile_psd_follows_its_class_line_over_the_band() {
    // 20 km of class D at 5 cm: Welch with 409.6 m segments (97 averages, 0.0024 cycles/m).
    let psd = Iso8608::class(RoadClass::D);
    let mut p = RandomProfile::new(psd, 11, TrackRelation::Independent, 1024).unwrap();
    let ds = 0.05;
    let x = sample(&mut p, Track::Left, ds, 400_000);
    let est = welch(&x, ds, 8192).unwrap();
    let dn = est.frequency[1];
    // Third-octave bands inside the band (the edge bands hold half a band of power).
    let mut worst: f64 = 0.0;
    let mut centre: f64 = 0.016;
    let mut bands = 0;
    while centre * 2f64.powf(1.0 / 6.0) < psd.n_max {
        let (lo, hi) = (centre / 2f64.powf(1.0 / 6.0), centre * 2f64.powf(1.0 / 6.0));
        // Power in the band: estimate (bins whose centre lies in it) against the line.
        let got: f64 = est.frequency.iter().zip(&est.density).filter(|(f, _)| **f >= lo && **f < hi).map(|(_, d)| d * dn).sum();
        let nlo = (lo / dn).ceil() * dn;
        let nhi = (hi / dn).ceil() * dn;
        let want = psd.gd_n0_m3 * 0.01 * (1.0 / (nlo - dn / 2.0) - 1.0 / (nhi - dn / 2.0));
        let err = got / want - 1.0;
        worst = worst.max(err.abs());
        assert!(err.abs() < 0.10, "band {centre:.4} cycles/m: {got:e} m² against the class line's {want:e} m² ({:+.1} %)", 100.0 * err);
        centre *= 2f64.powf(1.0 / 3.0);
        bands += 1;
    }
    assert!(bands >= 20, "{bands} bands checked");
    eprintln!("class D PSD: worst third-octave band error {:.1} % over {bands} bands", 100.0 * worst);
}

#[test]
fn iso8608_rms_heights_are_3_8_mm_for_class_a_doubling_each_class() {
    // docs/models.md §7: class A ≈ 3.8 mm over 0.011–2.83 cycles/m, doubling each class.
    let mut previous = 0.0;
    for (i, class) in RoadClass::ALL.iter().enumerate() {
        let psd = Iso8608::class(*class);
        let mut p = RandomProfile::new(psd, 5, TrackRelation::Identical, 1024).unwrap();
        // By design the sinusoids carry exactly the band's variance.
        assert!((p.design_variance() / psd.rms_height_m().powi(2) - 1.0).abs() < 1e-12);
        // 20 km for class A; the others scale it exactly, so 2.5 km shows the doubling.
        let h = rms(&sample(&mut p, Track::Left, 0.05, if i == 0 { 400_000 } else { 50_000 }));
        let nominal = 3.8e-3 * 2f64.powi(i as i32);
        assert!((h / nominal - 1.0).abs() < 0.05, "class {class}: r.m.s. {h} m over 20 km, nominal {nominal} m");
        if i > 1 {
            assert!((h / previous - 2.0).abs() < 1e-9, "class {class} doubles the one below");
        }
        if i == 0 {
            eprintln!("class A: r.m.s. {:.3} mm realised over 20 km (closed form {:.3} mm)", h * 1e3, psd.rms_height_m() * 1e3);
        }
        previous = h;
    }
}

#[test]
fn the_same_seed_gives_the_same_road_bitwise() {
    let make = |seed| {
        let mut p = RandomProfile::new(Iso8608::class(RoadClass::C), seed, TrackRelation::Independent, 512).unwrap();
        (sample(&mut p, Track::Left, 0.02, 5000), sample(&mut p, Track::Right, 0.02, 5000))
    };
    let (a, b, c) = (make(7), make(7), make(8));
    assert!(a.0.iter().zip(&b.0).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.1.iter().zip(&b.1).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.0.iter().zip(&c.0).any(|(x, y)| x != y), "another seed, another road");
    // The left track of a seed does not depend on how the right one is made.
    let mut same = RandomProfile::new(Iso8608::class(RoadClass::C), 7, TrackRelation::Identical, 512).unwrap();
    let l = sample(&mut same, Track::Left, 0.02, 5000);
    assert!(l.iter().zip(&a.0).all(|(x, y)| x.to_bits() == y.to_bits()));
    let r = sample(&mut same, Track::Right, 0.02, 5000);
    assert!(l.iter().zip(&r).all(|(x, y)| x.to_bits() == y.to_bits()), "identical tracks");
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let ab: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    ab / (a.iter().map(|x| x * x).sum::<f64>() * b.iter().map(|x| x * x).sum::<f64>()).sqrt()
}

#[test]
fn track_relations_give_their_correlation() {
    let psd = Iso8608::class(RoadClass::D);
    let corr = |rel| {
        let mut p = RandomProfile::new(psd, 21, rel, 1024).unwrap();
        let (l, r) = (sample(&mut p, Track::Left, 0.05, 400_000), sample(&mut p, Track::Right, 0.05, 400_000));
        correlation(&l, &r)
    };
    let ind = corr(TrackRelation::Independent);
    assert!(ind.abs() < 0.1, "independent tracks: correlation {ind}");
    // exp(−ρ n B): expected correlation Σ Gd γ dn / Σ Gd dn on a fine log grid.
    let rel = TrackRelation::Exponential { rho: 2.0, width_m: 1.8 };
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..100_000 {
        let n = psd.n_min * (psd.n_max / psd.n_min).powf((i as f64 + 0.5) / 100_000.0);
        let w = psd.displacement_psd_spatial(n) * n; // d n = n d ln n
        num += w * rel.coherence(n);
        den += w;
    }
    let want = num / den;
    let got = corr(rel);
    assert!((got - want).abs() < 0.1, "exponential coherence: correlation {got}, expected {want}");
    eprintln!("track correlation: independent {ind:.3}; exponential ρ = 2, B = 1.8 m: {got:.3} (expected {want:.3})");
}

fn half() -> Model {
    presets::load("saravanan-half-car", &[]).unwrap()
}

/// Runs a road over `model` for `samples` at `dt` and returns u per contact.
fn inputs(road: &mut dyn RoadInput, samples: usize, dt: f64) -> Vec<Vec<f64>> {
    let nc = road.contacts();
    let mut out = vec![Vec::new(); nc];
    for k0 in (0..samples).step_by(1000) {
        let len = 1000.min(samples - k0);
        let (mut u, mut ud) = (vec![0.0; nc * len], vec![0.0; nc * len]);
        road.fill(k0, dt, len, &mut u, &mut ud);
        for j in 0..nc {
            out[j].extend_from_slice(&u[j * len..(j + 1) * len]);
        }
    }
    out
}

#[test]
fn the_rear_contact_sees_the_front_profile_a_wheelbase_later() {
    // v = 1.91 m/s: the 1.910 m wheelbase is 1 s, 500 samples at 500 Hz.
    let spec = RoadSpec::parse("iso8608:E,seed=4+bump:height=0.05,length=0.5,at=3", &RoadDefaults::default()).unwrap();
    let mut road = spec.road(&half(), 1.91, 10.0).unwrap();
    let u = inputs(&mut road, 5000, 0.002);
    let scale = rms(&u[0]);
    let worst = (0..4500).map(|k| (u[1][k + 500] - u[0][k]).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9 * scale, "rear vs front one wheelbase later: {worst} m (r.m.s. {scale} m)");
}

#[test]
fn a_sine_profile_is_the_paper_s_sine_road() {
    let model = presets::load("saravanan-full-car", &[]).unwrap();
    let spec = RoadSpec::parse("sine:amplitude=0.025,wavelength=1,right_phase=30", &RoadDefaults::default()).unwrap();
    let mut a = spec.road(&model, 2.0, 10.0).unwrap();
    let mut b = SineRoad::new(&model, SineSpec { right_phase_rad: 30f64.to_radians(), ..SineSpec::PAPER_DEFAULT }).unwrap();
    let (ua, ub) = (inputs(&mut a, 3000, 0.001), inputs(&mut b, 3000, 0.001));
    for j in 0..4 {
        let worst = ua[j].iter().zip(&ub[j]).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12, "contact {j}: {worst} m");
    }
    // A sum of sines adds.
    let s = RoadSpec::parse("sine:amplitude=0.01,wavelength=2+sine:amplitude=0.005,wavelength=0.5", &RoadDefaults::default()).unwrap();
    let mut p = s.profile().unwrap();
    let (mut h, mut sl) = ([0.0], [0.0]);
    p.fill(Track::Left, 0.3, 0.1, &mut h, &mut sl);
    let want = 0.01 * (std::f64::consts::PI * 0.3).sin() + 0.005 * (4.0 * std::f64::consts::PI * 0.3).sin();
    assert!((h[0] - want).abs() < 1e-15);
}

#[test]
fn obstacles_have_their_height_length_place_and_track() {
    let spec =
        RoadSpec::parse("bump:height=0.05,length=0.5,at=10,track=left+pothole:depth=0.04,length=0.6,at=20+step:height=0.03,length=0.2,at=30", &RoadDefaults::default())
            .unwrap();
    let mut p = spec.profile().unwrap();
    let at = |p: &mut Box<dyn Profile>, track, s: f64| {
        let (mut h, mut sl) = ([0.0], [0.0]);
        p.fill(track, s, 0.01, &mut h, &mut sl);
        (h[0], sl[0])
    };
    assert!((at(&mut p, Track::Left, 10.25).0 - 0.05).abs() < 1e-15, "bump top");
    assert_eq!(at(&mut p, Track::Right, 10.25).0, 0.0, "bump on the left only");
    assert_eq!(at(&mut p, Track::Left, 9.99), (0.0, 0.0));
    assert!((at(&mut p, Track::Right, 20.3).0 + 0.04).abs() < 1e-15, "pothole bottom");
    assert!((at(&mut p, Track::Left, 50.0).0 - 0.03).abs() < 1e-15, "after the step");
    // Slopes are the derivative of the heights.
    for s in [10.1, 20.13, 30.07] {
        let d = (at(&mut p, Track::Left, s + 1e-6).0 - at(&mut p, Track::Left, s - 1e-6).0) / 2e-6;
        assert!((d - at(&mut p, Track::Left, s).1).abs() < 1e-6, "slope at {s}");
    }
    // A bump the run never crosses.
    let e = spec.road(&half(), 2.0, 12.0).err().unwrap().to_string();
    assert!(e.contains("step at 30 m with length 0.2 m ends at 30.2 m, beyond the 24 m"), "{e}");
    assert!(spec.road(&half(), 2.0, 15.2).is_ok());
}

#[test]
fn a_measured_profile_is_interpolated_and_checked() {
    let dir = tempfile_dir();
    let path = dir.join("profile.csv");
    let rows: String = (0..=200).map(|i| format!("{},{},{}\n", i as f64 * 0.1, 0.001 * i as f64, -0.001 * i as f64)).collect();
    std::fs::write(&path, format!("distance,left,right\n{rows}")).unwrap();
    let spec = RoadSpec::parse(&format!("csv:{}", path.display()), &RoadDefaults::default()).unwrap();
    // 20 m of file; the half car needs v·T + 1.910 m.
    let mut road = spec.road(&half(), 1.0, 18.0).unwrap();
    let u = inputs(&mut road, 1000, 0.01);
    // The rear contact stands on the first row at t = 0, the front 1.910 m further.
    assert!(u[1][0].abs() < 1e-15);
    assert!((u[0][0] - 0.001 * 19.1).abs() < 1e-12, "{}", u[0][0]);
    assert!((u[0][500] - 0.001 * (19.1 + 50.0)).abs() < 1e-12);
    let e = spec.road(&half(), 1.0, 18.2).err().unwrap().to_string();
    assert!(e.contains("covers 20 m but the run needs 20.11") && e.contains("plus the wheelbase 1.91"), "{e}");
    std::fs::write(&path, "0,0,0\n0.1,0,0\n0.1,0,0\n").unwrap();
    let e = spec.profile().err().unwrap().to_string();
    assert!(e.contains("line 3") && e.contains("must increase"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

fn tempfile_dir() -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("wbv-roads-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_random_road_starts_flat_under_every_contact_and_fades_in() {
    let model = presets::load("saravanan-full-car", &[]).unwrap();
    let spec = RoadSpec::parse("iso8608:E,fade=5", &RoadDefaults::default()).unwrap();
    let mut road = spec.road(&model, 2.0, 10.0).unwrap();
    let u = inputs(&mut road, 5000, 0.002);
    // No jolt at t = 0: every contact starts on flat road; the front ones leave it at once,
    // the rear ones a wheelbase (1.910 m / 2 m/s = 0.955 s) later.
    for (j, uj) in u.iter().enumerate() {
        assert_eq!(uj[0], 0.0, "contact {j} at t = 0");
    }
    assert!(u[2][..477].iter().all(|&x| x == 0.0), "rear left flat until it reaches s = 0");
    // Smooth: the largest step between samples in the fade is no larger than after it.
    let step = |x: &[f64]| x.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    assert!(step(&u[0][..1250]) <= 1.5 * step(&u[0][1250..]), "fade {} vs road {}", step(&u[0][..1250]), step(&u[0][1250..]));
    // Past the fade, the stationary profile itself.
    let mut p = RandomProfile::new(Iso8608::class(RoadClass::E), 1, TrackRelation::Identical, 1024).unwrap();
    let (mut h, mut sl) = ([0.0], [0.0]);
    p.fill(Track::Left, 8.0, 0.004, &mut h, &mut sl);
    assert!((u[0][2000] - h[0]).abs() < 1e-12, "{} vs {}", u[0][2000], h[0]);
}
