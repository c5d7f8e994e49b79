//! `ambkit-levitation`: large-gap magnetic suspension (coil fields, permanent-magnet
//! cores, the 6-DOF LGMSS model). Being written.
#![deny(missing_docs)]
