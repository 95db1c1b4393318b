//! Scenario-file values that take either a keyword/name or a structure (`dt_s`, `species`),
//! with hand-written deserializers so their errors stay precise.

use std::fmt;

use schemars::JsonSchema;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::file::SpeciesFractions;

/// The keyword `"auto"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum AutoKeyword {
    /// Choose automatically.
    #[default]
    Auto,
}

/// `"auto"` or a fixed time step in seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum DtChoice {
    /// `"auto"`: the smallest stability limit × `dt_safety`.
    Auto(AutoKeyword),
    /// A fixed time step (s), > 0.
    Fixed(f64),
}

impl Default for DtChoice {
    fn default() -> Self {
        DtChoice::Auto(AutoKeyword::Auto)
    }
}

impl<'de> Deserialize<'de> for DtChoice {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = DtChoice;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("\"auto\" or a time step in seconds")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<DtChoice, E> {
                if v == "auto" {
                    Ok(DtChoice::Auto(AutoKeyword::Auto))
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<DtChoice, E> {
                Ok(DtChoice::Fixed(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<DtChoice, E> {
                Ok(DtChoice::Fixed(v as f64))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<DtChoice, E> {
                Ok(DtChoice::Fixed(v as f64))
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// Species of a source's grains: a name (`"A"`), or a rule (`{"fractions": ...}`,
/// `{"split": ...}`).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(untagged)]
pub enum SpeciesChoice {
    /// Every grain of the source has this species.
    Name(String),
    /// Species assigned per grain by a rule.
    Rule(SpeciesRuleSpec),
}

/// A per-grain species rule.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SpeciesRuleSpec {
    /// Species name → fraction of the source's grains (≥ 0, summing to 1). The counts match
    /// the fractions exactly (largest-remainder rounding) and are shuffled over the grains
    /// with the source's seeded random stream, so the species start well mixed.
    Fractions(SpeciesFractions),
    /// Species by the side of a plane perpendicular to an axis.
    Split(SplitSpec),
}

/// Split a source's grains by the position of their centre along an axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SplitSpec {
    /// World axis: `"x"`, `"y"` or `"z"`.
    pub axis: AxisName,
    /// Coordinate of the dividing plane (m).
    pub at_m: f64,
    /// Species of grains whose centre coordinate is below `at_m`.
    pub below: String,
    /// Species of grains whose centre coordinate is at or above `at_m`.
    pub above: String,
}

/// A world axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum AxisName {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl AxisName {
    /// Index 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            AxisName::X => 0,
            AxisName::Y => 1,
            AxisName::Z => 2,
        }
    }
}

impl<'de> Deserialize<'de> for SpeciesChoice {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SpeciesChoice;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a species name, {\"fractions\": {...}} or {\"split\": {...}}")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<SpeciesChoice, E> {
                Ok(SpeciesChoice::Name(v.to_owned()))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<SpeciesChoice, A::Error> {
                const VARIANTS: &[&str] = &["fractions", "split"];
                let Some(key) = map.next_key::<String>()? else {
                    return Err(de::Error::invalid_length(0, &self));
                };
                let rule = match key.as_str() {
                    "fractions" => SpeciesRuleSpec::Fractions(map.next_value()?),
                    "split" => SpeciesRuleSpec::Split(map.next_value()?),
                    other => return Err(de::Error::unknown_variant(other, VARIANTS)),
                };
                if let Some(extra) = map.next_key::<String>()? {
                    return Err(de::Error::custom(format!(
                        "unexpected `{extra}`: give exactly one of `fractions` or `split`"
                    )));
                }
                Ok(SpeciesChoice::Rule(rule))
            }
        }
        deserializer.deserialize_any(V)
    }
}
