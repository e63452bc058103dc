//! Running `sta` under limits: its peak resident memory and its wall time, killed at a time
//! limit; the output is kept up to a cap, so that a large export does not fill this process's
//! memory.
//!
//! The peak memory is the high-water mark of the child's own address space (`VmHWM` of
//! `/proc/PID/status`, which needs nothing installed), read every millisecond until it exits:
//! a mark only grows, and growing by 1 GiB takes far longer than a millisecond. The kernel's
//! `wait4` account (`ru_maxrss`) cannot be used: it includes the high-water mark of this test
//! process, whose address space the child shares until its `exec`.

use std::io::{Read, Write};
use std::process::Stdio;
use std::time::{Duration, Instant};

/// One run of `sta`.
#[derive(Debug)]
pub struct Measured {
    /// The exit code; `None` when killed by a signal (or at the time limit).
    pub code: Option<i32>,
    /// The signal that ended it, if one did.
    pub signal: Option<i32>,
    /// Whether it was killed at the time limit.
    pub timed_out: bool,
    /// Stdout, up to the cap.
    pub stdout: Vec<u8>,
    /// The whole length of stdout, bytes.
    pub stdout_len: u64,
    /// Stderr (up to 1 MiB).
    pub stderr: String,
    /// Wall time.
    pub elapsed: Duration,
    /// Peak resident set size of the child, bytes.
    pub max_rss: u64,
}

impl Measured {
    /// Whether stdout was kept whole.
    pub fn stdout_whole(&self) -> bool {
        self.stdout.len() as u64 == self.stdout_len
    }
}

/// Reads `r` to its end, keeping the first `keep` bytes: (kept, total length).
fn drain(mut r: impl Read, keep: usize) -> (Vec<u8>, u64) {
    let (mut kept, mut total, mut buf) = (Vec::new(), 0u64, vec![0u8; 1 << 16]);
    loop {
        match r.read(&mut buf) {
            Ok(0) | Err(_) => return (kept, total),
            Ok(n) => {
                total += n as u64;
                let room = keep.saturating_sub(kept.len()).min(n);
                kept.extend_from_slice(&buf[..room]);
            }
        }
    }
}

/// Runs `sta args` with `stdin` as its standard input (none: empty), killed after `limit`;
/// stdout is kept up to `keep` bytes.
// the child is reaped by `waitpid` after its last memory reading, not by `Child::wait`
#[allow(clippy::zombie_processes)]
pub fn run_measured(
    args: &[String],
    stdin: Option<&[u8]>,
    limit: Duration,
    keep: usize,
) -> Measured {
    let start = Instant::now();
    let mut child = super::command()
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run sta");
    let feeder = child.stdin.take().map(|mut w| {
        let bytes = stdin.unwrap_or_default().to_vec();
        std::thread::spawn(move || {
            let _ = w.write_all(&bytes);
        })
    });
    let so = child.stdout.take().expect("stdout");
    let se = child.stderr.take().expect("stderr");
    let to = std::thread::spawn(move || drain(so, keep));
    let te = std::thread::spawn(move || drain(se, 1 << 20));
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    let mut timed_out = false;
    let status_file = format!("/proc/{pid}/status");
    let mut max_rss = 0u64;
    loop {
        if let Some(hwm) = high_water_mark(&status_file) {
            max_rss = max_rss.max(hwm);
        }
        // SAFETY: waitpid on our own child with a valid pointer to a local
        let r = unsafe { libc::waitpid(pid, &mut status, libc::WNOHANG) };
        if r == pid {
            break;
        }
        assert!(
            r == 0,
            "waitpid failed: {}",
            std::io::Error::last_os_error()
        );
        if start.elapsed() > limit && !timed_out {
            timed_out = true;
            let _ = child.kill();
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    let elapsed = start.elapsed();
    if let Some(f) = feeder {
        let _ = f.join();
    }
    let (stdout, stdout_len) = to.join().unwrap_or_default();
    let (stderr, _) = te.join().unwrap_or_default();
    let exited = libc::WIFEXITED(status);
    Measured {
        code: exited.then(|| libc::WEXITSTATUS(status)),
        signal: libc::WIFSIGNALED(status).then(|| libc::WTERMSIG(status)),
        timed_out,
        stdout,
        stdout_len,
        stderr: String::from_utf8_lossy(&stderr).into_owned(),
        elapsed,
        max_rss,
    }
}

/// `VmHWM` of a `/proc/PID/status` file, bytes (`None` once the process has exited).
fn high_water_mark(status_file: &str) -> Option<u64> {
    let text = std::fs::read_to_string(status_file).ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
