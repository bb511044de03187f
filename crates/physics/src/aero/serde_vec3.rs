//! Serde adapters for `nalgebra::Vector3<f64>` (stored as `[x, y, z]`), so that solver
//! state can be serialized (the FMU's `fmi2SerializeFMUstate`) without turning on
//! nalgebra's own serde feature. Use as `#[serde(with = "crate::aero::serde_vec3")]` on a
//! `Vector3<f64>` field, or `#[serde(with = "crate::aero::serde_vec3::vec")]` on a
//! `Vec<Vector3<f64>>` field.

use nalgebra::Vector3;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Serialize one vector as `[x, y, z]`.
pub fn serialize<S: Serializer>(v: &Vector3<f64>, s: S) -> Result<S::Ok, S::Error> {
    [v.x, v.y, v.z].serialize(s)
}

/// Deserialize one vector from `[x, y, z]`.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vector3<f64>, D::Error> {
    <[f64; 3]>::deserialize(d).map(Vector3::from)
}

/// The same for a `Vec` of vectors.
pub mod vec {
    use super::*;

    /// Serialize as a sequence of `[x, y, z]`.
    pub fn serialize<S: Serializer>(v: &[Vector3<f64>], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|p| [p.x, p.y, p.z]))
    }

    /// Deserialize from a sequence of `[x, y, z]`.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Vector3<f64>>, D::Error> {
        Vec::<[f64; 3]>::deserialize(d).map(|a| a.into_iter().map(Vector3::from).collect())
    }
}
