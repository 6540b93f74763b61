//! The bundled `multichamber` strategy against the targets of `airride_cli::targets` on the
//! handling suite, beside the basic logic and the passive hard car: every target measured and
//! printed beside its limit. The suite's targets must hold, except the misses listed in
//! [`KNOWN_MISSES`], each bounded by the figure measured when it was listed (README, "Beyond
//! the paper's chicane"): a listed miss that starts to pass fails the test too, so the list
//! stays what the README says.
//!
//! The holdout suite is run and printed beside it, not asserted: a strategy is never tuned on
//! it, and a test that had to pass on it would make it a tuning set.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use airride_cli::suite::{self, Suite};
use airride_cli::targets::{self, TargetCheck};
use airride_sim::Registry;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// (scenario, target, largest measured / limit allowed, why it is missed). The bounds are the
/// figures measured when the strategy was chosen (README), with 3 % for the switches' timing.
const KNOWN_MISSES: [(&str, &str, f64, &str); 2] = [
    (
        "paper-chicane",
        "gain_paper",
        1.048 * 1.03,
        "the gain needs the valves opened before the wheel is 10 deg past the centre, where a \
         turn exit's overshoot cannot be told from a reversal (measured 0.891 × hard; see \
         the_gain_targets_and_the_turn_exit_rule_cannot_both_hold)",
    ),
    (
        "chicane-120kmh-slow",
        "gain_reversal",
        1.275 * 1.03,
        "a reversal at 0.42 rad/s: when the wheel is 10.5 deg past the centre (no earlier, \
         or a turn exit's overshoot would count), the stroke has crossed and there is \
         nothing left to re-reference; the strategy runs as basic does (1.21 × hard; see \
         the_gain_targets_and_the_turn_exit_rule_cannot_both_hold)",
    ),
];

fn run(path: &Path) -> (Suite, Vec<TargetCheck>) {
    let suite = Suite::load(path).expect("the suite loads");
    let registry = Arc::new(Registry::bundled());
    let strategies = ["hard", "basic", "multichamber"].map(str::to_owned);
    let rows = suite::run(&suite, &strategies, &[], &registry, 2, &|_, _| {});
    for r in &rows {
        assert_eq!(r.status, "ok", "{} with {}", r.scenario, r.strategy);
    }
    let checks = targets::check(&rows, "multichamber", &|s| suite.tags_of(s));
    (suite, checks)
}

fn print(title: &str, checks: &[TargetCheck]) {
    println!(
        "{title}: {} of {} targets met",
        checks.iter().filter(|c| c.met()).count(),
        checks.len()
    );
    for c in checks {
        println!(
            "  {:30} {:14} measured {:10.4}  limit {:10.4}  {}",
            c.scenario,
            c.target,
            c.measured,
            c.limit,
            if c.met() { "met" } else { "MISSED" }
        );
    }
}

#[test]
fn multichamber_meets_the_targets_on_the_handling_suite() {
    let (suite, checks) = run(&root().join("suites/handling.toml"));
    print("handling suite", &checks);
    let (_, holdout) = run(&root().join("holdout/holdout.toml"));
    print("holdout suite (not asserted)", &holdout);

    // Every scenario of the suite is judged on the comfort and handling targets.
    let judged: std::collections::BTreeSet<&str> =
        checks.iter().map(|c| c.scenario.as_str()).collect();
    assert_eq!(judged.len(), suite.scenarios.len());
    // The gain targets exist where the suite's tags ask for them.
    for (target, tag) in [
        ("gain_paper", targets::TAG_PAPER_GAIN),
        ("gain_reversal", targets::TAG_REVERSAL_GAIN),
    ] {
        let tagged = suite
            .scenarios
            .iter()
            .filter(|(_, tags)| tags.iter().any(|t| t == tag))
            .count();
        assert!(tagged > 0, "no scenario tagged {tag}");
        assert_eq!(
            checks.iter().filter(|c| c.target == target).count(),
            tagged,
            "{target}"
        );
    }

    let mut failures = Vec::new();
    for c in &checks {
        let known = KNOWN_MISSES
            .iter()
            .find(|(s, t, _, _)| *s == c.scenario && *t == c.target);
        match known {
            None if !c.met() => failures.push(format!(
                "{} {}: {:.4} over the limit {:.4}",
                c.scenario, c.target, c.measured, c.limit
            )),
            Some((_, _, bound, why)) => {
                if c.met() {
                    failures.push(format!(
                        "{} {} is listed as missed but is met now ({:.4} ≤ {:.4}): update \
                         KNOWN_MISSES and the README",
                        c.scenario, c.target, c.measured, c.limit
                    ));
                } else if c.measured > bound * c.limit {
                    failures.push(format!(
                        "{} {}: {:.4}, beyond the listed miss ({:.3} × the limit {:.4}): {why}",
                        c.scenario, c.target, c.measured, bound, c.limit
                    ));
                }
            }
            None => {}
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The lead that the gain targets would need, `--set controller.…` as in the README: the wheel
/// 2° past the centre at 0.3 rad/s or faster, confirmed by a load moving at 300 N/s, no cap.
const EARLY_LEAD: [(&str, &str); 4] = [
    ("controller.steering_lead_min_angle_deg", "2"),
    ("controller.steering_lead_min_rate_radps", "0.3"),
    ("controller.inversion_min_rate_n_per_s", "300"),
    ("controller.kick_cap_n", "inf"),
];

/// Why two of the known misses are a conflict of targets, not a calibration left undone. A
/// reversal and a turn exit that overshoots the centre share their past, in the wheel and in the
/// car, until the wheel is as far past the centre as the exit may overshoot (10°): no signal the
/// ECU has tells them apart sooner. The paper chicane's 0.85 × hard and the slow 120 km/h
/// chicane's 0.95 × hard need the valves opened sooner than that. The test shows both sides: the
/// early lead meets both gains, and opens the turn exit early with a kick basic does not have;
/// the default keeps the turn exit and misses the gains.
#[test]
fn the_gain_targets_and_the_turn_exit_rule_cannot_both_hold() {
    let scenario = |name: &str, tags: &[&str]| {
        (
            root().join("scenarios").join(format!("{name}.toml")),
            tags.iter().map(|t| (*t).to_owned()).collect::<Vec<_>>(),
        )
    };
    let suite = Suite {
        path: root().join("suites/handling.toml"),
        name: "conflict".to_owned(),
        description: String::new(),
        valves: Vec::new(),
        scenarios: vec![
            scenario("paper-chicane", &[targets::TAG_PAPER_GAIN]),
            scenario("chicane-120kmh-slow", &[targets::TAG_REVERSAL_GAIN]),
            scenario("turn-exit-fast-overshoot", &[targets::TAG_TURN_EXIT]),
        ],
    };
    let plain = |s: &str| suite::Plan {
        label: s.to_owned(),
        strategy: s.to_owned(),
        overrides: Vec::new(),
    };
    let early = suite::Plan {
        label: "multichamber[early lead]".to_owned(),
        strategy: "multichamber".to_owned(),
        overrides: EARLY_LEAD
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect(),
    };
    let plans = [
        plain("hard"),
        plain("basic"),
        plain("multichamber"),
        early.clone(),
    ];
    let registry = Arc::new(Registry::bundled());
    let rows = suite::run_plans(&suite, &plans, &[], &registry, 2, &|_, _| {});
    for r in &rows {
        assert_eq!(r.status, "ok", "{} with {}", r.scenario, r.strategy);
    }
    let tags = |s: &str| suite.tags_of(s);
    let lookup = |checks: &[TargetCheck], scenario: &str, target: &str| {
        checks
            .iter()
            .find(|c| c.scenario == scenario && c.target == target)
            .unwrap_or_else(|| panic!("{scenario} {target}"))
            .clone()
    };
    let default = targets::check(&rows, "multichamber", &tags);
    let early_checks = targets::check(&rows, &early.label, &tags);
    print("default", &default);
    print("early lead", &early_checks);

    // The early lead meets both gains (measured 0.845 and 0.906 × hard)…
    for (scenario, target) in [
        ("paper-chicane", "gain_paper"),
        ("chicane-120kmh-slow", "gain_reversal"),
    ] {
        let c = lookup(&early_checks, scenario, target);
        assert!(c.met(), "{scenario} {target}: {} > {}", c.measured, c.limit);
        assert!(!lookup(&default, scenario, target).met(), "{scenario}");
    }
    // …and opens the turn exit early, at four corners, with a kick several times basic's
    // (342 N against 53 N), where the default opens nothing early and kicks as basic does.
    for target in ["early_openings", "kick"] {
        let e = lookup(&early_checks, "turn-exit-fast-overshoot", target);
        assert!(!e.met(), "turn exit {target} with the early lead: {e:?}");
        let d = lookup(&default, "turn-exit-fast-overshoot", target);
        assert!(d.met(), "turn exit {target} with the default: {d:?}");
    }
    let kick = lookup(&early_checks, "turn-exit-fast-overshoot", "kick");
    assert!(kick.measured > 4.0 * kick.limit, "{kick:?}");
    // On the two chicanes the early lead keeps the roll, the kicks, the switches and J_z
    // within their targets: the conflict is the turn exit's. (Its Wk rms on the slow chicane,
    // 0.0033 m/s², is 1.15 × basic's, a figure a hundred times below what a driver feels.)
    for c in early_checks
        .iter()
        .filter(|c| c.scenario != "turn-exit-fast-overshoot" && !c.target.starts_with("wk"))
    {
        assert!(c.met(), "{c:?}");
    }
}
