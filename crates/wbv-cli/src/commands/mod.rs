//! One file per verb.

pub mod assess;
pub mod equations;
pub mod exposure;
pub mod frf;
pub mod modes;
pub mod optimize;
pub mod presets;
pub mod random;
pub mod road;
pub mod run;
pub mod simulate;
