//! The paper's models are unchanged by three-dimensional links and points: their assembled
//! matrices equal, bit for bit, those recorded before links got an axis and points a height
//! (`tests/data/paper_matrices.txt`, written by the code of 2026-12-17 with `WBV_BLESS=1`).

use wbv::assembly::LinearSystem;
use wbv::presets;

const PAPER: [&str; 4] = ["saravanan-half-car", "saravanan-full-car", "saravanan-half-car-vehicle", "saravanan-full-car-vehicle"];

fn dump() -> String {
    let mut out = String::new();
    for name in PAPER {
        let sys = LinearSystem::assemble(&presets::load(name, &[]).unwrap()).unwrap();
        out += &format!("# {name}: {}\n", sys.dofs.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(" "));
        for (what, m) in [("M", &sys.m), ("C", &sys.c), ("K", &sys.k), ("Bk", &sys.bk), ("Bc", &sys.bc)] {
            for r in 0..m.nrows() {
                // `{:e}` prints the shortest decimal that reads back as the same f64.
                out += &format!("{what}[{r}] {}\n", (0..m.ncols()).map(|c| format!("{:e}", m[(r, c)])).collect::<Vec<_>>().join(" "));
            }
        }
    }
    out
}

#[test]
fn the_paper_models_matrices_are_unchanged_bit_for_bit() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/paper_matrices.txt");
    let now = dump();
    if std::env::var_os("WBV_BLESS").is_some() {
        std::fs::write(path, &now).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(path).unwrap();
    for (i, (a, b)) in recorded.lines().zip(now.lines()).enumerate() {
        assert_eq!(a, b, "line {} of {path}", i + 1);
    }
    assert_eq!(recorded.lines().count(), now.lines().count());
}
