//! Rerun recordings of airride runs.
//!
//! A recording holds, on the `sim_time` timeline:
//! - `world/car/<link>`: each URDF link's pose (world from link), with its visual geometry as
//!   static children `world/car/<link>/visual_<i>`;
//! - `world/road/ground/<i>_<j>`: the ground checkerboard, in 40 m blocks logged as the car
//!   first comes near them; `world/road/profile`: the patch of an obstacle or random road;
//!   `world/path`: the driver's path; `world/gates/{cones,lanes}`: the ISO 3888-1 gates;
//! - `world/tire_forces`: the four tires' road-plane forces (longitudinal and lateral) as arrows
//!   at the contact points (`FORCE_ARROW_M_PER_N` of the record crate's scene, metres per
//!   newton);
//! - `world/follow`: the car's position on the ground and its heading, without roll and pitch:
//!   the origin of the default 3D view, a chase camera in which the body rolls and pitches;
//! - `signals/<name>`: every whole-vehicle signal of the CSV, same name, same numbers;
//!   `signals/corners/<name>`: every corner signal as four series fl, fr, rl, rr;
//! - `plots/roll_deg`, `plots/pitch_deg`: roll and pitch in degrees, for the default blueprint.
//!
//! Signals are buffered and sent in bulk with `send_columns` (one chunk per entity per flush),
//! not one call per value per step.

use std::path::{Path, PathBuf};

use airride_record::scene::{
    CORNER_COLORS, FORCE_ARROW_M_PER_N, GroundTiler, LinkVisual, Scene, SurfaceMesh,
    force_arrow_origin, ground_force_in_world,
};
use airride_record::signals::{Sample, Sampler};
use airride_record::{CORNER_SIGNALS, PartialPath, RecordError, Staged, VEHICLE_SIGNALS};
use airride_sim::articulation::Geometry;
use airride_sim::kinematics::Kinematics;
use airride_sim::{Corner, RunModel, StepRecord};
use rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TimeSeriesView, Vertical,
};
use rerun::{RecordingStream, RecordingStreamBuilder, TimeColumn};

/// The timeline every temporal entity is logged on: simulated time since the start of the run.
pub const TIMELINE: &str = "sim_time";
/// The application id of airride recordings (the viewer keeps one blueprint per application).
pub const APPLICATION_ID: &str = "airride";
/// The default gRPC address of a Rerun viewer (`rerun` listens there).
pub const DEFAULT_CONNECT_URL: &str = "rerun+http://127.0.0.1:9876/proxy";
/// How long the end of a run waits for a viewer to take what was streamed.
const VIEWER_FLUSH_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(20);
/// How long to wait for a viewer to accept a connection and answer the HTTP/2 handshake
/// before the run starts.
const VIEWER_PROBE_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(5);

/// The HTTP/2 client connection preface followed by an empty SETTINGS frame (RFC 9113 §3.4).
const H2_PREFACE: &[u8] = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n\x00\x00\x00\x04\x00\x00\x00\x00\x00";

/// Fails fast when no Rerun viewer answers at a `rerun+http(s)://HOST:PORT/…` address: nothing
/// listens, or a peer accepts the connection but does not answer gRPC's HTTP/2 handshake
/// within [`VIEWER_PROBE_TIMEOUT`] (the SDK itself would buffer the whole run and wait for a
/// viewer for ever).
fn probe_viewer(url: &str) -> Result<(), String> {
    probe_viewer_within(url, VIEWER_PROBE_TIMEOUT)
}

fn probe_viewer_within(url: &str, timeout: std::time::Duration) -> Result<(), String> {
    use std::io::{Read, Write};
    use std::net::ToSocketAddrs;
    let (scheme, rest) = url.split_once("://").unwrap_or(("", url));
    let authority = rest.split('/').next().unwrap_or_default();
    let addrs: Vec<_> = authority
        .to_socket_addrs()
        .map_err(|e| format!("cannot resolve `{authority}`: {e}"))?
        .collect();
    let deadline = std::time::Instant::now() + timeout;
    let mut last = None;
    for addr in &addrs {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        if left.is_zero() {
            break;
        }
        let mut stream = match std::net::TcpStream::connect_timeout(addr, left) {
            Ok(s) => s,
            Err(e) => {
                last = Some(e.to_string());
                continue;
            }
        };
        // TLS (`rerun+https`) cannot be probed past the connection.
        if scheme.ends_with("https") {
            return Ok(());
        }
        let answer = (|| -> std::io::Result<[u8; 9]> {
            let left = deadline.saturating_duration_since(std::time::Instant::now());
            let left = left.max(std::time::Duration::from_millis(1));
            stream.set_write_timeout(Some(left))?;
            stream.set_read_timeout(Some(left))?;
            stream.write_all(H2_PREFACE)?;
            let mut frame = [0_u8; 9];
            stream.read_exact(&mut frame)?;
            Ok(frame)
        })();
        return match answer {
            // A server's first frame is its SETTINGS frame (type 4).
            Ok(frame) if frame[3] == 0x04 => Ok(()),
            Ok(_) => Err(format!(
                "{authority} answered, but not as a Rerun viewer (no gRPC/HTTP2 handshake); \
                 give the address of a running `rerun` to --connect"
            )),
            Err(e) => Err(format!(
                "{authority} accepted the connection but did not answer the gRPC handshake \
                 within {} s ({e}); is a Rerun viewer listening there?",
                timeout.as_secs_f64()
            )),
        };
    }
    Err(format!(
        "no Rerun viewer is listening at {authority}{}; start one with `rerun` (it listens on \
         127.0.0.1:9876) or give its address to --connect",
        last.map_or_else(String::new, |e| format!(" ({e})"))
    ))
}

/// Samples buffered before a bulk send: one second of a 1 kHz run.
const FLUSH_SAMPLES: usize = 1000;

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// An `.rrd` file, written beside its name and moved into place when complete.
    File(PathBuf),
    /// A running viewer's gRPC server (`rerun+http://HOST:PORT/proxy`).
    Connect(String),
}

impl Target {
    fn describe(&self) -> String {
        match self {
            Target::File(p) => p.display().to_string(),
            Target::Connect(url) => url.clone(),
        }
    }
}

pub use airride_record::Options;

/// A Rerun recording of one run. Call [`RerunRecorder::record`] after every simulation step
/// and [`RerunRecorder::finish`] at the end; dropped unfinished (a failed run), it leaves no
/// file behind.
#[derive(Debug)]
pub struct RerunRecorder {
    rec: RecordingStream,
    target: Target,
    file: Option<PartialPath>,
    sampler: Sampler,
    link_paths: Vec<String>,
    ground: GroundTiler,
    buffers: Buffers,
}

#[derive(Debug, Default)]
struct Buffers {
    times_s: Vec<f64>,
    /// One column per vehicle signal.
    vehicle: Vec<Vec<f64>>,
    /// One column per corner signal, four values per sample.
    corners: Vec<Vec<f64>>,
    roll_deg: Vec<f64>,
    pitch_deg: Vec<f64>,
    pose_times_s: Vec<f64>,
    /// Per link: translations and rotations (x, y, z, w).
    link_translations: Vec<Vec<[f32; 3]>>,
    link_rotations: Vec<Vec<[f32; 4]>>,
    /// Four per pose sample.
    /// The chase frame: the car's position on the ground and its heading.
    follow_translations: Vec<[f32; 3]>,
    follow_rotations: Vec<[f32; 4]>,
    arrow_origins: Vec<[f32; 3]>,
    arrow_vectors: Vec<[f32; 3]>,
}

fn v3(p: [f64; 3]) -> [f32; 3] {
    p.map(|c| c as f32)
}

fn rerun_error(target: &Target, e: impl std::fmt::Display) -> RecordError {
    RecordError::Writer {
        target: target.describe(),
        message: e.to_string(),
    }
}

/// The default layout: the 3D view of the car beside the plots of roll and pitch, with the
/// strokes and the valve states below them. The 3D view's origin is `world/follow`, which moves
/// and turns with the car but neither rolls nor pitches: a chase camera behind and to the left
/// of the car, in which the body's roll and pitch show against the road.
pub fn default_blueprint() -> DefaultBlueprint {
    let car: ContainerLike = Spatial3DView::new("Car")
        .with_origin("/world/follow")
        .with_contents(["/world/**"])
        .into();
    let car_view_path = match &car {
        ContainerLike::View(view) => view.blueprint_path().to_string(),
        _ => unreachable!("a view converts to ContainerLike::View"),
    };
    let plots = Vertical::new([
        ContainerLike::from(TimeSeriesView::new("Roll [deg]").with_contents(["/plots/roll_deg"])),
        TimeSeriesView::new("Pitch [deg]")
            .with_contents(["/plots/pitch_deg"])
            .into(),
        TimeSeriesView::new("Stroke [m]")
            .with_contents(["/signals/corners/stroke_m"])
            .into(),
        TimeSeriesView::new("Valve open")
            .with_contents(["/signals/corners/valve_open"])
            .into(),
    ]);
    DefaultBlueprint {
        layout: Blueprint::new(
            Horizontal::new([car, plots.into()]).with_column_shares([0.58, 0.42]),
        ),
        car_view_path,
        // In the follow frame: 9 m behind, 5 m to the left, 10 m up, looking down at the car
        // (high enough to see the force arrows on the far side of the body).
        eye_m: [-9.0, 5.0, 10.0],
        look_at_m: [0.0, 0.0, 0.5],
    }
}

/// The default blueprint: the layout, and the 3D view's camera (a view property the layout API
/// does not set, logged into the same blueprint).
#[derive(Debug)]
pub struct DefaultBlueprint {
    layout: Blueprint,
    car_view_path: String,
    eye_m: [f32; 3],
    look_at_m: [f32; 3],
}

impl DefaultBlueprint {
    /// Sends it through `rec`, active and as the application's default.
    pub fn send(&self, rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
        use rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D;
        use rerun::log::LogMsg;
        let (capture, storage) = RecordingStreamBuilder::new(APPLICATION_ID).memory()?;
        self.layout.send(
            &capture,
            rerun::blueprint::BlueprintActivation {
                make_active: true,
                make_default: true,
            },
        )?;
        let msgs = storage.take();
        let Some(activation) = msgs.iter().find_map(|m| match m {
            LogMsg::BlueprintActivationCommand(cmd) => Some(cmd.clone()),
            _ => None,
        }) else {
            return Ok(());
        };
        let blueprint_id = activation.blueprint_id.clone();
        let mut blueprint: Vec<LogMsg> = msgs
            .into_iter()
            .filter(|m| {
                m.store_id() == &blueprint_id && !matches!(m, LogMsg::BlueprintActivationCommand(_))
            })
            .collect();
        let (eye, eye_storage) = RecordingStreamBuilder::from_store_id(&blueprint_id).memory()?;
        eye.set_time_sequence("blueprint", 0);
        eye.log(
            format!("{}/EyeControls3D", self.car_view_path),
            &EyeControls3D::new()
                .with_position(self.eye_m)
                .with_look_target(self.look_at_m),
        )?;
        blueprint.extend(
            eye_storage
                .take()
                .into_iter()
                .filter(|m| matches!(m, LogMsg::ArrowMsg(..))),
        );
        rec.send_blueprint(blueprint, activation);
        Ok(())
    }
}

impl RerunRecorder {
    /// Opens the recording of `model`'s run and logs its static scene.
    pub fn create(target: Target, model: &RunModel, options: Options) -> Result<Self, RecordError> {
        let builder = RecordingStreamBuilder::new(APPLICATION_ID).recording_name(format!(
            "{} ({})",
            model.name,
            model.valves.name()
        ));
        let (rec, file) = match &target {
            Target::File(path) => {
                let file = PartialPath::new(path)?;
                let rec = builder
                    .save(file.partial())
                    .map_err(|e| rerun_error(&target, e))?;
                (rec, Some(file))
            }
            Target::Connect(url) => {
                probe_viewer(url).map_err(|e| rerun_error(&target, e))?;
                let rec = builder
                    .connect_grpc_opts(url.clone())
                    .map_err(|e| rerun_error(&target, e))?;
                (rec, None)
            }
        };
        default_blueprint()
            .send(&rec)
            .map_err(|e| rerun_error(&target, e))?;
        let scene = Scene::new(model);
        let link_paths: Vec<String> = scene
            .links
            .iter()
            .map(|l| format!("world/car/{}", l.name))
            .collect();
        let n_links = link_paths.len();
        let mut ground = GroundTiler::new(&model.road);
        let first_blocks = ground.reach_scene(&scene, model.initial.position_xy_m);
        let recorder = Self {
            rec,
            target,
            file,
            sampler: Sampler::new(model.record_every_steps, options.pose_every_samples),
            link_paths,
            ground,
            buffers: Buffers {
                vehicle: vec![Vec::new(); VEHICLE_SIGNALS.len()],
                corners: vec![Vec::new(); CORNER_SIGNALS.len()],
                link_translations: vec![Vec::new(); n_links],
                link_rotations: vec![Vec::new(); n_links],
                ..Buffers::default()
            },
        };
        recorder
            .log_scene(&scene)
            .and_then(|()| log_ground(&recorder.rec, first_blocks))
            .map_err(|e| rerun_error(&recorder.target, e))?;
        Ok(recorder)
    }

    fn log_scene(&self, scene: &Scene) -> rerun::RecordingStreamResult<()> {
        let rec = &self.rec;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        for mesh in &scene.road {
            log_mesh(rec, &format!("world/road/{}", mesh.name), mesh)?;
        }
        if !scene.path.is_empty() {
            rec.log_static(
                "world/path",
                &rerun::LineStrips3D::new([scene.path.iter().map(|&p| v3(p)).collect::<Vec<_>>()])
                    .with_colors([rerun::Color::from_rgb(250, 220, 70)])
                    .with_radii([0.03]),
            )?;
        }
        if !scene.cones.is_empty() {
            rec.log_static(
                "world/gates/cones",
                &rerun::Points3D::new(scene.cones.iter().map(|&p| v3(p)))
                    .with_colors([rerun::Color::from_rgb(255, 120, 20)])
                    .with_radii([0.12]),
            )?;
            rec.log_static(
                "world/gates/lanes",
                &rerun::LineStrips3D::new(
                    scene
                        .gate_lines
                        .iter()
                        .map(|l| l.iter().map(|&p| v3(p)).collect::<Vec<_>>()),
                )
                .with_colors([rerun::Color::from_rgb(255, 255, 255)])
                .with_radii([0.04]),
            )?;
        }
        for (link, path) in scene.links.iter().zip(&self.link_paths) {
            for (i, visual) in link.visuals.iter().enumerate() {
                log_visual(rec, &format!("{path}/visual_{i}"), visual)?;
            }
        }
        // The arrows' colours and radius never change: logged once, not with every pose.
        rec.log_static(
            "world/tire_forces",
            &rerun::Arrows3D::update_fields()
                .with_colors(
                    CORNER_COLORS
                        .map(|[r, g, b, a]| rerun::Color::from_unmultiplied_rgba(r, g, b, a)),
                )
                .with_radii([0.04]),
        )?;
        let corner_names = Corner::ALL.map(|c| c.key());
        let corner_lines = rerun::SeriesLines::new()
            .with_names(corner_names)
            .with_colors(
                CORNER_COLORS.map(|[r, g, b, a]| rerun::Color::from_unmultiplied_rgba(r, g, b, a)),
            );
        for s in CORNER_SIGNALS {
            rec.log_static(format!("signals/corners/{}", s.name), &corner_lines)?;
        }
        rec.log_static(
            "plots/roll_deg",
            &rerun::SeriesLines::new()
                .with_names(["roll"])
                .with_colors([rerun::Color::from_rgb(200, 60, 200)]),
        )?;
        rec.log_static(
            "plots/pitch_deg",
            &rerun::SeriesLines::new()
                .with_names(["pitch"])
                .with_colors([rerun::Color::from_rgb(40, 170, 200)]),
        )?;
        Ok(())
    }

    /// Takes the state after one simulation step: recorded when the step is one of the
    /// scenario's recorded steps (as in the CSV).
    pub fn record(
        &mut self,
        record: &StepRecord,
        kinematics: &Kinematics,
    ) -> Result<(), RecordError> {
        let pose = match self.sampler.step() {
            Sample::Skip => return Ok(()),
            Sample::Signals => false,
            Sample::Posed => true,
        };
        let b = &mut self.buffers;
        b.times_s.push(record.time_s);
        for (column, s) in b.vehicle.iter_mut().zip(VEHICLE_SIGNALS) {
            column.push((s.get)(record));
        }
        for (column, s) in b.corners.iter_mut().zip(CORNER_SIGNALS) {
            column.extend(Corner::ALL.map(|c| (s.get)(&record.corners[c])));
        }
        b.roll_deg.push(record.roll_rad.to_degrees());
        b.pitch_deg.push(record.pitch_rad.to_degrees());
        if pose {
            let blocks = self
                .ground
                .reach(record.position_m[0], record.position_m[1]);
            if !blocks.is_empty() {
                log_ground(&self.rec, blocks).map_err(|e| rerun_error(&self.target, e))?;
            }
            let b = &mut self.buffers;
            b.pose_times_s.push(record.time_s);
            for (i, link) in kinematics.links.iter().enumerate() {
                b.link_translations[i].push(v3(link.origin.to_array()));
                let q = link.rotation;
                b.link_rotations[i].push([q.x as f32, q.y as f32, q.z as f32, q.w as f32]);
            }
            let (half_s, half_c) = (0.5 * record.yaw_rad).sin_cos();
            b.follow_translations.push([
                record.position_m[0] as f32,
                record.position_m[1] as f32,
                0.0,
            ]);
            b.follow_rotations
                .push([0.0, 0.0, half_s as f32, half_c as f32]);
            for c in Corner::ALL {
                b.arrow_origins.push(v3(force_arrow_origin(record, c)));
                let f = ground_force_in_world(record, c);
                b.arrow_vectors.push(v3(f.map(|v| v * FORCE_ARROW_M_PER_N)));
            }
        }
        if self.buffers.times_s.len() >= FLUSH_SAMPLES {
            self.flush()?;
        }
        Ok(())
    }

    /// Sends the buffered samples in bulk.
    fn flush(&mut self) -> Result<(), RecordError> {
        self.send_buffers()
            .map_err(|e| rerun_error(&self.target, e))
    }

    fn send_buffers(&mut self) -> rerun::RecordingStreamResult<()> {
        let rec = &self.rec;
        let b = &mut self.buffers;
        if !b.times_s.is_empty() {
            let time = || TimeColumn::new_duration_secs(TIMELINE, b.times_s.iter().copied());
            for (column, s) in b.vehicle.iter_mut().zip(VEHICLE_SIGNALS) {
                rec.send_columns(
                    format!("signals/{}", s.name),
                    [time()],
                    rerun::Scalars::new(column.drain(..)).columns_of_unit_batches()?,
                )?;
            }
            let n = b.times_s.len();
            for (column, s) in b.corners.iter_mut().zip(CORNER_SIGNALS) {
                rec.send_columns(
                    format!("signals/corners/{}", s.name),
                    [time()],
                    rerun::Scalars::new(column.drain(..)).columns(std::iter::repeat_n(4, n))?,
                )?;
            }
            rec.send_columns(
                "plots/roll_deg",
                [time()],
                rerun::Scalars::new(b.roll_deg.drain(..)).columns_of_unit_batches()?,
            )?;
            rec.send_columns(
                "plots/pitch_deg",
                [time()],
                rerun::Scalars::new(b.pitch_deg.drain(..)).columns_of_unit_batches()?,
            )?;
            b.times_s.clear();
        }
        if !b.pose_times_s.is_empty() {
            let time = || TimeColumn::new_duration_secs(TIMELINE, b.pose_times_s.iter().copied());
            for (i, path) in self.link_paths.iter().enumerate() {
                rec.send_columns(
                    path.as_str(),
                    [time()],
                    rerun::Transform3D::update_fields()
                        .with_many_translation(b.link_translations[i].drain(..))
                        .with_many_quaternion(
                            b.link_rotations[i]
                                .drain(..)
                                .map(rerun::Quaternion::from_xyzw),
                        )
                        .columns_of_unit_batches()?,
                )?;
            }
            rec.send_columns(
                "world/follow",
                [time()],
                rerun::Transform3D::update_fields()
                    .with_many_translation(b.follow_translations.drain(..))
                    .with_many_quaternion(
                        b.follow_rotations
                            .drain(..)
                            .map(rerun::Quaternion::from_xyzw),
                    )
                    .columns_of_unit_batches()?,
            )?;
            let n = b.pose_times_s.len();
            rec.send_columns(
                "world/tire_forces",
                [time()],
                rerun::Arrows3D::update_fields()
                    .with_origins(b.arrow_origins.drain(..))
                    .with_vectors(b.arrow_vectors.drain(..))
                    .columns(std::iter::repeat_n(4, n))?,
            )?;
            b.pose_times_s.clear();
        }
        Ok(())
    }

    /// Number of samples recorded so far (as many as the CSV's rows).
    pub fn samples(&self) -> u64 {
        self.sampler.samples()
    }

    /// Sends what is buffered, waits for the sink, and moves the file into place. Returns the
    /// file's path (`None` when streaming to a viewer).
    pub fn finish(self) -> Result<Option<PathBuf>, RecordError> {
        match self.stage()? {
            Some(staged) => Ok(Some(staged.commit()?.keep())),
            None => Ok(None),
        }
    }

    /// Sends what is buffered and waits for the sink (a viewer at most
    /// [`VIEWER_FLUSH_TIMEOUT`]); a file is then complete but not yet at its name (see
    /// [`airride_record::commit_all`]). `None` when streaming to a viewer.
    pub fn stage(mut self) -> Result<Option<Staged>, RecordError> {
        self.flush()?;
        match &self.target {
            Target::File(_) => self.rec.flush_blocking(),
            // A viewer that went away must not hang the run.
            Target::Connect(_) => self.rec.flush_with_timeout(VIEWER_FLUSH_TIMEOUT),
        }
        .map_err(|e| rerun_error(&self.target, e))?;
        self.rec.disconnect();
        self.file.take().map(PartialPath::stage).transpose()
    }
}

/// Logs a static triangle mesh with vertex colours.
fn log_mesh(
    rec: &RecordingStream,
    path: &str,
    mesh: &SurfaceMesh,
) -> rerun::RecordingStreamResult<()> {
    rec.log_static(
        path,
        &rerun::Mesh3D::new(mesh.vertices_m.iter().map(|&p| v3(p)))
            .with_triangle_indices(mesh.triangles.iter().copied())
            .with_vertex_colors(
                mesh.colors
                    .iter()
                    .map(|&[r, g, b, a]| rerun::Color::from_unmultiplied_rgba(r, g, b, a)),
            ),
    )
}

/// Logs the ground blocks the car has come near for the first time.
fn log_ground(
    rec: &RecordingStream,
    blocks: Vec<(String, SurfaceMesh)>,
) -> rerun::RecordingStreamResult<()> {
    for (id, mesh) in blocks {
        log_mesh(rec, &format!("world/road/ground/{id}"), &mesh)?;
    }
    Ok(())
}

/// Logs one URDF visual: a static pose in its link and its shape.
fn log_visual(
    rec: &RecordingStream,
    path: &str,
    visual: &LinkVisual,
) -> rerun::RecordingStreamResult<()> {
    let t = &visual.link_from_visual;
    let q = t.rotation;
    let mut pose = rerun::Transform3D::from_translation(v3(t.translation.to_array()))
        .with_quaternion(rerun::Quaternion::from_xyzw([
            q.x as f32, q.y as f32, q.z as f32, q.w as f32,
        ]));
    if let Geometry::Mesh { scale, .. } = &visual.geometry {
        pose = pose.with_scale(v3(*scale));
    }
    rec.log_static(path, &pose)?;
    let [r, g, b, a] = visual.color;
    let color = rerun::Color::from_unmultiplied_rgba(r, g, b, a);
    match &visual.geometry {
        Geometry::Box { size_m } => rec.log_static(
            path,
            &rerun::Boxes3D::from_half_sizes([v3(size_m.map(|s| 0.5 * s))])
                .with_colors([color])
                .with_fill_mode(rerun::FillMode::Solid),
        ),
        Geometry::Cylinder { radius_m, length_m } => rec.log_static(
            path,
            &rerun::Cylinders3D::from_lengths_and_radii([*length_m as f32], [*radius_m as f32])
                .with_colors([color])
                .with_fill_mode(rerun::FillMode::Solid),
        ),
        Geometry::Sphere { radius_m } => rec.log_static(
            path,
            &rerun::Ellipsoids3D::from_radii([*radius_m as f32])
                .with_colors([color])
                .with_fill_mode(rerun::FillMode::Solid),
        ),
        Geometry::Mesh { filename, .. } => {
            // Meshes load through the SDK's importers (STL, OBJ, glTF); the scene resolved the
            // file name against the URDF's folder.
            match rerun::Asset3D::from_file_path(Path::new(filename)) {
                Ok(asset) => rec.log_static(path, &asset.with_albedo_factor(color.0)),
                // The file cannot be read: draw nothing of this visual rather than fail the run.
                Err(_) => Ok(()),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peer_that_accepts_and_never_answers_fails_the_probe_in_time() {
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        // Accept and hold the connection without a word.
        let holder = std::thread::spawn(move || listener.accept().map(|(s, _)| s));
        let started = std::time::Instant::now();
        let e = probe_viewer_within(
            &format!("rerun+http://{addr}/proxy"),
            std::time::Duration::from_millis(300),
        )
        .unwrap_err();
        assert!(started.elapsed() < std::time::Duration::from_secs(5));
        assert!(
            e.contains(&addr.to_string()) && e.contains("did not answer the gRPC handshake"),
            "{e}"
        );
        drop(holder.join());
    }

    #[test]
    fn nothing_listening_fails_the_probe() {
        let addr = {
            let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
            l.local_addr().unwrap()
        };
        let e = probe_viewer(&format!("rerun+http://{addr}/proxy")).unwrap_err();
        assert!(
            e.contains("no Rerun viewer is listening") && e.contains(&addr.to_string()),
            "{e}"
        );
    }

    #[test]
    fn a_peer_that_speaks_another_protocol_is_not_a_viewer() {
        use std::io::Write;
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let server = std::thread::spawn(move || {
            let (mut s, _) = listener.accept().unwrap();
            s.write_all(b"HTTP/1.1 400 Bad Request\r\n\r\n").unwrap();
            s
        });
        let e = probe_viewer(&format!("rerun+http://{addr}/proxy")).unwrap_err();
        assert!(e.contains("not as a Rerun viewer"), "{e}");
        drop(server.join());
    }
}
