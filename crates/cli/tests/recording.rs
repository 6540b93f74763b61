//! Recordings as a user makes them (`airride run --rrd/--mcap/--connect`, `airride batch
//! --rrd-dir/--mcap-dir`), read back with real readers, never with our own writer: the `mcap`
//! crate's reader; and, through the pinned Python environment that `scripts/setup-python-tests`
//! installs, the Rerun CLI (`rerun rrd verify`, `rerun mcap check`, `rerun mcap convert`), the
//! Rerun SDK's RRD reader and the `mcap` package with its protobuf decoder.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::{airride, fresh_dir, repo, stderr};
use prost::Message as _;

/// The URDF links of the bundled sedan, in articulation order.
const LINKS: [&str; 11] = [
    "chassis",
    "carrier_fl",
    "knuckle_fl",
    "wheel_fl",
    "carrier_fr",
    "knuckle_fr",
    "wheel_fr",
    "carrier_rl",
    "wheel_rl",
    "carrier_rr",
    "wheel_rr",
];

/// The CSV as columns by name.
fn read_csv(path: &Path) -> BTreeMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let names: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    for line in lines {
        for (column, value) in columns.iter_mut().zip(line.split(',')) {
            column.push(value.parse().expect("number"));
        }
    }
    names.into_iter().zip(columns).collect()
}

fn run_ok(args: &[&str]) {
    let o = airride(args);
    assert!(o.status.success(), "airride {args:?}: {}", stderr(&o));
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

// ---------------------------------------------------------------------------------------------
// The Python readers.

/// The pinned Python environment, or `None` (with a note) when the caller opted out with
/// `AIRRIDE_SKIP_PYTHON_READERS=1`. Missing otherwise, the test fails with the fix.
fn python_env() -> Option<PathBuf> {
    let venv = std::env::var_os("AIRRIDE_PYTHON_VENV")
        .map_or_else(|| repo().join("target/python-venv"), PathBuf::from);
    if venv.join("bin/python").exists() && venv.join("bin/rerun").exists() {
        return Some(venv);
    }
    if std::env::var_os("AIRRIDE_SKIP_PYTHON_READERS").is_some_and(|v| v == "1") {
        eprintln!("note: AIRRIDE_SKIP_PYTHON_READERS=1: the Python readers' checks are skipped");
        return None;
    }
    panic!(
        "the Python readers are not installed at {}: run scripts/setup-python-tests \
         (the README's test command does it first), or set \
         AIRRIDE_SKIP_PYTHON_READERS=1 to skip these checks",
        venv.display()
    );
}

/// A child started in a process group of its own (its id is the group's), so that it and every
/// process it starts can be stopped together: SIGTERM to the group, then SIGKILL to whatever is
/// left after 10 s. Stopped on drop whatever the test's outcome.
struct ProcessGroup {
    child: std::process::Child,
    stopped: bool,
}

impl ProcessGroup {
    fn spawn(command: &mut Command) -> Self {
        use std::os::unix::process::CommandExt as _;
        let child = command
            .process_group(0)
            .spawn()
            .expect("the process starts");
        Self {
            child,
            stopped: false,
        }
    }

    /// Whether any process of the group is alive (`kill -0 -PGID`).
    fn alive(&self) -> bool {
        Command::new("kill")
            .args(["-0", "--", &format!("-{}", self.child.id())])
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    }

    fn signal(&self, signal: &str) {
        let _ = Command::new("kill")
            .args([signal, "--", &format!("-{}", self.child.id())])
            .stderr(Stdio::null())
            .status();
    }

    fn stop(&mut self) {
        if self.stopped {
            return;
        }
        self.stopped = true;
        self.signal("-TERM");
        let _ = self.child.wait();
        let started = std::time::Instant::now();
        while self.alive() && started.elapsed() < std::time::Duration::from_secs(10) {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        if self.alive() {
            self.signal("-KILL");
            while self.alive() && started.elapsed() < std::time::Duration::from_secs(15) {
                std::thread::sleep(std::time::Duration::from_millis(50));
            }
        }
    }
}

impl Drop for ProcessGroup {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The ids of the running `rerun` processes whose command line holds `args`
/// (`pgrep -f "rerun.*ARGS"`).
fn rerun_processes(args: &str) -> BTreeSet<u32> {
    Command::new("pgrep")
        .args(["-f", &format!("rerun.*{args}")])
        .output()
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .filter_map(|l| l.trim().parse().ok())
                .collect()
        })
        .unwrap_or_default()
}

fn tool(venv: &Path, name: &str) -> Command {
    let mut c = Command::new(venv.join("bin").join(name));
    // The CLI sends no usage data on CI; say so everywhere.
    c.env("CI", "1");
    c
}

fn python_json(venv: &Path, script: &str, file: &Path) -> serde_json::Value {
    let o = tool(venv, "python")
        .arg(repo().join("tests/python").join(script))
        .arg(file)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "{script} {}: {}",
        file.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("json")
}

fn rerun_cli_ok(venv: &Path, args: &[&str]) {
    let o = tool(venv, "rerun").args(args).output().expect("rerun runs");
    assert!(
        o.status.success(),
        "rerun {args:?}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn count(v: &serde_json::Value, entity: &str) -> u64 {
    v["counts"][entity]
        .as_u64()
        .unwrap_or_else(|| panic!("{entity} missing from {}", v["counts"]))
}

/// The roll series and the four strokes read from the recording equal the CSV's, bit for bit.
fn assert_rrd_series_equal_csv(rrd: &serde_json::Value, csv: &BTreeMap<String, Vec<f64>>) {
    assert_eq!(f64s(&rrd["roll_rad"]), csv["roll_rad"]);
    let strokes = rrd["stroke_m"].as_array().expect("strokes");
    assert_eq!(strokes.len(), csv["time_s"].len());
    for (k, corner) in ["fl", "fr", "rl", "rr"].iter().enumerate() {
        let column: Vec<f64> = strokes.iter().map(|row| row[k].as_f64().unwrap()).collect();
        assert_eq!(column, csv[&format!("stroke_m_{corner}")], "{corner}");
    }
    // The display series is the same roll in degrees.
    for (deg, rad) in f64s(&rrd["roll_deg"]).iter().zip(&csv["roll_rad"]) {
        assert!((deg - rad.to_degrees()).abs() < 1e-12);
    }
}

#[test]
fn rrd_opens_in_rerun_with_the_car_the_scene_and_every_csv_sample() {
    let dir = fresh_dir("recording", "rrd");
    let (csv, rrd) = (dir.join("dlc.csv"), dir.join("dlc.rrd"));
    run_ok(&[
        "run",
        "scenarios/double-lane-change.toml",
        "--set",
        "duration_secs=2",
        "--csv",
        s(&csv),
        "--rrd",
        s(&rrd),
    ]);
    assert!(!dir.join("dlc.rrd.partial").exists());
    let Some(venv) = python_env() else { return };
    rerun_cli_ok(&venv, &["rrd", "verify", s(&rrd)]);
    let got = python_json(&venv, "read_rrd.py", &rrd);
    let csv = read_csv(&csv);
    let rows = csv["time_s"].len() as u64;
    assert_eq!(rows, 2000, "2 s at 1 ms, every step recorded");

    assert_eq!(got["recordings"], serde_json::json!(["airride"]));
    assert_eq!(
        got["blueprints"], 1,
        "the default blueprint travels with the file"
    );
    for view in ["Car", "Roll [deg]", "Pitch [deg]"] {
        assert!(
            got["views"].as_array().unwrap().iter().any(|v| v == view),
            "{view} in {}",
            got["views"]
        );
    }
    // Every signal of the CSV, with as many samples as the CSV has rows.
    for name in csv.keys() {
        let entity = match name.rsplit_once('_') {
            Some((base, "fl" | "fr" | "rl" | "rr")) => format!("/signals/corners/{base}"),
            _ => format!("/signals/{name}"),
        };
        assert_eq!(count(&got, &entity), rows, "{entity}");
    }
    // The car posed at every sample, and the tire forces.
    for link in LINKS {
        assert_eq!(count(&got, &format!("/world/car/{link}")), rows, "{link}");
    }
    assert_eq!(count(&got, "/world/tire_forces"), rows);
    // The static scene: road, path, gates and the URDF visuals.
    let statics: BTreeSet<&str> = got["static_entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    for entity in [
        "/world",
        "/world/road/ground/0_0",
        "/world/path",
        "/world/gates/cones",
        "/world/gates/lanes",
        "/world/car/chassis/visual_0",
        "/world/car/chassis/visual_1",
        "/world/car/wheel_fl/visual_0",
        "/world/car/carrier_rr/visual_0",
    ] {
        assert!(statics.contains(entity), "{entity} in {statics:?}");
    }
    // The timeline is simulated time: the first sample at the end of the first step.
    assert_eq!(got["sim_time_ns"][0], 1_000_000);
    assert_rrd_series_equal_csv(&got, &csv);
}

#[test]
fn the_pose_rate_thins_the_3d_car_but_not_the_signals() {
    let dir = fresh_dir("recording", "pose-rate");
    let rrd = dir.join("bump.rrd");
    let mcap = dir.join("bump.mcap");
    run_ok(&[
        "run",
        "scenarios/bump.toml",
        "--set",
        "duration_secs=1",
        "--rrd",
        s(&rrd),
        "--mcap",
        s(&mcap),
        "--pose-rate-hz",
        "50",
    ]);
    // 1 kHz samples posed at 50 Hz: every 20th sample, the first included.
    let summary = mcap_summary(&mcap);
    assert_eq!(summary["/signals"], 1000);
    assert_eq!(summary["/tf"], 50 * LINKS.len() as u64);
    assert_eq!(summary["/tire_forces"], 50);
    let Some(venv) = python_env() else { return };
    let got = python_json(&venv, "read_rrd.py", &rrd);
    assert_eq!(count(&got, "/signals/roll_rad"), 1000);
    assert_eq!(count(&got, "/world/car/chassis"), 50);
    assert_eq!(count(&got, "/world/tire_forces"), 50);
    // The obstacle road has its profile patch.
    assert!(
        got["static_entities"]
            .as_array()
            .unwrap()
            .iter()
            .any(|v| v == "/world/road/profile")
    );
}

#[test]
fn a_bad_pose_rate_is_refused_before_anything_is_written() {
    let dir = fresh_dir("recording", "bad-rate");
    let rrd = dir.join("x.rrd");
    let o = airride(&[
        "run",
        "scenarios/bump.toml",
        "--rrd",
        s(&rrd),
        "--pose-rate-hz=-5",
    ]);
    assert_eq!(o.status.code(), Some(2), "bad input");
    assert!(stderr(&o).contains("--pose-rate-hz -5"), "{}", stderr(&o));
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing written"
    );
}

#[test]
fn a_bad_connect_address_is_refused() {
    let o = airride(&["run", "scenarios/bump.toml", "--connect", "nowhere"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("HOST:PORT"), "{}", stderr(&o));
}

#[test]
fn connect_without_a_viewer_fails_fast_and_says_how_to_start_one() {
    // A loopback port nothing listens on.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port();
    let started = std::time::Instant::now();
    let o = airride(&[
        "run",
        "scenarios/bump.toml",
        "--set",
        "duration_secs=0.2",
        "--connect",
        &format!("127.0.0.1:{port}"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("no Rerun viewer is listening") && e.contains("rerun"),
        "{e}"
    );
    assert!(
        started.elapsed().as_secs() < 60,
        "it did not wait for a viewer"
    );
}

#[test]
fn connect_streams_the_run_into_a_listening_rerun() {
    let Some(venv) = python_env() else { return };
    let dir = fresh_dir("recording", "connect");
    let (csv, received) = (dir.join("run.csv"), dir.join("received.rrd"));
    // A free loopback port for the viewer's gRPC server.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port();
    // The `rerun` entry point is a Python wrapper that starts the real viewer binary as its
    // child: both run in a process group of their own, stopped as a group by its id.
    let mut server = ProcessGroup::spawn(
        tool(&venv, "rerun")
            .args(["--bind", "127.0.0.1", "--port", &port.to_string(), "--save"])
            .arg(&received)
            .stdout(Stdio::null())
            .stderr(Stdio::null()),
    );
    // Wait (at most 20 s) until it listens.
    let listening = (0..200).any(|_| {
        std::thread::sleep(std::time::Duration::from_millis(100));
        std::net::TcpStream::connect(("127.0.0.1", port)).is_ok()
    });
    let addr = format!("127.0.0.1:{port}");
    let o = listening.then(|| {
        airride(&[
            "run",
            "scenarios/step-steer.toml",
            "--set",
            "duration_secs=1.5",
            "--csv",
            s(&csv),
            "--connect",
            &addr,
        ])
    });
    // Give the server a moment to write what it received, then stop the whole group.
    std::thread::sleep(std::time::Duration::from_millis(500));
    server.stop();
    assert!(
        !server.alive(),
        "a process of the viewer's group outlived the test"
    );
    let left = rerun_processes(&format!("--port {port}"));
    assert!(
        left.is_empty(),
        "rerun processes outlived the test: {left:?}"
    );
    assert!(listening, "rerun listened on {addr}");
    let o = o.unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout)
            .contains(&format!("streamed to rerun+http://{addr}/proxy"))
    );
    let got = python_json(&venv, "read_rrd.py", &received);
    let csv = read_csv(&csv);
    assert_eq!(got["recordings"], serde_json::json!(["airride"]));
    assert_eq!(got["blueprints"], 1);
    assert_eq!(count(&got, "/signals/roll_rad"), 1500);
    assert_eq!(count(&got, "/world/car/chassis"), 1500);
    assert_rrd_series_equal_csv(&got, &csv);
}

// ---------------------------------------------------------------------------------------------
// MCAP.

/// Message counts per topic, from the file's summary, through the `mcap` crate.
fn mcap_summary(path: &Path) -> BTreeMap<String, u64> {
    let bytes = std::fs::read(path).expect("mcap");
    let summary = mcap::Summary::read(&bytes)
        .expect("a valid summary section")
        .expect("a summary");
    let stats = summary.stats.expect("statistics");
    summary
        .channels
        .values()
        .map(|c| {
            (
                c.topic.clone(),
                stats
                    .channel_message_counts
                    .get(&c.id)
                    .copied()
                    .unwrap_or(0),
            )
        })
        .collect()
}

/// The `double` fields of a flat protobuf message by field number, and its embedded messages.
fn decode_fields(mut buf: &[u8]) -> (BTreeMap<u64, f64>, BTreeMap<u64, Vec<u8>>) {
    fn varint(buf: &mut &[u8]) -> u64 {
        let mut v = 0_u64;
        for shift in (0..64).step_by(7) {
            let b = buf[0];
            *buf = &buf[1..];
            v |= u64::from(b & 0x7f) << shift;
            if b < 0x80 {
                break;
            }
        }
        v
    }
    let (mut doubles, mut messages) = (BTreeMap::new(), BTreeMap::new());
    while !buf.is_empty() {
        let key = varint(&mut buf);
        match key & 7 {
            1 => {
                let v = f64::from_le_bytes(buf[..8].try_into().unwrap());
                buf = &buf[8..];
                doubles.insert(key >> 3, v);
            }
            2 => {
                let n = varint(&mut buf) as usize;
                messages.insert(key >> 3, buf[..n].to_vec());
                buf = &buf[n..];
            }
            w => panic!("unexpected wire type {w}"),
        }
    }
    (doubles, messages)
}

#[test]
fn mcap_reads_back_with_the_mcap_crate_and_matches_the_csv() {
    let dir = fresh_dir("recording", "mcap");
    let (csv_path, path) = (dir.join("chicane.csv"), dir.join("chicane.mcap"));
    run_ok(&[
        "run",
        "scenarios/paper-chicane.toml",
        "--set",
        "duration_secs=2",
        "--csv",
        s(&csv_path),
        "--mcap",
        s(&path),
    ]);
    let csv = read_csv(&csv_path);
    let rows = csv["time_s"].len();
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    let schemas: BTreeMap<String, String> = summary
        .schemas
        .values()
        .map(|s| (s.name.clone(), s.encoding.clone()))
        .collect();
    assert_eq!(
        schemas,
        [
            ("airride.Signals", "protobuf"),
            ("foxglove.FrameTransform", "protobuf"),
            ("foxglove.SceneUpdate", "protobuf"),
        ]
        .map(|(a, b)| (a.to_owned(), b.to_owned()))
        .into()
    );
    let counts = mcap_summary(&path);
    assert_eq!(counts["/signals"], rows as u64);
    assert_eq!(counts["/tf"], (rows * LINKS.len()) as u64);
    assert_eq!(counts["/tire_forces"], rows as u64);
    assert!(counts["/scene"] >= 1);

    // Every message, in log-time order, through the crate's validating stream reader.
    let mut roll = Vec::new();
    let mut stroke_rr = Vec::new();
    let mut children = BTreeSet::new();
    let mut scene_ids = Vec::new();
    let mut last_time = 0;
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.expect("a valid message");
        assert!(message.log_time >= last_time, "log times in order");
        last_time = message.log_time;
        assert_eq!(message.channel.message_encoding, "protobuf");
        match message.channel.topic.as_str() {
            "/signals" => {
                let (doubles, corners) = decode_fields(&message.data);
                // Field 8 is roll_rad (the CSV's eighth column); fields 20..23 the corners.
                roll.push(doubles[&8]);
                assert_eq!(
                    (doubles[&1] * 1e9).round(),
                    message.log_time as f64,
                    "log time is sim time"
                );
                let (rr, _) = decode_fields(&corners[&23]);
                stroke_rr.push(rr[&1]);
            }
            "/tf" => {
                let t = foxglove::schemas::FrameTransform::decode(&message.data[..]).unwrap();
                assert_eq!(t.parent_frame_id, "world");
                let r = t.rotation.unwrap();
                let norm = r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w;
                assert!((norm - 1.0).abs() < 1e-9);
                children.insert(t.child_frame_id);
            }
            "/scene" => {
                let u = foxglove::schemas::SceneUpdate::decode(&message.data[..]).unwrap();
                scene_ids.extend(u.entities.into_iter().map(|e| e.id));
            }
            "/tire_forces" => {
                let u = foxglove::schemas::SceneUpdate::decode(&message.data[..]).unwrap();
                assert_eq!(u.entities[0].arrows.len(), 4, "four tires on the ground");
            }
            other => panic!("unexpected topic {other}"),
        }
    }
    assert_eq!(roll, csv["roll_rad"]);
    assert_eq!(stroke_rr, csv["stroke_m_rr"]);
    assert_eq!(children, LINKS.iter().map(|l| (*l).to_owned()).collect());
    assert!(scene_ids.contains(&"car/chassis".to_owned()));
    assert!(scene_ids.contains(&"road/ground/0_0".to_owned()));
    // The ground follows the car: blocks under every sampled position.
    let block = |v: f64| (v / 40.0).floor() as i64;
    for (x, y) in csv["x_m"].iter().zip(&csv["y_m"]).step_by(100) {
        let id = format!("road/ground/{}_{}", block(*x), block(*y));
        assert!(scene_ids.contains(&id), "{id}");
    }
}

#[test]
fn mcap_passes_the_python_mcap_reader_and_rerun() {
    let Some(venv) = python_env() else { return };
    let dir = fresh_dir("recording", "mcap-python");
    let (csv_path, path) = (dir.join("dlc.csv"), dir.join("dlc.mcap"));
    run_ok(&[
        "run",
        "scenarios/double-lane-change.toml",
        "--set",
        "duration_secs=1.5",
        "--csv",
        s(&csv_path),
        "--mcap",
        s(&path),
    ]);
    let csv = read_csv(&csv_path);
    let rows = csv["time_s"].len() as u64;
    let got = python_json(&venv, "read_mcap.py", &path);
    let expected_channels = serde_json::json!({
        "/tf": {"schema": "foxglove.FrameTransform", "encoding": "protobuf", "count": rows * 11},
        "/tire_forces": {"schema": "foxglove.SceneUpdate", "encoding": "protobuf", "count": rows},
        "/signals": {"schema": "airride.Signals", "encoding": "protobuf", "count": rows},
    });
    // The scene: once at the start, then each time the car reaches new ground.
    let scene = got["channels"]["/scene"].clone();
    assert_eq!(scene["schema"], "foxglove.SceneUpdate");
    assert!(scene["count"].as_u64().unwrap() >= 1);
    let mut channels = got["channels"].clone();
    channels.as_object_mut().unwrap().remove("/scene");
    assert_eq!(channels, expected_channels);
    assert_eq!(got["decoded"]["/scene"], scene["count"]);
    // Every message decoded through the schemas in the file, as many as the summary says.
    for (topic, c) in expected_channels.as_object().unwrap() {
        assert_eq!(got["decoded"][topic], c["count"], "{topic}");
    }
    assert_eq!(f64s(&got["roll_rad"]), csv["roll_rad"]);
    assert_eq!(f64s(&got["stroke_m_fl"]), csv["stroke_m_fl"]);
    assert_eq!(got["tf_children"].as_array().unwrap().len(), LINKS.len());
    assert_eq!(got["arrows_per_update"], serde_json::json!([4]));
    for id in [
        "car/chassis",
        "car/wheel_rr",
        "road/ground/0_0",
        "path",
        "gates",
    ] {
        assert!(
            got["scene_ids"].as_array().unwrap().iter().any(|v| v == id),
            "{id} in {}",
            got["scene_ids"]
        );
    }
    // Rerun's own checks and import of the same file.
    rerun_cli_ok(&venv, &["mcap", "check", s(&path)]);
    let converted = dir.join("converted.rrd");
    rerun_cli_ok(&venv, &["mcap", "convert", s(&path), "-o", s(&converted)]);
    rerun_cli_ok(&venv, &["rrd", "verify", s(&converted)]);
}

#[test]
fn mcap_output_is_deterministic() {
    let dir = fresh_dir("recording", "mcap-determinism");
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    for p in [&a, &b] {
        run_ok(&[
            "run",
            "scenarios/bump.toml",
            "--set",
            "duration_secs=0.5",
            "--mcap",
            s(p),
        ]);
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn a_diverging_run_leaves_no_recording() {
    let dir = fresh_dir("recording", "diverged");
    let (rrd, mcap) = (dir.join("x.rrd"), dir.join("x.mcap"));
    let mut args = vec!["run", "scenarios/bump.toml"];
    args.extend(common::DIVERGING);
    args.extend(["--rrd", s(&rrd), "--mcap", s(&mcap)]);
    let o = airride(&args);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("diverged"), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(
        left.is_empty(),
        "no recording or partial file left: {left:?}"
    );
}

#[test]
fn batch_records_every_run() {
    let dir = fresh_dir("recording", "batch");
    let (out, rrd_dir, mcap_dir) = (dir.join("out"), dir.join("rrd"), dir.join("mcap"));
    run_ok(&[
        "batch",
        "scenarios/paper-chicane.toml",
        "--valves",
        "hard,multichamber",
        "--set",
        "duration_secs=1",
        "--jobs",
        "2",
        "--out",
        s(&out),
        "--rrd-dir",
        s(&rrd_dir),
        "--mcap-dir",
        s(&mcap_dir),
    ]);
    let venv = python_env();
    for id in ["0000-paper-chicane-hard", "0001-paper-chicane-multichamber"] {
        let csv = read_csv(&out.join("runs").join(format!("{id}.csv")));
        let mcap = mcap_dir.join(format!("{id}.mcap"));
        assert_eq!(mcap_summary(&mcap)["/signals"], csv["time_s"].len() as u64);
        let rrd = rrd_dir.join(format!("{id}.rrd"));
        assert!(rrd.exists(), "{}", rrd.display());
        if let Some(venv) = &venv {
            rerun_cli_ok(venv, &["rrd", "verify", s(&rrd)]);
            assert_rrd_series_equal_csv(&python_json(venv, "read_rrd.py", &rrd), &csv);
        }
    }
}
