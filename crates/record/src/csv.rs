//! One row per recorded step, SI units and the README's signs. Numbers are written in Rust's
//! shortest round-trip form, so the same run gives the same bytes.

use std::io::Write;
use std::path::{Path, PathBuf};

use airride_sim::{Corner, CornerRecord, StepRecord};

use crate::{AtomicFile, RecordError};

type VehicleColumn = (&'static str, fn(&StepRecord) -> f64);

const VEHICLE_COLUMNS: &[VehicleColumn] = &[
    ("time_s", |r| r.time_s),
    ("x_m", |r| r.position_m[0]),
    ("y_m", |r| r.position_m[1]),
    ("z_m", |r| r.position_m[2]),
    ("vx_mps", |r| r.vx_mps),
    ("vy_mps", |r| r.vy_mps),
    ("yaw_rate_radps", |r| r.yaw_rate_radps),
    ("roll_rad", |r| r.roll_rad),
    ("pitch_rad", |r| r.pitch_rad),
    ("yaw_rad", |r| r.yaw_rad),
    ("ax_mps2", |r| r.ax_mps2),
    ("ay_mps2", |r| r.ay_mps2),
    ("az_mps2", |r| r.az_mps2),
    ("az_front_mps2", |r| r.az_front_mps2),
    ("az_rear_mps2", |r| r.az_rear_mps2),
    ("steer_rad", |r| r.steer_rad),
    ("steering_wheel_rad", |r| r.steering_wheel_rad),
    ("throttle", |r| r.throttle),
    ("brake", |r| r.brake),
];

type CornerColumn = (&'static str, fn(&CornerRecord) -> f64);

const CORNER_COLUMNS: &[CornerColumn] = &[
    ("stroke_m", |c| c.stroke_m),
    ("stroke_rate_mps", |c| c.stroke_rate_mps),
    ("spring_force_n", |c| c.spring_force_n),
    ("damper_force_n", |c| c.damper_force_n),
    ("end_stop_force_n", |c| c.end_stop_force_n),
    ("p_main_pa", |c| c.p_main_pa),
    ("p_aux_pa", |c| c.p_aux_pa),
    ("valve_open", |c| if c.valve_open { 1.0 } else { 0.0 }),
    ("kick_force_n", |c| c.kick_force_n),
    ("load_transfer_n", |c| c.load_transfer_n),
    ("controller_state", |c| f64::from(c.controller_state)),
    ("tire_fx_n", |c| c.tire_fx_n),
    ("tire_fy_n", |c| c.tire_fy_n),
    ("tire_fz_n", |c| c.tire_fz_n),
    ("slip_ratio", |c| c.slip_ratio),
    ("slip_angle_rad", |c| c.slip_angle_rad),
    ("wheel_spin_radps", |c| c.wheel_spin_radps),
];

/// The CSV header: vehicle columns, then each corner quantity for fl, fr, rl, rr.
pub fn csv_header() -> String {
    let mut names: Vec<String> = VEHICLE_COLUMNS
        .iter()
        .map(|(n, _)| (*n).to_owned())
        .collect();
    for (name, _) in CORNER_COLUMNS {
        for c in Corner::ALL {
            names.push(format!("{name}_{}", c.key()));
        }
    }
    names.join(",")
}

/// Writes step records to a CSV file, atomically.
#[derive(Debug)]
pub struct CsvWriter {
    file: AtomicFile,
    line: String,
}

impl CsvWriter {
    /// Creates `path` (written in place only when [`CsvWriter::finish`] succeeds) and writes the
    /// header.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let mut file = AtomicFile::create(path)?;
        let header = csv_header();
        writeln!(file, "{header}").map_err(|e| file.error(e))?;
        Ok(Self {
            file,
            line: String::with_capacity(4096),
        })
    }

    /// Appends one row.
    pub fn write(&mut self, r: &StepRecord) -> Result<(), RecordError> {
        use std::fmt::Write as _;
        let line = &mut self.line;
        line.clear();
        for (i, (_, get)) in VEHICLE_COLUMNS.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            let _ = write!(line, "{}", get(r));
        }
        for (_, get) in CORNER_COLUMNS {
            for c in Corner::ALL {
                let _ = write!(line, ",{}", get(&r.corners[c]));
            }
        }
        line.push('\n');
        let bytes = self.line.as_bytes();
        self.file.write_all(bytes).map_err(|e| self.file.error(e))
    }

    /// Completes the file and moves it into place.
    pub fn finish(self) -> Result<PathBuf, RecordError> {
        self.file.finish()
    }
}
