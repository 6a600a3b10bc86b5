//! Hot loops compiled for the vector extensions this CPU has, chosen at run time: the selector
//! and the `multiversion!` macro of `wbv_iso2631::cpu`, so that both crates dispatch one way.

pub(crate) use wbv_iso2631::cpu::{selected_path, Path};
pub(crate) use wbv_iso2631::multiversion;

#[cfg(test)]
pub(crate) use wbv_iso2631::cpu::paths_under_test;
