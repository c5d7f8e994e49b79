//! `ambkit-lti`: the linear time-invariant systems core shared by every ambkit stage.
//!
//! Actuators, amplifiers, sensors, controllers, rotors and levitated cores all end up
//! as LTI systems that are interconnected, discretized, checked for stability and
//! looked at in the frequency domain. This crate does that, exactly and fast:
//!
//! - data: [`StateSpace`] (A, B, C, D with [`SignalNames`] and a [`Timebase`]),
//!   [`TransferFunction`] (SISO, numerator/denominator [`Polynomial`]s);
//! - verbs, one module each: [`interconnect`] (series, parallel, feedback, append,
//!   connection by names), [`discretize`] (Tustin forms of spec 7.22, zero-order
//!   hold), [`difference_equation`] (spec 7.18), [`balance`] (Parlett-Reinsch),
//!   [`eigen`] (eigenvalues and the EIGS table of spec Table 8.3), [`freqresp`]
//!   (Hessenberg and modal methods) and [`bode`], [`zeros`], [`margins`] (gain/phase margins,
//!   sensitivity), [`time_response`] (step, impulse, sampled input), [`lqr`] (continuous
//!   and discrete Riccati equations), [`stability`] (stable / marginal / unstable
//!   verdicts with a stated tolerance), [`memory`] (size estimates checked before
//!   dense allocations).
//!
//! It depends on no other ambkit crate and never does I/O or printing.
//!
//! ```
//! use ambkit_lti::{TransferFunction, StateSpace};
//! let g = TransferFunction::new(vec![1.0, 200.0], vec![1.0, 30.0, 200.0])?;
//! let ss: StateSpace = g.to_state_space()?;
//! assert_eq!(ss.states(), 2);
//! # Ok::<(), ambkit_lti::LtiError>(())
//! ```
#![deny(missing_docs)]

pub mod balance;
pub mod bode;
pub mod difference_equation;
pub mod discretize;
pub mod eigen;
mod error;
pub mod expm;
pub mod freqresp;
pub mod interconnect;
pub mod linalg;
pub mod lqr;
pub mod margins;
pub mod memory;
mod names;
pub mod polynomial;
pub mod stability;
mod state_space;
pub mod time_response;
pub mod transfer_function;
pub mod zeros;

pub use error::{LtiError, Result};
pub use names::{SignalNames, numbered};
pub use polynomial::Polynomial;
pub use state_space::{StateSpace, Timebase, mat_from_rows, mat_to_rows};
pub use transfer_function::TransferFunction;
