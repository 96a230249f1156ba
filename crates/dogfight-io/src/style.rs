//! The one palette of the workspace: the pursuer is red and the evader blue in every figure,
//! chart overlay and Tacview recording; runs compared on one chart get colours of their own,
//! none of them red or blue, so that a run is never mistaken for a player.

use dogfight_core::Player;

/// The pursuer's colour (red), as an SVG/CSS colour.
pub const PURSUER: &str = "#c62a1f";
/// The evader's colour (blue).
pub const EVADER: &str = "#1f5fbf";
/// The evader's dash pattern (SVG `stroke-dasharray`); the pursuer's lines are solid.
pub const EVADER_DASH: &str = "9 5";

/// Colours for Runs 1-4 of the thesis when several runs share one chart (green, orange,
/// purple, brown): distinct from each other and from [`PURSUER`] and [`EVADER`].
pub const RUNS: [&str; 4] = ["#2a8f3c", "#e07b00", "#7b3fa0", "#8c564b"];

/// A player's colour.
pub fn colour(who: Player) -> &'static str {
    match who {
        Player::Pursuer => PURSUER,
        Player::Evader => EVADER,
    }
}

/// A player's colour in words, as a legend says it: `red` or `blue`.
pub fn colour_name(who: Player) -> &'static str {
    match who {
        Player::Pursuer => "red",
        Player::Evader => "blue",
    }
}

/// A player's colour as Tacview names it (ACMI 2.2 `Color` property): `Red` or `Blue`.
pub fn acmi_colour(who: Player) -> &'static str {
    match who {
        Player::Pursuer => "Red",
        Player::Evader => "Blue",
    }
}

/// Run `run`'s colour (1-based, Runs 1-4; others wrap around).
pub fn run_colour(run: usize) -> &'static str {
    RUNS[run.saturating_sub(1) % RUNS.len()]
}
