//! Bounded runs of the commands whose work grows with their input. `sta export` evaluates its
//! samples as it writes them: its peak memory does not grow with the sample count and stays
//! below 1 GiB at the largest grid it accepts (10^7 samples; a debug build, ten times slower,
//! is measured at 2·10^5 and the release build at the bound itself), and one sample beyond
//! the bound is one line and exit 2. `sta animate` counts its held frames and the pixels of a
//! strip before drawing anything.
//!
//! The memory is the high-water mark of each child's own address space (`/proc/PID/status`),
//! which needs nothing installed.

use crate::common;

use std::time::Duration;

use common::fails_with;
use common::measured::{run_measured, Measured};

/// Most resident memory of any accepted input.
const RSS_LIMIT: u64 = 1 << 30;

/// Generous: a failure of this test is about memory, not speed (which is for the benches).
const TIME_LIMIT: Duration = Duration::from_secs(1800);

/// `sta export` of a crane-like hanging double over `tf` s at `rate` Hz in `format`, its output
/// counted and dropped.
fn export(tf: &str, rate: &str, format: &str) -> Measured {
    let args: Vec<String> = [
        "export", "--l", "1,1", "--system", "hanging", "--d", "2", "--tf", tf, "--rate", rate,
        "--format", format,
    ]
    .into_iter()
    .map(String::from)
    .collect();
    let m = run_measured(&args, None, TIME_LIMIT, 0);
    assert_eq!(m.code, Some(0), "sta {}: {}", args.join(" "), m.stderr);
    m
}

#[test]
fn export_memory_does_not_grow_with_the_sample_count() {
    // 10^4 samples, and the most this build can write in seconds: 2·10^5 in a debug build,
    // 9 999 999 (the bound is 10^7) in a release build
    let (tf, rate, samples) = if cfg!(debug_assertions) {
        ("20", "10000", 200_001u64)
    } else {
        ("9.999998", "1e6", 9_999_999)
    };
    for format in ["csv", "json"] {
        let small = export("1", "10000", format);
        let large = export(tf, rate, format);
        // every sample is written: at least two characters for each of its seven values
        assert!(
            large.stdout_len >= 14 * samples,
            "{format}: {} bytes",
            large.stdout_len
        );
        assert!(
            large.max_rss < RSS_LIMIT,
            "{format}: {} MiB",
            large.max_rss >> 20
        );
        // holding the samples would take at least 56 bytes each (seven values)
        let growth = large.max_rss.saturating_sub(small.max_rss);
        assert!(
            growth < 8 << 20,
            "{format}: {} MiB more for {samples} samples than for 10^4 ({} MiB, {} MiB)",
            growth >> 20,
            small.max_rss >> 20,
            large.max_rss >> 20
        );
    }
    // one sample beyond the bound
    let err = fails_with(
        &[
            "export", "--l", "10", "--d", "2", "--tf", "10", "--rate", "1e6",
        ],
        2,
    );
    assert!(err.contains("more than 10^7 samples"), "{err}");
    fails_with(
        &[
            "export", "--l", "10", "--d", "2", "--tf", "10", "--dt", "1e-7",
        ],
        2,
    );
}

#[test]
fn animate_counts_held_frames_and_strip_pixels_before_drawing() {
    let gif = common::tmp("hold.gif");
    let g = gif.to_str().unwrap();
    let err = fails_with(
        &[
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--out", g, "--hold", "1e6",
        ],
        2,
    );
    assert!(
        err.contains("invalid hold = 1e6") && err.contains("at most 3000"),
        "{err}"
    );
    // 73 frames of the move and 2928 held: one too many
    let err = fails_with(
        &[
            "animate", "--l", "10", "--d", "2", "--tf", "6", "--out", g, "--hold", "244",
        ],
        2,
    );
    assert!(err.contains("3001 frames"), "{err}");
    let svg = common::tmp("smil.svg");
    fails_with(
        &[
            "animate",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--out",
            svg.to_str().unwrap(),
            "--smil",
            "--hold",
            "1e300",
        ],
        2,
    );
    let png = common::tmp("strip.png");
    let err = fails_with(
        &[
            "animate",
            "--l",
            "10",
            "--d",
            "2",
            "--tf",
            "6",
            "--out",
            png.to_str().unwrap(),
            "--frames",
            "3000",
            "--cols",
            "1",
            "--width",
            "4000",
            "--height",
            "4000",
        ],
        2,
    );
    assert!(err.contains("invalid strip"), "{err}");
    // a hold within the bound draws
    let ok = common::sta(&[
        "animate", "--l", "10", "--d", "2", "--tf", "6", "--out", g, "--fps", "2", "--hold", "3",
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}
