//! Whole-number scene fields that also take a number written with a zero fraction (`25.0`, as
//! Python's `json.dump` and many exporters write counts), and refuse `2.5` or `-1` by value.

use serde::de::{self, Deserializer, Unexpected, Visitor};
use serde::Deserialize;

/// A `u32` read from any JSON number that is a whole number in range.
#[derive(Clone, Copy)]
struct Whole(u32);

impl<'de> Deserialize<'de> for Whole {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(WholeVisitor)
    }
}

struct WholeVisitor;

impl Visitor<'_> for WholeVisitor {
    type Value = Whole;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a whole number (0 or more)")
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Whole, E> {
        u32::try_from(v)
            .map(Whole)
            .map_err(|_| E::invalid_value(Unexpected::Unsigned(v), &self))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Whole, E> {
        u32::try_from(v)
            .map(Whole)
            .map_err(|_| E::invalid_value(Unexpected::Signed(v), &self))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Whole, E> {
        if v.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&v) {
            Ok(Whole(v as u32))
        } else {
            Err(E::invalid_value(Unexpected::Float(v), &self))
        }
    }
}

/// For `#[serde(deserialize_with)]` on a `u32`.
pub fn one<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    Whole::deserialize(d).map(|w| w.0)
}

/// On a `[u32; 2]`.
pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<[u32; 2], D::Error> {
    <[Whole; 2]>::deserialize(d).map(|[a, b]| [a.0, b.0])
}

/// On a `Vec<[u32; 2]>`.
pub fn pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[u32; 2]>, D::Error> {
    Vec::<[Whole; 2]>::deserialize(d).map(|v| v.into_iter().map(|[a, b]| [a.0, b.0]).collect())
}
