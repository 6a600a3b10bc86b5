//! Text for people, shared by the verbs.

pub mod assessment;
pub mod modes;
