//! The examples of `sta`, each a program of its own in this directory: run one from the
//! repository root with `cargo run --release --example NAME` (`compare_ansatz` is the main job:
//! every design, validated side by side). This library is empty; it exists because a package
//! needs a target of its own besides its examples.
