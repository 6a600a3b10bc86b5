//! Text for people, shared by the verbs.

pub mod assessment;
pub mod modes;
pub mod nonlinear;
pub mod seat_test;
pub mod simulation;
