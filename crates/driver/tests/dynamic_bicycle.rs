//! The preview driver on a single-track car with tire and yaw dynamics, where damping
//! matters: a 2300 kg sedan (yaw inertia 5500 kg·m², CoG midway along a 3.3 m wheelbase,
//! steering ratio 16) on saturating tires with a lateral relaxation length, at a constant
//! forward speed. Per axle, the steady lateral force is `μ Fz sin(C atan(B α))` (μ = 1,
//! C = 1.3, B for a cornering stiffness of 120 kN/rad), reached through the first-order lag
//! `Ḟ = (v / σ)(F_ss − F)`, σ = 0.5 m; 1 ms explicit Euler steps. Its yaw rate rises in
//! about 0.25 s, and its rear axle runs about 3° outside its heading at 5 m/s².
//!
//! Checked: taking up a 1 m lane offset at 80 km/h without ringing, the ISO 3888-1 double lane change at 80 km/h with every body
//! corner inside the lanes and the car settled soon after the exit, and a 100 m circle at
//! 80 km/h (with the rear axle's lateral speed, and without it).

use airride_driver::{
    DoubleLaneChangeParams, Gate, Path, PathCursor, PreviewDriver, PreviewDriverParams,
    PreviewInputs, Turn, iso3888_1_double_lane_change,
};

const DT: f64 = 0.001;
const MASS_KG: f64 = 2300.0;
const YAW_INERTIA_KGM2: f64 = 5500.0;
/// CoG to front axle and to rear axle, m.
const A_M: f64 = 1.65;
const B_M: f64 = 1.65;
const WHEELBASE_M: f64 = A_M + B_M;
const RATIO: f64 = 16.0;
const CORNERING_STIFFNESS_N_PER_RAD: f64 = 120_000.0;
const SHAPE: f64 = 1.3;
const RELAXATION_M: f64 = 0.5;
const G: f64 = 9.81;
/// Body: 4.9 m long, 1.85 m wide, centred on the CoG.
const HALF_LENGTH_M: f64 = 2.45;
const WIDTH_M: f64 = 1.85;

/// Single-track car, CoG states in the body frame, tire forces per axle.
#[derive(Clone, Copy)]
struct Car {
    x: f64,
    y: f64,
    yaw: f64,
    vx: f64,
    vy: f64,
    yaw_rate: f64,
    front_n: f64,
    rear_n: f64,
}

/// Steady lateral force of an axle carrying `load_n` at slip angle `alpha`, N.
fn tire_n(load_n: f64, alpha: f64) -> f64 {
    let b = CORNERING_STIFFNESS_N_PER_RAD / (SHAPE * load_n);
    load_n * (SHAPE * (b * alpha).atan()).sin()
}

impl Car {
    /// Going straight along +x at `v` with the CoG at `(x, y)`.
    fn new(x: f64, y: f64, v: f64) -> Self {
        Self {
            x,
            y,
            yaw: 0.0,
            vx: v,
            vy: 0.0,
            yaw_rate: 0.0,
            front_n: 0.0,
            rear_n: 0.0,
        }
    }

    fn step(&mut self, steering_wheel_rad: f64) {
        let delta = steering_wheel_rad / RATIO;
        let alpha_f = delta - ((self.vy + A_M * self.yaw_rate) / self.vx).atan();
        let alpha_r = -((self.vy - B_M * self.yaw_rate) / self.vx).atan();
        let load_f = MASS_KG * G * B_M / WHEELBASE_M;
        let load_r = MASS_KG * G * A_M / WHEELBASE_M;
        let rate = self.vx / RELAXATION_M;
        let front_n = self.front_n + rate * (tire_n(load_f, alpha_f) - self.front_n) * DT;
        let rear_n = self.rear_n + rate * (tire_n(load_r, alpha_r) - self.rear_n) * DT;
        let fy = self.front_n * delta.cos() + self.rear_n;
        let mz = A_M * self.front_n * delta.cos() - B_M * self.rear_n;
        let (s, c) = self.yaw.sin_cos();
        self.x += (self.vx * c - self.vy * s) * DT;
        self.y += (self.vx * s + self.vy * c) * DT;
        self.yaw += self.yaw_rate * DT;
        self.vy += (fy / MASS_KG - self.vx * self.yaw_rate) * DT;
        self.yaw_rate += mz / YAW_INERTIA_KGM2 * DT;
        self.front_n = front_n;
        self.rear_n = rear_n;
    }

    fn rear_axle(&self) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [self.x - B_M * c, self.y - B_M * s]
    }

    /// What the driver sees; `with_lateral_speed = false` hides the rear axle's sideslip.
    fn observe(&self, with_lateral_speed: bool) -> PreviewInputs {
        PreviewInputs {
            rear_axle_xy_m: self.rear_axle(),
            yaw_rad: self.yaw,
            forward_speed_mps: self.vx,
            lateral_speed_mps: if with_lateral_speed {
                self.vy - B_M * self.yaw_rate
            } else {
                0.0
            },
            yaw_rate_radps: self.yaw_rate,
        }
    }

    /// Smallest margin of the body's corners inside `gate`, m, or `None` when no corner is
    /// between its entry and exit.
    fn corner_margin(&self, gate: &Gate) -> Option<f64> {
        let (s, c) = self.yaw.sin_cos();
        let half = 0.5 * WIDTH_M;
        [
            (HALF_LENGTH_M, half),
            (HALF_LENGTH_M, -half),
            (-HALF_LENGTH_M, -half),
            (-HALF_LENGTH_M, half),
        ]
        .iter()
        .map(|&(lx, ly)| [self.x + c * lx - s * ly, self.y + s * lx + c * ly])
        .filter(|p| (gate.entry_x_m..=gate.exit_x_m).contains(&p[0]))
        .map(|p| (gate.left_y_m - p[1]).min(p[1] - gate.right_y_m))
        .reduce(f64::min)
    }
}

fn preview() -> PreviewDriver {
    PreviewDriver::new(PreviewDriverParams::new(WHEELBASE_M, RATIO)).unwrap()
}

/// Drives `car` along `path` with `follower` for `secs`, calling `each` after every step
/// with the time, the car and the rear axle's offset from the path.
fn drive(
    path: &Path,
    follower: PreviewDriver,
    car: &mut Car,
    secs: f64,
    with_lateral_speed: bool,
    mut each: impl FnMut(f64, &Car, f64),
) {
    let mut state = follower.initial_state();
    let mut cursor = PathCursor::default();
    for k in 0..(secs / DT).round() as usize {
        let t = k as f64 * DT;
        let steering = follower.update(path, &mut state, &car.observe(with_lateral_speed), DT);
        car.step(steering);
        let (offset, _, _) = path.lateral_offset_and_heading(car.rear_axle(), &mut cursor);
        each(t + DT, car, offset);
    }
}

/// Undershoot (most negative offset) and worst offset from 3 s on when taking up a 1 m
/// offset from a straight lane at 80 km/h.
fn lane_offset(follower: PreviewDriver) -> (f64, f64) {
    let path = Path::line([0.0, 0.0], 0.0).unwrap();
    let mut car = Car::new(0.0, 1.0, 80.0 / 3.6);
    let mut undershoot = 0.0_f64;
    let mut after_3_s = 0.0_f64;
    drive(&path, follower, &mut car, 8.0, true, |t, _, offset| {
        undershoot = undershoot.min(offset);
        if t >= 3.0 {
            after_3_s = after_3_s.max(offset.abs());
        }
    });
    (undershoot, after_3_s)
}

#[test]
fn takes_up_a_lane_offset_without_ringing() {
    // Preview driver, measured: undershoot 4 mm, 3.4 cm at most from 3 s on (the last
    // centimetres come in slowly, without a swing).
    let (undershoot, after_3_s) = lane_offset(preview());
    assert!(undershoot > -0.05, "preview: {undershoot}");
    assert!(after_3_s < 0.05, "preview: {after_3_s}");
}

/// What one run through the ISO 3888-1 double lane change gives.
struct LaneChange {
    /// Smallest margin of the body's corners inside sections 1, 3 and 5, m.
    margins: [f64; 3],
    /// Largest offset of the CoG from the centre of lane 5 in the first, the second and
    /// the following seconds after the body has left section 5, m.
    after_exit: [f64; 3],
}

/// The double lane change at `kmh` with the preview driver of `params`.
fn lane_change(kmh: f64, params: PreviewDriverParams) -> LaneChange {
    let dlc = iso3888_1_double_lane_change(&DoubleLaneChangeParams::new(WIDTH_M)).unwrap();
    let follower = PreviewDriver::new(params).unwrap();
    let mut car = Car::new(-50.0, 0.0, kmh / 3.6);
    let lane_5 = dlc.gates()[2].centre_y_m();
    let mut run = LaneChange {
        margins: [f64::INFINITY; 3],
        after_exit: [0.0; 3],
    };
    let mut exit_time = None;
    drive(dlc.path(), follower, &mut car, 13.0, true, |t, car, _| {
        for (margin, gate) in run.margins.iter_mut().zip(dlc.gates()) {
            if let Some(m) = car.corner_margin(gate) {
                *margin = margin.min(m);
            }
        }
        if exit_time.is_none() && car.x - HALF_LENGTH_M > dlc.exit_x_m() {
            exit_time = Some(t);
        }
        if let Some(t0) = exit_time {
            // Whole seconds since the exit, the third slot for 2 s and later.
            let i = ((t - t0).floor() as usize).min(2);
            run.after_exit[i] = run.after_exit[i].max((car.y - lane_5).abs());
        }
    });
    assert!(exit_time.is_some(), "the car did not leave section 5");
    run
}

#[test]
fn drives_the_iso_3888_1_double_lane_change() {
    // Every corner of the body inside sections 1, 3 and 5, and the car back on the lane
    // centre soon after the exit, without a swing.
    //
    // 60 km/h with the defaults, measured: margins 0.158, 0.083 and 0.096 m; after the exit
    // 8.6 cm, then 1.0 cm, then 0.8 mm.
    let run = lane_change(60.0, PreviewDriverParams::new(WHEELBASE_M, RATIO));
    for (margin, section) in run.margins.iter().zip([1, 3, 5]) {
        assert!(
            *margin > 0.05,
            "60 km/h: section {section}: margin {margin} m"
        );
    }
    assert!(run.after_exit[1] < 0.03, "60 km/h: {:?}", run.after_exit);
    // 80 km/h. This car answers the wheel faster than the full sedan the defaults were tuned
    // on (it has no roll and no steering compliance), so it takes a shorter response time:
    // 0.0175 s per m/s instead of 0.0225 (0.39 s at 80 km/h instead of 0.5 s); with the
    // defaults it touches the lower cone line of section 3 (margin −7 mm). Measured:
    // margins 0.099, 0.096 and 0.101 m; after the exit 9.1 cm, then 4.9 cm, then 9 mm.
    let params = PreviewDriverParams {
        response_time_s_per_mps: 0.0175,
        ..PreviewDriverParams::new(WHEELBASE_M, RATIO)
    };
    let run = lane_change(80.0, params);
    for (margin, section) in run.margins.iter().zip([1, 3, 5]) {
        assert!(
            *margin > 0.05,
            "80 km/h: section {section}: margin {margin} m"
        );
    }
    assert!(run.after_exit[2] < 0.03, "80 km/h: {:?}", run.after_exit);
}

/// Worst offset of the rear axle from a 100 m left circle between 10 s and 20 s at 80 km/h
/// (4.9 m/s²), starting on it; the driver sees the rear axle's lateral speed or not.
fn circle_offset(with_lateral_speed: bool) -> f64 {
    let r = 100.0;
    let path = Path::circle([-B_M, r], r, Turn::Left).unwrap();
    let mut car = Car::new(0.0, 0.0, 80.0 / 3.6);
    let mut worst = 0.0_f64;
    drive(
        &path,
        preview(),
        &mut car,
        20.0,
        with_lateral_speed,
        |t, _, offset| {
            if t >= 10.0 {
                worst = worst.max(offset.abs());
            }
        },
    );
    worst
}

#[test]
fn holds_a_100_m_circle_at_80_kmh() {
    // The rear axle runs 3° outside the heading here. Predicting along its direction of
    // travel, the driver holds the circle (measured: 6 mm); predicting along the heading
    // (lateral speed hidden) it aims 0.9 m inside its real course over the 18 m preview,
    // steers out and settles 1.28 m outside the circle.
    let with = circle_offset(true);
    assert!(with < 0.03, "{with}");
    let without = circle_offset(false);
    assert!(without > 0.5, "{without}");
}
