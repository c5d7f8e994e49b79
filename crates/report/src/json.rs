//! Pretty JSON for any serializable result.
//!
//! Output is indented by two spaces and ends with a newline, so it can go to
//! stdout or a file as is.
//!
//! # Non-finite numbers
//!
//! JSON has no NaN or infinity. Policy: **non-finite floats are written as
//! `null`** (this is what `serde_json` does), so the output is always valid
//! JSON. A reader that needs to tell NaN from infinity must get that
//! information from another field; analyses should report failures as errors
//! rather than NaN in the first place.
//!
//! ```
//! #[derive(serde::Serialize)]
//! struct Gains {
//!     #[serde(rename = "force_current_gain_N_per_A")]
//!     force_current_gain: f64,
//!     #[serde(rename = "stiffness_N_per_m")]
//!     stiffness: f64,
//! }
//! let json = ambkit_report::json::to_json_string(&Gains {
//!     force_current_gain: 120.5,
//!     stiffness: f64::NAN,
//! })?;
//! assert_eq!(
//!     json,
//!     "{\n  \"force_current_gain_N_per_A\": 120.5,\n  \"stiffness_N_per_m\": null\n}\n"
//! );
//! # Ok::<(), ambkit_report::ReportError>(())
//! ```

use serde::Serialize;

use crate::error::Result;

/// Serializes `value` as pretty JSON followed by a newline.
///
/// # Errors
/// [`ReportError::Json`](crate::ReportError::Json) when the value's
/// `Serialize` implementation fails (e.g. a map with non-string keys).
pub fn to_json_string<T: Serialize + ?Sized>(value: &T) -> Result<String> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    Ok(text)
}

/// Serializes `value` as a [`serde_json::Value`] (non-finite floats become
/// `null`), for callers that assemble a larger document.
///
/// # Errors
/// [`ReportError::Json`](crate::ReportError::Json) when serialization fails.
pub fn to_json_value<T: Serialize + ?Sized>(value: &T) -> Result<serde_json::Value> {
    Ok(serde_json::to_value(value)?)
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;

    #[derive(Serialize)]
    struct Sample {
        values: Vec<f64>,
        single: f32,
        name: &'static str,
    }

    #[test]
    fn non_finite_floats_become_null_and_output_parses() {
        let sample = Sample {
            values: vec![1.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-300],
            single: f32::NAN,
            name: "a \"quoted\" name",
        };
        let text = to_json_string(&sample).unwrap();
        assert!(text.ends_with("}\n"));
        let parsed: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(parsed["values"][0], 1.5);
        assert!(parsed["values"][1].is_null());
        assert!(parsed["values"][2].is_null());
        assert!(parsed["values"][3].is_null());
        assert_eq!(parsed["values"][4], 1e-300);
        assert!(parsed["single"].is_null());
        assert_eq!(to_json_value(&sample).unwrap(), parsed);
    }

    #[test]
    fn invalid_maps_are_errors() {
        let mut map = BTreeMap::new();
        map.insert(vec![1_u8], 2);
        let error = to_json_string(&map).unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("cannot serialize the result to JSON")
        );
    }
}
