//! The end-to-end tests of the `sta` binary and the checks on the repository itself, in one
//! test binary (one link instead of one per file): each former `tests/NAME.rs` is the module
//! `NAME`, and `common` holds what they share (running `sta`, reading its answers). A new test
//! file goes beside this one with its `mod` line here (`test_layout` checks that none is left
//! out); proptest keeps a module's failures in `tests/proptest-regressions/NAME.txt`.

mod common;

mod architecture;
mod cli;
mod cli_boundary;
mod cli_bounds;
mod cli_cart_pole;
mod cli_chain;
mod cli_crane2d;
mod cli_crane2d_min_time;
mod cli_crane2d_pictures;
mod cli_ecosystem;
mod cli_end_accel;
mod cli_export;
mod cli_export_code;
mod cli_fall_hint;
mod cli_gains;
mod cli_help;
mod cli_hoist;
mod cli_hoist_limits;
mod cli_hoist_path;
mod cli_hoist_shaped;
mod cli_hoist_track;
mod cli_honest;
mod cli_honest_figures;
mod cli_identify;
mod cli_min_time_chain;
mod cli_pictures;
mod cli_plants;
mod cli_plot_beside;
mod cli_plot_pictures;
mod cli_props;
mod cli_replan;
mod cli_reports;
mod cli_retarget;
mod cli_sensitivity;
mod cli_shooting;
mod cli_simulate_report;
mod cli_start_commands;
mod cli_sweep;
mod cli_swing_up;
mod cli_swing_up_starts;
mod cli_trace_ends;
mod cli_track;
mod cli_track_measure;
mod cli_track_start;
mod self_contained;
mod test_layout;
