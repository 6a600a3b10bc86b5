//! One file per verb.

pub mod equations;
pub mod presets;
pub mod run;
pub mod simulate;
