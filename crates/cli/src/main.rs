//! The `ambkit` command-line interface.
fn main() {}
