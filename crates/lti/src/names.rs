//! Signal names carried by every system representation.

use crate::error::{LtiError, Result};

/// Names of the inputs, outputs and states of a system.
///
/// Every representation embeds one of these, so interconnection by name and
/// readable output work the same way for state-space and transfer-function models.
/// Default names are `u0, u1, ...`, `y0, y1, ...` and `x0, x1, ...`.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SignalNames {
    /// One name per input.
    pub inputs: Vec<String>,
    /// One name per output.
    pub outputs: Vec<String>,
    /// One name per state.
    pub states: Vec<String>,
}

impl SignalNames {
    /// Default names for a system with the given numbers of inputs, outputs and states.
    pub fn numbered(inputs: usize, outputs: usize, states: usize) -> Self {
        Self {
            inputs: numbered("u", inputs),
            outputs: numbered("y", outputs),
            states: numbered("x", states),
        }
    }

    /// Checks the counts match a system's sizes and that no list repeats a name.
    pub fn check(&self, inputs: usize, outputs: usize, states: usize) -> Result<()> {
        for (kind, list, want) in [
            ("input", &self.inputs, inputs),
            ("output", &self.outputs, outputs),
            ("state", &self.states, states),
        ] {
            if list.len() != want {
                return Err(LtiError::Invalid(format!(
                    "{} {kind} names given for a system with {want} {kind}s",
                    list.len()
                )));
            }
            if let Some(dup) = first_duplicate(list) {
                return Err(LtiError::Invalid(format!(
                    "{kind} name {dup:?} is used twice"
                )));
            }
        }
        Ok(())
    }

    /// Index of the input with this name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|n| n == name)
    }

    /// Index of the output with this name.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|n| n == name)
    }
}

/// `prefix0, prefix1, ...` with `count` entries.
pub fn numbered(prefix: &str, count: usize) -> Vec<String> {
    (0..count).map(|i| format!("{prefix}{i}")).collect()
}

fn first_duplicate(list: &[String]) -> Option<&str> {
    let mut seen = std::collections::HashSet::new();
    list.iter()
        .find(|n| !seen.insert(n.as_str()))
        .map(String::as_str)
}
