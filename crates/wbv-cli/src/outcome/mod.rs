//! Each command's result as data, apart from the arguments that produced it and from its
//! rendering: commands compute these, `render` and `report` only present them.

pub mod assess;
pub mod seat_test;
pub mod simulation;
