//! A(8), VDV, time to limits, zones, comfort labels, axes, ISO 2631-5, by hand-computed numbers.
use approx::assert_abs_diff_eq;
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
    let v2 =
        vdv_day(&[VdvOperation { vdv: 6.0, measured_s: 3600.0, exposure_s: 4.0 * 3600.0 }, VdvOperation { vdv: 3.0, measured_s: 1800.0, exposure_s: 3600.0 }]).unwrap();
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
    // B.2 from the VDV zone through eVDV = 1.4·a_w·T^¼: at 8 h, 8.5/(1.4·28800^¼) = 0.4661
    let (lo4, hi4) = caution_zone_bounds_fourth(8.0);
    assert_abs_diff_eq!(lo4, 8.5 / (1.4 * 28800f64.powf(0.25)), epsilon = 1e-12);
    assert_abs_diff_eq!(lo4, 0.4661, epsilon = 1e-4);
    assert_abs_diff_eq!(hi4 / lo4, 2.0, epsilon = 1e-12);
    let (lo4h, _) = caution_zone_bounds_fourth(0.5); // ×16^¼ = 2
    assert!((lo4h - 2.0 * lo4).abs() < 1e-12);
    assert_eq!(health_caution_zone_sqrt(0.449, 8.0), CautionZone::Below);
    assert_eq!(health_caution_zone_sqrt(0.45, 8.0), CautionZone::Inside);
    assert_eq!(health_caution_zone_sqrt(0.91, 8.0), CautionZone::Above);
    assert_eq!(health_caution_zone_fourth(0.92, 0.5), CautionZone::Below);
    assert_eq!(health_caution_zone_fourth(0.94, 0.5), CautionZone::Inside);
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
