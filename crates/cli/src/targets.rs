//! The targets a controlled valve strategy is held to on a maneuver suite, against the basic
//! logic and the passive hard car run on the same scenarios (README, "Valve strategies").
//!
//! Per scenario, for the strategy judged:
//!
//! | target | limit |
//! |---|---|
//! | `peak_roll` | peak \|roll\| ≤ 1.02 × basic's |
//! | `j_roll` | J_roll ≤ basic's, where held phases exist (0.1 % for the step timing of the valves) |
//! | `kick` | largest kick ≤ basic's + 10 N; where the strategy opened at a maneuver inversion, ≤ max(basic's, 800 N), except on turn exits |
//! | `early_openings` | on scenarios tagged [`TAG_TURN_EXIT`]: no inversion opening (the turn exit opens nothing early) |
//! | `switches` | valve switches per second of the busiest corner ≤ max(2, basic's) |
//! | `residual_lean` | ≤ max(0.2°, basic's): on a rough road the road itself rolls the car after the maneuver, and basic leans as much |
//! | `wk_rms` | Wk rms of a_z ≤ 1.1 × basic's |
//! | `j_z_front`, `j_z_rear` | J_z above each axle ≤ 1.2 × basic's |
//! | `gain_paper` | J_roll ≤ 0.85 × hard's, on scenarios tagged [`TAG_PAPER_GAIN`] |
//! | `gain_reversal` | J_roll ≤ 0.95 × hard's, on scenarios tagged [`TAG_REVERSAL_GAIN`] |
//!
//! The kick's 10 N is the kick of 0.15 mm of stroke at the sedan's 70 N/mm, what one 1 ms step
//! of a 0.15 m/s stroke moves: two runs whose valves open a step apart differ by that much.

use crate::suite::{SuiteMetrics, SuiteRow};

/// Suite tag of the scenarios on which the paper's chicane gain is expected.
pub const TAG_PAPER_GAIN: &str = "paper-gain";
/// Suite tag of the chicanes on which a re-referencing gain is expected (reversals at
/// 1.5–2 rad/s, or at 120 km/h).
pub const TAG_REVERSAL_GAIN: &str = "reversal-gain";

/// Suite tag of the turn exits (with or without an overshoot past the centre, up to 10°): no
/// inversion opening, and kicks no larger than basic's.
pub const TAG_TURN_EXIT: &str = "turn-exit";

/// The largest kick beyond basic's allowed at a maneuver inversion [N].
pub const INVERSION_KICK_N: f64 = 800.0;
/// Kicks within this of basic's count as equal [N] (see the module docs).
pub const KICK_SLACK_N: f64 = 10.0;

/// One target on one scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetCheck {
    /// The scenario's name.
    pub scenario: String,
    /// The target's name (module docs).
    pub target: &'static str,
    /// The strategy's figure.
    pub measured: f64,
    /// Its limit on this scenario.
    pub limit: f64,
}

impl TargetCheck {
    /// Whether the figure is within its limit.
    pub fn met(&self) -> bool {
        self.measured <= self.limit
    }
}

/// The targets of `strategy` on every scenario of `rows` where it, `basic` and `hard` all ran
/// (`tags_of` gives a scenario file's suite tags). Scenarios in suite order, targets in the
/// order of the module docs; a target whose figure does not exist on a scenario is left out.
pub fn check(
    rows: &[SuiteRow],
    strategy: &str,
    tags_of: &dyn Fn(&str) -> Vec<String>,
) -> Vec<TargetCheck> {
    let find = |scenario: &str, s: &str| {
        rows.iter()
            .find(|r| r.scenario == scenario && r.strategy == s && r.status == "ok")
    };
    let mut out = Vec::new();
    for row in rows
        .iter()
        .filter(|r| r.strategy == strategy && r.status == "ok")
    {
        let (Some(basic), Some(hard)) = (find(&row.scenario, "basic"), find(&row.scenario, "hard"))
        else {
            continue;
        };
        let tags = tags_of(&row.scenario);
        let mut push = |target, measured: Option<f64>, limit: Option<f64>| {
            if let (Some(measured), Some(limit)) = (measured, limit) {
                out.push(TargetCheck {
                    scenario: row.name.clone(),
                    target,
                    measured,
                    limit,
                });
            }
        };
        let (m, b, h): (&SuiteMetrics, &SuiteMetrics, &SuiteMetrics) =
            (&row.metrics, &basic.metrics, &hard.metrics);
        push(
            "peak_roll",
            Some(m.peak_roll_deg),
            Some(1.02 * b.peak_roll_deg),
        );
        push("j_roll", m.j_roll_deg, b.j_roll_deg.map(|j| 1.001 * j));
        let has = |tag: &str| tags.iter().any(|t| t == tag);
        let turn_exit = has(TAG_TURN_EXIT);
        let kick_limit = if m.inversion_openings > 0 && !turn_exit {
            b.max_kick_n.max(INVERSION_KICK_N)
        } else {
            b.max_kick_n + KICK_SLACK_N
        };
        push("kick", Some(m.max_kick_n), Some(kick_limit));
        if turn_exit {
            push(
                "early_openings",
                Some(m.inversion_openings as f64),
                Some(0.0),
            );
        }
        push(
            "switches",
            Some(m.switches_per_s),
            Some(b.switches_per_s.max(2.0)),
        );
        push(
            "residual_lean",
            m.residual_lean_deg,
            Some(b.residual_lean_deg.unwrap_or(0.0).max(0.2)),
        );
        push("wk_rms", m.wk_rms_mps2, b.wk_rms_mps2.map(|w| 1.1 * w));
        push(
            "j_z_front",
            m.j_z_front_mps2,
            b.j_z_front_mps2.map(|j| 1.2 * j),
        );
        push(
            "j_z_rear",
            m.j_z_rear_mps2,
            b.j_z_rear_mps2.map(|j| 1.2 * j),
        );
        if has(TAG_PAPER_GAIN) {
            push("gain_paper", m.j_roll_deg, h.j_roll_deg.map(|j| 0.85 * j));
        }
        if has(TAG_REVERSAL_GAIN) {
            push(
                "gain_reversal",
                m.j_roll_deg,
                h.j_roll_deg.map(|j| 0.95 * j),
            );
        }
    }
    out
}

/// The checks as a Markdown table, misses first, each with its measured value beside the limit.
pub fn to_markdown(strategy: &str, checks: &[TargetCheck]) -> String {
    let missed: Vec<&TargetCheck> = checks.iter().filter(|c| !c.met()).collect();
    let mut s = format!(
        "## Targets of `{strategy}` against basic and hard\n\n{} of {} met.\n\n\
         | scenario | target | measured | limit | met |\n|---|---|---|---|---|\n",
        checks.len() - missed.len(),
        checks.len()
    );
    for c in missed
        .iter()
        .copied()
        .chain(checks.iter().filter(|c| c.met()))
    {
        s.push_str(&format!(
            "| {} | {} | {:.4} | {:.4} | {} |\n",
            c.scenario,
            c.target,
            c.measured,
            c.limit,
            if c.met() { "yes" } else { "**no**" }
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(strategy: &str, m: SuiteMetrics) -> SuiteRow {
        SuiteRow {
            scenario: "a.toml".into(),
            name: "a".into(),
            strategy: strategy.into(),
            status: "ok".into(),
            metrics: m,
        }
    }

    #[test]
    fn limits_follow_basic_and_hard_and_the_tags() {
        let basic = SuiteMetrics {
            peak_roll_deg: 2.0,
            j_roll_deg: Some(1.0),
            max_kick_n: 300.0,
            switches_per_s: 0.5,
            residual_lean_deg: Some(0.05),
            wk_rms_mps2: Some(0.1),
            j_z_front_mps2: Some(0.5),
            j_z_rear_mps2: Some(0.4),
            ..SuiteMetrics::default()
        };
        let hard = SuiteMetrics {
            j_roll_deg: Some(0.9),
            ..basic
        };
        let judged = SuiteMetrics {
            peak_roll_deg: 2.05,
            j_roll_deg: Some(0.8),
            max_kick_n: 700.0,
            inversion_openings: 2,
            wk_rms_mps2: Some(0.111),
            ..basic
        };
        let rows = [row("hard", hard), row("basic", basic), row("x", judged)];
        let checks = check(&rows, "x", &|_| vec![TAG_PAPER_GAIN.to_owned()]);
        let get = |t: &str| checks.iter().find(|c| c.target == t).unwrap();
        assert!((get("peak_roll").limit - 2.04).abs() < 1e-12);
        assert!(!get("peak_roll").met());
        // An inversion opening may kick up to 800 N.
        assert_eq!(get("kick").limit, 800.0);
        assert!(get("kick").met());
        assert!(!get("wk_rms").met());
        assert!((get("gain_paper").limit - 0.765).abs() < 1e-12);
        assert!(!get("gain_paper").met());
        assert!(checks.iter().all(|c| c.target != "gain_reversal"));
        assert!(checks.iter().all(|c| c.target != "early_openings"));
        // On a turn exit an inversion opening is a miss, and buys no kick allowance.
        let checks = check(&rows, "x", &|_| vec![TAG_TURN_EXIT.to_owned()]);
        let get = |t: &str| checks.iter().find(|c| c.target == t).unwrap();
        assert_eq!(get("early_openings").measured, 2.0);
        assert!(!get("early_openings").met());
        assert_eq!(get("kick").limit, 310.0);
        // Without an inversion opening the kick is held to basic's.
        let rows = [
            row("hard", hard),
            row("basic", basic),
            row(
                "x",
                SuiteMetrics {
                    inversion_openings: 0,
                    ..judged
                },
            ),
        ];
        let checks = check(&rows, "x", &|_| Vec::new());
        let kick = checks.iter().find(|c| c.target == "kick").unwrap();
        assert_eq!(kick.limit, 310.0);
        assert!(!kick.met());
    }
}
