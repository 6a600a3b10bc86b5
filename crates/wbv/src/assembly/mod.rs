//! From topology to matrices: M q̈ + C q̇ + K q = B_k u(t) + B_c u̇(t).
//!
//! Each link contributes through its deflection δ = a·q − e·u, where a maps the DOFs to the
//! relative displacement of its two attachment points along the link's axis, and e selects the
//! road contact under its lower end (for a vertical link: the road moves contacts vertically).
//! A point r = (x, y, z) of a body with translation t and small rotation ω = (φ, θ, ψ) (roll,
//! pitch, yaw) moves by t + ω × r:
//!
//! ```text
//! along x:  X + z·θ − y·ψ      along y:  Y − z·φ + x·ψ      along z:  Z − x·θ + y·φ
//! ```
//!
//! Then K = Σ k a aᵀ, C = Σ c a aᵀ, B_k = Σ k a eᵀ, B_c = Σ c a eᵀ: symmetric by construction,
//! never typed by hand.

mod state_space;

pub use state_space::{OutputKind, OutputMap, StateSpace, SEAT_AXIS_NAMES};

use crate::error::{Result, WbvError};
use crate::model::{Direction, LowerEnd, Model, Point, SeatAxes};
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
    /// Fore-aft displacement of the centre of gravity, m (forward positive).
    Surge,
    /// Lateral displacement of the centre of gravity, m (left positive).
    Sway,
    /// Rotation about z, rad (nose left positive).
    Yaw,
}

impl DofKind {
    /// Whether the coordinate is an angle (rad) rather than a displacement (m).
    pub fn is_rotation(self) -> bool {
        matches!(self, DofKind::Pitch | DofKind::Roll | DofKind::Yaw)
    }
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
        if self.kind.is_rotation() {
            "rad"
        } else {
            "m"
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
    /// Direction the link acts along; the road displaces only vertical links.
    pub axis: Direction,
}

/// The seat surface's accelerations along x, y and z as rows over the DOFs: a = g_acc·q̈ +
/// g_disp·q (the second is the tilt of gravity a seat-pad accelerometer senses, zero when
/// [`SeatAxes::Inertial`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SeatAxesMap {
    /// The seat body's name.
    pub seat: String,
    /// x, y, z: coefficients of q̈ (length n each).
    pub acc: [DVector<f64>; 3],
    /// x, y, z: coefficients of q, m/s² per m or rad (the gravity tilt).
    pub disp: [DVector<f64>; 3],
    /// Whether the gravity tilt is included.
    pub axes: SeatAxes,
    /// How the rows were formed, in words (for the output's notes).
    pub basis: String,
}

impl SeatAxesMap {
    /// Whether the seat moves at all along axis `i` (0 = x, 1 = y, 2 = z) in this model.
    pub fn moves(&self, i: usize) -> bool {
        self.acc[i].amax() > 0.0 || self.disp[i].amax() > 0.0
    }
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
    /// The seat surface's x, y, z accelerations over the DOFs, when the model has a seat.
    pub seat_axes: Option<SeatAxesMap>,
}

/// DOF indices of one body's freedoms.
#[derive(Debug, Clone, Copy)]
struct BodyDofs {
    heave: usize,
    pitch: Option<usize>,
    roll: Option<usize>,
    surge: Option<usize>,
    sway: Option<usize>,
    yaw: Option<usize>,
}

impl BodyDofs {
    /// Adds `sign` × the displacement along `axis` of point `at` (t + ω × r) to `a`.
    fn point_gradient(&self, at: Point, axis: Direction, sign: f64, a: &mut DVector<f64>) {
        let mut add = |dof: Option<usize>, lever: f64| {
            if let Some(i) = dof {
                a[i] += sign * lever;
            }
        };
        match axis {
            Direction::X => {
                add(self.surge, 1.0);
                add(self.pitch, at.z);
                add(self.yaw, -at.y);
            }
            Direction::Y => {
                add(self.sway, 1.0);
                add(self.roll, -at.z);
                add(self.yaw, at.x);
            }
            Direction::Z => {
                add(Some(self.heave), 1.0);
                add(self.pitch, -at.x);
                add(self.roll, at.y);
            }
        }
    }
}

/// The seat surface's three accelerations. z is the seat body's heave. x and y are the seat
/// body's own surge and sway when it has them; otherwise the seat moves horizontally with the
/// point it stands on (the explicit `seat_point`, else the lower attachment of its vertical link
/// to a body, with its height). The accelerometer's axes tilt with the seat body when it pitches
/// or rolls, else with the body it stands on: for small angles its x reads a_x − g·θ and its y
/// a_y + g·φ (R(ω)ᵀ(a + g·ẑ) ≈ a + g·ẑ − g·ω × ẑ, docs/models.md §9).
fn seat_axes_map(model: &Model, index: &[BodyDofs], n: usize) -> Option<SeatAxesMap> {
    let seat_name = model.seat_body()?;
    let seat = model.body_index(seat_name)?;
    let own = index[seat];
    let base: Option<(usize, Point)> = match &model.model.seat_point {
        Some(p) => model.body_index(&p.body).map(|b| (b, Point { x: p.x, y: p.y, z: p.z })),
        None => model.links.iter().filter(|l| l.upper == seat_name && l.axis == Direction::Z).find_map(|l| match model.lower_end(l) {
            Some(LowerEnd::Body(b)) => Some((b, l.lower_at)),
            _ => None,
        }),
    };
    let zero = || DVector::zeros(n);
    let mut acc = [zero(), zero(), zero()];
    let mut basis = Vec::new();
    own.point_gradient(Point::default(), Direction::Z, 1.0, &mut acc[2]);
    for (i, axis, own_dof) in [(0, Direction::X, own.surge), (1, Direction::Y, own.sway)] {
        match (own_dof, base) {
            (Some(_), _) => own.point_gradient(Point::default(), axis, 1.0, &mut acc[i]),
            (None, Some((b, at))) => {
                if i == 0 {
                    basis.push(format!("x and y at the seat are those of '{}' at ({}, {}, {}) m, the point the seat stands on", model.bodies[b].name, at.x, at.y, at.z));
                }
                index[b].point_gradient(at, axis, 1.0, &mut acc[i]);
            }
            (None, None) => {}
        }
    }
    let axes = model.model.seat_axes;
    let mut disp = [zero(), zero(), zero()];
    if axes == SeatAxes::Accelerometer {
        let g = crate::model::STANDARD_GRAVITY;
        let tilt = |own_dof: Option<usize>, base_dof: fn(&BodyDofs) -> Option<usize>| own_dof.or_else(|| base.and_then(|(b, _)| base_dof(&index[b])));
        if let Some(p) = tilt(own.pitch, |d| d.pitch) {
            disp[0][p] = -g;
        }
        if let Some(r) = tilt(own.roll, |d| d.roll) {
            disp[1][r] = g;
        }
        basis.push("as a seat-pad accelerometer reads them: its axes tilt with the seat, so x also senses −g·θ and y +g·φ (gravity's tilt)".into());
    } else {
        basis.push("the inertial acceleration alone, in the vehicle's axes (no gravity tilt)".into());
    }
    Some(SeatAxesMap { seat: seat_name.to_string(), acc, disp, axes, basis: basis.join("; ") })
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
        // body index → DOF indices of heave, pitch, roll, surge, sway, yaw
        let mut index: Vec<BodyDofs> = Vec::new();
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
            // Surge, sway and yaw come after, so models without them keep today's DOF order.
            let mut extra = |on: bool, kind: DofKind, suffix: &str, symbol: String, inertia: String| {
                on.then(|| {
                    dofs.push(Dof { name: format!("{}_{suffix}", b.name), body: bi, kind, symbol, inertia_symbol: inertia });
                    dofs.len() - 1
                })
            };
            let mass_symbol = b.symbol.clone().unwrap_or_else(|| format!("m_{}", b.name));
            let surge = extra(b.surge, DofKind::Surge, "surge", format!("x_{}", b.name), mass_symbol.clone());
            let sway = extra(b.sway, DofKind::Sway, "sway", format!("y_{}", b.name), mass_symbol);
            let yaw = extra(b.yaw_inertia.is_some(), DofKind::Yaw, "yaw", format!("ψ_{}", b.name), format!("I_zz,{}", b.name));
            index.push(BodyDofs { heave, pitch, roll, surge, sway, yaw });
        }
        let n = dofs.len();
        let nc = model.contacts.len();
        let mut m = DMatrix::zeros(n, n);
        for (bi, b) in model.bodies.iter().enumerate() {
            let d = index[bi];
            for (dof, inertia) in [
                (Some(d.heave), Some(b.mass)),
                (d.pitch, b.pitch_inertia),
                (d.roll, b.roll_inertia),
                (d.surge, Some(b.mass)),
                (d.sway, Some(b.mass)),
                (d.yaw, b.yaw_inertia),
            ] {
                if let (Some(i), Some(v)) = (dof, inertia) {
                    m[(i, i)] = v;
                }
            }
        }
        let point_gradient = |bi: usize, at: Point, axis: Direction, sign: f64, a: &mut DVector<f64>| index[bi].point_gradient(at, axis, sign, a);
        let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
        let (mut bk, mut bc) = (DMatrix::zeros(n, nc), DMatrix::zeros(n, nc));
        let mut links = Vec::new();
        for l in &model.links {
            let mut a = DVector::zeros(n);
            let upper = model.body_index(&l.upper).expect("validated");
            point_gradient(upper, l.upper_at, l.axis, 1.0, &mut a);
            let contact = match model.lower_end(l).expect("validated") {
                LowerEnd::Body(b) => {
                    point_gradient(b, l.lower_at, l.axis, -1.0, &mut a);
                    None
                }
                LowerEnd::Contact(j) => Some(j),
            };
            if a.amax() == 0.0 && l.k + l.c > 0.0 {
                return Err(WbvError::Invalid {
                    source_name: "model".into(),
                    message: format!(
                        "link '{}' acts along {} but neither of its ends can move along {} (no {} freedom at its points): give a body that freedom, or move the link's points",
                        l.name(),
                        l.axis.letter(),
                        l.axis.letter(),
                        match l.axis {
                            Direction::X => "surge, or pitch at a height, or yaw off the centre line,",
                            Direction::Y => "sway, or roll at a height, or yaw off the centre,",
                            Direction::Z => "heave",
                        }
                    ),
                });
            }
            let road = if l.axis == Direction::Z { contact } else { None };
            let aat = &a * a.transpose();
            k += l.k * &aat;
            c += l.c * &aat;
            if let Some(j) = road {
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
                contact: road,
                axis: l.axis,
            });
        }
        let seat_axes = seat_axes_map(model, &index, n);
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
            seat_axes,
        };
        sys.tidy_symbols();
        sys.check_grounded(model)?;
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
            // Surge and sway move the body's own mass: their inertia is its heave's, set below.
            if !matches!(d.kind, DofKind::Surge | DofKind::Sway) {
                slots.push((&mut d.inertia_symbol, owner));
            }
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
        for i in 0..self.dofs.len() {
            if matches!(self.dofs[i].kind, DofKind::Surge | DofKind::Sway) {
                let body = self.dofs[i].body;
                if let Some(h) = self.dofs.iter().find(|d| d.body == body && d.kind == DofKind::Heave) {
                    self.dofs[i].inertia_symbol = h.inertia_symbol.clone();
                }
            }
        }
    }

    fn model_body_name(&self, dof: &Dof) -> String {
        self.dofs.iter().find(|d| d.body == dof.body && d.kind == DofKind::Heave).map(|d| d.name.clone()).unwrap_or_default()
    }

    /// A singular K means a free rigid-body motion. It is blamed on the lowest body that moves
    /// in it (one that rests on no other moving body), since the bodies above only ride along; on that
    /// body, on a rotation if one takes part, since a heave with a pitch is a pitch about
    /// another point, which the message gives. (The largest component alone would compare
    /// metres with radians, and blame a seat carried by a pitching body.)
    fn check_grounded(&self, model: &Model) -> Result<()> {
        let scale = self.k.amax().max(f64::MIN_POSITIVE);
        let eig = nalgebra::SymmetricEigen::new(self.k.clone() / scale);
        let (imin, &lmin) = eig.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).expect("at least one DOF");
        if lmin > 1e-12 {
            return Ok(());
        }
        let v = eig.eigenvectors.column(imin);
        // The DOFs that take part (the largest alone where the vector is degenerate).
        let mut moving: Vec<usize> = (0..self.dofs.len()).filter(|&i| v[i].abs() >= 0.1 * v.amax()).collect();
        if moving.is_empty() {
            moving.push(v.iamax());
        }
        // The lowest: a moving body that rests on no other moving body.
        let name = |b: usize| model.bodies[b].name.as_str();
        let moves = |b: usize| moving.iter().any(|&i| self.dofs[i].body == b);
        let body = moving
            .iter()
            .map(|&i| self.dofs[i].body)
            .find(|&b| !model.bodies_below(name(b)).iter().any(|n| model.body_index(n).is_some_and(moves)))
            .unwrap_or(self.dofs[moving[0]].body);
        let on_body: Vec<usize> = moving.iter().copied().filter(|&i| self.dofs[i].body == body).collect();
        let largest = |dofs: &mut dyn Iterator<Item = usize>| dofs.max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()));
        let free =
            largest(&mut on_body.iter().copied().filter(|&i| self.dofs[i].kind.is_rotation())).or_else(|| largest(&mut on_body.iter().copied())).unwrap_or(moving[0]);
        let heave = on_body.iter().copied().find(|&i| self.dofs[i].kind == DofKind::Heave).map_or(0.0, |i| v[i]);
        let f = &self.dofs[free];
        // A point (x, y) of the body moves by z − x·θ + y·φ: it is still at x = z/θ (pitch) or
        // y = −z/φ (roll).
        let freedom = match f.kind {
            DofKind::Heave => "heave",
            DofKind::Pitch => "pitch",
            DofKind::Roll => "roll",
            DofKind::Surge => "surge (fore-aft)",
            DofKind::Sway => "sway (lateral)",
            DofKind::Yaw => "yaw",
        };
        let about = match f.kind {
            DofKind::Pitch if heave != 0.0 => format!(" about x = {:.3} m", heave / v[free]),
            DofKind::Roll if heave != 0.0 => format!(" about y = {:.3} m", -heave / v[free]),
            _ => String::new(),
        };
        Err(WbvError::Invalid {
            source_name: "model".into(),
            message: format!(
                "the {freedom} of body '{}'{about} is restrained by no link: DOF '{}' has no elastic path to the road (the stiffness matrix is singular); \
                 add a link along that freedom, or for a rotation attach links at different positions",
                self.model_body_name(f),
                f.name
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
