//! A(8), VDV, time to limits, zones, comfort labels, axes, ISO 2631-5, by hand-computed numbers.
use approx::{abs_diff_eq, assert_abs_diff_eq};
use wbv_iso2631::exposure::*;
use wbv_iso2631::zones::*;
use wbv_iso2631::{axis_weighting, vibration_total_value, Axis, Position, Purpose, Weighting};

#[test]
fn a8_by_hand() {
    // 0.8 m/s² for 3 h and 0.4 m/s² for 2.5 h: √((0.64·3 + 0.16·2.5)/8) = √(2.32/8) = 0.538516...
    let ops = [Operation::new(0.8, 3.0 * 3600.0).unwrap(), Operation::new(0.4, 2.5 * 3600.0).unwrap()];
    assert_abs_diff_eq!(a8(&ops), (2.32f64 / 8.0).sqrt(), epsilon = 1e-12);
    assert!(Operation::new(0.5, -1.0).is_err());
    assert!(a8_checked(&[Operation { aw: 0.5, duration_s: -3.0 }]).is_err());
    let d = a8_directive(&[AxisOperation { awx: 0.3, awy: 0.2, awz: 0.35, duration_s: 4.0 * 3600.0 }]).unwrap();
    // x: 1.4·0.3·√(4/8) = 0.29698; z: 0.35·√0.5 = 0.24749
    assert!((d.x - 0.42 * 0.5f64.sqrt()).abs() < 1e-12 && d.governing_axis == 'x');
}

#[test]
fn vdv_day_and_times() {
    // VDV 6 over 1 h, exposed 4 h: 6·4^¼ = 8.48528
    let v = vdv_day(&[VdvOperation { vdv: 6.0, measured_s: 3600.0, exposure_s: 4.0 * 3600.0 }]).unwrap();
    assert_abs_diff_eq!(v, 6.0 * 2f64.sqrt(), epsilon = 1e-12);
    // two operations: (6⁴·4 + 3⁴·2)^¼ = (5184 + 162)^¼
    let v2 = vdv_day(&[
        VdvOperation { vdv: 6.0, measured_s: 3600.0, exposure_s: 4.0 * 3600.0 },
        VdvOperation { vdv: 3.0, measured_s: 1800.0, exposure_s: 3600.0 },
    ]).unwrap();
    assert_abs_diff_eq!(v2, 5346f64.powf(0.25), epsilon = 1e-12);
    assert!(vdv_day(&[VdvOperation { vdv: 1.0, measured_s: 10.0, exposure_s: -1.0 }]).is_err());
    // a_w 1 m/s²: action at 8·0.25 = 2 h, limit at 8·1.3225 = 10.58 h
    assert_abs_diff_eq!(hours_to_reach_a8(1.0, ACTION_A8), 2.0, epsilon = 1e-12);
    assert_abs_diff_eq!(hours_to_reach_a8(1.0, LIMIT_A8), 10.58, epsilon = 1e-12);
    // VDV 4.55 in 1 h reaches 9.1 after 2⁴ = 16 h
    assert_abs_diff_eq!(hours_to_reach_vdv(4.55, 3600.0, ACTION_VDV), 16.0, epsilon = 1e-9);
    assert_eq!(hours_to_reach_a8(0.0, ACTION_A8), f64::INFINITY);
}

#[test]
fn format_hours_cases() {
    assert_eq!(format_hours(3.0 + 10.0 / 60.0), "3 h 10 min");
    assert_eq!(format_hours(0.75), "45 min");
    assert_eq!(format_hours(2.0), "2 h");
    assert_eq!(format_hours(30.0), "> 24 h");
    assert_eq!(format_hours(f64::INFINITY), "never");
    assert_eq!(format_hours(0.001), "< 1 min");
}

#[test]
fn zone_boundaries() {
    assert_eq!(caution_zone_bounds_sqrt(8.0), (0.45, 0.90));
    let (lo, hi) = caution_zone_bounds_sqrt(2.0); // ×√4 = 2
    assert!((lo - 0.9).abs() < 1e-12 && (hi - 1.8).abs() < 1e-12);
    let (lo4, _) = caution_zone_bounds_fourth(0.5); // ×16^¼ = 2
    assert_abs_diff_eq!(lo4, 0.9, epsilon = 1e-12);
    assert_eq!(health_caution_zone_sqrt(0.449, 8.0), CautionZone::Below);
    assert_eq!(health_caution_zone_sqrt(0.45, 8.0), CautionZone::Inside);
    assert_eq!(health_caution_zone_sqrt(0.91, 8.0), CautionZone::Above);
    assert_eq!(health_caution_zone_fourth(0.89, 0.5), CautionZone::Below);
    assert_eq!(health_caution_zone_vdv(17.5), CautionZone::Above);
}

#[test]
fn comfort_labels_overlap() {
    assert_eq!(comfort_labels(0.2), vec!["not uncomfortable"]);
    assert_eq!(comfort_labels(0.55), vec!["a little uncomfortable", "fairly uncomfortable"]);
    assert_eq!(comfort_labels(0.9), vec!["fairly uncomfortable", "uncomfortable"]);
    assert_eq!(comfort_labels(2.2), vec!["very uncomfortable", "extremely uncomfortable"]);
    assert!(comfort_labels(f64::NAN).is_empty());
}

#[test]
fn axes_and_total_value() {
    assert_eq!(axis_weighting(Position::Seat, Axis::X, Purpose::Health).unwrap(), (Weighting::Wd, 1.4));
    assert_eq!(axis_weighting(Position::SeatBack, Axis::X, Purpose::Comfort).unwrap(), (Weighting::Wc, 0.8));
    assert_eq!(axis_weighting(Position::Seat, Axis::Rx, Purpose::Comfort).unwrap(), (Weighting::We, 0.63));
    assert_eq!(axis_weighting(Position::Feet, Axis::Z, Purpose::Comfort).unwrap(), (Weighting::Wk, 0.4));
    assert!(axis_weighting(Position::Standing, Axis::Z, Purpose::Health).is_err());
    assert!("seat-back".parse::<Position>().is_ok());
    assert!("bench".parse::<Position>().unwrap_err().to_string().contains("seat, seat-back"));
    assert!("q".parse::<Axis>().unwrap_err().to_string().contains("x, y, z"));
    // √((1.4·0.3)² + (1.4·0.4)² + 0.5²) = √(0.1764 + 0.3136 + 0.25) = √0.74
    let av = vibration_total_value(&[(1.4, 0.3), (1.4, 0.4), (1.0, 0.5)]);
    assert_abs_diff_eq!(av, 0.74f64.sqrt(), epsilon = 1e-12);
}

#[test]
fn iso2631_5_structure() {
    use wbv_iso2631::shock::*;
    // unity at DC, as the model is defined
    assert_abs_diff_eq!(transfer_response(0.0).0, 1.0, epsilon = 1e-12);
    let sd = SpinalDose::new(1000.0).unwrap();
    for f in [0.5, 2.0, 5.0, 10.0, 20.0] {
        let r = sd.response(f).0 / transfer_response(f).0;
        assert!(abs_diff_eq!(r, 1.0, epsilon = 0.02), "{f} Hz: {r}");
    }
    assert!(SpinalDose::new(100.0).is_err());
    let d = ShockDose { duration_s: 3600.0, dz: 5.0, peaks: 10 };
    assert_abs_diff_eq!(d.daily(64.0 * 3600.0).unwrap(), 10.0, epsilon = 1e-12); // 64^(1/6) = 2
    let r = r_factor(0.5, 30.0, 1, 64.0).unwrap(); // 0.5·2/(6.75 − 0.052·30 − 0.029·9.81)
    assert_abs_diff_eq!(r, 1.0 / (6.75 - 1.56 - 0.28449), epsilon = 1e-12);
    assert!(injury_probability(0.0) == 0.0 && injury_probability(3.0) > 0.5);
}

#[test]
fn seat_assessment_runs() {
    let fs = 500.0;
    let x: Vec<f64> = (0..(fs as usize * 30)).map(|i| (2.0 * std::f64::consts::PI * 4.0 * i as f64 / fs).sin()).collect();
    let s = wbv_iso2631::assess_seat_z(&x, fs, 8.0).unwrap();
    assert_abs_diff_eq!(s.a8, s.metrics.aw, epsilon = 1e-12);
    assert!(s.metrics.msdv.is_some() && s.shock_dz.is_some());
    assert!(wbv_iso2631::assess_seat_z(&x, fs, -1.0).is_err());
}
