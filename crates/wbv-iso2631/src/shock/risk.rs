//! Annex C: daily compressive stress, the factor R over the years of exposure against the
//! age-dependent ultimate strength of the lumbar spine, and the probability of an adverse
//! health effect, for men and women.

use super::S_STAT_MPA;
use crate::error::Iso2631Error;

/// The sex of the exposed person: Annex C has constants for each.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    /// Male (the Annex C example: 82 kg).
    Male,
    /// Female (Annex C NOTE 5: 64 kg).
    Female,
}

impl Sex {
    /// "male" or "female".
    pub fn name(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }

    /// The Annex C constants for this sex.
    pub fn constants(self) -> SexConstants {
        match self {
            Sex::Male => SexConstants {
                body_mass_kg: 82.0,
                mz_mpa_per_m_s2: 0.029,
                strength_intercept_mpa: 6.75,
                strength_age_slope_mpa_per_year: 0.052,
                weibull_alpha: 1.613,
                weibull_beta: 2.799,
                r_at_10_50_90_percent: [0.72, 1.42, 2.17],
            },
            Sex::Female => SexConstants {
                body_mass_kg: 64.0,
                mz_mpa_per_m_s2: 0.025,
                strength_intercept_mpa: 6.75,
                strength_age_slope_mpa_per_year: 0.039,
                weibull_alpha: 0.959,
                weibull_beta: 3.709,
                r_at_10_50_90_percent: [0.52, 0.87, 1.20],
            },
        }
    }
}

impl std::fmt::Display for Sex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Sex {
    type Err = Iso2631Error;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "male" | "m" | "man" => Ok(Sex::Male),
            "female" | "f" | "woman" => Ok(Sex::Female),
            _ => Err(Iso2631Error::UnknownSex { name: s.to_string() }),
        }
    }
}

/// The Annex C constants of one sex. All transcribed from the 2018 edition by phonometry and
/// not checked against the text; the Weibull pair is cross-checked against Table C.2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SexConstants {
    /// Body mass of the model person, kg (documentation: m_z is for this mass).
    pub body_mass_kg: f64,
    /// m_z of Formula C.1 (S_d = m_z·D_zd), MPa per m/s².
    pub mz_mpa_per_m_s2: f64,
    /// Ultimate strength at age 0 of Formula C.4, MPa (S_u = intercept − slope·age).
    pub strength_intercept_mpa: f64,
    /// Loss of ultimate strength with age S_age of Formula C.4, MPa/year.
    pub strength_age_slope_mpa_per_year: f64,
    /// Weibull scale α of Formula C.5 (Table C.1), in units of R.
    pub weibull_alpha: f64,
    /// Weibull shape β of Formula C.5 (Table C.1).
    pub weibull_beta: f64,
    /// R for a probability of 10 %, 50 % and 90 % (Table C.2).
    pub r_at_10_50_90_percent: [f64; 3],
}

/// The person's exposure history for the factor R: b, n and N of Formula C.3.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExposureHistory {
    /// Age b at the start of exposure, years.
    pub start_age_years: f64,
    /// Number n of years of exposure.
    pub years: u32,
    /// Number N of exposure days a year.
    pub days_per_year: f64,
}

impl Default for ExposureHistory {
    /// The Annex C example's history: exposure from age 20, for 20 years, 120 days a year
    /// (transcribed; the standard's own example, not a typical driver's working life).
    fn default() -> Self {
        ExposureHistory::ANNEX_C_EXAMPLE
    }
}

impl ExposureHistory {
    /// The Annex C example: b = 20 years, n = 20 years, N = 120 days a year.
    pub const ANNEX_C_EXAMPLE: ExposureHistory = ExposureHistory { start_age_years: 20.0, years: 20, days_per_year: 120.0 };

    /// A checked history: `start_age_years` finite and 0–120, `years` at least 1,
    /// `days_per_year` in (0, 366].
    pub fn new(start_age_years: f64, years: u32, days_per_year: f64) -> Result<Self, Iso2631Error> {
        let h = ExposureHistory { start_age_years, years, days_per_year };
        h.check()?;
        Ok(h)
    }

    /// Refuses values the model cannot take (see [`new`](Self::new)).
    pub fn check(&self) -> Result<(), Iso2631Error> {
        let bad = |field: &str, value: f64, reason: &str| Err(Iso2631Error::ExposureHistory { field: field.into(), value, reason: reason.into() });
        if !(self.start_age_years.is_finite() && (0.0..=120.0).contains(&self.start_age_years)) {
            return bad("age at the start of exposure", self.start_age_years, "must be a number of years from 0 to 120");
        }
        if self.years == 0 {
            return bad("years of exposure", 0.0, "must be at least 1");
        }
        if !(self.days_per_year.is_finite() && self.days_per_year > 0.0 && self.days_per_year <= 366.0) {
            return bad("days a year", self.days_per_year, "must be more than 0 and at most 366");
        }
        Ok(())
    }

    /// Age at the end of exposure, b + n, years.
    pub fn end_age_years(&self) -> f64 {
        self.start_age_years + self.years as f64
    }
}

/// Daily compressive stress S_d = m_z·D_zd (Formula C.1), MPa, for `dzd` (m/s²).
pub fn daily_stress_mpa(dzd: f64, sex: Sex) -> f64 {
    sex.constants().mz_mpa_per_m_s2 * dzd
}

/// S_d for a man, MPa (the form earlier callers use; see [`daily_stress_mpa`]).
pub fn daily_stress(dzd: f64) -> f64 {
    daily_stress_mpa(dzd, Sex::Male)
}

/// Ultimate strength S_u = 6.75 − S_age·age (Formula C.4), MPa, at `age_years`.
pub fn ultimate_strength_mpa(age_years: f64, sex: Sex) -> f64 {
    let c = sex.constants();
    c.strength_intercept_mpa - c.strength_age_slope_mpa_per_year * age_years
}

/// R = [Σ_{i=0}^{n−1} (S_d·N^⅙ / (S_u(b+i) − S_stat))⁶]^⅙ (Formula C.3): each year i of the
/// history adds the year's dose against the strength at the age b + i reached that year,
/// S_d in MPa. Errors on an invalid history or when S_u − S_stat ≤ 0 within it.
pub fn r_factor(sed_mpa: f64, sex: Sex, history: &ExposureHistory) -> Result<f64, Iso2631Error> {
    history.check()?;
    if !(sed_mpa.is_finite() && sed_mpa >= 0.0) {
        return Err(Iso2631Error::invalid("ISO 2631-5 daily compressive stress", format!("must be finite and non-negative; got {sed_mpa} MPa")));
    }
    let num = sed_mpa * history.days_per_year.powf(1.0 / 6.0);
    let mut s = 0.0;
    for i in 0..history.years {
        let age = history.start_age_years + i as f64;
        let su = ultimate_strength_mpa(age, sex);
        if su - S_STAT_MPA <= 0.0 {
            return Err(Iso2631Error::StrengthExhausted { sex: sex.name().into(), age, strength_mpa: su, static_mpa: S_STAT_MPA });
        }
        s += (num / (su - S_STAT_MPA)).powi(6);
    }
    Ok(s.powf(1.0 / 6.0))
}

/// Probability P = 1 − exp(−(R/α)^β) (0…1) of an adverse health effect (Formula C.5).
pub fn injury_probability(r: f64, sex: Sex) -> f64 {
    let c = sex.constants();
    1.0 - (-(r.max(0.0) / c.weibull_alpha).powf(c.weibull_beta)).exp()
}

/// The R at which P reaches `p` (0 < p < 1): R = α·(−ln(1 − p))^{1/β}.
pub fn r_for_probability(p: f64, sex: Sex) -> f64 {
    let c = sex.constants();
    c.weibull_alpha * (-(1.0 - p).ln()).powf(1.0 / c.weibull_beta)
}

/// What every ISO 2631-5 assessment rests on, for output.
const BASIS: &str = "ISO 2631-5:2018: clause 5 (Formulae 1 to 5: seat-to-spine transfer function, dose of the positive response \
peaks, daily dose) and Annex C (Formulae C.1 to C.5, Tables C.1 and C.2: compressive stress, R over the years of exposure, \
probability of an adverse health effect to the lumbar vertebral end-plates). Applies to seated persons, to the unweighted \
vertical (z) acceleration measured at the seat beneath the ischial tuberosities, with peaks up to 137.3 m/s² (14 g) over \
0.01 to 80 Hz. The standard sets no limit value: P is a probability, not a verdict.";

/// The assumptions every ISO 2631-5 assessment carries, for output.
const ASSUMPTIONS: [&str; 4] = [
    "The coefficients (transfer function, 1.07, m_z, strength regression, Weibull constants, Table C.2) are as transcribed \
     from the 2018 edition by a public implementation (phonometry), not checked against the standard's text; cross-checked: \
     the transcribed Annex D filter matches the transfer function, the Weibull constants give Table C.2, and the Annex C \
     example is reproduced.",
    "S_stat = 0.281 MPa for both sexes, the value Annex C prints: it reproduces both printed examples (male R 1.22, female \
     R 0.97), which m_z·9.81 does not for the female.",
    "R counts whole years: year i of the history (i = 0 to n − 1) is set against the strength at age b + i.",
    "The ages for which the strength regression holds are not known to us: exposure before 18 or after 65 is flagged, \
     not refused.",
];

/// The ISO 2631-5 Annex C assessment of one person's daily dose over an exposure history.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ShockAssessment {
    /// Daily dose D_zd, m/s².
    pub dzd: f64,
    /// Daily compressive stress S_d = m_z·D_zd, MPa (S_ed in the 2004 edition).
    pub sed_mpa: f64,
    /// The factor R (Formula C.3), dimensionless.
    pub r: f64,
    /// Probability of an adverse health effect, 0…1 (Formula C.5).
    pub probability: f64,
    /// Sex whose constants are used.
    pub sex: Sex,
    /// The exposure history R is accumulated over.
    pub history: ExposureHistory,
    /// The constants used.
    pub constants: SexConstants,
    /// Static stress S_stat, MPa.
    pub s_stat_mpa: f64,
    /// Ultimate strength S_u in the first and in the last year of exposure, MPa.
    pub strength_first_last_mpa: [f64; 2],
    /// Where the inputs lie outside what the model is known to cover, in plain language.
    pub notes: Vec<String>,
    /// What the figures rest on.
    pub basis: &'static str,
    /// The values that are assumptions rather than sources.
    pub assumptions: Vec<&'static str>,
}

impl ShockAssessment {
    /// Assesses a daily dose `dzd` (m/s²) for `sex` over `history`. Errors on a negative or
    /// non-finite dose, an invalid history or one that outlasts the strength model.
    pub fn new(dzd: f64, sex: Sex, history: &ExposureHistory) -> Result<Self, Iso2631Error> {
        if !(dzd.is_finite() && dzd >= 0.0) {
            return Err(Iso2631Error::invalid("ISO 2631-5 daily dose D_zd", format!("must be finite and non-negative; got {dzd} m/s²")));
        }
        let sed = daily_stress_mpa(dzd, sex);
        let r = r_factor(sed, sex, history)?;
        let mut notes = Vec::new();
        if *history == ExposureHistory::ANNEX_C_EXAMPLE {
            notes.push(
                "The exposure history is the Annex C example's (exposure from age 20, for 20 years, 120 days a year), the \
                 default: R and P are for that history, not necessarily this driver's; give the driver's own."
                    .to_string(),
            );
        }
        if history.start_age_years < 18.0 {
            notes.push(format!("Exposure starts at age {}: the strength model is for adult spines (assumed from 18 years).", history.start_age_years));
        }
        if history.end_age_years() > 65.0 {
            notes.push(format!(
                "Exposure lasts to age {}: beyond 65 the strength regression is extrapolated (its age range is assumed to end there).",
                history.end_age_years()
            ));
        }
        let last = history.start_age_years + (history.years - 1) as f64;
        Ok(ShockAssessment {
            dzd,
            sed_mpa: sed,
            r,
            probability: injury_probability(r, sex),
            sex,
            history: *history,
            constants: sex.constants(),
            s_stat_mpa: S_STAT_MPA,
            strength_first_last_mpa: [ultimate_strength_mpa(history.start_age_years, sex), ultimate_strength_mpa(last, sex)],
            notes,
            basis: BASIS,
            assumptions: ASSUMPTIONS.to_vec(),
        })
    }
}
