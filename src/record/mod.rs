//! Recording: named time series (CSV), PNG figures in the manner of the paper's Figs. 6–9
//! (feature `figures`), MCAP logs that Foxglove and Rerun open as a 3D scene with plots (feature
//! `mcap`, written through the Foxglove SDK: [`mcap`]), and the live view that streams a run to
//! Foxglove while it goes (feature `live`: `record::live`). CSV and MCAP files are written under a
//! temporary name and renamed when complete ([`write_atomically`]).
//!
//! # Channels
//! Every series has a name in the manner of JSBSim's property names that ends in its unit:
//! `stick_aileron_rad`, `stick_aileron_ref_rad`, `grip_force_x_N`, `r_shoulder_flex_q_rad`,
//! `r_shoulder_rot_util_1`. Accepted unit suffixes: [`UNIT_SUFFIXES`]. The first CSV column is
//! always `time_s`.
//!
//! # 3D input
//! Generic, so the recorder knows nothing of the human: a list of frames (name, parent) set
//! once with [`Recorder::set_scene`] together with the primitives (capsules, boxes, spheres)
//! fixed to those frames, and per recorded step the list of poses `parent_from_frame` in the
//! same order ([`Recorder::push_scene`]).
//!
//! # Determinism
//! Numbers are written with Rust's shortest round-trip formatting (`{:e}`) in the CSV and as
//! the exact IEEE doubles in the MCAP's protobuf messages, in a fixed order, so the same run
//! gives byte-identical files.

#[cfg(feature = "live")]
pub mod live;
#[cfg(feature = "mcap")]
pub mod mcap;
#[cfg(feature = "figures")]
pub mod plot;

#[cfg(feature = "live")]
pub use self::live::{LiveOptions, LiveView};
#[cfg(feature = "mcap")]
pub use self::mcap::{LogChannels, McapAttachment, McapOptions};
#[cfg(feature = "figures")]
pub use self::plot::{paper_figures, plot_panels, FigureSpec, PanelSpec, SeriesSpec};

use nalgebra::{Isometry3, Vector3};
use std::io::Write;
use std::path::Path;

/// The seven DOFs of the right arm, in the human's order (the joints of the paper's Fig. 8).
pub const ARM_DOFS: [&str; 7] = ["shoulder_flex", "shoulder_abd", "shoulder_rot", "elbow_flex", "forearm_pro", "wrist_flex", "wrist_dev"];

/// Unit suffixes a channel name may end with.
pub const UNIT_SUFFIXES: &[&str] =
    &["_rad", "_rad_s", "_rad_s2", "_deg", "_deg_s", "_m", "_mps", "_mps2", "_N", "_Nm", "_Nms_rad", "_Nm_rad", "_s", "_1", "_pct", "_kg", "_g", "_Pa"];

/// The segments of a body model as capsules fixed to its body frames (the frames named as the
/// bodies): one from a body's origin to each child joint, or, for a leaf with mass, one along
/// twice its centre of mass.
pub fn skeleton_primitives(model: &dhm_core::Model) -> Vec<Primitive> {
    let skin = [0.85, 0.65, 0.5, 1.0];
    let mut prims = Vec::new();
    for (i, b) in model.bodies().iter().enumerate() {
        let children: Vec<Vector3<f64>> =
            model.bodies().iter().filter(|c| c.parent.map(|p| p.0) == Some(i)).map(|c| c.joint.parent_from_joint.translation).collect();
        let mut k = 0;
        for c in &children {
            if c.norm() > 1e-3 {
                let shape = Shape::Capsule { a: Vector3::zeros(), b: *c, radius: 0.035 };
                prims.push(Primitive { frame: b.name.clone(), id: format!("{}_{k}", b.name), shape, color: skin });
                k += 1;
            }
        }
        if k == 0 && b.inertia.mass > 0.0 {
            let r = (b.inertia.com.norm() * 0.8).clamp(0.03, 0.06);
            let shape = Shape::Capsule { a: Vector3::zeros(), b: b.inertia.com * 2.0, radius: r };
            prims.push(Primitive { frame: b.name.clone(), id: format!("{}_0", b.name), shape, color: skin });
        }
    }
    prims
}

/// Errors of the recorder.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A channel name is malformed, duplicated or unknown.
    #[error("channel `{name}`: {why}")]
    Channel {
        /// The name.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// A row or a scene sample has the wrong length or a bad time.
    #[error("{what}: expected {expected}, got {got}")]
    Shape {
        /// What was pushed.
        what: String,
        /// Expected length.
        expected: usize,
        /// Got length.
        got: usize,
    },
    /// A scene definition is inconsistent.
    #[error("scene: {0}")]
    Scene(String),
    /// Writing a file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The MCAP writer failed (feature `mcap`).
    #[cfg(feature = "mcap")]
    #[error("MCAP {path}: {source}")]
    Mcap {
        /// The path (or the channel).
        path: String,
        /// The writer's error.
        source: foxglove::FoxgloveError,
    },
    /// The live view's server could not start or was used out of order.
    #[error("live view: {0}")]
    Live(String),
    /// Drawing a figure failed.
    #[error("figure {path}: {message}")]
    Plot {
        /// The path.
        path: String,
        /// The backend's message.
        message: String,
    },
}

/// Writes a file so that no file of that name ever looks whole before it is: `write` fills
/// `.<name>.partial` beside it (its directory created first), which is renamed to `path` when
/// `write` succeeded and removed when it failed. An interrupted process leaves at most the
/// `.partial` file. `write` gets the file and the path to show in errors.
pub fn write_atomically(path: &Path, write: impl FnOnce(std::fs::File, &str) -> Result<(), RecordError>) -> Result<(), RecordError> {
    let shown = path.display().to_string();
    let io = |source| RecordError::Io { path: shown.clone(), source };
    let name = path.file_name().ok_or_else(|| io(std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path names no file")))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let partial = path.with_file_name(format!(".{}.partial", name.to_string_lossy()));
    let f = std::fs::File::create(&partial).map_err(io)?;
    match write(f, &shown) {
        Ok(()) => std::fs::rename(&partial, path).map_err(io),
        Err(e) => {
            // The error that matters is the write's; a failed removal leaves a `.partial`.
            let _ = std::fs::remove_file(&partial);
            Err(e)
        }
    }
}

/// Checks a channel name: `[A-Za-z0-9_]`, starting with a letter, ending in a unit suffix.
pub fn check_channel_name(name: &str) -> Result<(), RecordError> {
    let err = |why: &str| Err(RecordError::Channel { name: name.into(), why: why.into() });
    if !name.chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
        return err("must start with a letter");
    }
    if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return err("may contain only [A-Za-z0-9_]");
    }
    if !UNIT_SUFFIXES.iter().any(|s| name.ends_with(s) && name.len() > s.len()) {
        return err(&format!("must end with a unit suffix, one of {UNIT_SUFFIXES:?}"));
    }
    Ok(())
}

/// A frame of the 3D scene: its name and its parent's (the root's parent is a frame that is
/// not itself defined, e.g. `"world"`).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameDef {
    /// Frame name (`"aircraft"`, `"stick_grip"`, `"r_upper_arm"`, …).
    pub name: String,
    /// Parent frame name.
    pub parent: String,
}

/// The shape of a primitive, in its frame's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A capsule between two points with a radius (m).
    Capsule {
        /// One end.
        a: Vector3<f64>,
        /// The other end.
        b: Vector3<f64>,
        /// Radius (m).
        radius: f64,
    },
    /// A box with its centre pose and edge lengths (m).
    Box {
        /// Pose of the box centre in the frame.
        pose: Isometry3<f64>,
        /// Edge lengths along the box's x, y, z (m).
        size: Vector3<f64>,
    },
    /// A sphere.
    Sphere {
        /// Centre (m).
        centre: Vector3<f64>,
        /// Radius (m).
        radius: f64,
    },
}

/// A primitive fixed to a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// The frame it is fixed to.
    pub frame: String,
    /// Unique id (the Foxglove entity id).
    pub id: String,
    /// Shape.
    pub shape: Shape,
    /// RGBA in [0, 1].
    pub color: [f64; 4],
}

/// Named time series and an optional 3D scene history.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    names: Vec<String>,
    /// Row-major `[time, values…]`.
    rows: Vec<f64>,
    frames: Vec<FrameDef>,
    primitives: Vec<Primitive>,
    scene_times: Vec<f64>,
    scene_poses: Vec<Isometry3<f64>>,
}

impl Recorder {
    /// A recorder with the given channels (names checked with [`check_channel_name`]).
    pub fn new<S: AsRef<str>>(channels: &[S]) -> Result<Recorder, RecordError> {
        let mut names: Vec<String> = Vec::with_capacity(channels.len());
        for c in channels {
            let c = c.as_ref();
            check_channel_name(c)?;
            if c == "time_s" {
                return Err(RecordError::Channel { name: c.into(), why: "is reserved for the time column".into() });
            }
            if names.iter().any(|n| n == c) {
                return Err(RecordError::Channel { name: c.into(), why: "is duplicated".into() });
            }
            names.push(c.to_string());
        }
        Ok(Recorder { names, ..Default::default() })
    }

    /// Reserves room for `n` rows.
    pub fn reserve(&mut self, n: usize) {
        self.rows.reserve(n * (self.names.len() + 1));
    }

    /// The channel names (without `time_s`).
    pub fn channels(&self) -> &[String] {
        &self.names
    }

    /// The column index of a channel.
    pub fn index_of(&self, name: &str) -> Result<usize, RecordError> {
        self.names.iter().position(|n| n == name).ok_or_else(|| RecordError::Channel { name: name.into(), why: "is not recorded".into() })
    }

    /// Appends a row: the time and one value per channel, in order.
    pub fn push(&mut self, time_s: f64, values: &[f64]) -> Result<(), RecordError> {
        if values.len() != self.names.len() {
            return Err(RecordError::Shape { what: "Recorder::push values".into(), expected: self.names.len(), got: values.len() });
        }
        self.rows.push(time_s);
        self.rows.extend_from_slice(values);
        Ok(())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len() / (self.names.len() + 1)
    }

    /// Whether no row was pushed.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Row `i` as `[time, values…]`.
    pub fn row(&self, i: usize) -> &[f64] {
        let w = self.names.len() + 1;
        &self.rows[i * w..(i + 1) * w]
    }

    /// Peak |f(row)| over the rows with time in `[lo, hi]` s (`row[0]` is the time), and when.
    pub fn peak(&self, lo: f64, hi: f64, f: impl Fn(&[f64]) -> f64) -> (f64, f64) {
        (0..self.len()).map(|i| self.row(i)).filter(|r| (lo..=hi).contains(&r[0])).fold((0.0, 0.0), |best, r| {
            let v = f(r).abs();
            if v > best.0 {
                (v, r[0])
            } else {
                best
            }
        })
    }

    /// The time column (s).
    pub fn times(&self) -> Vec<f64> {
        (0..self.len()).map(|i| self.row(i)[0]).collect()
    }

    /// A channel's values.
    pub fn column(&self, name: &str) -> Result<Vec<f64>, RecordError> {
        let j = self.index_of(name)? + 1;
        Ok((0..self.len()).map(|i| self.row(i)[j]).collect())
    }

    /// Writes the CSV: a header `time_s,<channels>` and one line per row, numbers in Rust's
    /// shortest round-trip scientific format.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        write!(w, "time_s")?;
        for n in &self.names {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for i in 0..self.len() {
            for (j, v) in self.row(i).iter().enumerate() {
                if j > 0 {
                    write!(w, ",")?;
                }
                write!(w, "{v:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    }

    /// Writes the CSV to a file (creating its directory), through a temporary name renamed
    /// when complete ([`write_atomically`]).
    pub fn write_csv_file(&self, path: impl AsRef<Path>) -> Result<(), RecordError> {
        write_atomically(path.as_ref(), |f, shown| {
            let io = |source| RecordError::Io { path: shown.into(), source };
            let mut w = std::io::BufWriter::new(f);
            self.write_csv(&mut w).map_err(io)?;
            w.into_inner().map_err(|e| io(e.into_error()))?.sync_all().map_err(io)
        })
    }

    /// Defines the 3D scene: frames (each name once) and primitives fixed to them.
    pub fn set_scene(&mut self, frames: Vec<FrameDef>, primitives: Vec<Primitive>) -> Result<(), RecordError> {
        for (i, f) in frames.iter().enumerate() {
            if f.name.is_empty() || f.parent.is_empty() {
                return Err(RecordError::Scene(format!("frame {i} has an empty name or parent")));
            }
            if frames[..i].iter().any(|g| g.name == f.name) {
                return Err(RecordError::Scene(format!("frame `{}` is defined twice", f.name)));
            }
            if f.name == f.parent {
                return Err(RecordError::Scene(format!("frame `{}` is its own parent", f.name)));
            }
        }
        for p in &primitives {
            if !frames.iter().any(|f| f.name == p.frame) {
                return Err(RecordError::Scene(format!("primitive `{}` is on the undefined frame `{}`", p.id, p.frame)));
            }
        }
        for (i, p) in primitives.iter().enumerate() {
            if primitives[..i].iter().any(|q| q.id == p.id) {
                return Err(RecordError::Scene(format!("primitive id `{}` is used twice", p.id)));
            }
        }
        self.frames = frames;
        self.primitives = primitives;
        self.scene_times.clear();
        self.scene_poses.clear();
        Ok(())
    }

    /// The scene's frames.
    pub fn frames(&self) -> &[FrameDef] {
        &self.frames
    }

    /// The scene's primitives.
    pub fn primitives(&self) -> &[Primitive] {
        &self.primitives
    }

    /// Appends a scene sample: `parent_from_frame` for every frame of [`Recorder::set_scene`],
    /// in that order.
    pub fn push_scene(&mut self, time_s: f64, poses: &[Isometry3<f64>]) -> Result<(), RecordError> {
        if poses.len() != self.frames.len() {
            return Err(RecordError::Shape { what: "Recorder::push_scene poses".into(), expected: self.frames.len(), got: poses.len() });
        }
        self.scene_times.push(time_s);
        self.scene_poses.extend_from_slice(poses);
        Ok(())
    }

    /// Number of scene samples.
    pub fn scene_len(&self) -> usize {
        self.scene_times.len()
    }

    /// Scene sample `i`: its time and poses.
    pub fn scene_sample(&self, i: usize) -> (f64, &[Isometry3<f64>]) {
        let n = self.frames.len();
        (self.scene_times[i], &self.scene_poses[i * n..(i + 1) * n])
    }
}
