//! `wbv equations MODEL [--matrices]`.

use anyhow::Result;
use clap::Args;
use wbv::equations::{equations, matrix_text};

/// Print the equations of motion derived from the model's topology.
#[derive(Args)]
#[command(
    after_help = "Examples:\n  wbv equations saravanan-half-car\n  wbv equations my-tractor.toml --matrices --set seat-body.k=3000\n  wbv equations saravanan-half-car --occupant rigid-occupant"
)]
pub struct EquationsArgs {
    #[command(flatten)]
    pub model: super::ModelArgs,
    /// Also print the numeric M, C, K and road input matrices.
    #[arg(long)]
    pub matrices: bool,
}

/// Runs `wbv equations`.
pub fn run(args: &EquationsArgs) -> Result<()> {
    let model = args.model.resolve()?;
    let sys = wbv::LinearSystem::assemble(&model)?;
    println!("Equations of motion of '{}' ({} DOF), derived from its links:", model.model.name, sys.n());
    for n in super::replaced_notes(&model) {
        println!("  Note: {n}");
    }
    for eq in equations(&sys) {
        println!("  [{}] {}", eq.dof, eq.to_text());
    }
    let legend: Vec<String> = sys.dofs.iter().map(|d| format!("{} = {} ({})", d.symbol, d.name, d.unit())).collect();
    println!("\nCoordinates from static equilibrium: {}", legend.join(", "));
    let params: Vec<String> = sys.links.iter().map(|l| format!("{}, {} = link '{}' ({} N/m, {} N·s/m)", l.k_symbol, l.c_symbol, l.name, l.k, l.c)).collect();
    println!("Links (each its own symbols): {}", params.join("; "));
    let inputs: Vec<String> = sys.contacts.iter().zip(&sys.contact_symbols).map(|(c, s)| format!("{s} = road under '{c}' (m)")).collect();
    if !inputs.is_empty() {
        println!("Road inputs: {}", inputs.join(", "));
    }
    if args.matrices {
        let dofs: Vec<String> = sys.dofs.iter().map(|d| d.name.clone()).collect();
        println!();
        println!("{}", matrix_text("M, mass matrix", "kg, kg·m²", &dofs, &dofs, &sys.m));
        println!("{}", matrix_text("C, damping matrix", "N·s/m", &dofs, &dofs, &sys.c));
        println!("{}", matrix_text("K, stiffness matrix", "N/m", &dofs, &dofs, &sys.k));
        println!("{}", matrix_text("B_k, road displacement input", "N/m", &dofs, &sys.contacts, &sys.bk));
        println!("{}", matrix_text("B_c, road velocity input", "N·s/m", &dofs, &sys.contacts, &sys.bc));
    }
    Ok(())
}
