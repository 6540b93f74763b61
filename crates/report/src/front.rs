//! The handling–comfort front of a parameter sweep over a maneuver suite: one point per
//! setting of a strategy, its handling figure (J_roll / hard over the suite) against its
//! worst comfort figures (the largest kick, the largest Wk rms / basic).

use std::path::{Path, PathBuf};

use plotters::prelude::SeriesLabelPosition;

use crate::ReportError;
use crate::plot::{self, Line, Markers, Panel, Shape, Stack, colors};

/// One setting of a strategy on the suite.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontPoint {
    /// The setting's label (strategy and swept values).
    pub label: String,
    /// Handling: J_roll / J_roll(hard), geometric mean over the scenarios with held phases.
    pub j_roll_by_hard: f64,
    /// The largest kick over the suite [N].
    pub max_kick_n: f64,
    /// The largest Wk rms / basic's over the suite.
    pub max_wk_by_basic: f64,
    /// How many comfort targets of the suite it misses (kicks, Wk, J_z, lean, switches).
    pub comfort_missed: usize,
    /// Whether this is the strategy's default setting (no swept value).
    pub is_default: bool,
}

/// Writes `front-kick.{png,svg}` (J_roll / hard against the largest kick) and
/// `front-wk.{png,svg}` (against the largest Wk rms / basic) into `dir`; returns the paths.
pub fn write_front(
    title: &str,
    points: &[FrontPoint],
    dir: &Path,
) -> Result<Vec<PathBuf>, ReportError> {
    type Axis = (&'static str, &'static str, fn(&FrontPoint) -> f64);
    let axes: [Axis; 2] = [
        ("front-kick", "largest kick over the suite [N]", |p| {
            p.max_kick_n
        }),
        (
            "front-wk",
            "largest Wk rms of a_z / basic's over the suite",
            |p| p.max_wk_by_basic,
        ),
    ];
    let mut written = Vec::new();
    for (stem, x_desc, x_of) in axes {
        let pick = |f: &dyn Fn(&FrontPoint) -> bool| -> Vec<(f64, f64)> {
            points
                .iter()
                .filter(|p| f(p))
                .map(|p| (x_of(p), p.j_roll_by_hard))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect()
        };
        let mut panel = Panel::new("J_roll / hard (geometric mean)");
        panel.legend = SeriesLabelPosition::MiddleMiddle;
        let xs: Vec<f64> = points.iter().map(x_of).filter(|x| x.is_finite()).collect();
        if let (Some(lo), Some(hi)) = (
            xs.iter().copied().reduce(f64::min),
            xs.iter().copied().reduce(f64::max),
        ) {
            panel.lines.push(
                Line::new("hard car", colors::HARD, vec![(lo, 1.0), (hi, 1.0)])
                    .dashed()
                    .width(1),
            );
        }
        panel.markers.push(Markers {
            name: "meets every comfort target".into(),
            color: colors::PAPER,
            shape: Shape::Circle,
            points: pick(&|p| p.comfort_missed == 0 && !p.is_default),
        });
        panel.markers.push(Markers {
            name: "misses one".into(),
            color: colors::BASIC,
            shape: Shape::Circle,
            points: pick(&|p| p.comfort_missed == 1 && !p.is_default),
        });
        panel.markers.push(Markers {
            name: "misses several".into(),
            color: plotters::style::RGBColor(190, 190, 190),
            shape: Shape::Circle,
            points: pick(&|p| p.comfort_missed > 1 && !p.is_default),
        });
        panel.markers.push(Markers {
            name: "default".into(),
            color: colors::MULTICHAMBER,
            shape: Shape::Triangle,
            points: pick(&|p| p.is_default),
        });
        panel.markers.retain(|m| !m.points.is_empty());
        let stack = Stack {
            title: title.to_owned(),
            x_desc: x_desc.to_owned(),
            panels: vec![panel],
            size: (900, 600),
        };
        std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
            path: dir.to_owned(),
            source,
        })?;
        written.extend(plot::save(&stack, dir, stem)?);
    }
    Ok(written)
}
