//! One file per verb.

pub mod assess;
pub mod equations;
pub mod exposure;
pub mod frf;
pub mod modes;
pub mod presets;
pub mod run;
pub mod simulate;
