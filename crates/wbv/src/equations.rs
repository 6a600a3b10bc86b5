//! The equations of motion, read back from the assembled matrices' sources (the links), in the
//! paper's style: one equation per DOF, symbolic parameters, relative coordinates in brackets.

use crate::assembly::LinearSystem;
use std::fmt::Write;

/// Whether a term is a spring or a damper term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TermKind {
    /// k·(…) on displacements.
    Stiffness,
    /// c·(…) on velocities.
    Damping,
}

/// One term of an equation: `factor · parameter · (Σ coef·coordinate)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Spring or damper.
    pub kind: TermKind,
    /// Parameter symbol (`k_h`).
    pub parameter: String,
    /// Lever factor in front of the bracket (1 for a heave DOF's own link; −x or y for rotations).
    pub factor: f64,
    /// The bracket: (coefficient, coordinate symbol) pairs.
    pub bracket: Vec<(f64, String)>,
}

/// A road input on the right-hand side: `factor · parameter · u_j(t)` (or u̇_j for dampers).
#[derive(Debug, Clone, PartialEq)]
pub struct InputTerm {
    /// Spring or damper.
    pub kind: TermKind,
    /// Parameter symbol.
    pub parameter: String,
    /// Lever factor.
    pub factor: f64,
    /// Road input symbol (`u_f`).
    pub input: String,
}

/// The equation of one DOF: inertia · q̈ + Σ terms = Σ inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    /// DOF name.
    pub dof: String,
    /// Mass or inertia symbol.
    pub inertia: String,
    /// Coordinate symbol.
    pub coordinate: String,
    /// Left-hand side terms, dampers first then springs (the paper's order), in link order.
    pub terms: Vec<Term>,
    /// Right-hand side road terms.
    pub inputs: Vec<InputTerm>,
}

/// The equations of motion of every DOF, derived from the links (never typed by hand).
pub fn equations(sys: &LinearSystem) -> Vec<Equation> {
    let sym = |j: usize| sys.dofs[j].symbol.clone();
    (0..sys.n())
        .map(|i| {
            let mut terms = Vec::new();
            let mut inputs = Vec::new();
            for kind in [TermKind::Damping, TermKind::Stiffness] {
                for l in &sys.links {
                    let ai = l.a[i];
                    let (value, parameter) = match kind {
                        TermKind::Damping => (l.c, &l.c_symbol),
                        TermKind::Stiffness => (l.k, &l.k_symbol),
                    };
                    if ai == 0.0 || value == 0.0 {
                        continue;
                    }
                    // A unit lever is folded into the bracket so the own coordinate comes first
                    // with a plus sign, as the paper writes (y2 − y1) in the equation of y2.
                    let (factor, sign) = if ai.abs() == 1.0 { (1.0, ai) } else { (ai, 1.0) };
                    let mut bracket: Vec<(f64, String)> = (0..sys.n()).filter(|&j| l.a[j] != 0.0).map(|j| (sign * l.a[j], sym(j))).collect();
                    // Own coordinate first.
                    if let Some(pos) = bracket.iter().position(|(_, s)| *s == sym(i)) {
                        let own = bracket.remove(pos);
                        bracket.insert(0, own);
                    }
                    terms.push(Term { kind, parameter: parameter.clone(), factor, bracket });
                    if let Some(j) = l.contact {
                        inputs.push(InputTerm { kind, parameter: parameter.clone(), factor: ai, input: sys.contact_symbols[j].clone() });
                    }
                }
            }
            // Springs on the right-hand side first, as the paper writes k_f·A·sin(ωt).
            inputs.sort_by_key(|t| t.kind == TermKind::Damping);
            Equation { dof: sys.dofs[i].name.clone(), inertia: sys.dofs[i].inertia_symbol.clone(), coordinate: sym(i), terms, inputs }
        })
        .collect()
}

/// `y1` → `ẏ1` (one dot) or `ÿ1` (two), with combining marks on the first character.
pub fn dotted(symbol: &str, dots: usize) -> String {
    let mut chars = symbol.chars();
    let first = chars.next().map(String::from).unwrap_or_default();
    let mark = match dots {
        0 => "",
        1 => "\u{307}",
        _ => "\u{308}",
    };
    format!("{first}{mark}{}", chars.as_str())
}

fn number(x: f64) -> String {
    let s = format!("{:.4}", x.abs());
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn bracket_text(bracket: &[(f64, String)], dots: usize) -> String {
    let mut out = String::new();
    for (k, (coef, s)) in bracket.iter().enumerate() {
        let neg = *coef < 0.0;
        if k == 0 {
            if neg {
                out.push('−');
            }
        } else {
            out.push_str(if neg { " − " } else { " + " });
        }
        if coef.abs() != 1.0 {
            let _ = write!(out, "{}·", number(*coef));
        }
        out.push_str(&dotted(s, dots));
    }
    if bracket.len() > 1 || bracket.first().is_some_and(|b| b.0.abs() != 1.0) {
        format!("({out})")
    } else {
        out
    }
}

fn signed(first: bool, factor: f64, body: &str) -> String {
    let lever = if factor.abs() != 1.0 { format!("{}·", number(factor)) } else { String::new() };
    match (first, factor < 0.0) {
        (true, false) => format!("{lever}{body}"),
        (true, true) => format!("−{lever}{body}"),
        (false, false) => format!(" + {lever}{body}"),
        (false, true) => format!(" − {lever}{body}"),
    }
}

impl Equation {
    /// The equation in the paper's style, e.g.
    /// `m_h·ÿ1 + C_h(ẏ1 − ẏ2) + k_h(y1 − y2) = 0`.
    pub fn to_text(&self) -> String {
        let mut lhs = format!("{}·{}", self.inertia, dotted(&self.coordinate, 2));
        for t in &self.terms {
            let dots = if t.kind == TermKind::Damping { 1 } else { 0 };
            let inner = bracket_text(&t.bracket, dots);
            let sep = if inner.starts_with('(') { "" } else { "·" };
            lhs.push_str(&signed(false, t.factor, &format!("{}{sep}{inner}", t.parameter)));
        }
        let mut rhs = String::new();
        for (k, t) in self.inputs.iter().enumerate() {
            let dots = if t.kind == TermKind::Damping { 1 } else { 0 };
            rhs.push_str(&signed(k == 0, t.factor, &format!("{}·{}(t)", t.parameter, dotted(&t.input, dots))));
        }
        if rhs.is_empty() {
            rhs.push('0');
        }
        format!("{lhs} = {rhs}")
    }
}

/// A labelled numeric matrix, for `wbv equations --matrices`.
pub fn matrix_text(title: &str, unit: &str, rows: &[String], cols: &[String], m: &nalgebra::DMatrix<f64>) -> String {
    let width = 12usize;
    let label = rows.iter().map(|r| r.chars().count()).max().unwrap_or(0).max(4);
    let mut out = format!("{title} ({unit})\n{:label$}", "");
    for c in cols {
        let c: String = c.chars().take(width - 1).collect();
        let _ = write!(out, " {c:>width$}");
    }
    out.push('\n');
    for (i, r) in rows.iter().enumerate() {
        let _ = write!(out, "{r:label$}");
        for j in 0..m.ncols() {
            let v = m[(i, j)];
            let cell = if v == 0.0 { "0".to_string() } else { format!("{v:.5e}") };
            let _ = write!(out, " {cell:>width$}");
        }
        out.push('\n');
    }
    out
}

/// Each link's stiffness symbol as the equations print it (each link its own, no minus signs),
/// in the model's link order; a link's own name where the assembly does not list it.
pub fn link_symbols(model: &crate::Model, sys: &LinearSystem) -> Vec<String> {
    if sys.links.len() == model.links.len() {
        sys.links.iter().map(|l| l.k_symbol.clone()).collect()
    } else {
        model.links.iter().map(|l| l.k_symbol.clone().unwrap_or_else(|| l.name())).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{assembly::LinearSystem, presets};

    /// The paper's equations (1)–(8) with the corrections of docs/errata.md (1: k_vl in eq. 3;
    /// 2: C_cf in eq. 7; 3: k_r on the right of eq. 8), written out by hand from the paper.
    const CORRECTED: [&str; 8] = [
        "m_h·ÿ1 + C_h(ẏ1 − ẏ2) + k_h(y1 − y2) = 0",
        "m_u·ÿ2 + C_h(ẏ2 − ẏ1) + C_uv(ẏ2 − ẏ3) + C_u(ẏ2 − ẏ4) + k_h(y2 − y1) + k_uv(y2 − y3) + k_u(y2 − y4) = 0",
        "m_v·ÿ3 + C_uv(ẏ3 − ẏ2) + C_vl(ẏ3 − ẏ4) + k_uv(y3 − y2) + k_vl(y3 − y4) = 0",
        "m_l·ÿ4 + C_u(ẏ4 − ẏ2) + C_vl(ẏ4 − ẏ3) + C_l(ẏ4 − ẏ5) + k_u(y4 − y2) + k_vl(y4 − y3) + k_l(y4 − y5) = 0",
        "m_s·ÿ5 + C_l(ẏ5 − ẏ4) + C_s(ẏ5 − ẏ6) + k_l(y5 − y4) + k_s(y5 − y6) = 0",
        "m_1·ÿ6 + C_s(ẏ6 − ẏ5) + C_cr(ẏ6 − ẏ8) + C_cf(ẏ6 − ẏ7) + k_s(y6 − y5) + k_cr(y6 − y8) + k_cf(y6 − y7) = 0",
        "m_f·ÿ7 + C_cf(ẏ7 − ẏ6) + k_cf(y7 − y6) + k_f·y7 = k_f·u_f(t)",
        "m_r·ÿ8 + C_cr(ẏ8 − ẏ6) + k_cr(y8 − y6) + k_r·y8 = k_r·u_r(t)",
    ];

    /// Splits "lhs = rhs" into (inertia term, set of LHS terms, RHS), so the order of terms
    /// (which the paper does not keep consistent) does not matter but every term does.
    fn terms(eq: &str) -> (String, Vec<String>, String) {
        let nfc = eq.replace("y\u{307}", "ẏ").replace("y\u{308}", "ÿ");
        let (lhs, rhs) = nfc.split_once(" = ").unwrap();
        let mut parts: Vec<String> = lhs.split(" + ").map(String::from).collect();
        let inertia = parts.remove(0);
        parts.sort();
        (inertia, parts, rhs.to_string())
    }

    #[test]
    fn half_car_equations_equal_the_corrected_paper_term_by_term() {
        let sys = LinearSystem::assemble(&presets::load("saravanan-half-car", &[]).unwrap()).unwrap();
        let eqs = equations(&sys);
        assert_eq!(eqs.len(), 8);
        for (eq, expected) in eqs.iter().zip(CORRECTED) {
            assert_eq!(terms(&eq.to_text()), terms(expected), "\n got: {}\nwant: {expected}", eq.to_text());
        }
    }
}
