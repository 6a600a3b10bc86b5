//! Static equilibrium under gravity: how far each DOF settles and each link deflects when the
//! model is put down on a flat road, and the preloads the nonlinear links carry there.
//!
//! Every analysis measures q from this equilibrium. A unilateral tyre's total force is its
//! static preload plus the dynamic force, so the preloads computed here are what decides when
//! a wheel leaves the road; a stroke measured from the unloaded length is placed by the static
//! deflection of its link.

use super::{LinkContact, Model, StopsFrom};
use crate::assembly::{DofKind, LinearSystem};
use crate::error::Result;
use nalgebra::DVector;
use serde::Serialize;
use thiserror::Error;

/// Standard gravity, m/s² (ISO 80000-3), used by every verb for the static equilibrium.
pub const STANDARD_GRAVITY: f64 = wbv_iso2631::record::G;

/// wbv's default bound on a link's static deflection, m, for links without a stroke: a
/// deflection beyond it is reported as a warning on every verb (it is how a stiffness typed in
/// the wrong unit shows, e.g. k = 4 N/m for 4 kN/m). A choice of wbv's, not a standard: 0.1 m
/// is more than a tractor tyre, seat or suspension spring deflects under its static load.
pub const DEFAULT_SAG_BOUND_M: f64 = 0.1;

/// Why a model has no static equilibrium wbv can use.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StaticsError {
    /// Gravity is not a finite number.
    #[error("gravity must be finite, got {0} m/s²")]
    Gravity(f64),
    /// The stiffness matrix is singular: some DOF has no elastic path to the road.
    #[error("the model has no static equilibrium: DOF '{dof}' has no elastic path to the road (the stiffness matrix is not positive definite); add a spring to it")]
    NoEquilibrium {
        /// The DOF that moves most in the free motion.
        dof: String,
    },
    /// The stiffness matrix is not positive definite (the plain static deflection, without naming a DOF).
    #[error("the stiffness matrix is not positive definite: the model has no static equilibrium")]
    NotPositiveDefinite,
    /// A unilateral link would pull at rest: its wheel could not stand on the road.
    #[error("link '{link}' is unilateral (it can only push on the road) but at rest it would pull with {force_n:.1} N: the model cannot stand on its tyres; check the masses and which way the link points (upper = the body it carries)")]
    UnilateralPulls {
        /// The link.
        link: String,
        /// Its static force, N (tension positive).
        force_n: f64,
    },
    /// A stroke measured from the unloaded length leaves the static equilibrium on a stop.
    #[error("link '{link}': at rest it deflects {deflection_m:.4} m, which is already on its {side} stop (travel {travel_m} m from the unloaded length); the static equilibrium sits on a stop: give a stiffer spring, a longer stroke, or travels from the equilibrium (stops.from = \"equilibrium\")")]
    OnStop {
        /// The link.
        link: String,
        /// Its static deflection, m (negative when compressed).
        deflection_m: f64,
        /// `extension` or `compression`.
        side: &'static str,
        /// The travel of that side as written, m.
        travel_m: f64,
    },
}

/// One body at rest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyStatic {
    /// Body name.
    pub name: String,
    /// Static displacement of its centre of gravity, m (z up: negative when it settles).
    pub heave_m: f64,
    /// Sag: how far it settles, m (−heave).
    pub sag_m: f64,
    /// Static pitch, rad (nose down positive), when the body has a pitch DOF.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_rad: Option<f64>,
    /// Static roll, rad (right side down positive), when the body has a roll DOF.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_rad: Option<f64>,
}

/// One link at rest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkStatic {
    /// Link name.
    pub name: String,
    /// Static deflection, m (upper point minus lower point: negative when compressed).
    pub deflection_m: f64,
    /// Static force k·δ, N (tension positive: negative when it carries load in compression).
    pub force_n: f64,
    /// Whether the link stands on a road contact (a tyre).
    pub tyre: bool,
    /// Whether it is unilateral.
    pub unilateral: bool,
    /// Its stops as dynamic deflections from the equilibrium, m: (extension stop at +e,
    /// compression stop at −c, both travels positive), when it has stops.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stops_from_equilibrium: Option<(Option<f64>, Option<f64>)>,
    /// The bound its static deflection is held to for the sag warning, m: its stroke when it
    /// has stops on both sides, else [`DEFAULT_SAG_BOUND_M`].
    pub sag_bound_m: f64,
    /// Whether that bound is the link's stroke (else wbv's default).
    pub sag_bound_is_stroke: bool,
}

/// The static equilibrium of a model under gravity (flat road, u = 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Statics {
    /// Gravity, m/s².
    pub g: f64,
    /// Every body.
    pub bodies: Vec<BodyStatic>,
    /// Every link, in model order.
    pub links: Vec<LinkStatic>,
    /// The static displacement of every DOF, m and rad, in the system's DOF order.
    #[serde(skip)]
    pub q: DVector<f64>,
}

/// A static deflection beyond its bound: the model's data (a unit error in k, a soft spring)
/// put the equilibrium where no real link could hold it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SagWarning {
    /// The link.
    pub link: String,
    /// Its static deflection, m.
    pub deflection_m: f64,
    /// The bound, m.
    pub bound_m: f64,
    /// Whether the bound is the link's stroke (else wbv's default).
    pub bound_is_stroke: bool,
}

impl SagWarning {
    /// The warning for people.
    pub fn message(&self) -> String {
        let what =
            if self.bound_is_stroke { format!("its stroke of {:.3} m", self.bound_m) } else { format!("wbv's bound of {} m (links without a stroke)", self.bound_m) };
        format!(
            "link '{}' deflects {:.3} m under gravity, more than {what}: check its stiffness and its unit (N/m); a real {} would sit on its stops",
            self.link,
            self.deflection_m.abs(),
            if self.bound_is_stroke { "seat" } else { "spring" }
        )
    }
}

impl Statics {
    /// The equilibrium of `model` (assembled as `sys`) under gravity `g`, m/s². Fails when there
    /// is none (a free DOF), when a unilateral link would pull at rest, or when a stroke
    /// measured from the unloaded length leaves it on a stop.
    pub fn new(model: &Model, sys: &LinearSystem, g: f64) -> std::result::Result<Statics, StaticsError> {
        if !g.is_finite() {
            return Err(StaticsError::Gravity(g));
        }
        let q = solve(sys, g)?;
        let bodies = model
            .bodies
            .iter()
            .enumerate()
            .map(|(bi, b)| {
                let of = |kind: DofKind| sys.dofs.iter().position(|d| d.body == bi && d.kind == kind).map(|i| q[i]);
                let heave = of(DofKind::Heave).unwrap_or(0.0);
                BodyStatic { name: b.name.clone(), heave_m: heave, sag_m: -heave, pitch_rad: of(DofKind::Pitch), roll_rad: of(DofKind::Roll) }
            })
            .collect();
        let mut links = Vec::new();
        for (l, map) in model.links.iter().zip(&sys.links) {
            let d = map.a.dot(&q);
            let force = l.k * d;
            let unilateral = l.contact == LinkContact::Unilateral;
            if unilateral && force > 0.0 {
                return Err(StaticsError::UnilateralPulls { link: map.name.clone(), force_n: force });
            }
            if let Some(s) = &l.stops {
                if s.from == StopsFrom::Unloaded {
                    if let Some(e) = s.extension.filter(|&e| d >= e) {
                        return Err(StaticsError::OnStop { link: map.name.clone(), deflection_m: d, side: "extension", travel_m: e });
                    }
                    if let Some(c) = s.compression.filter(|&c| d <= -c) {
                        return Err(StaticsError::OnStop { link: map.name.clone(), deflection_m: d, side: "compression", travel_m: c });
                    }
                }
            }
            let stroke = l.stops.map_or(f64::INFINITY, |s| s.stroke());
            links.push(LinkStatic {
                name: map.name.clone(),
                deflection_m: d,
                force_n: force,
                tyre: map.contact.is_some(),
                unilateral,
                stops_from_equilibrium: l.stops.map(|s| s.from_equilibrium(d)),
                sag_bound_m: if stroke.is_finite() { stroke } else { DEFAULT_SAG_BOUND_M },
                sag_bound_is_stroke: stroke.is_finite(),
            });
        }
        Ok(Statics { g, bodies, links, q })
    }

    /// The links whose static deflection passes their bound (the stroke of a link with stops on
    /// both sides, else [`DEFAULT_SAG_BOUND_M`]).
    pub fn sag_warnings(&self) -> Vec<SagWarning> {
        self.links
            .iter()
            .filter(|l| l.deflection_m.abs() > l.sag_bound_m)
            .map(|l| SagWarning { link: l.name.clone(), deflection_m: l.deflection_m, bound_m: l.sag_bound_m, bound_is_stroke: l.sag_bound_is_stroke })
            .collect()
    }

    /// The static record of link `name`.
    pub fn link(&self, name: &str) -> Option<&LinkStatic> {
        self.links.iter().find(|l| l.name == name)
    }
}

/// The sag warnings of `model` at standard gravity, for verbs that do not otherwise need the
/// statics; a model whose equilibrium cannot be computed gives none here (the verb's own
/// assembly reports why).
pub fn sag_warnings(model: &Model) -> Vec<SagWarning> {
    LinearSystem::assemble(model).ok().and_then(|sys| Statics::new(model, &sys, STANDARD_GRAVITY).ok()).map(|s| s.sag_warnings()).unwrap_or_default()
}

/// q = K⁻¹·f with f = −m·g on each heave DOF (z up) and zero moments (gravity acts at each
/// body's centre of gravity).
fn solve(sys: &LinearSystem, g: f64) -> std::result::Result<DVector<f64>, StaticsError> {
    let f = DVector::from_iterator(sys.n(), sys.dofs.iter().enumerate().map(|(i, d)| if d.kind == DofKind::Heave { -sys.m[(i, i)] * g } else { 0.0 }));
    match sys.k.clone().cholesky() {
        Some(c) => Ok(c.solve(&f)),
        None => {
            let eig = nalgebra::SymmetricEigen::new(sys.k.clone());
            let imin = eig.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |x| x.0);
            let free = eig.eigenvectors.column(imin).iamax();
            Err(StaticsError::NoEquilibrium { dof: sys.dofs.get(free).map_or_else(String::new, |d| d.name.clone()) })
        }
    }
}

/// Static displacement of every DOF under gravity `g` (m/s², e.g. 9.81), m and rad:
/// q = K⁻¹·f with f = −m·g on each heave DOF (z up) and zero moments (gravity acts at each
/// body's centre of gravity). The road is flat (u = 0).
pub fn static_deflection(sys: &LinearSystem, g: f64) -> Result<DVector<f64>> {
    if !g.is_finite() {
        return Err(StaticsError::Gravity(g).into());
    }
    Ok(solve(sys, g).map_err(|_| StaticsError::NotPositiveDefinite)?)
}

/// Static deflection of every link under gravity, m (upper point minus lower point: negative
/// when compressed), with its name, in model order.
pub fn static_link_deflections(sys: &LinearSystem, g: f64) -> Result<Vec<(String, f64)>> {
    let q = static_deflection(sys, g)?;
    Ok(sys.links.iter().map(|l| (l.name.clone(), l.a.dot(&q))).collect())
}
