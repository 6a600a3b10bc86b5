//! First-order form without input derivatives, and the map from state to every output.
//!
//! With p = M q̇ − B_c u the state x = [q; p] obeys ẋ = A x + B u, with no u̇ term:
//! q̇ = M⁻¹p + M⁻¹B_c u, ṗ = −K q − C M⁻¹ p + (B_k − C M⁻¹ B_c) u. A first-order hold on u is
//! then exact for a piecewise-linear road, and the velocity input stays consistent with it.

use super::LinearSystem;
use nalgebra::DMatrix;

/// ẋ = A x + B u with x = [q; M q̇ − B_c u].
#[derive(Debug, Clone)]
pub struct StateSpace {
    /// State matrix (2n × 2n), 1/s.
    pub a: DMatrix<f64>,
    /// Input matrix (2n × contacts).
    pub b: DMatrix<f64>,
}

/// The quantity an output row measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    /// DOF displacement, m or rad.
    Displacement,
    /// DOF velocity, m/s or rad/s.
    Velocity,
    /// DOF absolute acceleration, m/s² or rad/s².
    Acceleration,
    /// Link deflection (upper minus lower point), m.
    Deflection,
    /// Link force k·δ + c·δ̇, N (positive in tension).
    Force,
    /// The seat surface's acceleration along x, y or z (rows `seat_x`, `seat_y`, `seat_z`),
    /// m/s²: what a seat-pad accelerometer reads unless the model asks for the inertial one
    /// ([`crate::model::SeatAxes`]).
    SeatAxis,
}

impl OutputKind {
    /// The quantity in words, as CSV headers and JSON name it.
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::Displacement => "displacement",
            OutputKind::Velocity => "velocity",
            OutputKind::Acceleration => "acceleration",
            OutputKind::Deflection => "deflection",
            OutputKind::Force => "force",
            OutputKind::SeatAxis => "seat acceleration",
        }
    }
}

/// y = C x + D u + E u̇ for every output: DOF displacement, velocity, acceleration, then link
/// deflection and force, then the seat surface's x, y, z accelerations when the model has a seat.
#[derive(Debug, Clone)]
pub struct OutputMap {
    /// Output names (`head`, `seat-body`), one per row.
    pub names: Vec<String>,
    /// What each row measures.
    pub kinds: Vec<OutputKind>,
    /// SI unit of each row.
    pub units: Vec<&'static str>,
    /// State-to-output matrix.
    pub c: DMatrix<f64>,
    /// Road displacement feed-through.
    pub d: DMatrix<f64>,
    /// Road velocity feed-through.
    pub e: DMatrix<f64>,
}

impl OutputMap {
    /// Row of the output with this name and kind.
    pub fn row(&self, name: &str, kind: OutputKind) -> Option<usize> {
        (0..self.names.len()).find(|&i| self.names[i] == name && self.kinds[i] == kind)
    }

    /// The seat's axis rows that move in this model: (0 = x, 1 = y, 2 = z, row).
    pub fn seat_axes(&self) -> Vec<(usize, usize)> {
        SEAT_AXIS_NAMES.iter().enumerate().filter_map(|(i, n)| self.row(n, OutputKind::SeatAxis).map(|r| (i, r))).collect()
    }

    /// Rows of one kind, in order.
    pub fn rows_of(&self, kind: OutputKind) -> impl Iterator<Item = usize> + '_ {
        (0..self.kinds.len()).filter(move |&i| self.kinds[i] == kind)
    }
}

/// Names of the seat's axis rows, x, y, z.
pub const SEAT_AXIS_NAMES: [&str; 3] = ["seat_x", "seat_y", "seat_z"];

impl LinearSystem {
    /// M⁻¹, which is diagonal for lumped bodies but is inverted generally.
    fn m_inverse(&self) -> DMatrix<f64> {
        self.m.clone().try_inverse().expect("validated masses are positive")
    }

    /// The first-order form ẋ = A x + B u.
    pub fn state_space(&self) -> StateSpace {
        let n = self.n();
        let nc = self.contacts.len();
        let minv = self.m_inverse();
        let cminv = &self.c * &minv;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).copy_from(&minv);
        a.view_mut((n, 0), (n, n)).copy_from(&(-&self.k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&cminv));
        let mut b = DMatrix::zeros(2 * n, nc);
        b.view_mut((0, 0), (n, nc)).copy_from(&(&minv * &self.bc));
        b.view_mut((n, 0), (n, nc)).copy_from(&(&self.bk - &cminv * &self.bc));
        StateSpace { a, b }
    }

    /// The output map of every DOF and link quantity.
    pub fn outputs(&self) -> OutputMap {
        let n = self.n();
        let nc = self.contacts.len();
        let minv = self.m_inverse();
        let nl = self.links.len();
        let seat_rows: Vec<usize> = self.seat_axes.as_ref().map(|s| (0..3).filter(|&i| s.moves(i)).collect()).unwrap_or_default();
        let ny = 3 * n + 2 * nl + seat_rows.len();
        let (mut c, mut d, mut e) = (DMatrix::zeros(ny, 2 * n), DMatrix::zeros(ny, nc), DMatrix::zeros(ny, nc));
        let (mut names, mut kinds, mut units) = (Vec::new(), Vec::new(), Vec::new());
        let rot = |i: usize| self.dofs[i].unit() == "rad";
        // q
        for i in 0..n {
            c[(i, i)] = 1.0;
        }
        // q̇ = M⁻¹ p + M⁻¹ B_c u
        c.view_mut((n, n), (n, n)).copy_from(&minv);
        d.view_mut((n, 0), (n, nc)).copy_from(&(&minv * &self.bc));
        // q̈ = M⁻¹(−K q − C q̇ + B_k u + B_c u̇)
        let mc = &minv * &self.c;
        c.view_mut((2 * n, 0), (n, n)).copy_from(&(-&minv * &self.k));
        c.view_mut((2 * n, n), (n, n)).copy_from(&(-&mc * &minv));
        d.view_mut((2 * n, 0), (n, nc)).copy_from(&(&minv * (&self.bk - &self.c * &minv * &self.bc)));
        e.view_mut((2 * n, 0), (n, nc)).copy_from(&(&minv * &self.bc));
        for (kind, u_lin, u_rot) in [(OutputKind::Displacement, "m", "rad"), (OutputKind::Velocity, "m/s", "rad/s"), (OutputKind::Acceleration, "m/s²", "rad/s²")] {
            for i in 0..n {
                names.push(self.dofs[i].name.clone());
                kinds.push(kind);
                units.push(if rot(i) { u_rot } else { u_lin });
            }
        }
        for (li, l) in self.links.iter().enumerate() {
            let (r_def, r_force) = (3 * n + li, 3 * n + nl + li);
            let a_minv = l.a.transpose() * &minv;
            let a_minv_bc = &a_minv * &self.bc;
            for i in 0..n {
                c[(r_def, i)] = l.a[i];
                c[(r_force, i)] = l.k * l.a[i];
                c[(r_force, n + i)] = l.c * a_minv[i];
            }
            for j in 0..nc {
                let sel = if l.contact == Some(j) { 1.0 } else { 0.0 };
                d[(r_def, j)] = -sel;
                // δ̇ = a M⁻¹ (p + B_c u) − e u̇
                d[(r_force, j)] = -l.k * sel + l.c * a_minv_bc[j];
                e[(r_force, j)] = -l.c * sel;
            }
        }
        for (kind, unit) in [(OutputKind::Deflection, "m"), (OutputKind::Force, "N")] {
            for l in &self.links {
                names.push(l.name.clone());
                kinds.push(kind);
                units.push(unit);
            }
        }
        if let Some(seat) = &self.seat_axes {
            // Each axis row is g_acc·(q̈ rows) + g_disp·(q rows); axes the seat cannot move along
            // are left out.
            for (r, &i) in seat_rows.iter().enumerate() {
                let row = 3 * n + 2 * nl + r;
                for j in 0..n {
                    let (ga, gd) = (seat.acc[i][j], seat.disp[i][j]);
                    if ga != 0.0 {
                        for m in [&mut c, &mut d, &mut e] {
                            let src = m.row(2 * n + j).clone_owned();
                            let mut dst = m.row_mut(row);
                            dst += ga * src;
                        }
                    }
                    c[(row, j)] += gd;
                }
                names.push(SEAT_AXIS_NAMES[i].to_string());
                kinds.push(OutputKind::SeatAxis);
                units.push("m/s²");
            }
        }
        OutputMap { names, kinds, units, c, d, e }
    }
}
