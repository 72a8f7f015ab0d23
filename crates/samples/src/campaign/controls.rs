//! Feed overrides and holds applied while a case runs.

use crate::rng::Rng;

/// Share of cases that get controls.
const CONTROLLED_SHARE: f64 = 0.3;
/// Most controls of a case (a hold and its resume count as two).
const MOST_CONTROLS: usize = 4;
/// An override below this is raised again soon after (so that the motion does not crawl).
const SLOW_OVERRIDE: f64 = 0.3;
/// Longest a hold stands or a slow override lasts before it is lifted, s.
const LONGEST_PAUSE_S: f64 = 0.05;

/// A control request, as the operator gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Feed override factor (0 to 2; 1 = 100 %).
    Override(f64),
    /// Feed hold: stop along the path.
    Hold,
    /// Continue after a hold.
    Resume,
}

/// A control at a time of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedControl {
    /// Plan time, s: the control applies at the end of the first piece reaching it (where
    /// the daemon cuts its queue).
    pub at_s: f64,
    /// What it asks for.
    pub control: Control,
}

impl std::fmt::Display for TimedControl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.control {
            Control::Override(x) => write!(f, "override {x:.3} at {:.4} s", self.at_s),
            Control::Hold => write!(f, "hold at {:.4} s", self.at_s),
            Control::Resume => write!(f, "resume at {:.4} s", self.at_s),
        }
    }
}

/// Controls for a program of about `estimate_s` of motion: none for most cases, else up to
/// [`MOST_CONTROLS`] at random times within the motion, each hold resumed and each slow
/// override (below [`SLOW_OVERRIDE`], 0 included) lifted within [`LONGEST_PAUSE_S`].
pub(super) fn controls(rng: &mut Rng, estimate_s: f64) -> Vec<TimedControl> {
    let mut out = Vec::new();
    if !rng.chance(CONTROLLED_SHARE) {
        return out;
    }
    let count = 1 + rng.below(MOST_CONTROLS);
    let mut times: Vec<f64> = (0..count).map(|_| rng.range(0.0, estimate_s)).collect();
    times.sort_by(f64::total_cmp);
    for at_s in times {
        if out.len() >= MOST_CONTROLS {
            break;
        }
        let lifted_s = at_s + rng.range(0.0, LONGEST_PAUSE_S);
        let roll = rng.unit();
        if roll < 0.35 {
            out.push(TimedControl {
                at_s,
                control: Control::Hold,
            });
            out.push(TimedControl {
                at_s: lifted_s,
                control: Control::Resume,
            });
        } else {
            let factor = if roll < 0.45 {
                0.0
            } else if roll < 0.6 {
                rng.range(0.05, SLOW_OVERRIDE)
            } else {
                rng.range(SLOW_OVERRIDE, 2.0)
            };
            out.push(TimedControl {
                at_s,
                control: Control::Override(factor),
            });
            if factor < SLOW_OVERRIDE {
                out.push(TimedControl {
                    at_s: lifted_s,
                    control: Control::Override(rng.range(0.8, 1.5)),
                });
            }
        }
    }
    out.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    out
}
