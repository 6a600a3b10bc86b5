//! What is minimised and what is limited: metrics of the response in one scenario, combined
//! over scenarios into objectives and constraints.
//!
//! An objective is the weighted mean of its metric over the scenarios (each scenario's
//! `weight`), or the metric of one named scenario. A constraint must hold in every scenario
//! (its worst scenario counts), or in the one it names.

use super::OptimizeError;
use crate::error::Result;

/// A scalar figure of the response in one scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// ISO 2631-1 Wk-weighted r.m.s. vertical acceleration of the seat surface a_w, m/s².
    SeatAw,
    /// Unweighted r.m.s. vertical acceleration of the head, m/s².
    HeadRms,
    /// Vibration dose value of the Wk-weighted seat acceleration over the scenario's
    /// duration, m/s^1.75.
    SeatVdv,
    /// r.m.s. deflection of the seat suspension link (seat working space), m.
    SeatTravelRms,
    /// Largest absolute deflection of the seat suspension link, m.
    SeatTravelPeak,
    /// r.m.s. dynamic tyre force over the static tyre load, of the worst tyre (dimensionless).
    TyreLoadRms,
    /// Static deflection of the seat suspension link under standard gravity, m (its absolute
    /// value, from the static equilibrium of [`crate::model::Statics`]): how far the seat
    /// settles from the spring's unloaded length under its occupant. The same in every
    /// scenario.
    SeatStaticSag,
    /// Natural frequency of the seat with its occupant on the seat suspension link, Hz:
    /// f = √(k_s/m)/(2π) with k_s the seat link's stiffness and m the mass it carries at rest
    /// (its static force over g: seat plus occupant). Equivalently f = √(g/δ)/(2π) with δ the
    /// static sag, so a bound on one is a bound on the other. It treats seat and occupant as
    /// one rigid mass on the seat spring over a fixed floor (the occupant's own compliance and
    /// the cab's motion, which lower the coupled frequency somewhat, are left out). The same in
    /// every scenario.
    SeatNaturalFrequency,
    /// Fraction of the time the worst tyre's total load (static plus dynamic) would be
    /// negative, 0–1: the linear validity of [`crate::sim::validity`] (random road: the
    /// Gaussian P(load < 0) = Φ(−L₀/σ_F); sine: arccos(L₀/F̂)/π; time run: the fraction of
    /// samples). A candidate evaluated by the nonlinear simulation (it left its linear range,
    /// see [`crate::optimize::evaluate`]): the fraction of the run the worst unilateral tyre
    /// spends in the air.
    TyreLiftOffFraction,
    /// Impacts on the seat suspension link's end-stops per hour of such driving, 1/h: the
    /// impacts the exact piecewise-linear simulation ([`crate::sim::piecewise`]) counts in a
    /// time run of the scenario from rest (its road, duration and rate, the start-up included)
    /// with every end-stop and unilateral tyre of the candidate, times 3600 over the run's
    /// duration. 0 for a seat link without stops (no run is made). Every scenario method
    /// makes this run when the metric is asked for.
    EndstopImpactsPerHour,
    /// SEAT value of the seat part for the spec's input class (`seat_class = "AG2"`), the
    /// ratio of seat-surface over platform Wk-weighted r.m.s. (dimensionless, ISO 10326-1):
    /// the frequency-domain SEAT of [`crate::seat_test::seat_by_frequency`], the mean of the
    /// light (55 kg) and the heavy (98 kg) test person, each a rigid mass on the seat body (the
    /// seat test's default), end-stops ignored. The seat part is the candidate model itself
    /// when it is one (one base contact and a seat), else the seat split from it
    /// ([`crate::model::parts::split`]); the model's own occupant is not used. The same in
    /// every scenario.
    SeatFactor,
    /// Transmissibility at resonance of the damping test (dimensionless, seat over platform
    /// acceleration): the seat part loaded by the 75 kg inert mass, swept from half to twice
    /// its lowest natural frequency, as [`crate::seat_test::damping_test`]: for a seat with
    /// end-stops its piecewise-linear time sweep, for a linear seat the FRF peak the sweep
    /// equals ([`crate::seat_test::damping::linear_damping_peak`]). The same in every scenario.
    DampingTransmissibility,
    /// ISO 2631-1 Wd-weighted r.m.s. fore-aft acceleration of the seat surface a_wx, m/s²
    /// (the seat's x axis, docs/models.md §9: a seat-pad accelerometer's, with the tilt of
    /// gravity, unless the model says `seat_axes = "inertial"`); 0 when the seat cannot move
    /// fore-aft in the model.
    SeatAwX,
    /// The same laterally, a_wy (Wd), m/s².
    SeatAwY,
    /// The seat's vibration total value for health, a_v = √((1.4·a_wx)² + (1.4·a_wy)² + a_wz²),
    /// m/s² (ISO 2631-1 §6.5 with the seat's k of Annex B).
    SeatAv,
    /// The Directive's daily exposure A(8) for 8 hours a day of the scenario: the highest of
    /// 1.4·a_wx, 1.4·a_wy and a_wz, m/s² (2002/44/EC; the governing axis).
    SeatA8,
}

/// Number of metrics, the length of [`Metric::ALL`].
pub const METRIC_COUNT: usize = 16;

impl Metric {
    /// Every metric, in the order of [`Metric::index`].
    pub const ALL: [Metric; METRIC_COUNT] = [
        Metric::SeatAw,
        Metric::HeadRms,
        Metric::SeatVdv,
        Metric::SeatTravelRms,
        Metric::SeatTravelPeak,
        Metric::TyreLoadRms,
        Metric::SeatStaticSag,
        Metric::SeatNaturalFrequency,
        Metric::TyreLiftOffFraction,
        Metric::EndstopImpactsPerHour,
        Metric::SeatFactor,
        Metric::DampingTransmissibility,
        Metric::SeatAwX,
        Metric::SeatAwY,
        Metric::SeatAv,
        Metric::SeatA8,
    ];

    /// The name written in a spec.
    pub fn name(self) -> &'static str {
        match self {
            Metric::SeatAw => "seat_aw",
            Metric::HeadRms => "head_rms",
            Metric::SeatVdv => "seat_vdv",
            Metric::SeatTravelRms => "seat_travel_rms",
            Metric::SeatTravelPeak => "seat_travel_peak",
            Metric::TyreLoadRms => "tyre_load_rms",
            Metric::SeatStaticSag => "seat_static_sag",
            Metric::SeatNaturalFrequency => "seat_natural_frequency",
            Metric::TyreLiftOffFraction => "tyre_lift_off_fraction",
            Metric::EndstopImpactsPerHour => "endstop_impacts_per_hour",
            Metric::SeatFactor => "seat_factor",
            Metric::DampingTransmissibility => "damping_transmissibility",
            Metric::SeatAwX => "seat_aw_x",
            Metric::SeatAwY => "seat_aw_y",
            Metric::SeatAv => "seat_av",
            Metric::SeatA8 => "seat_a8",
        }
    }

    /// `value` and its unit, for a label or a message: `0.025 m`; a ratio (unit 1) bare.
    pub fn with_unit(self, value: f64) -> String {
        match self.unit() {
            "1" => format!("{value}"),
            u => format!("{value} {u}"),
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::SeatAw | Metric::HeadRms | Metric::SeatAwX | Metric::SeatAwY | Metric::SeatAv | Metric::SeatA8 => "m/s²",
            Metric::SeatVdv => "m/s^1.75",
            Metric::SeatTravelRms | Metric::SeatTravelPeak | Metric::SeatStaticSag => "m",
            Metric::SeatNaturalFrequency => "Hz",
            Metric::EndstopImpactsPerHour => "1/h",
            Metric::TyreLoadRms | Metric::TyreLiftOffFraction | Metric::SeatFactor | Metric::DampingTransmissibility => "1",
        }
    }

    /// What it is, for people.
    pub fn describe(self) -> &'static str {
        match self {
            Metric::SeatAw => "seat a_w (Wk-weighted r.m.s. vertical acceleration)",
            Metric::SeatAwX => "seat a_wx (Wd-weighted r.m.s. fore-aft acceleration)",
            Metric::SeatAwY => "seat a_wy (Wd-weighted r.m.s. lateral acceleration)",
            Metric::SeatAv => "seat vibration total value √((1.4·a_wx)² + (1.4·a_wy)² + a_wz²)",
            Metric::SeatA8 => "A(8) for 8 h a day: the highest of 1.4·a_wx, 1.4·a_wy, a_wz (Directive 2002/44/EC)",
            Metric::HeadRms => "head r.m.s. acceleration",
            Metric::SeatVdv => "seat VDV (Wk)",
            Metric::SeatTravelRms => "seat travel r.m.s. (seat link deflection)",
            Metric::SeatTravelPeak => "seat travel peak (seat link deflection)",
            Metric::TyreLoadRms => "dynamic tyre load r.m.s. / static load (worst tyre)",
            Metric::SeatStaticSag => "static sag of the seat link under gravity",
            Metric::SeatNaturalFrequency => "seat natural frequency √(k_s/m)/2π, m the mass the seat link carries",
            Metric::TyreLiftOffFraction => "fraction of the time a tyre would pull (worst tyre)",
            Metric::EndstopImpactsPerHour => "impacts on the seat link's end-stops per hour (nonlinear time run)",
            Metric::SeatFactor => "SEAT value of the seat part for seat_class (frequency domain, mean of the light and heavy person)",
            Metric::DampingTransmissibility => "damping-test transmissibility at resonance (75 kg inert mass; time sweep with end-stops, FRF peak without)",
        }
    }

    /// Position in [`Metric::ALL`].
    pub fn index(self) -> usize {
        Metric::ALL.iter().position(|&m| m == self).expect("listed")
    }

    /// Whether a random response (a spectrum) cannot give it: it needs a time series.
    pub fn needs_series(self) -> bool {
        matches!(self, Metric::SeatVdv | Metric::SeatTravelPeak)
    }

    /// Whether it is a property of the design at rest, the same in every scenario.
    pub fn is_static(self) -> bool {
        matches!(self, Metric::SeatStaticSag | Metric::SeatNaturalFrequency | Metric::SeatFactor | Metric::DampingTransmissibility)
    }

    /// Whether it is computed only when a spec asks for it (the seat test's, and the seat's
    /// horizontal axes, which cost extra rows and weightings in every evaluation).
    pub fn on_request(self) -> bool {
        self.is_seat_test() || self.is_seat_horizontal()
    }

    /// Whether it needs the seat's fore-aft and lateral axes (a_wx, a_wy, or their combinations).
    pub fn is_seat_horizontal(self) -> bool {
        matches!(self, Metric::SeatAwX | Metric::SeatAwY | Metric::SeatAv | Metric::SeatA8)
    }

    /// Whether it is a figure of the seat test of the seat part ([`crate::seat_test`]).
    pub fn is_seat_test(self) -> bool {
        matches!(self, Metric::SeatFactor | Metric::DampingTransmissibility)
    }

    /// Parses a spec name, listing the valid ones when it is unknown.
    pub fn parse(s: &str) -> Result<Metric> {
        Metric::ALL.iter().copied().find(|m| m.name() == s.trim()).ok_or_else(|| {
            OptimizeError::UnknownMetric {
                given: s.to_string(),
                suggestion: crate::names::did_you_mean(s.trim(), Metric::ALL.iter().map(|m| m.name())),
                valid: Metric::ALL.iter().map(|m| format!("{} ({}, {})", m.name(), m.describe(), m.unit())).collect::<Vec<_>>().join(", "),
            }
            .into()
        })
    }
}

/// Values of every metric in one scenario (NaN where the scenario's method does not give it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenarioMetrics(pub [f64; METRIC_COUNT]);

impl ScenarioMetrics {
    /// The value of `m`, in its unit.
    pub fn get(&self, m: Metric) -> f64 {
        self.0[m.index()]
    }
}

/// One objective to minimise.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// What is measured.
    pub metric: Metric,
    /// Index of the one scenario it is measured in; `None`: the weighted mean over all.
    pub scenario: Option<usize>,
    /// Weight in a GA's weighted sum (several objectives), dimensionless.
    pub weight: Option<f64>,
}

impl Objective {
    /// Its value over the scenarios, in the metric's unit.
    pub fn value(&self, metrics: &[ScenarioMetrics], weights: &[f64]) -> f64 {
        match self.scenario {
            Some(s) => metrics[s].get(self.metric),
            None => {
                let total: f64 = weights.iter().sum();
                metrics.iter().zip(weights).map(|(m, w)| w * m.get(self.metric)).sum::<f64>() / total
            }
        }
    }

    /// A label with unit, e.g. `seat_aw [m/s²]` or `seat_aw@field [m/s²]`.
    pub fn label(&self, scenario_names: &[String]) -> String {
        match self.scenario {
            Some(s) => format!("{}@{} [{}]", self.metric.name(), scenario_names[s], self.metric.unit()),
            None => format!("{} [{}]", self.metric.name(), self.metric.unit()),
        }
    }
}

/// Which side of a constraint's limit is allowed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// value ≤ limit, in the metric's unit (positive).
    AtMost(f64),
    /// value ≥ limit, in the metric's unit (positive).
    AtLeast(f64),
}

impl Bound {
    /// The limit, in the metric's unit.
    pub fn limit(self) -> f64 {
        match self {
            Bound::AtMost(x) | Bound::AtLeast(x) => x,
        }
    }

    /// The upper limit, when it is one.
    pub fn max(self) -> Option<f64> {
        match self {
            Bound::AtMost(x) => Some(x),
            Bound::AtLeast(_) => None,
        }
    }

    /// The lower limit, when it is one.
    pub fn min(self) -> Option<f64> {
        match self {
            Bound::AtLeast(x) => Some(x),
            Bound::AtMost(_) => None,
        }
    }
}

/// A limit on a metric: an upper (`max`) or a lower (`min`) one.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// What is limited.
    pub metric: Metric,
    /// Index of the one scenario it applies to; `None`: every scenario.
    pub scenario: Option<usize>,
    /// The allowed side of the limit, in the metric's unit.
    pub bound: Bound,
}

impl Constraint {
    /// Its value: the metric in its scenario, or the worst over all (the largest for an upper
    /// limit, the smallest for a lower one), in the metric's unit; NaN when any is NaN.
    pub fn value(&self, metrics: &[ScenarioMetrics]) -> f64 {
        match self.scenario {
            Some(s) => metrics[s].get(self.metric),
            None => {
                let values = metrics.iter().map(|m| m.get(self.metric));
                match self.bound {
                    Bound::AtMost(_) => values.fold(f64::NEG_INFINITY, |a, b| if b.is_nan() || a.is_nan() { f64::NAN } else { a.max(b) }),
                    Bound::AtLeast(_) => values.fold(f64::INFINITY, |a, b| if b.is_nan() || a.is_nan() { f64::NAN } else { a.min(b) }),
                }
            }
        }
    }

    /// Relative excess beyond the limit, (value − max)/max or (min − value)/min, or 0 when it
    /// holds; ∞ for NaN.
    pub fn violation(&self, value: f64) -> f64 {
        if value.is_nan() {
            return f64::INFINITY;
        }
        match self.bound {
            Bound::AtMost(max) => ((value - max) / max).max(0.0),
            Bound::AtLeast(min) => ((min - value) / min).max(0.0),
        }
    }

    /// A label, e.g. `seat_travel_rms ≤ 0.025 m` or `seat_natural_frequency ≥ 1.5 Hz`.
    pub fn label(&self, scenario_names: &[String]) -> String {
        let at = self.scenario.map(|s| format!("@{}", scenario_names[s])).unwrap_or_default();
        let op = match self.bound {
            Bound::AtMost(_) => "≤",
            Bound::AtLeast(_) => "≥",
        };
        format!("{}{at} {op} {}", self.metric.name(), self.metric.with_unit(self.bound.limit()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bound's label carries the metric's unit, except a ratio's "1".
    #[test]
    fn a_label_gives_the_unit_but_not_a_ratios_one() {
        let c = |metric, bound| Constraint { metric, scenario: None, bound };
        assert_eq!(c(Metric::SeatTravelRms, Bound::AtMost(0.025)).label(&[]), "seat_travel_rms ≤ 0.025 m");
        assert_eq!(c(Metric::DampingTransmissibility, Bound::AtMost(2.0)).label(&[]), "damping_transmissibility ≤ 2");
        assert_eq!(Metric::SeatFactor.with_unit(0.8), "0.8");
    }
}
