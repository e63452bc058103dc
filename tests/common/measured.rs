//! Running `sta` under limits: its peak resident memory, from the kernel's account of the
//! child (`wait4`'s `ru_maxrss`, which needs nothing installed), and its wall time, killed at
//! a time limit; the output is kept up to a cap, so that a large export does not fill this
//! process's memory.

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
    /// Peak resident set size, bytes.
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
// the child is reaped by `wait4` (which also gives its resource usage), not by `Child::wait`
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
    // SAFETY: an all-zero rusage is a valid value of this plain C struct
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let mut timed_out = false;
    loop {
        // SAFETY: wait4 on our own child with valid pointers to locals
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            break;
        }
        assert!(r == 0, "wait4 failed: {}", std::io::Error::last_os_error());
        if start.elapsed() > limit && !timed_out {
            timed_out = true;
            let _ = child.kill();
        }
        std::thread::sleep(Duration::from_millis(2));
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
        // Linux counts ru_maxrss in KiB
        max_rss: usage.ru_maxrss.max(0) as u64 * 1024,
    }
}
