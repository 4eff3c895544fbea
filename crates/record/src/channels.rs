//! The channels of a recording: topic, schema name and the JSON schema embedded in every file.
//!
//! The Foxglove schemas are the official ones (from the foxglove/schemas repository, MIT licence),
//! so Foxglove and Lichtblick pick their panels by name; the one change is a `"type": "integer"`
//! beside the `oneOf` of the two enum fields of `foxglove.SceneUpdate`, which older JSON-schema
//! parsers need. The project schemas (`ltgad.*`) are in `crates/record/schemas/` and describe
//! every field.

/// Schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";
/// Frame of the scans.
pub const LASER_FRAME: &str = "laser";
/// Frame of the legs (the walker frame of `geom`).
pub const WALKER_FRAME: &str = "walker";

/// One channel of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Topic {
    /// `/scan`: `foxglove.LaserScan`.
    Scan,
    /// `/tf`: `foxglove.FrameTransform`, walker → laser.
    Transform,
    /// `/legs`: `foxglove.SceneUpdate`.
    Legs,
    /// `/legs/track`: `ltgad.LegTrack`.
    Track,
    /// `/gait`: `ltgad.Gait`.
    Gait,
    /// `/diagnostics`: `ltgad.Diagnostics`.
    Diagnostics,
    /// `/gait/parameters`: `ltgad.GaitParameters`, one per completed stride.
    GaitParameters,
    /// `/truth`: `ltgad.Truth`, the simulated walker's true legs and phase per scan (only in
    /// recordings of the built-in simulator).
    Truth,
}

impl Topic {
    /// Every channel, in the order they are registered in a file.
    pub const ALL: [Topic; 8] = [
        Topic::Scan,
        Topic::Transform,
        Topic::Legs,
        Topic::Track,
        Topic::Gait,
        Topic::Diagnostics,
        Topic::GaitParameters,
        Topic::Truth,
    ];

    /// The topic name.
    pub fn name(self) -> &'static str {
        match self {
            Topic::Scan => "/scan",
            Topic::Transform => "/tf",
            Topic::Legs => "/legs",
            Topic::Track => "/legs/track",
            Topic::Gait => "/gait",
            Topic::Diagnostics => "/diagnostics",
            Topic::GaitParameters => "/gait/parameters",
            Topic::Truth => "/truth",
        }
    }

    /// The channel a topic name stands for, if it is one of ours.
    pub fn from_name(name: &str) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The schema's name (its `title`).
    pub fn schema_name(self) -> &'static str {
        match self {
            Topic::Scan => "foxglove.LaserScan",
            Topic::Transform => "foxglove.FrameTransform",
            Topic::Legs => "foxglove.SceneUpdate",
            Topic::Track => "ltgad.LegTrack",
            Topic::Gait => "ltgad.Gait",
            Topic::Diagnostics => "ltgad.Diagnostics",
            Topic::GaitParameters => "ltgad.GaitParameters",
            Topic::Truth => "ltgad.Truth",
        }
    }

    /// The JSON schema embedded in the file.
    pub fn schema(self) -> &'static str {
        match self {
            Topic::Scan => include_str!("../schemas/foxglove.LaserScan.json"),
            Topic::Transform => include_str!("../schemas/foxglove.FrameTransform.json"),
            Topic::Legs => include_str!("../schemas/foxglove.SceneUpdate.json"),
            Topic::Track => include_str!("../schemas/ltgad.LegTrack.json"),
            Topic::Gait => include_str!("../schemas/ltgad.Gait.json"),
            Topic::Diagnostics => include_str!("../schemas/ltgad.Diagnostics.json"),
            Topic::GaitParameters => include_str!("../schemas/ltgad.GaitParameters.json"),
            Topic::Truth => include_str!("../schemas/ltgad.Truth.json"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    #[test]
    fn schemas_are_json_titled_by_their_name_and_typed_everywhere() {
        for topic in Topic::ALL {
            let schema: Value = serde_json::from_str(topic.schema()).unwrap();
            assert_eq!(schema["title"], topic.schema_name(), "{topic:?}");
            assert_eq!(Topic::from_name(topic.name()), Some(topic));
            untyped_properties(&schema, topic.schema_name());
        }
        assert_eq!(Topic::from_name("/other"), None);
    }

    /// Every property carries a `type` (older Lichtblick parsers reject those without).
    fn untyped_properties(schema: &Value, path: &str) {
        if let Some(props) = schema.get("properties").and_then(Value::as_object) {
            for (name, prop) in props {
                let here = format!("{path}.{name}");
                assert!(prop.get("type").is_some(), "{here} has no type");
                untyped_properties(prop, &here);
                if let Some(items) = prop.get("items") {
                    untyped_properties(items, &here);
                }
            }
        }
    }

    #[test]
    fn embedded_foxglove_schemas_are_the_official_ones_but_for_enum_types() {
        let official = [
            (
                Topic::Scan,
                include_str!("../../../tests/fixtures/foxglove-schemas/LaserScan.json"),
            ),
            (
                Topic::Transform,
                include_str!("../../../tests/fixtures/foxglove-schemas/FrameTransform.json"),
            ),
            (
                Topic::Legs,
                include_str!("../../../tests/fixtures/foxglove-schemas/SceneUpdate.json"),
            ),
        ];
        for (topic, text) in official {
            let mut want: Value = serde_json::from_str(text).unwrap();
            add_enum_types(&mut want);
            let got: Value = serde_json::from_str(topic.schema()).unwrap();
            assert_eq!(got, want, "{topic:?}");
        }
    }

    fn add_enum_types(v: &mut Value) {
        match v {
            Value::Object(map) => {
                if map.contains_key("oneOf") && !map.contains_key("type") {
                    map.insert("type".into(), "integer".into());
                }
                map.values_mut().for_each(add_enum_types);
            }
            Value::Array(items) => items.iter_mut().for_each(add_enum_types),
            _ => {}
        }
    }
}
