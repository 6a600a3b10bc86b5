//! wbv core: models described as data, assembled into matrices, driven by roads, analysed in the
//! time and frequency domains. SI units throughout.
//!
//! Data flow: [`model::Model`] → [`assembly::LinearSystem`] (M, C, K, B_k, B_c) →
//! [`sim`] (exact discretisation) with a [`road`] input → responses → ISO 2631 (`wbv_iso2631`).

pub mod assembly;
mod cpu;
pub mod equations;
pub mod error;
pub mod freq;
pub mod model;
pub mod names;
pub mod numbers;
pub mod optimize;
pub mod presets;
pub mod road;
pub mod seat_test;
pub mod sim;

pub use assembly::LinearSystem;
pub use error::{Result, WbvError};
pub use model::Model;

/// Resolves a MODEL argument: an existing file (or a name ending in `.toml`) is read from disk,
/// anything else must be a preset name.
pub fn resolve_model(spec: &str, sets: &[String]) -> Result<Model> {
    let path = std::path::Path::new(spec);
    if path.exists() || spec.ends_with(".toml") {
        model::load_model(path, sets)
    } else {
        presets::load(spec, sets)
    }
}
