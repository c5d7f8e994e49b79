//! `ambkit-model`: reads ambkit model files (TOML) into validated domain objects.
#![deny(missing_docs)]
