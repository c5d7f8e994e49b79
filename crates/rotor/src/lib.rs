//! `ambkit-rotor`: rotor finite elements, modal analysis and AMB closed loops. Being written.
#![deny(missing_docs)]
