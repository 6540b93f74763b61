//! The ISO 3888-1 double lane change: gates and a centre path through them.

use std::f64::consts::PI;

use crate::error::{DriverError, require_finite, require_non_negative, require_positive};
use crate::path::Path;

/// Lateral offset of lane 3 (right edge of lane 3 from right edge of lane 1), m.
pub const ISO3888_1_LATERAL_OFFSET_M: f64 = 3.5;

/// Spacing along x of the samples of the transitions, m: the chord of the sampled cosine
/// deviates from it by `κ Δx² / 8` < 0.3 mm.
pub const TRANSITION_SAMPLE_SPACING_M: f64 = 0.25;

/// Lengths of sections 1 to 5, m.
const SECTION_LENGTHS_M: [f64; 5] = [15.0, 30.0, 25.0, 25.0, 15.0];

/// One lane section between its two cone lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    /// Section number in the standard: 1, 3 or 5.
    pub section: u8,
    /// x of the entry cones, m.
    pub entry_x_m: f64,
    /// x of the exit cones, m.
    pub exit_x_m: f64,
    /// y of the left cone line, m.
    pub left_y_m: f64,
    /// y of the right cone line, m.
    pub right_y_m: f64,
}

impl Gate {
    /// Lane width, m.
    #[must_use]
    pub fn width_m(&self) -> f64 {
        self.left_y_m - self.right_y_m
    }

    /// y of the lane's centre line, m.
    #[must_use]
    pub fn centre_y_m(&self) -> f64 {
        0.5 * (self.left_y_m + self.right_y_m)
    }

    /// Whether `xy_m` lies in the lane: between the entry and exit and between the cone
    /// lines (edges included).
    #[must_use]
    pub fn contains(&self, xy_m: [f64; 2]) -> bool {
        (self.entry_x_m..=self.exit_x_m).contains(&xy_m[0])
            && (self.right_y_m..=self.left_y_m).contains(&xy_m[1])
    }

    /// Cone positions along both cone lines: left line first, then right, each from entry
    /// to exit, evenly spaced at no more than `max_spacing_m` (entry and exit included).
    /// A convenience for drawing and for checks; the standard's own cone count per line is
    /// not modelled. A `max_spacing_m` that is not > 0 gives the entry and exit cones only.
    #[must_use]
    pub fn cone_positions(&self, max_spacing_m: f64) -> Vec<[f64; 2]> {
        let length = self.exit_x_m - self.entry_x_m;
        let gaps = if max_spacing_m > 0.0 {
            // Far below usize::MAX for any sane spacing; at least one gap.
            (length / max_spacing_m).ceil().clamp(1.0, 1.0e6) as usize
        } else {
            1
        };
        let mut cones = Vec::with_capacity(2 * (gaps + 1));
        for y in [self.left_y_m, self.right_y_m] {
            for k in 0..=gaps {
                let x = self.entry_x_m + length * (k as f64) / (gaps as f64);
                cones.push([x, y]);
            }
        }
        cones
    }
}

/// The ISO 3888-1 track: the three gates and a centre path through them.
///
/// # Track (ISO 3888-1, for a vehicle of width `w`)
///
/// | section | length | lane width | lane |
/// |---|---|---|---|
/// | 1 | 15 m | `1.1 w + 0.25` | the entry lane, centred on y = 0 |
/// | 2 | 30 m | — | transition to the left |
/// | 3 | 25 m | `1.2 w + 0.25` | offset 3.5 m to the left |
/// | 4 | 25 m | — | transition back |
/// | 5 | 15 m | `1.3 w + 0.25` | the exit lane |
///
/// **Datum.** The lateral offset is taken between the right-hand cone lines: the right edge
/// of lane 3 lies 3.5 m to the left of the right edge of lane 1, and lanes 1 and 5 share
/// their right edge. (Readings of the standard's figure differ; some tools measure the
/// 3.5 m from the centre of lane 1 instead. [`ISO3888_1_LATERAL_OFFSET_M`] names the value.)
///
/// **Placement** ([`DoubleLaneChangeParams`]). The track runs along +x; lane 1's entry is
/// centred on `entry_xy_m` (the origin by default). The path starts `lead_in_m` before
/// section 1 on lane 1's centre line and runs `run_out_m` past the end of section 5.
///
/// # Path
///
/// The centre lines of the three lanes, joined across sections 2 and 4 by cosine
/// transitions `y = y₀ + (y₁ − y₀)(1 − cos(π u))/2`, `u` the fraction of the section's
/// length: tangent-continuous, with zero heading at the gates and a peak curvature of
/// `π² Δy / (2 L²)` (0.0197 /m on section 2 and 0.0270 /m on section 4 for w = 1.85 m).
/// The transitions are sampled every [`TRANSITION_SAMPLE_SPACING_M`] along x into a
/// [`Polyline`](crate::Polyline); the straight parts are single segments.
#[derive(Debug, Clone, PartialEq)]
pub struct DoubleLaneChange {
    path: Path,
    gates: [Gate; 3],
}

impl DoubleLaneChange {
    /// The centre path (a polyline; see [`DoubleLaneChange`]).
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The lane sections 1, 3 and 5, in driving order.
    #[must_use]
    pub fn gates(&self) -> &[Gate; 3] {
        &self.gates
    }

    /// x of the exit of section 5 (the end of the track), m.
    #[must_use]
    pub fn exit_x_m(&self) -> f64 {
        self.gates[2].exit_x_m
    }
}

/// Where and for which vehicle to lay out the ISO 3888-1 track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleLaneChangeParams {
    /// Width of the vehicle, m: sizes the lanes.
    pub vehicle_width_m: f64,
    /// Centre of the entry of section 1 (where lane 1's first cones stand), m. The track
    /// runs along +x from there.
    pub entry_xy_m: [f64; 2],
    /// Straight before section 1, m.
    pub lead_in_m: f64,
    /// Straight after section 5, m.
    pub run_out_m: f64,
}

impl DoubleLaneChangeParams {
    /// The track for a vehicle `vehicle_width_m` wide with section 1 entering at the origin
    /// and 50 m straights before and after. (The path also continues straight beyond its
    /// ends, see [`Polyline`](crate::Polyline), so the straights matter for drawing only.)
    #[must_use]
    pub fn new(vehicle_width_m: f64) -> Self {
        Self {
            vehicle_width_m,
            entry_xy_m: [0.0, 0.0],
            lead_in_m: 50.0,
            run_out_m: 50.0,
        }
    }
}

/// The ISO 3888-1 double lane change laid out by `params`.
///
/// # Errors
///
/// [`DriverError::InvalidField`] for a `vehicle_width_m` not finite and > 0, a non-finite
/// `entry_xy_m`, or a lead-in or run-out not finite and >= 0.
pub fn iso3888_1_double_lane_change(
    params: &DoubleLaneChangeParams,
) -> Result<DoubleLaneChange, DriverError> {
    require_positive("vehicle_width_m", params.vehicle_width_m)?;
    require_finite("entry_xy_m[0]", params.entry_xy_m[0])?;
    require_finite("entry_xy_m[1]", params.entry_xy_m[1])?;
    require_non_negative("lead_in_m", params.lead_in_m)?;
    require_non_negative("run_out_m", params.run_out_m)?;
    let w = params.vehicle_width_m;
    let [x0, y0] = params.entry_xy_m;
    let [l1, l2, l3, l4, l5] = SECTION_LENGTHS_M;
    let x = [0.0, l1, l1 + l2, l1 + l2 + l3, l1 + l2 + l3 + l4].map(|x| x0 + x);
    let x_end = x[4] + l5;

    let width_1 = 1.1 * w + 0.25;
    let width_3 = 1.2 * w + 0.25;
    let width_5 = 1.3 * w + 0.25;
    let right_1 = y0 - 0.5 * width_1;
    let right_3 = right_1 + ISO3888_1_LATERAL_OFFSET_M;
    let gate = |section, entry_x_m, exit_x_m, right_y_m: f64, width: f64| Gate {
        section,
        entry_x_m,
        exit_x_m,
        left_y_m: right_y_m + width,
        right_y_m,
    };
    let gates = [
        gate(1, x[0], x[1], right_1, width_1),
        gate(3, x[2], x[3], right_3, width_3),
        gate(5, x[4], x_end, right_1, width_5),
    ];
    let [y1, y3, y5] = gates.map(|g| g.centre_y_m());

    let mut points = vec![[x[0] - params.lead_in_m, y1]];
    push_transition(&mut points, x[1], x[2], y1, y3);
    push_transition(&mut points, x[3], x[4], y3, y5);
    points.push([x_end + params.run_out_m, y5]);
    let path = Path::polyline(points)?;
    Ok(DoubleLaneChange { path, gates })
}

/// Pushes the straight up to `(x0, y0)` and the sampled cosine transition to `(x1, y1)`.
fn push_transition(points: &mut Vec<[f64; 2]>, x0: f64, x1: f64, y0: f64, y1: f64) {
    let length = x1 - x0;
    // The section lengths are multiples of the spacing; round to be safe.
    let n = (length / TRANSITION_SAMPLE_SPACING_M).round().max(1.0) as u32;
    for k in 0..=n {
        let u = f64::from(k) / f64::from(n);
        let y = if k == n {
            y1
        } else {
            y0 + (y1 - y0) * 0.5 * (1.0 - (PI * u).cos())
        };
        points.push([x0 + length * u, y]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::PathCursor;

    #[test]
    fn gates_follow_the_standard() {
        let w = 1.85;
        let params = DoubleLaneChangeParams {
            run_out_m: 30.0,
            ..DoubleLaneChangeParams::new(w)
        };
        let dlc = iso3888_1_double_lane_change(&params).unwrap();
        let [g1, g3, g5] = *dlc.gates();
        assert_eq!([g1.section, g3.section, g5.section], [1, 3, 5]);
        assert_eq!([g1.entry_x_m, g1.exit_x_m], [0.0, 15.0]);
        assert_eq!([g3.entry_x_m, g3.exit_x_m], [45.0, 70.0]);
        assert_eq!([g5.entry_x_m, g5.exit_x_m], [95.0, 110.0]);
        assert!((g1.width_m() - (1.1 * w + 0.25)).abs() < 1e-12);
        assert!((g3.width_m() - (1.2 * w + 0.25)).abs() < 1e-12);
        assert!((g5.width_m() - (1.3 * w + 0.25)).abs() < 1e-12);
        assert!(g1.centre_y_m().abs() < 1e-12);
        assert!((g3.right_y_m - g1.right_y_m - 3.5).abs() < 1e-12);
        assert!((g5.right_y_m - g1.right_y_m).abs() < 1e-12);
        assert!((dlc.exit_x_m() - 110.0).abs() < 1e-12);
        let cones = g3.cone_positions(5.0);
        assert_eq!(cones.len(), 12);
        assert_eq!(cones[0], [45.0, g3.left_y_m]);
        assert_eq!(cones[11], [70.0, g3.right_y_m]);
    }

    #[test]
    fn path_runs_on_the_lane_centres_and_is_smooth() {
        let params = DoubleLaneChangeParams {
            run_out_m: 30.0,
            ..DoubleLaneChangeParams::new(1.85)
        };
        let dlc = iso3888_1_double_lane_change(&params).unwrap();
        let path = dlc.path();
        let mut cursor = PathCursor::default();
        // 190 m along x plus Δy²π²/(16 L) for each cosine: 0.265 m and 0.287 m.
        assert!(
            (path.length_m() - 190.55).abs() < 0.02,
            "{}",
            path.length_m()
        );
        for g in dlc.gates() {
            for k in 0..=10 {
                let x = g.entry_x_m + (g.exit_x_m - g.entry_x_m) * f64::from(k) / 10.0;
                let (off, heading, _) =
                    path.lateral_offset_and_heading([x, g.centre_y_m()], &mut cursor);
                assert!(off.abs() < 1e-9, "section {} x = {x}: {off}", g.section);
                // At the entry and exit vertices the heading is that of the transition.
                let tol = if k == 0 || k == 10 { 4e-3 } else { 1e-9 };
                assert!(
                    heading.abs() < tol,
                    "section {} x = {x}: {heading}",
                    g.section
                );
            }
        }
        // Mid-transition of section 2: halfway up, the steepest heading π Δy / (2 L).
        let dy = dlc.gates()[1].centre_y_m();
        let (off, heading, _) = path.lateral_offset_and_heading([30.0, 0.5 * dy], &mut cursor);
        assert!(off.abs() < 1e-3, "{off}");
        assert!(
            (heading - (PI * dy / 60.0).atan()).abs() < 1e-3,
            "{heading}"
        );
        assert_eq!(path.point_at(0.0), [-50.0, 0.0]);
    }

    #[test]
    fn entry_point_moves_the_whole_track() {
        let here = iso3888_1_double_lane_change(&DoubleLaneChangeParams::new(1.8)).unwrap();
        let params = DoubleLaneChangeParams {
            entry_xy_m: [120.0, -2.0],
            ..DoubleLaneChangeParams::new(1.8)
        };
        let there = iso3888_1_double_lane_change(&params).unwrap();
        for (a, b) in here.gates().iter().zip(there.gates()) {
            assert!((b.entry_x_m - a.entry_x_m - 120.0).abs() < 1e-12);
            assert!((b.right_y_m - a.right_y_m + 2.0).abs() < 1e-12);
            assert!((b.width_m() - a.width_m()).abs() < 1e-12);
        }
        let p = there.path().point_at(200.0);
        let q = here.path().point_at(200.0);
        assert!((p[0] - q[0] - 120.0).abs() < 1e-9 && (p[1] - q[1] + 2.0).abs() < 1e-9);
    }

    #[test]
    fn validation_names_the_field() {
        let bad = |p: DoubleLaneChangeParams| iso3888_1_double_lane_change(&p).unwrap_err();
        let ok = DoubleLaneChangeParams::new(1.8);
        assert_eq!(
            bad(DoubleLaneChangeParams::new(0.0)).field(),
            "vehicle_width_m"
        );
        let e = bad(DoubleLaneChangeParams {
            lead_in_m: -1.0,
            ..ok
        });
        assert_eq!(e.field(), "lead_in_m");
        let e = bad(DoubleLaneChangeParams {
            entry_xy_m: [f64::NAN, 0.0],
            ..ok
        });
        assert_eq!(e.field(), "entry_xy_m[0]");
        let short = DoubleLaneChangeParams {
            lead_in_m: 0.0,
            run_out_m: 0.0,
            ..ok
        };
        assert!(iso3888_1_double_lane_change(&short).is_ok());
    }
}
