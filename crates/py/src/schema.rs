//! The Rust structs' serde forms as the one schema of the Python API: their
//! field and variant names read from the `Deserialize` impls, keyword
//! arguments turned into a struct with errors naming the bad key, and a
//! struct turned back into Python objects. No field is named here, so a field
//! added to a Rust struct reaches Python with no edit.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde::de::{self, DeserializeOwned, Visitor};
use serde::Serialize;

use crate::enums::{PyDomain, PyFace, PyMethod};

/// What a [`Probe`] saw: the field names of a struct, or the variants of an
/// enum (with the fields of each struct variant).
#[derive(Debug)]
struct Seen(String);

impl std::fmt::Display for Seen {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Seen {}
impl de::Error for Seen {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Seen(msg.to_string())
    }
}

/// A deserializer that only records the names serde asks for, then stops.
enum Probe {
    /// Record a struct's fields.
    Struct,
    /// Record an enum's variants; for `Some(i)`, the fields of variant `i`.
    Enum(Option<u32>),
}

/// Names recorded by a probe (the `Err` carries them out of serde).
static FIELDS: std::sync::Mutex<Vec<&'static str>> = std::sync::Mutex::new(Vec::new());

fn record(names: &'static [&'static str]) -> Seen {
    *FIELDS.lock().unwrap_or_else(|e| e.into_inner()) = names.to_vec();
    Seen("probe".into())
}

impl<'de> de::Deserializer<'de> for Probe {
    type Error = Seen;
    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Seen> {
        Err(record(&[]))
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Seen> {
        Err(record(fields))
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Seen> {
        match self {
            Probe::Enum(Some(i)) => visitor.visit_enum(VariantProbe(i)),
            _ => Err(record(variants)),
        }
    }
    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map identifier ignored_any
    }
}

/// Selects variant `i` of an enum and records the fields of its struct.
struct VariantProbe(u32);

impl<'de> de::EnumAccess<'de> for VariantProbe {
    type Error = Seen;
    type Variant = Self;
    fn variant_seed<S: de::DeserializeSeed<'de>>(self, seed: S) -> Result<(S::Value, Self), Seen> {
        use de::IntoDeserializer;
        let v = seed.deserialize(self.0.into_deserializer())?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for VariantProbe {
    type Error = Seen;
    fn unit_variant(self) -> Result<(), Seen> {
        Err(record(&[]))
    }
    fn newtype_variant_seed<S: de::DeserializeSeed<'de>>(self, _: S) -> Result<S::Value, Seen> {
        Err(record(&[]))
    }
    fn tuple_variant<V: Visitor<'de>>(self, _: usize, _: V) -> Result<V::Value, Seen> {
        Err(record(&[]))
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        _: V,
    ) -> Result<V::Value, Seen> {
        Err(record(fields))
    }
}

fn probe<T: DeserializeOwned>(p: Probe) -> Vec<&'static str> {
    // One probe at a time: the lock is held across the deserialize.
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _guard = ONE.lock().unwrap_or_else(|e| e.into_inner());
    let _ = T::deserialize(p);
    std::mem::take(&mut *FIELDS.lock().unwrap_or_else(|e| e.into_inner()))
}

/// The serde field names of struct `T`, in declaration order.
pub fn fields_of<T: DeserializeOwned>() -> Vec<&'static str> {
    probe::<T>(Probe::Struct)
}

/// The variants of the externally tagged enum `T` with the fields of each.
pub fn variants_of<T: DeserializeOwned>() -> Vec<(&'static str, Vec<&'static str>)> {
    let names = probe::<T>(Probe::Enum(None));
    (0..names.len())
        .map(|i| (names[i], probe::<T>(Probe::Enum(Some(i as u32)))))
        .collect()
}

/// A Python value in the plain form `pythonize` reads: the API's enums as
/// their serde names, objects with a `to_dict` (a `Punch`) as that dict,
/// numpy scalars and arrays as Python numbers and lists.
pub fn plain<'py>(v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let py = v.py();
    if v.is_none()
        || v.is_instance_of::<pyo3::types::PyBool>()
        || v.is_instance_of::<pyo3::types::PyInt>()
        || v.is_instance_of::<pyo3::types::PyFloat>()
        || v.is_instance_of::<pyo3::types::PyString>()
    {
        return Ok(v.clone());
    }
    if let Ok(e) = v.cast::<PyFace>() {
        return Ok(e.as_any().str()?.into_any());
    }
    if let Ok(e) = v.cast::<PyMethod>() {
        return Ok(e.as_any().str()?.into_any());
    }
    if let Ok(e) = v.cast::<PyDomain>() {
        return Ok(e.as_any().str()?.into_any());
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let out = PyDict::new(py);
        for (k, x) in d.iter() {
            out.set_item(k, plain(&x)?)?;
        }
        return Ok(out.into_any());
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .map(|x| plain(&x?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(PyList::new(py, items)?.into_any());
    }
    if v.hasattr("to_dict")? {
        return v.call_method0("to_dict");
    }
    if v.hasattr("tolist")? {
        // numpy scalars and arrays
        return plain(&v.call_method0("tolist")?);
    }
    Ok(v.clone())
}

/// `T` from its serde form as Python objects; the error names the key:
/// TypeError for a value of the wrong type (`G must be a real number, got
/// string "steel"`), ValueError otherwise (`invalid scene: unknown key ...`).
pub fn from_form<T: DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let obj = plain(obj)?;
    let mut de = pythonize::Depythonizer::from_object(&obj);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let msg = e.inner().to_string();
        form_error(what, &path, &msg)
    })
}

/// The name of the key at `path` (`punch.flat_circle.radius` -> `punch.radius`:
/// the variant tag in the middle is the kind, not a key).
fn key_name(what: &str, path: &str) -> String {
    let parts: Vec<&str> = path.split('.').filter(|p| *p != "?").collect();
    let name = match parts.as_slice() {
        [] => what.to_string(),
        [one] => (*one).to_string(),
        [first, .., last] => format!("{first}.{last}"),
    };
    match (what, parts.last()) {
        // A punch alone: `kind.field`, named by its field.
        ("punch", Some(last)) if !name.starts_with("punch") => format!("punch.{last}"),
        _ => name,
    }
}

fn form_error(what: &str, path: &str, msg: &str) -> PyErr {
    let name = key_name(what, path);
    // pythonize passes Python's own TypeError through.
    if let Some(rest) = msg.strip_prefix("TypeError: ") {
        return PyTypeError::new_err(match rest.split_once("must be real number, not ") {
            Some((_, got)) => format!("{name} must be a real number, got {got}"),
            None => format!("{name}: {rest}"),
        });
    }
    if let Some(rest) = msg.strip_prefix("unexpected type: ") {
        return PyTypeError::new_err(format!("{name}: wrong type: {rest}"));
    }
    if let Some(rest) = msg.strip_prefix("invalid type: ") {
        let (got, expected) = rest.split_once(", expected ").unwrap_or((rest, "?"));
        let expected = match expected {
            "f64" | "f32" => "a real number",
            "usize" | "u64" | "u32" | "i64" => "an int",
            e => e,
        };
        return PyTypeError::new_err(format!("{name} must be {expected}, got {got}"));
    }
    // serde's "missing field `b`" / "unknown field `x`, expected ..." in the
    // API's words (the keys of a scene file).
    let msg = match msg.strip_prefix("missing field `") {
        Some(rest) => format!("missing key(s) {}", rest.trim_end_matches('`')),
        None => msg.replace("unknown field", "unknown key"),
    };
    if path.is_empty() || path == "." {
        PyValueError::new_err(format!("invalid {what}: {msg}"))
    } else {
        PyValueError::new_err(format!("invalid {what}: {msg} (at {name})"))
    }
}

/// `value` as Python objects through its serde form, as a dict; the
/// `serde_inf` strings `"inf"`/`"-inf"` become floats again.
pub fn to_form<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyDict>> {
    let d = pythonize::pythonize(py, value)?;
    let d = d.cast_into::<PyDict>().map_err(PyErr::from)?;
    for (k, v) in d.iter() {
        if let Ok(s) = v.extract::<String>() {
            match s.as_str() {
                "inf" => d.set_item(k, f64::INFINITY)?,
                "-inf" => d.set_item(k, f64::NEG_INFINITY)?,
                _ => {}
            }
        }
    }
    Ok(d)
}

/// The TypeError of a keyword that is no field.
pub fn unexpected(class: &str, key: &str, known: &[&str]) -> PyErr {
    PyTypeError::new_err(format!(
        "{class}() got an unexpected keyword argument '{key}' (known: {})",
        known.join(", ")
    ))
}

/// The AttributeError of a name that is no field.
pub fn no_attr(class: &str, name: &str) -> PyErr {
    pyo3::exceptions::PyAttributeError::new_err(format!(
        "'{class}' object has no attribute '{name}'"
    ))
}
