//! MCAP logs for Foxglove and Rerun, written through the Foxglove SDK (the `foxglove` crate; its
//! MCAP writer with zstd chunks). The live view (`record::live`, feature `live`) logs the same
//! messages through the same [`LogChannels`] to the SDK's WebSocket server.
//!
//! # Channels (protobuf message encoding, protobuf schemas)
//! * `/tf` — `foxglove.FrameTransforms`: every scene frame's `parent_from_frame` per scene
//!   sample;
//! * `/scene` — `foxglove.SceneUpdate`: the primitives as frame-locked entities (a capsule is
//!   a `CylinderPrimitive` and two `SpherePrimitive`s — Foxglove has no capsule), at the first
//!   scene sample and then every [`McapOptions::scene_update_period_s`];
//! * `/signals` — `dhm.Signals` ([`signals_descriptor`]): one message per recorded row (or every
//!   [`McapOptions::signal_every_n_rows`]), `time_s` and one `double` field per CSV channel in
//!   the CSV's order, so Foxglove plots `/signals.stick_aileron_rad`.
//!
//! The signals are protobuf rather than JSON for two reasons: Rerun's MCAP import decodes
//! protobuf channels (JSON ones it keeps as raw bytes), and a number costs 9–10 bytes instead of
//! 20–25 characters, which with zstd keeps a 10 s condition at every step far under 15 MB. The
//! schema is built per log from the channel names, so any recorder's channels are logged.
//!
//! Every message's log time and own timestamp (`FrameTransform.timestamp`,
//! `SceneEntity.timestamp`, `Signals.time_s`) is the simulated time, nanoseconds from zero.
//! Metadata records and attachments (the pilot's URDF, the scenario) are the caller's.

use super::{FrameDef, Primitive, RecordError, Recorder, Shape};
use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, Duration, FrameTransform, FrameTransforms, Pose, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp,
    Vector3 as FgVector3,
};
use foxglove::{Channel, Context, McapCompression, McapWriteOptions, PartialMetadata, RawChannel, Schema};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use prost::Message as _;
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{DescriptorProto, FieldDescriptorProto, FileDescriptorProto, FileDescriptorSet};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;
use std::sync::Arc;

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
/// Full name of the signals' protobuf message.
pub const SIGNALS_SCHEMA: &str = "dhm.Signals";

/// The protobuf schema of the signals: a file `dhm/signals.proto` (proto3, package `dhm`) with
/// the message `Signals { double time_s = 1; double <channel> = 2; … }`, one field per channel
/// in order, numbered from 2. Channel names are valid field names (`[A-Za-z][A-Za-z0-9_]*`,
/// [`super::check_channel_name`]).
pub fn signals_descriptor(channels: &[String]) -> FileDescriptorSet {
    let field = |name: &str, number: i32| FieldDescriptorProto {
        name: Some(name.to_string()),
        number: Some(number),
        label: Some(Label::Optional as i32),
        r#type: Some(Type::Double as i32),
        json_name: Some(name.to_string()),
        ..Default::default()
    };
    let fields = std::iter::once(field("time_s", 1)).chain(channels.iter().zip(2..).map(|(c, n)| field(c, n))).collect();
    FileDescriptorSet {
        file: vec![FileDescriptorProto {
            name: Some("dhm/signals.proto".into()),
            package: Some("dhm".into()),
            message_type: vec![DescriptorProto { name: Some("Signals".into()), field: fields, ..Default::default() }],
            syntax: Some("proto3".into()),
            ..Default::default()
        }],
    }
}

fn nanos(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

fn stamp(t: f64) -> Timestamp {
    let ns = nanos(t);
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn v3(v: &Vector3<f64>) -> FgVector3 {
    FgVector3 { x: v.x, y: v.y, z: v.z }
}

fn quat(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn pose(p: &Isometry3<f64>) -> Pose {
    Pose { position: Some(v3(&p.translation.vector)), orientation: Some(quat(&p.rotation)) }
}

fn color(c: &[f64; 4]) -> Color {
    Color { r: c[0], g: c[1], b: c[2], a: c[3] }
}

/// The entities of a scene: every primitive frame-locked to its frame, stamped `t`.
pub fn scene_update(primitives: &[Primitive], t: f64) -> SceneUpdate {
    let entities = primitives
        .iter()
        .map(|p| {
            let mut e = SceneEntity {
                timestamp: Some(stamp(t)),
                frame_id: p.frame.clone(),
                id: p.id.clone(),
                lifetime: Some(Duration::new(0, 0)),
                frame_locked: true,
                ..Default::default()
            };
            let sphere = |centre: Vector3<f64>, radius: f64| SpherePrimitive {
                pose: Some(pose(&Isometry3::from_parts(centre.into(), UnitQuaternion::identity()))),
                size: Some(v3(&Vector3::repeat(2.0 * radius))),
                color: Some(color(&p.color)),
            };
            match p.shape {
                Shape::Capsule { a, b, radius } => {
                    let d = b - a;
                    let rot = UnitQuaternion::rotation_between(&Vector3::z(), &d)
                        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
                    let mid = Isometry3::from_parts(((a + b) * 0.5).into(), rot);
                    e.cylinders.push(CylinderPrimitive {
                        pose: Some(pose(&mid)),
                        size: Some(v3(&Vector3::new(2.0 * radius, 2.0 * radius, d.norm()))),
                        bottom_scale: 1.0,
                        top_scale: 1.0,
                        color: Some(color(&p.color)),
                    });
                    e.spheres.extend([sphere(a, radius), sphere(b, radius)]);
                }
                Shape::Box { pose: bp, size } => e.cubes.push(CubePrimitive { pose: Some(pose(&bp)), size: Some(v3(&size)), color: Some(color(&p.color)) }),
                Shape::Sphere { centre, radius } => e.spheres.push(sphere(centre, radius)),
            }
            e
        })
        .collect();
    SceneUpdate { deletions: vec![], entities }
}

/// The transforms of one scene sample: `parent_from_frame` of every frame, stamped `t`.
pub fn frame_transforms(frames: &[FrameDef], poses: &[Isometry3<f64>], t: f64) -> FrameTransforms {
    let transforms = frames
        .iter()
        .zip(poses)
        .map(|(f, p)| FrameTransform {
            timestamp: Some(stamp(t)),
            parent_frame_id: f.parent.clone(),
            child_frame_id: f.name.clone(),
            translation: Some(v3(&p.translation.vector)),
            rotation: Some(quat(&p.rotation)),
        })
        .collect();
    FrameTransforms { transforms }
}

/// The three channels of a log on one Foxglove [`Context`], whatever its sinks (an MCAP file,
/// the live WebSocket server): one code path for files and the live view.
pub struct LogChannels {
    tf: Channel<FrameTransforms>,
    scene: Channel<SceneUpdate>,
    signals: Arc<RawChannel>,
    n_signals: usize,
    buf: Vec<u8>,
}

impl LogChannels {
    /// The channels `/tf`, `/scene` and `/signals` (for these channel names) on `ctx`.
    pub fn new(ctx: &Arc<Context>, channels: &[String]) -> Result<LogChannels, RecordError> {
        let schema = Schema::new(SIGNALS_SCHEMA, "protobuf", signals_descriptor(channels).encode_to_vec());
        let signals = ctx
            .channel_builder(TOPIC_SIGNALS)
            .message_encoding("protobuf")
            .schema(schema)
            .build_raw()
            .map_err(|source| RecordError::Mcap { path: TOPIC_SIGNALS.into(), source })?;
        Ok(LogChannels {
            tf: ctx.channel_builder(TOPIC_TF).build(),
            scene: ctx.channel_builder(TOPIC_SCENE).build(),
            signals,
            n_signals: channels.len(),
            buf: Vec::with_capacity(10 * (channels.len() + 1)),
        })
    }

    /// Logs a recorded row `[time, values…]` to `/signals`.
    pub fn log_signals(&mut self, row: &[f64]) -> Result<(), RecordError> {
        if row.len() != self.n_signals + 1 {
            return Err(RecordError::Shape { what: "LogChannels::log_signals row".into(), expected: self.n_signals + 1, got: row.len() });
        }
        self.buf.clear();
        for (tag, v) in (1u32..).zip(row) {
            prost::encoding::double::encode(tag, v, &mut self.buf);
        }
        self.signals.log_with_meta(&self.buf, PartialMetadata::with_log_time(nanos(row[0])));
        Ok(())
    }

    /// Logs one scene sample to `/tf`.
    pub fn log_transforms(&self, frames: &[FrameDef], poses: &[Isometry3<f64>], t: f64) {
        self.tf.log_with_time(&frame_transforms(frames, poses, t), nanos(t));
    }

    /// Closes the three channels (their topics can then be advertised anew).
    pub fn close(&self) {
        self.tf.close();
        self.scene.close();
        self.signals.close();
    }

    /// Logs the scene's primitives to `/scene`.
    pub fn log_scene(&self, primitives: &[Primitive], t: f64) {
        if !primitives.is_empty() {
            self.scene.log_with_time(&scene_update(primitives, t), nanos(t));
        }
    }
}

impl Recorder {
    /// Logs the whole recording, in time order, to `channels`: every `signal_every_n_rows`-th
    /// row, every scene sample, and the scene's entities at the first sample and then every
    /// `scene_update_period_s`.
    pub fn log_to(&self, channels: &mut LogChannels, signal_every_n_rows: usize, scene_update_period_s: f64) -> Result<(), RecordError> {
        if signal_every_n_rows == 0 {
            return Err(RecordError::Scene("signal_every_n_rows must be >= 1".into()));
        }
        let mut next_scene_update = f64::NEG_INFINITY;
        let (n_rows, n_scene) = (self.len(), self.scene_len());
        let (mut i, mut j) = (0usize, 0usize);
        while i < n_rows || j < n_scene {
            let t_row = if i < n_rows { self.row(i)[0] } else { f64::INFINITY };
            let t_scene = if j < n_scene { self.scene_sample(j).0 } else { f64::INFINITY };
            if t_scene <= t_row {
                if t_scene >= next_scene_update {
                    channels.log_scene(self.primitives(), t_scene);
                    let from = if next_scene_update.is_finite() { next_scene_update } else { t_scene };
                    next_scene_update = from + scene_update_period_s;
                }
                let (t, poses) = self.scene_sample(j);
                channels.log_transforms(self.frames(), poses, t);
                j += 1;
            } else {
                if i % signal_every_n_rows == 0 {
                    channels.log_signals(self.row(i))?;
                }
                i += 1;
            }
        }
        Ok(())
    }

    /// Writes the MCAP log to a writer (module doc for the channels); returns the writer.
    pub fn write_mcap_to<W: Write + Seek + Send + 'static>(&self, w: W, opts: &McapOptions, path_for_errors: &str) -> Result<W, RecordError> {
        let err = |source: foxglove::FoxgloveError| RecordError::Mcap { path: path_for_errors.into(), source };
        let ctx = Context::new();
        let options = McapWriteOptions::new().compression(Some(McapCompression::Zstd)).profile("");
        let writer = ctx.mcap_writer_with_options(options).create(w).map_err(err)?;
        let mut channels = LogChannels::new(&ctx, self.channels())?;
        self.log_to(&mut channels, opts.signal_every_n_rows, opts.scene_update_period_s)?;
        for a in &opts.attachments {
            writer
                .attach(&foxglove::McapAttachment {
                    log_time: 0,
                    create_time: 0,
                    name: a.name.clone(),
                    media_type: a.media_type.clone(),
                    data: std::borrow::Cow::Borrowed(&a.data),
                })
                .map_err(err)?;
        }
        for (name, kv) in &opts.metadata {
            writer.write_metadata(name, kv.clone()).map_err(err)?;
        }
        let mut inner = writer.close().map_err(err)?;
        inner.flush().map_err(|source| RecordError::Io { path: path_for_errors.into(), source })?;
        Ok(inner)
    }

    /// Writes the MCAP log to a file (creating its directory). The log is written to a
    /// temporary name beside it and renamed when complete, so an interrupted write never
    /// leaves a file of that name that looks whole.
    pub fn write_mcap_file(&self, path: impl AsRef<Path>, opts: &McapOptions) -> Result<(), RecordError> {
        let path = path.as_ref();
        super::write_atomically(path, |file, shown| {
            let f = self.write_mcap_to(std::io::BufWriter::new(file), opts, shown)?;
            f.into_inner()
                .map_err(|e| RecordError::Io { path: shown.into(), source: e.into_error() })?
                .sync_all()
                .map_err(|source| RecordError::Io { path: shown.into(), source })
        })
    }
}
