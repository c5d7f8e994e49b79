//! `ambkit-report`: renders ambkit results as tables, JSON, CSV, SVG and HTML.
#![deny(missing_docs)]
