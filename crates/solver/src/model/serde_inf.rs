//! Serde form of an `f64` that may be `+inf` (`Scene::lam`, the lengths `a`,
//! `R1`, `R2` of a physical scene): JSON has no infinity and `serde_json`
//! writes it as `null`, which it then refuses as an `f64`. Here `+inf` is
//! written as the string `"inf"` (by human-readable formats; others keep the
//! float) and read back from `"inf"`, `"Infinity"`, `"+inf"` or `null`.
//! A NaN is refused when writing: it would read back as something else.
//!
//! ```
//! #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
//! struct S {
//!     #[serde(with = "wedgecontact_solver::serde_inf")]
//!     lam: f64,
//! }
//! let json = serde_json::to_string(&S { lam: f64::INFINITY }).unwrap();
//! assert_eq!(json, r#"{"lam":"inf"}"#);
//! assert_eq!(serde_json::from_str::<S>(&json).unwrap(), S { lam: f64::INFINITY });
//! assert_eq!(serde_json::from_str::<S>(r#"{"lam":1.5}"#).unwrap(), S { lam: 1.5 });
//! assert!(serde_json::to_string(&S { lam: f64::NAN }).is_err());
//! ```

use serde::{de, ser, Deserialize, Deserializer, Serializer};

/// Write `v`, `+inf` as `"inf"` in human-readable formats; NaN is an error.
pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_nan() {
        Err(ser::Error::custom(
            "NaN has no serde form here (a number or inf)",
        ))
    } else if *v == f64::INFINITY && s.is_human_readable() {
        s.serialize_str("inf")
    } else {
        s.serialize_f64(*v)
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum NumOrStr {
    Num(f64),
    Str(String),
    Null(()),
}

/// Read a number, `"inf"` (`"Infinity"`, `"+inf"`) or `null` (= `+inf`).
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    match NumOrStr::deserialize(d)? {
        NumOrStr::Num(v) => Ok(v),
        NumOrStr::Null(()) => Ok(f64::INFINITY),
        NumOrStr::Str(s) if matches!(s.as_str(), "inf" | "Infinity" | "+inf") => Ok(f64::INFINITY),
        NumOrStr::Str(s) => Err(de::Error::custom(format!(
            "expected a number or \"inf\", got {s:?}"
        ))),
    }
}

/// The same for an optional value; absent is `None` (pair it with
/// `default, skip_serializing_if = "Option::is_none"`).
pub mod opt {
    use serde::{Deserializer, Serializer};

    /// Write `Some(v)` as [`super::serialize`] does, `None` as none.
    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(v) => super::serialize(v, s),
            None => s.serialize_none(),
        }
    }

    /// Read a present value as [`super::deserialize`] does.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        super::deserialize(d).map(Some)
    }
}
