//! ISO 2631-1 Annex B health guidance caution zones and Annex C comfort reactions.
//!
//! **The two zones, each from its own definition** (docs/assessment.md §Zones):
//! * eq. (B.1), a_w·T^½ constant: the zone passes through [`SQRT_ZONE_8H`], 0.45 and 0.90 m/s²
//!   at 8 h (the figures the standard's text gives for the 4–8 h range its guidance rests on),
//!   and scales as √(8 h/T).
//! * eq. (B.2), a_w·T^¼ constant: the zone is the VDV zone of B.3.1, 8.5 to 17 m/s^1.75, read
//!   through the estimated VDV eVDV = 1.4·a_w·T^¼ (ISO 2631-1 §6.3.3). So a_w = VDV/(1.4·T^¼):
//!   0.466 and 0.932 m/s² at 8 h (T = 28 800 s). The same 1.4 relates the Directive's
//!   0.5 m/s² to 9.1 m/s^1.75 and 1.15 m/s² to 21 m/s^1.75, which is how those pairs were set.
//!
//! The zones are meant mainly for 4 h to 8 h a day (B.3.1); outside that range the functions
//! still answer and [`ZONE_BASIS_HOURS`] lets callers say so.

/// eq. (B.1) zone boundaries at 8 h, m/s² (module notes).
pub const SQRT_ZONE_8H: (f64, f64) = (0.45, 0.90);
/// The zone in VDV terms, m/s^1.75 (ISO 2631-1 B.3.1).
pub const VDV_ZONE: (f64, f64) = (8.5, 17.0);
/// Factor of the estimated VDV, eVDV = 1.4·a_w·T^¼ (ISO 2631-1 §6.3.3).
pub const EVDV_FACTOR: f64 = 1.4;
/// Daily durations on which Annex B mainly rests, h (B.3.1).
pub const ZONE_BASIS_HOURS: (f64, f64) = (4.0, 8.0);

/// Where an exposure falls relative to the health guidance caution zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CautionZone {
    /// Below the zone: health effects not clearly documented.
    Below,
    /// In the zone: caution with respect to potential health risks.
    Inside,
    /// Above the zone: health risks are likely.
    Above,
}

impl CautionZone {
    /// Plain-language meaning, after ISO 2631-1 B.3.1.
    pub fn meaning(self) -> &'static str {
        match self {
            CautionZone::Below => "below the health guidance caution zone: health effects have not been clearly documented",
            CautionZone::Inside => "inside the health guidance caution zone: caution with respect to potential health risks",
            CautionZone::Above => "above the health guidance caution zone: health risks are likely",
        }
    }

    /// "below", "inside", "above".
    pub fn word(self) -> &'static str {
        match self {
            CautionZone::Below => "below",
            CautionZone::Inside => "inside",
            CautionZone::Above => "above",
        }
    }

    fn classify(v: f64, (lo, hi): (f64, f64)) -> CautionZone {
        if v < lo {
            CautionZone::Below
        } else if v <= hi {
            CautionZone::Inside
        } else {
            CautionZone::Above
        }
    }
}

/// Zone boundaries (m/s²) for a daily exposure of `hours` by eq. (B.1): a_8h·√(8 h/T).
/// Infinite bounds for T ≤ 0 (no exposure cannot be in any zone).
pub fn caution_zone_bounds_sqrt(hours: f64) -> (f64, f64) {
    if !(hours > 0.0) || !hours.is_finite() {
        return (f64::INFINITY, f64::INFINITY);
    }
    let k = (8.0 / hours).sqrt();
    (SQRT_ZONE_8H.0 * k, SQRT_ZONE_8H.1 * k)
}

/// Zone boundaries (m/s²) for a daily exposure of `hours` by eq. (B.2): VDV/(1.4·T^¼), T in s.
pub fn caution_zone_bounds_fourth(hours: f64) -> (f64, f64) {
    if !(hours > 0.0) || !hours.is_finite() {
        return (f64::INFINITY, f64::INFINITY);
    }
    let t4 = (hours * 3600.0).powf(0.25);
    (VDV_ZONE.0 / (EVDV_FACTOR * t4), VDV_ZONE.1 / (EVDV_FACTOR * t4))
}

/// Hours a day after which a level `aw` (m/s²) reaches the eq. (B.1) boundary `bound_8h`
/// (m/s² at 8 h): 8 h·(bound/a_w)². Infinite for a_w ≤ 0.
pub fn hours_to_sqrt_bound(aw: f64, bound_8h: f64) -> f64 {
    if !(aw > 0.0) {
        return f64::INFINITY;
    }
    8.0 * (bound_8h / aw).powi(2)
}

/// Hours a day after which a level `aw` (m/s²) reaches the eq. (B.2) boundary of VDV
/// `vdv_bound` (m/s^1.75): T = (VDV/(1.4·a_w))⁴ s, in h. Infinite for a_w ≤ 0.
pub fn hours_to_fourth_bound(aw: f64, vdv_bound: f64) -> f64 {
    if !(aw > 0.0) {
        return f64::INFINITY;
    }
    (vdv_bound / (EVDV_FACTOR * aw)).powi(4) / 3600.0
}

/// Zone of a weighted r.m.s. `aw` (m/s², with the health k factor) held for `hours` a day,
/// eq. (B.1).
pub fn health_caution_zone_sqrt(aw: f64, hours: f64) -> CautionZone {
    CautionZone::classify(aw, caution_zone_bounds_sqrt(hours))
}

/// Zone by eq. (B.2), the T^¼ family (for signals with high crest factors).
pub fn health_caution_zone_fourth(aw: f64, hours: f64) -> CautionZone {
    CautionZone::classify(aw, caution_zone_bounds_fourth(hours))
}

/// Zone of a daily VDV (m/s^1.75) against 8.5–17 m/s^1.75.
pub fn health_caution_zone_vdv(vdv: f64) -> CautionZone {
    CautionZone::classify(vdv, VDV_ZONE)
}

/// Comfort bands of ISO 2631-1 C.2.3, m/s²: (lower, upper, label); they overlap on purpose.
pub const COMFORT_BANDS: [(f64, f64, &str); 6] = [
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, f64::INFINITY, "extremely uncomfortable"),
];

/// Every comfort label whose band contains `aw` (m/s², a_w or total value a_v); lower bound
/// inclusive, upper exclusive. Empty for a negative or NaN value.
pub fn comfort_labels(aw: f64) -> Vec<&'static str> {
    COMFORT_BANDS.iter().filter(|(lo, hi, _)| aw >= *lo && aw < *hi).map(|b| b.2).collect()
}
