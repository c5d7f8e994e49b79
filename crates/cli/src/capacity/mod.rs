//! Load capacity commands: `ambkit actuator capacity` (polar capacity of an actuator
//! model, spec 2.12) and `ambkit capacity table` (specific capacity, spec Table 2.3).

pub mod actuator;
pub mod table;
