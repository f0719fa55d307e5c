//! Helpers for the tests of the `shapemorph` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_shapemorph");

/// A bundled example shape.
pub fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/shapes")
        .join(name)
}

/// Every bundled example shape, sorted by name.
pub fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/shapes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    v.sort();
    v
}

/// A fresh empty directory, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let k = N.fetch_add(1, Ordering::Relaxed);
        let p = std::env::temp_dir().join(format!(
            "shapemorph-cli-test-{}-{tag}-{k}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.path(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// Names of the files in the directory, sorted.
    pub fn files(&self) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(&self.0)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs the binary with `args`.
pub fn run<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

/// Asserts success and returns stdout.
pub fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}, stderr: {}",
        o.status.code(),
        stderr(o)
    );
    stdout(o)
}

/// A spec file for flubber's method (every sample a feature, cyclic offset, linear), with
/// `samples` uniform samples.
pub fn flubber_spec(dir: &TempDir, samples: usize) -> PathBuf {
    dir.write(
        &format!("flubber-{samples}.toml"),
        &format!(
            "[sampling]\nsamples = {samples}\n\n[detector]\ntype = \"every-sample\"\n\n[descriptor]\ntype = \"position\"\n\n[matcher]\ntype = \"cyclic-offset\"\n\n[interpolator]\ntype = \"linear\"\n"
        ),
    )
}

/// Debian's Chromium, which the browser tests drive headless (skipped where it is absent).
pub const CHROMIUM: &str = "/usr/bin/chromium";

/// Headless Chromium with a fresh profile at `profile` and no network traffic of its own.
pub fn chromium(profile: &Path) -> Command {
    let mut c = Command::new(CHROMIUM);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--disable-dev-shm-usage",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

/// The DOM of `page` (with `query` after its address) after its scripts ran, and
/// `budget_ms` of virtual time when given.
pub fn dump_dom_after(page: &Path, query: &str, profile: &Path, budget_ms: Option<u32>) -> String {
    let url = format!("file://{}{query}", page.display());
    let mut c = chromium(profile);
    c.args(budget_ms.map(|ms| format!("--virtual-time-budget={ms}")))
        .arg("--dump-dom")
        .arg(&url);
    String::from_utf8(succeed(&mut c)).unwrap()
}

/// Runs `c` (Chromium), failing the test with its standard error unless it succeeds; its
/// standard output.
pub fn succeed(c: &mut Command) -> Vec<u8> {
    let o = c.output().expect("chromium runs");
    assert!(
        o.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o.stdout
}
