//! MCAP logs for Foxglove, written with the `mcap` crate (the container is not hand-written).
//!
//! Channels (JSON message encoding, JSON-schema schemas):
//! * `/tf` — `foxglove.FrameTransforms`: every scene frame's `parent_from_frame` per scene
//!   sample;
//! * `/scene` — `foxglove.SceneUpdate`: the primitives as frame-locked entities (a capsule is
//!   a `CylinderPrimitive` and two `SpherePrimitive`s — Foxglove has no capsule), at the first
//!   scene sample and then every [`McapOptions::scene_update_period_s`];
//! * `/signals` — `dhm.Signals`: one message per recorded row (or every
//!   [`McapOptions::signal_every_n_rows`]), one number field per CSV channel, so Foxglove
//!   plots `/signals.stick_aileron_rad`.
//!
//! Metadata records and attachments (the pilot's URDF, the scenario) are the caller's.
//! Log times are the simulated times in nanoseconds from zero.

use super::{RecordError, Recorder, Shape};
use mcap::records::{MessageHeader, Metadata};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

/// A file attached to the log.
#[derive(Debug, Clone, PartialEq)]
pub struct McapAttachment {
    /// File name (`pilot.urdf`).
    pub name: String,
    /// Media type (`application/xml`, `application/toml`).
    pub media_type: String,
    /// Contents.
    pub data: Vec<u8>,
}

/// What goes into an MCAP file besides the recorder's data.
#[derive(Debug, Clone, PartialEq)]
pub struct McapOptions {
    /// Metadata records: name → key/value map (e.g. `scenario` → {`toml`: …},
    /// `software` → {`name`, `version`}).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Attachments (e.g. the pilot's URDF).
    pub attachments: Vec<McapAttachment>,
    /// Write every n-th recorded row to `/signals` (≥ 1). Default 1.
    pub signal_every_n_rows: usize,
    /// Period of the `/scene` updates (s). Default 1.0.
    pub scene_update_period_s: f64,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self { metadata: BTreeMap::new(), attachments: Vec::new(), signal_every_n_rows: 1, scene_update_period_s: 1.0 }
    }
}

/// Topic of the transforms.
pub const TOPIC_TF: &str = "/tf";
/// Topic of the scene primitives.
pub const TOPIC_SCENE: &str = "/scene";
/// Topic of the signals.
pub const TOPIC_SIGNALS: &str = "/signals";
/// Schema name of the signals.
pub const SIGNALS_SCHEMA: &str = "dhm.Signals";

fn time_schema() -> Value {
    json!({"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999u32}}})
}

fn vector3_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Vector3", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}})
}

fn quaternion_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Quaternion", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}})
}

fn pose_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Pose", "properties": {
        "position": vector3_schema(), "orientation": quaternion_schema()}})
}

fn color_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Color", "properties": {
        "r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}}})
}

/// JSON schema of `foxglove.FrameTransforms`.
pub fn frame_transforms_schema() -> String {
    json!({
        "title": "foxglove.FrameTransforms",
        "description": "An array of FrameTransform messages",
        "type": "object",
        "properties": {"transforms": {"type": "array", "items": {
            "title": "foxglove.FrameTransform",
            "description": "A transform between two reference frames in 3D space",
            "type": "object",
            "properties": {
                "timestamp": time_schema(),
                "parent_frame_id": {"type": "string"},
                "child_frame_id": {"type": "string"},
                "translation": vector3_schema(),
                "rotation": quaternion_schema()
            }}}}
    })
    .to_string()
}

/// JSON schema of `foxglove.SceneUpdate` (cube, sphere and cylinder primitives spelled out;
/// the other primitive lists are left as generic objects, always empty here).
pub fn scene_update_schema() -> String {
    let shape =
        |title: &str| json!({"type": "object", "title": title, "properties": {"pose": pose_schema(), "size": vector3_schema(), "color": color_schema()}});
    let cylinder = json!({"type": "object", "title": "foxglove.CylinderPrimitive", "properties": {
        "pose": pose_schema(), "size": vector3_schema(),
        "bottom_scale": {"type": "number"}, "top_scale": {"type": "number"}, "color": color_schema()}});
    let generic = json!({"type": "array", "items": {"type": "object"}});
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"type": "object", "title": "foxglove.SceneEntityDeletion", "properties": {
                "timestamp": time_schema(),
                "type": {"type": "integer", "enum": [0, 1]},
                "id": {"type": "string"}}}},
            "entities": {"type": "array", "items": {"type": "object", "title": "foxglove.SceneEntity", "properties": {
                "timestamp": time_schema(),
                "frame_id": {"type": "string"},
                "id": {"type": "string"},
                "lifetime": {"type": "object", "title": "duration", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
                "frame_locked": {"type": "boolean"},
                "metadata": {"type": "array", "items": {"type": "object", "title": "foxglove.KeyValuePair", "properties": {"key": {"type": "string"}, "value": {"type": "string"}}}},
                "arrows": generic.clone(),
                "cubes": {"type": "array", "items": shape("foxglove.CubePrimitive")},
                "spheres": {"type": "array", "items": shape("foxglove.SpherePrimitive")},
                "cylinders": {"type": "array", "items": cylinder},
                "lines": generic.clone(),
                "triangles": generic.clone(),
                "texts": generic.clone(),
                "models": generic
            }}}
        }
    })
    .to_string()
}

/// JSON schema of the signals message: `time_s` and one number per channel.
pub fn signals_schema(channels: &[String]) -> String {
    let mut props = serde_json::Map::new();
    props.insert("time_s".into(), json!({"type": "number"}));
    for c in channels {
        props.insert(c.clone(), json!({"type": "number"}));
    }
    json!({"title": SIGNALS_SCHEMA, "description": "The recorded signals of one step (names end in their unit)", "type": "object", "properties": props})
        .to_string()
}

fn stamp(t: f64) -> Value {
    let ns = nanos(t);
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

fn nanos(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

fn v3(v: &Vector3<f64>) -> Value {
    json!({"x": v.x, "y": v.y, "z": v.z})
}

fn quat(q: &UnitQuaternion<f64>) -> Value {
    json!({"x": q.i, "y": q.j, "z": q.k, "w": q.w})
}

fn pose(p: &Isometry3<f64>) -> Value {
    json!({"position": v3(&p.translation.vector), "orientation": quat(&p.rotation)})
}

fn color(c: &[f64; 4]) -> Value {
    json!({"r": c[0], "g": c[1], "b": c[2], "a": c[3]})
}

/// Finite numbers as numbers, others as `null` (JSON has no NaN).
fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)
}

impl Recorder {
    fn scene_update(&self, t: f64) -> Value {
        let entities: Vec<Value> = self
            .primitives()
            .iter()
            .map(|p| {
                let (mut cubes, mut spheres, mut cylinders) = (vec![], vec![], vec![]);
                match p.shape {
                    Shape::Capsule { a, b, radius } => {
                        let d = b - a;
                        let len = d.norm();
                        let rot = UnitQuaternion::rotation_between(&Vector3::z(), &d)
                            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
                        let mid = Isometry3::from_parts(((a + b) * 0.5).into(), rot);
                        cylinders.push(json!({"pose": pose(&mid), "size": v3(&Vector3::new(2.0 * radius, 2.0 * radius, len)),
                            "bottom_scale": 1.0, "top_scale": 1.0, "color": color(&p.color)}));
                        for end in [a, b] {
                            let s = Isometry3::from_parts(end.into(), UnitQuaternion::identity());
                            spheres.push(json!({"pose": pose(&s), "size": v3(&Vector3::repeat(2.0 * radius)), "color": color(&p.color)}));
                        }
                    }
                    Shape::Box { pose: bp, size } => cubes.push(json!({"pose": pose(&bp), "size": v3(&size), "color": color(&p.color)})),
                    Shape::Sphere { centre, radius } => {
                        let s = Isometry3::from_parts(centre.into(), UnitQuaternion::identity());
                        spheres.push(json!({"pose": pose(&s), "size": v3(&Vector3::repeat(2.0 * radius)), "color": color(&p.color)}));
                    }
                }
                json!({"timestamp": stamp(t), "frame_id": p.frame, "id": p.id, "lifetime": {"sec": 0, "nsec": 0},
                    "frame_locked": true, "metadata": [], "arrows": [], "cubes": cubes, "spheres": spheres,
                    "cylinders": cylinders, "lines": [], "triangles": [], "texts": [], "models": []})
            })
            .collect();
        json!({"deletions": [], "entities": entities})
    }

    fn transforms(&self, i: usize) -> Value {
        let (t, poses) = self.scene_sample(i);
        let ts: Vec<Value> = self
            .frames()
            .iter()
            .zip(poses)
            .map(|(f, p)| {
                json!({"timestamp": stamp(t), "parent_frame_id": f.parent, "child_frame_id": f.name,
                    "translation": v3(&p.translation.vector), "rotation": quat(&p.rotation)})
            })
            .collect();
        json!({ "transforms": ts })
    }

    fn signals(&self, i: usize) -> Value {
        let row = self.row(i);
        let mut m = serde_json::Map::new();
        m.insert("time_s".into(), num(row[0]));
        for (name, v) in self.channels().iter().zip(&row[1..]) {
            m.insert(name.clone(), num(*v));
        }
        Value::Object(m)
    }

    /// Writes the MCAP log to a writer (module doc for the channels).
    pub fn write_mcap_to<W: Write + Seek>(&self, w: W, opts: &McapOptions, path_for_errors: &str) -> Result<(), RecordError> {
        let err = |e: mcap::McapError| RecordError::Mcap { path: path_for_errors.into(), message: e.to_string() };
        if opts.signal_every_n_rows == 0 {
            return Err(RecordError::Mcap { path: path_for_errors.into(), message: "signal_every_n_rows must be >= 1".into() });
        }
        let mut out = mcap::WriteOptions::new().compression(None).profile("").create(w).map_err(err)?;
        let no_meta = BTreeMap::new();
        let tf_schema = out.add_schema("foxglove.FrameTransforms", "jsonschema", frame_transforms_schema().as_bytes()).map_err(err)?;
        let scene_schema = out.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema().as_bytes()).map_err(err)?;
        let sig_schema = out.add_schema(SIGNALS_SCHEMA, "jsonschema", signals_schema(self.channels()).as_bytes()).map_err(err)?;
        let tf = out.add_channel(tf_schema, TOPIC_TF, "json", &no_meta).map_err(err)?;
        let scene = out.add_channel(scene_schema, TOPIC_SCENE, "json", &no_meta).map_err(err)?;
        let sig = out.add_channel(sig_schema, TOPIC_SIGNALS, "json", &no_meta).map_err(err)?;
        let mut seq = [0u32; 3];
        let mut write = |out: &mut mcap::Writer<W>, k: usize, channel_id: u16, t: f64, v: &Value| -> Result<(), RecordError> {
            let bytes = serde_json::to_vec(v).map_err(|e| RecordError::Mcap { path: path_for_errors.into(), message: e.to_string() })?;
            let ns = nanos(t);
            out.write_to_known_channel(&MessageHeader { channel_id, sequence: seq[k], log_time: ns, publish_time: ns }, &bytes).map_err(err)?;
            seq[k] += 1;
            Ok(())
        };
        // Interleave in time order: signals rows and scene samples each sorted by time.
        let mut next_scene_update = f64::NEG_INFINITY;
        let (n_rows, n_scene) = (self.len(), self.scene_len());
        let (mut i, mut j) = (0usize, 0usize);
        while i < n_rows || j < n_scene {
            let t_row = if i < n_rows { self.row(i)[0] } else { f64::INFINITY };
            let t_scene = if j < n_scene { self.scene_sample(j).0 } else { f64::INFINITY };
            if t_scene <= t_row {
                if !self.primitives().is_empty() && t_scene >= next_scene_update {
                    write(&mut out, 1, scene, t_scene, &self.scene_update(t_scene))?;
                    next_scene_update =
                        if next_scene_update.is_finite() { next_scene_update + opts.scene_update_period_s } else { t_scene + opts.scene_update_period_s };
                }
                write(&mut out, 0, tf, t_scene, &self.transforms(j))?;
                j += 1;
            } else {
                if i % opts.signal_every_n_rows == 0 {
                    write(&mut out, 2, sig, t_row, &self.signals(i))?;
                }
                i += 1;
            }
        }
        for a in &opts.attachments {
            out.attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: a.name.clone(),
                media_type: a.media_type.clone(),
                data: std::borrow::Cow::Borrowed(&a.data),
            })
            .map_err(err)?;
        }
        for (name, kv) in &opts.metadata {
            out.write_metadata(&Metadata { name: name.clone(), metadata: kv.clone() }).map_err(err)?;
        }
        out.finish().map_err(err)?;
        let mut inner = out.into_inner();
        inner.flush().map_err(|source| RecordError::Io { path: path_for_errors.into(), source })
    }

    /// Writes the MCAP log to a file (creating its directory).
    pub fn write_mcap_file(&self, path: impl AsRef<Path>, opts: &McapOptions) -> Result<(), RecordError> {
        let path = path.as_ref();
        let shown = path.display().to_string();
        let io = |source| RecordError::Io { path: shown.clone(), source };
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let f = std::fs::File::create(path).map_err(io)?;
        self.write_mcap_to(std::io::BufWriter::new(f), opts, &shown)
    }
}
