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
pub mod seat_axes;
pub mod seat_test;
pub mod sim;

pub use assembly::LinearSystem;
pub use error::{Result, WbvError};
pub use model::Model;

/// Resolves a MODEL argument: an existing file (or a name ending in `.toml`) is read from disk,
/// anything else must be a preset name.
pub fn resolve_model(spec: &str, sets: &[String]) -> Result<Model> {
    model::parse_model(&model_source(spec, None)?, sets)
}

/// The text of a MODEL argument and the name its errors cite, by the one rule: a file that
/// exists (looked for first in `relative_to`, for a relative path), or any name ending in
/// `.toml`, is read from disk; anything else must be a preset (with "did you mean").
pub fn model_source(spec: &str, relative_to: Option<&std::path::Path>) -> Result<model::ModelSource> {
    let path = std::path::Path::new(spec);
    let path = match relative_to {
        Some(d) if path.is_relative() && d.join(path).exists() => d.join(path),
        _ => path.to_path_buf(),
    };
    if path.exists() || spec.ends_with(".toml") {
        let text = std::fs::read_to_string(&path).map_err(|e| WbvError::Unreadable { path: path.display().to_string(), reason: e.to_string() })?;
        Ok(model::ModelSource { name: path.display().to_string(), text })
    } else {
        let p = presets::find(spec)?;
        Ok(model::ModelSource { name: format!("preset {}", p.name), text: p.toml.to_string() })
    }
}
