//! ISO 2631-1 Annex B health guidance caution zones and Annex C comfort reactions.
//!
//! **Which figures.** Annex B gives the zone as a figure (B.1) with two families of
//! boundaries: eq. (B.1) a_w1·T1^½ = a_w2·T2^½ and eq. (B.2) a_w1·T1^¼ = a_w2·T2^¼. The
//! figure is read differently in the literature at 8 h (0.45–0.90 m/s², and 0.43–0.86 m/s²
//! when the eq. B.1 lines are taken through 3 and 6 m/s² at 10 min). We use **0.45 and
//! 0.90 m/s² at 8 h** for both families — the figures most often quoted, the ones the
//! Directive's 0.5 m/s² action value was set against, and the ones the standard's text gives
//! for the 4 h – 8 h range where the two equations coincide — and extend them with T^½ (B.1)
//! or T^¼ (B.2). [`SQRT_ZONE_8H_ALT`] holds the other reading for callers who want it. The VDV
//! form of the zone, 8.5 to 17 m/s^1.75 (B.3.1), is [`VDV_ZONE`].
//! The zone is meant for 4 h to 8 h exposures; outside that range it is an extrapolation the
//! standard treats with caution, and so do we: the functions still answer.

/// Lower and upper boundary at 8 h, m/s² (both families; see the module notes).
pub const ZONE_8H: (f64, f64) = (0.45, 0.90);
/// The alternative reading of the eq. (B.1) boundaries at 8 h, m/s².
pub const SQRT_ZONE_8H_ALT: (f64, f64) = (0.43, 0.86);
/// The zone in VDV terms, m/s^1.75 (ISO 2631-1 B.3.1).
pub const VDV_ZONE: (f64, f64) = (8.5, 17.0);

/// Where an exposure falls relative to the health guidance caution zone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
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

/// Zone boundaries (m/s²) for a daily exposure of `hours` by eq. (B.1): a·√(8 h/T).
/// Infinite bounds for T ≤ 0 (no exposure cannot be in any zone).
pub fn caution_zone_bounds_sqrt(hours: f64) -> (f64, f64) {
    scale_bounds(hours, 0.5)
}

/// Zone boundaries (m/s²) for a daily exposure of `hours` by eq. (B.2): a·(8 h/T)^¼.
pub fn caution_zone_bounds_fourth(hours: f64) -> (f64, f64) {
    scale_bounds(hours, 0.25)
}

fn scale_bounds(hours: f64, p: f64) -> (f64, f64) {
    if !(hours > 0.0) || !hours.is_finite() {
        return (f64::INFINITY, f64::INFINITY);
    }
    let k = (8.0 / hours).powf(p);
    (ZONE_8H.0 * k, ZONE_8H.1 * k)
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
