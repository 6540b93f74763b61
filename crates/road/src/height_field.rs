//! A rectangular patch of road sampled on a regular grid, held as a parry3d [`HeightField`].

use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::HeightField;
use parry3d_f64::utils::Array2;

use crate::error::{MAX_GRID_SAMPLES, RoadError};

/// Where the surface is, under one query point: the world height and the upward unit normal.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SurfacePoint {
    pub height_m: f64,
    pub normal: Vector,
}

/// The size and placement of a grid, checked against [`MAX_GRID_SAMPLES`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct GridSpec {
    /// World x of column 0 (m).
    pub x_first_m: f64,
    /// Column spacing dx (m).
    pub spacing_m: f64,
    /// Number of columns (samples along x), >= 2.
    pub columns: usize,
    /// World y of the lowest row (m).
    pub y_first_m: f64,
    /// Row spacing dy (m).
    pub lateral_spacing_m: f64,
    /// Number of rows (samples across), >= 2.
    pub rows: usize,
}

impl GridSpec {
    /// A grid of `columns_f × rows_f` samples, counts given as floats so that an absurd
    /// request is rejected before any conversion or allocation. `field` names the description
    /// field reported when the grid is too large.
    pub(crate) fn new(
        x_first_m: f64,
        spacing_m: f64,
        columns_f: f64,
        y_first_m: f64,
        lateral_spacing_m: f64,
        rows_f: f64,
        field: &str,
    ) -> Result<Self, RoadError> {
        let samples = columns_f * rows_f;
        if !(samples.is_finite() && samples <= MAX_GRID_SAMPLES as f64) {
            return Err(RoadError::GridTooLarge {
                field: field.to_owned(),
                columns: columns_f,
                rows: rows_f,
                limit: MAX_GRID_SAMPLES,
            });
        }
        // Both counts are now small positive integers held exactly in f64.
        Ok(Self {
            x_first_m,
            spacing_m,
            columns: (columns_f as usize).max(2),
            y_first_m,
            lateral_spacing_m,
            rows: (rows_f as usize).max(2),
        })
    }

    /// World x of column `j`.
    pub(crate) fn column_x_m(&self, j: usize) -> f64 {
        self.x_first_m + j as f64 * self.spacing_m
    }

    /// World y of row `k`, counted from the lowest y.
    pub(crate) fn row_y_m(&self, k: usize) -> f64 {
        self.y_first_m + k as f64 * self.lateral_spacing_m
    }
}

/// A sampled patch of road surface on a parry3d [`HeightField`].
///
/// # Frames
///
/// parry's height field lies in its local x–z plane with the heights along its local **y**;
/// our world is z-up. The field's local frame is the world frame rotated by +90° about x and
/// shifted to the patch centre `(cx, cy, 0)`:
///
/// ```text
/// local x = world x − cx        world x = local x + cx
/// local y = world z             world y = cy − local z
/// local z = cy − world y        world z = local y
/// ```
///
/// This is a proper rotation ([`RoadHeightField::pose`] returns it as a parry [`Pose`] for use
/// in a parry scene). Queries apply the mapping above directly: it only swaps and negates
/// components, so it adds no rounding to a world position, whereas a quaternion would.
///
/// Grid columns run along world x (`x_j = x_first + j·dx`), rows along world y; parry's row 0
/// is the highest y (the left edge). Heights are world z (m), scale along local y is 1.
/// Between samples parry triangulates each cell into two triangles, so the surface is
/// piecewise linear; where the two rows bracketing a point carry the same height (on a track
/// strip) this is exact linear interpolation along x.
///
/// # Off the patch
///
/// A query outside the patch is answered at the nearest point of the patch boundary (the
/// query's x and y are clamped into the patch): the boundary heights continue outward, like a
/// clamped texture, so the road is continuous everywhere. The normal is that of the continued
/// surface: the slope across the clamped direction is zero.
#[derive(Debug, Clone)]
pub struct RoadHeightField {
    field: HeightField,
    spec: GridSpec,
    centre_x_m: f64,
    centre_y_m: f64,
    half_length_m: f64,
    half_width_m: f64,
    min_height_m: f64,
    max_height_m: f64,
}

/// Fractions of the way to the cell centre by which a ray is moved, in turn, when it slipped
/// through a cell edge by rounding. The first moves it by ~1e−11 m on a centimetre grid (some
/// ten units in the last place of a coordinate 5 km from the patch centre), so the height
/// it returns differs from the edge's by far less than a nanometre; the others are fallbacks.
const NUDGES_TOWARDS_CENTRE: [f64; 3] = [1e-9, 1e-6, 1e-3];

impl RoadHeightField {
    /// Samples `height(j, k)` (world z, m) at column `j` and row `k` (rows counted from the
    /// lowest y) into a parry height field.
    pub(crate) fn from_fn(spec: GridSpec, mut height: impl FnMut(usize, usize) -> f64) -> Self {
        let (cols, rows) = (spec.columns, spec.rows);
        let mut data = Vec::with_capacity(cols * rows);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..cols {
            // parry's row index runs along local z = cy − y: row 0 is the highest y.
            for i in 0..rows {
                let h = height(j, rows - 1 - i);
                lo = lo.min(h);
                hi = hi.max(h);
                data.push(h);
            }
        }
        let length = (cols - 1) as f64 * spec.spacing_m;
        let width = (rows - 1) as f64 * spec.lateral_spacing_m;
        let field = HeightField::new(
            Array2::new(rows, cols, data),
            Vector::new(length, 1.0, width),
        );
        Self {
            field,
            spec,
            centre_x_m: spec.x_first_m + 0.5 * length,
            centre_y_m: spec.y_first_m + 0.5 * width,
            half_length_m: 0.5 * length,
            half_width_m: 0.5 * width,
            min_height_m: lo,
            max_height_m: hi,
        }
    }

    /// The parry shape, in its local frame (heights along local y).
    pub fn height_field(&self) -> &HeightField {
        &self.field
    }

    /// The pose of the shape in the world: `world = pose · local` (a +90° rotation about x,
    /// then the patch centre). Use it to place [`Self::height_field`] in a parry scene.
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            Vector::new(self.centre_x_m, self.centre_y_m, 0.0),
            Rotation::from_rotation_x(core::f64::consts::FRAC_PI_2),
        )
    }

    /// World x range `[first, last]` covered by the samples (m).
    pub fn x_range_m(&self) -> (f64, f64) {
        (
            self.centre_x_m - self.half_length_m,
            self.centre_x_m + self.half_length_m,
        )
    }

    /// World y range `[lowest, highest]` covered by the samples (m).
    pub fn y_range_m(&self) -> (f64, f64) {
        (
            self.centre_y_m - self.half_width_m,
            self.centre_y_m + self.half_width_m,
        )
    }

    /// Sample spacing along x (m).
    pub fn spacing_m(&self) -> f64 {
        self.spec.spacing_m
    }

    /// Sample spacing along y (m).
    pub fn lateral_spacing_m(&self) -> f64 {
        self.spec.lateral_spacing_m
    }

    /// Samples along x.
    pub fn columns(&self) -> usize {
        self.spec.columns
    }

    /// Samples across the road.
    pub fn rows(&self) -> usize {
        self.spec.rows
    }

    /// World x of column `j` (m).
    pub fn column_x_m(&self, j: usize) -> f64 {
        self.spec.column_x_m(j)
    }

    /// World y of row `k`, rows counted from the lowest y (m).
    pub fn row_y_m(&self, k: usize) -> f64 {
        self.spec.row_y_m(k)
    }

    /// The stored sample at column `j`, row `k` (rows from the lowest y), world z (m).
    pub fn sample_m(&self, j: usize, k: usize) -> Option<f64> {
        if j < self.spec.columns && k < self.spec.rows {
            Some(self.field.heights()[(self.spec.rows - 1 - k, j)])
        } else {
            None
        }
    }

    /// Lowest and highest sample (world z, m).
    pub fn height_range_m(&self) -> (f64, f64) {
        (self.min_height_m, self.max_height_m)
    }

    /// Linear interpolation along x of per-column values `sample(j)` at world `x`, clamped to
    /// the grid (the boundary value continues off it).
    pub(crate) fn interpolate_columns(&self, x: f64, sample: impl Fn(usize) -> f64) -> f64 {
        let last = self.spec.columns - 1;
        let u = ((x - self.spec.x_first_m) / self.spec.spacing_m).clamp(0.0, last as f64);
        let j = (u.floor() as usize).min(last - 1);
        let t = u - j as f64;
        let (a, b) = (sample(j), sample(j + 1));
        a + (b - a) * t
    }

    /// The surface under world `(x, y)` by a vertical ray cast through parry from `top_z_m`
    /// (which must be above [`Self::height_range_m`]'s maximum). `x`, `y` must be finite.
    pub(crate) fn surface_at(&self, x: f64, y: f64, top_z_m: f64) -> Option<SurfacePoint> {
        let lx = x - self.centre_x_m;
        let lz = self.centre_y_m - y;
        let clamped_x = lx.abs() > self.half_length_m;
        let clamped_y = lz.abs() > self.half_width_m;
        let lx = lx.clamp(-self.half_length_m, self.half_length_m);
        let lz = lz.clamp(-self.half_width_m, self.half_width_m);

        let reach = top_z_m - self.min_height_m + 1.0;
        let down = Vector::new(0.0, -1.0, 0.0);
        let origin = Vector::new(lx, top_z_m, lz);
        let cast = |o: Vector| {
            self.field
                .cast_local_ray_and_get_normal(&Ray::new(o, down), reach, true)
        };
        let hit = cast(origin).or_else(|| {
            // A ray exactly on a cell edge may slip between the two triangles' inclusive
            // tests by rounding (parry tests one cell for a vertical ray): move it a hair
            // into the cell it was assigned to, as little as will do.
            let (i, j) = self.field.closest_cell_at_point(origin);
            let cx = self.field.x_at(j) + 0.5 * self.field.cell_width();
            let cz = self.field.z_at(i) + 0.5 * self.field.cell_height();
            NUDGES_TOWARDS_CENTRE
                .iter()
                .find_map(|&f| cast(Vector::new(lx + (cx - lx) * f, top_z_m, lz + (cz - lz) * f)))
        })?;

        let n = if hit.normal.y < 0.0 {
            -hit.normal
        } else {
            hit.normal
        };
        let mut normal = Vector::new(n.x, -n.z, n.y);
        if (clamped_x || clamped_y) && normal.z > 0.0 {
            // Continued surface: keep only the slope along the boundary.
            let gx = if clamped_x { 0.0 } else { -normal.x / normal.z };
            let gy = if clamped_y { 0.0 } else { -normal.y / normal.z };
            normal = Vector::new(-gx, -gy, 1.0).normalize();
        }
        Some(SurfacePoint {
            height_m: top_z_m - hit.time_of_impact,
            normal,
        })
    }
}
