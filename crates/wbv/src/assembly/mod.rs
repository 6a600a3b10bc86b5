//! From topology to matrices: M q̈ + C q̇ + K q = B_k u(t) + B_c u̇(t).
//!
//! Each link contributes through its deflection δ = a·q − e·u, where a maps the DOFs to the
//! relative displacement of its two attachment points (z − x·θ + y·φ on each body) and e selects
//! the road contact under its lower end. Then K = Σ k a aᵀ, C = Σ c a aᵀ, B_k = Σ k a eᵀ,
//! B_c = Σ c a eᵀ: symmetric by construction, never typed by hand.

mod state_space;

pub use state_space::{OutputKind, OutputMap, StateSpace};

use crate::error::{Result, WbvError};
use crate::model::{LowerEnd, Model, Point};
use nalgebra::{DMatrix, DVector};

/// An eigenvalue of the state matrix whose imaginary part is at most this fraction of the
/// spectrum's scale (the largest |λ|, at least 1 s⁻¹) is taken as real: an overdamped root,
/// not half of a complex pair. One rule for the modes, the modal stepper and the FRF.
pub const REAL_EIGENVALUE_TOLERANCE: f64 = 1e-10;

/// Whether an eigenvalue with imaginary part `im` (s⁻¹) is real on a spectrum of `scale` (s⁻¹).
pub fn is_real_eigenvalue(im: f64, scale: f64) -> bool {
    im.abs() <= REAL_EIGENVALUE_TOLERANCE * scale
}

/// What a degree of freedom measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DofKind {
    /// Vertical displacement of a body's centre of gravity, m (up positive).
    Heave,
    /// Rotation about y, rad (nose down positive).
    Pitch,
    /// Rotation about x, rad (right side down positive).
    Roll,
}

/// One generalised coordinate of the assembled system.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    /// Name used everywhere (`head`, `body_pitch`).
    pub name: String,
    /// Index of its body in the model.
    pub body: usize,
    /// Heave, pitch or roll.
    pub kind: DofKind,
    /// Symbol of the coordinate in printed equations (`y1`, `θ_body`).
    pub symbol: String,
    /// Symbol of its mass or inertia (`m_h`, `I_yy`).
    pub inertia_symbol: String,
}

impl Dof {
    /// SI unit of the coordinate.
    pub fn unit(&self) -> &'static str {
        match self.kind {
            DofKind::Heave => "m",
            DofKind::Pitch | DofKind::Roll => "rad",
        }
    }
}

/// A link seen from the DOFs: deflection δ = a·q − (u of `contact`), force k·δ + c·δ̇.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkMap {
    /// Link name.
    pub name: String,
    /// Stiffness, N/m.
    pub k: f64,
    /// Damping, N·s/m.
    pub c: f64,
    /// Symbols for printed equations.
    pub k_symbol: String,
    /// Symbols for printed equations.
    pub c_symbol: String,
    /// Gradient of the deflection with respect to q (length n).
    pub a: DVector<f64>,
    /// Road contact under the lower end, if any.
    pub contact: Option<usize>,
}

/// The assembled linear system of a model.
#[derive(Debug, Clone)]
pub struct LinearSystem {
    /// Generalised coordinates, in matrix order.
    pub dofs: Vec<Dof>,
    /// Road contact names, in input order.
    pub contacts: Vec<String>,
    /// Symbol of each road input (`u_f`).
    pub contact_symbols: Vec<String>,
    /// Links, in model order.
    pub links: Vec<LinkMap>,
    /// Mass matrix, kg and kg·m².
    pub m: DMatrix<f64>,
    /// Damping matrix, N·s/m (and N·m·s/rad).
    pub c: DMatrix<f64>,
    /// Stiffness matrix, N/m (and N·m/rad).
    pub k: DMatrix<f64>,
    /// Road displacement input matrix, N/m.
    pub bk: DMatrix<f64>,
    /// Road velocity input matrix, N·s/m.
    pub bc: DMatrix<f64>,
}

impl LinearSystem {
    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Index of the DOF with this name.
    pub fn dof_index(&self, name: &str) -> Option<usize> {
        self.dofs.iter().position(|d| d.name == name)
    }

    /// Assembles a validated model. Fails when the stiffness matrix is singular (a body or a
    /// rotation with no elastic path to the road), naming the DOF that is free.
    pub fn assemble(model: &Model) -> Result<LinearSystem> {
        let mut dofs = Vec::new();
        // body index → (heave, pitch, roll) DOF indices
        let mut index = Vec::new();
        for (bi, b) in model.bodies.iter().enumerate() {
            let heave = dofs.len();
            dofs.push(Dof {
                name: b.name.clone(),
                body: bi,
                kind: DofKind::Heave,
                symbol: b.coordinate.clone().unwrap_or_else(|| format!("z_{}", b.name)),
                inertia_symbol: b.symbol.clone().unwrap_or_else(|| format!("m_{}", b.name)),
            });
            let pitch = b.pitch_inertia.map(|_| {
                dofs.push(Dof {
                    name: format!("{}_pitch", b.name),
                    body: bi,
                    kind: DofKind::Pitch,
                    symbol: format!("θ_{}", b.name),
                    inertia_symbol: format!("I_yy,{}", b.name),
                });
                dofs.len() - 1
            });
            let roll = b.roll_inertia.map(|_| {
                dofs.push(Dof {
                    name: format!("{}_roll", b.name),
                    body: bi,
                    kind: DofKind::Roll,
                    symbol: format!("φ_{}", b.name),
                    inertia_symbol: format!("I_xx,{}", b.name),
                });
                dofs.len() - 1
            });
            index.push((heave, pitch, roll));
        }
        let n = dofs.len();
        let nc = model.contacts.len();
        let mut m = DMatrix::zeros(n, n);
        for (bi, b) in model.bodies.iter().enumerate() {
            let (h, p, r) = index[bi];
            m[(h, h)] = b.mass;
            if let (Some(p), Some(i)) = (p, b.pitch_inertia) {
                m[(p, p)] = i;
            }
            if let (Some(r), Some(i)) = (r, b.roll_inertia) {
                m[(r, r)] = i;
            }
        }
        // Vertical displacement of point (x, y) of body bi: z − x·θ + y·φ (ISO 8855).
        let point_gradient = |bi: usize, at: Point, sign: f64, a: &mut DVector<f64>| {
            let (h, p, r) = index[bi];
            a[h] += sign;
            if let Some(p) = p {
                a[p] -= sign * at.x;
            }
            if let Some(r) = r {
                a[r] += sign * at.y;
            }
        };
        let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let (mut bk, mut bc) = (DMatrix::zeros(n, nc), DMatrix::zeros(n, nc));
        let mut links = Vec::new();
        for l in &model.links {
            let mut a = DVector::zeros(n);
            let upper = model.body_index(&l.upper).expect("validated");
            point_gradient(upper, l.upper_at, 1.0, &mut a);
            let contact = match model.lower_end(l).expect("validated") {
                LowerEnd::Body(b) => {
                    point_gradient(b, l.lower_at, -1.0, &mut a);
                    None
                }
                LowerEnd::Contact(j) => Some(j),
            };
            let aat = &a * a.transpose();
            k += l.k * &aat;
            c += l.c * &aat;
            if let Some(j) = contact {
                for i in 0..n {
                    bk[(i, j)] += l.k * a[i];
                    bc[(i, j)] += l.c * a[i];
                }
            }
            let name = l.name();
            links.push(LinkMap {
                k_symbol: l.k_symbol.clone().unwrap_or_else(|| format!("k_{name}")),
                c_symbol: l.c_symbol.clone().unwrap_or_else(|| format!("c_{name}")),
                name,
                k: l.k,
                c: l.c,
                a,
                contact,
            });
        }
        let mut sys = LinearSystem {
            dofs,
            contacts: model.contacts.iter().map(|c| c.name.clone()).collect(),
            contact_symbols: model.contacts.iter().map(|c| c.symbol.clone().unwrap_or_else(|| format!("u_{}", c.name))).collect(),
            links,
            m,
            c,
            k,
            bk,
            bc,
        };
        sys.tidy_symbols();
        sys.check_grounded()?;
        Ok(sys)
    }

    /// Makes every symbol of the printed equations readable and its owner's own: a '-' or '−'
    /// in a symbol (it reads as a minus sign) becomes '_', and a symbol that two DOFs, links or
    /// contacts share (two parts that both call their spring `k_s`) gets its owner's name as a
    /// further subscript: `k_s` → `k_{s,body_wheel}` and `k_{s,seat_body}`.
    fn tidy_symbols(&mut self) {
        let clean = |s: &str| s.replace(['-', '−'], "_");
        let mut slots: Vec<(&mut String, String)> = Vec::new();
        for d in &mut self.dofs {
            let owner = clean(&d.name);
            slots.push((&mut d.symbol, owner.clone()));
            slots.push((&mut d.inertia_symbol, owner));
        }
        for l in &mut self.links {
            let owner = clean(&l.name);
            slots.push((&mut l.k_symbol, owner.clone()));
            slots.push((&mut l.c_symbol, owner));
        }
        for (s, c) in self.contact_symbols.iter_mut().zip(&self.contacts) {
            slots.push((s, clean(c)));
        }
        for (s, _) in &mut slots {
            **s = clean(s);
        }
        let shared: Vec<String> = {
            let mut seen: Vec<&str> = Vec::new();
            let mut twice: Vec<String> = Vec::new();
            for (s, _) in &slots {
                if seen.contains(&s.as_str()) {
                    if !twice.contains(*s) {
                        twice.push(s.to_string());
                    }
                } else {
                    seen.push(s.as_str());
                }
            }
            twice
        };
        for (s, owner) in &mut slots {
            if shared.contains(*s) {
                **s = subscripted(s, owner);
            }
        }
    }

    /// A singular K means a free rigid-body motion; name the DOF that moves most in it.
    fn check_grounded(&self) -> Result<()> {
        let scale = self.k.amax().max(f64::MIN_POSITIVE);
        let eig = nalgebra::SymmetricEigen::new(self.k.clone() / scale);
        let (imin, &lmin) = eig.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).expect("at least one DOF");
        if lmin > 1e-12 {
            return Ok(());
        }
        let v = eig.eigenvectors.column(imin);
        let free = v.iamax();
        Err(WbvError::Invalid {
            source_name: "model".into(),
            message: format!(
                "DOF '{}' has no elastic path to the road (the stiffness matrix is singular): \
                 add a spring, or for a rotation attach links at different positions",
                self.dofs[free].name
            ),
        })
    }
}

/// `k_s` with `owner` → `k_{s,owner}`; `k_{s}` → `k_{s,owner}`; `k` → `k_{owner}`.
fn subscripted(symbol: &str, owner: &str) -> String {
    match symbol.split_once('_') {
        Some((base, sub)) => {
            let sub = sub.strip_prefix('{').and_then(|s| s.strip_suffix('}')).unwrap_or(sub);
            format!("{base}_{{{sub},{owner}}}")
        }
        None => format!("{symbol}_{{{owner}}}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    #[test]
    fn half_car_matrices_are_symmetric_and_definite() {
        let sys = LinearSystem::assemble(&presets::load("saravanan-half-car", &[]).unwrap()).unwrap();
        assert_eq!(sys.n(), 8);
        for mat in [&sys.m, &sys.c, &sys.k] {
            assert!((mat - mat.transpose()).amax() == 0.0);
        }
        assert!(sys.k.clone().cholesky().is_some(), "K positive definite");
        assert!(sys.m.clone().cholesky().is_some(), "M positive definite");
        let ev = nalgebra::SymmetricEigen::new(sys.c.clone()).eigenvalues;
        assert!(ev.min() > -1e-9 * sys.c.amax(), "C positive semi-definite");
    }
}
