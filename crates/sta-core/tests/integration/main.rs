//! The integration tests of `sta-core` in one test binary (one link instead of one per file):
//! each former `tests/NAME.rs` is the module `NAME`. A new test file goes beside this one with
//! its `mod` line here; proptest keeps a module's failures in `../proptest-regressions/NAME.txt`
//! and insta its snapshots in `snapshots/integration__NAME__*.snap`.

mod boundary;
mod chains;
mod damped_chains;
mod designs;
mod oscillatory_weights;
mod peaks;
mod replan;
