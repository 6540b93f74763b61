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
const KNOWN_MISSES: [(&str, &str, f64, &str); 3] = [
    (
        "sine-dwell-high",
        "j_z_front",
        1.08 * 1.03,
        "the corner re-referenced at the reversal ends the dwell 4.6 mm from its closing \
         stroke: a 228 N kick, where basic's is 147 N; the same re-referencing takes 21 % \
         off basic's peak roll (measured J_z 1.29 × basic's)",
    ),
    (
        "paper-chicane",
        "gain_paper",
        1.048 * 1.03,
        "on the sedan the bars and roll centres carry the half of the load transfer that no \
         valve can re-reference (measured 0.891 × hard; 0.85 asks for the slider car's share)",
    ),
    (
        "chicane-120kmh-slow",
        "gain_reversal",
        1.275 * 1.03,
        "a reversal at 0.42 rad/s: when the wheel is 10.5 deg past the centre (no earlier, \
         or a turn exit's overshoot would count), the stroke has crossed and there is \
         nothing left to re-reference; the strategy runs as basic does (1.21 × hard)",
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
