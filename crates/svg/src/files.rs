//! A morph's output files, as `shapemorph morph` and the Python bindings' `Morph.write` make
//! them: the five formats as one [`Format`], the frames fitted with curves and drawn into
//! text ([`fit_curves`], [`render`]), and writing that never leaves a partial file behind nor
//! overwrites an input ([`write_atomic`], [`write_dir_atomic`], [`refuse_overwrite`]).
//!
//! Every file goes to a temporary name in its own directory first (`.NAME.tmp-PID-N`) and is
//! renamed into place once it is whole: a failure (or a killed process) leaves the old file,
//! or none, at the path, never a partial one.

use std::fmt;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use shapemorph::kurbo::{BezPath, Point};

use crate::{animated_svg, frame_svgs, frames_json, html_preview, lottie};
use crate::{Color, Frames, WriteOptions};

/// Decimals of SVG and HTML coordinates unless the caller asks for others.
pub const DEFAULT_PRECISION: u8 = 3;

/// The default tolerance of curve frames, relative to the diagonal of the frames' bounding
/// box (see [`default_tolerance`]).
pub const RELATIVE_TOLERANCE: f64 = 1e-3;

/// The most points (frames times vertices) one morph output holds: about 320 MB in memory,
/// more as text.
pub const MAX_OUTPUT_POINTS: usize = 20_000_000;

/// What a morph is written as.
///
/// ```
/// use shapemorph_svg::Format;
/// assert_eq!(Format::from_name("lottie"), Some(Format::Lottie));
/// assert_eq!(Format::from_extension("page.HTM".as_ref()), Some(Format::Html));
/// assert_eq!(Format::Frames.to_string(), "frames");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// One animated SVG ([`animated_svg`]).
    Svg,
    /// A directory of SVG files, one a frame ([`frame_svgs`]), named `frame-000.svg`, ...
    Frames,
    /// A self-contained HTML preview ([`html_preview`]).
    Html,
    /// JSON frames ([`frames_json`]).
    Json,
    /// A Lottie animation ([`lottie`]).
    Lottie,
}

impl Format {
    /// Every format, in the order the help texts list them.
    pub const ALL: [Format; 5] = [
        Format::Svg,
        Format::Frames,
        Format::Html,
        Format::Json,
        Format::Lottie,
    ];

    /// The format's name: `svg`, `frames`, `html`, `json` or `lottie`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Frames => "frames",
            Format::Html => "html",
            Format::Json => "json",
            Format::Lottie => "lottie",
        }
    }

    /// The format of a name as [`Format::name`] gives it.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Format> {
        Format::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The format a file's extension says (any case): `.svg`, `.html` or `.htm`, `.json`.
    /// Frames (a directory) and Lottie (JSON too) have none.
    #[must_use]
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(Format::Svg),
            "html" | "htm" => Some(Format::Html),
            "json" => Some(Format::Json),
            _ => None,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The default curve tolerance of `frames`: [`RELATIVE_TOLERANCE`] of their bounding box's
/// diagonal (0 for no frames).
///
/// ```
/// use shapemorph_svg::{default_tolerance, Frames};
/// use shapemorph::kurbo::Point;
/// let f = Frames::uniform_single(2, true, |_| vec![Point::ORIGIN, Point::new(3.0, 4.0), Point::new(0.0, 4.0)]);
/// assert!((default_tolerance(&f) - 5e-3).abs() < 1e-15);
/// ```
#[must_use]
pub fn default_tolerance(frames: &Frames) -> f64 {
    let b = frames.bounds().unwrap_or_default();
    RELATIVE_TOLERANCE * b.width().hypot(b.height())
}

/// `frames` with cubic Béziers of one command structure fitted to every frame within
/// `tolerance` (corners kept), and the tolerance; `frames` unchanged and `None` when a fit is
/// not finite (the writers then draw the exact polygons).
///
/// ```
/// use shapemorph_svg::{fit_curves, Frames};
/// use shapemorph::kurbo::Point;
/// let square = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
/// let (f, tol) = fit_curves(Frames::uniform_single(3, true, |_| square.clone()), 0.01);
/// assert_eq!(tol, Some(0.01));
/// assert_eq!(f.curves.map(|c| c.len()), Some(3));
/// ```
#[must_use]
pub fn fit_curves(frames: Frames, tolerance: f64) -> (Frames, Option<f64>) {
    let polygons: Vec<&[Vec<Point>]> = frames
        .frames
        .iter()
        .map(|f| f.contours.as_slice())
        .collect();
    let curves = shapemorph::curves::fit_compatible_contours(&polygons, &frames.closed, tolerance);
    if curves.iter().all(BezPath::is_finite) {
        (frames.with_curves(curves), Some(tolerance))
    } else {
        (frames, None)
    }
}

impl WriteOptions {
    /// The options of a morph's output: `precision` decimals ([`DEFAULT_PRECISION`] when
    /// `None`), `duration` seconds a pass, and curve frames fitted within `curve_tolerance`
    /// written with only the decimals the tolerance needs unless a precision was asked for.
    ///
    /// ```
    /// use shapemorph_svg::WriteOptions;
    /// let o = WriteOptions::for_morph(None, 2.0, Some(0.1));
    /// assert_eq!((o.precision, o.curve_tolerance), (3, Some(0.1)));
    /// assert_eq!(WriteOptions::for_morph(Some(5), 2.0, Some(0.1)).curve_tolerance, None);
    /// ```
    #[must_use]
    pub fn for_morph(precision: Option<u8>, duration: f64, curve_tolerance: Option<f64>) -> Self {
        WriteOptions {
            precision: precision.unwrap_or(DEFAULT_PRECISION),
            duration,
            // Curve frames are no closer than the tolerance: unless decimals were asked for,
            // they are written with as many as keep a tenth of it.
            curve_tolerance: if precision.is_none() {
                curve_tolerance
            } else {
                None
            },
        }
    }
}

/// A morph drawn into text: one file, or the named files of [`Format::Frames`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Rendered {
    /// The text of one file.
    File(String),
    /// File names and their texts, to go into one directory.
    Dir(Vec<(String, String)>),
}

impl Rendered {
    /// Writes the file to `path` ([`write_atomic`]), or the files into the directory `path`
    /// ([`write_dir_atomic`], none over one of `inputs`).
    ///
    /// # Errors
    /// As [`write_atomic`] and [`write_dir_atomic`].
    pub fn write(&self, path: &Path, inputs: &[&Path]) -> Result<(), WriteError> {
        match self {
            Rendered::File(text) => write_atomic(path, text.as_bytes()),
            Rendered::Dir(files) => write_dir_atomic(path, files, inputs),
        }
    }
}

/// `frames` drawn as `format`: `title` names the HTML page and the Lottie animation, `fills`
/// are the source's and target's fills the Lottie animation starts and ends in
/// ([`Frames::with_fills`]); the frame files are named `frame-000.svg`, ... (as many digits
/// as the last index needs, at least 3).
///
/// ```
/// use shapemorph_svg::{render, Format, Frames, Rendered, WriteOptions};
/// use shapemorph::kurbo::Point;
/// let tri = |_| vec![Point::ORIGIN, Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
/// let r = render(Format::Frames, Frames::uniform_single(2, true, tri), [None, None], "t", &WriteOptions::default());
/// let Rendered::Dir(files) = r else { unreachable!() };
/// assert_eq!(files[1].0, "frame-001.svg");
/// ```
#[must_use]
pub fn render(
    format: Format,
    frames: Frames,
    fills: [Option<Color>; 2],
    title: &str,
    opts: &WriteOptions,
) -> Rendered {
    match format {
        Format::Svg => Rendered::File(animated_svg(&frames, opts)),
        Format::Json => Rendered::File(frames_json(&frames, opts)),
        Format::Lottie => Rendered::File(lottie(&frames.with_fills(fills), title, opts)),
        Format::Html => Rendered::File(html_preview(&frames, title, opts)),
        Format::Frames => {
            let svgs = frame_svgs(&frames, opts);
            let width = (svgs.len().max(1) - 1).to_string().len().max(3);
            Rendered::Dir(
                svgs.into_iter()
                    .enumerate()
                    .map(|(k, s)| (format!("frame-{k:0width$}.svg"), s))
                    .collect(),
            )
        }
    }
}

/// Why an output could not be written.
#[derive(Debug)]
#[non_exhaustive]
pub enum WriteError {
    /// The output is one of the inputs ([`refuse_overwrite`]).
    OverwritesInput {
        /// The output path, as given.
        output: PathBuf,
        /// The input it is, as given.
        input: PathBuf,
    },
    /// A file output is a directory.
    IsDirectory(PathBuf),
    /// A directory output exists and is not a directory.
    NotADirectory(PathBuf),
    /// The path names no file (it ends in `..`, or is a root).
    NotAFileName(PathBuf),
    /// The file system failed on `path`.
    Io {
        /// The file (or directory) that could not be written.
        path: PathBuf,
        /// What failed.
        source: std::io::Error,
    },
}

impl WriteError {
    /// Whether the paths asked for are at fault (every variant but [`WriteError::Io`]).
    ///
    /// ```
    /// use shapemorph_svg::WriteError;
    /// assert!(WriteError::IsDirectory(".".into()).is_bad_path());
    /// ```
    #[must_use]
    pub fn is_bad_path(&self) -> bool {
        !matches!(self, WriteError::Io { .. })
    }
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::OverwritesInput { output, input } => write!(
                f,
                "the output {} is the input {}; refusing to overwrite an input",
                output.display(),
                input.display()
            ),
            WriteError::IsDirectory(p) => write!(f, "the output {} is a directory", p.display()),
            WriteError::NotADirectory(p) => write!(
                f,
                "the output {} exists and is not a directory",
                p.display()
            ),
            WriteError::NotAFileName(p) => write!(f, "{}: not a file name", p.display()),
            WriteError::Io { path, source } => {
                write!(f, "cannot write {}: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            WriteError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Refuses an output path that is one of the inputs (compared as canonical paths; an output
/// that does not exist yet is none of them).
///
/// # Errors
/// [`WriteError::OverwritesInput`].
///
/// ```
/// use shapemorph_svg::refuse_overwrite;
/// let here = std::path::Path::new("Cargo.toml");
/// assert!(refuse_overwrite(here, &[here]).is_err());
/// assert!(refuse_overwrite("no-such-file.svg".as_ref(), &[here]).is_ok());
/// ```
pub fn refuse_overwrite(out: &Path, inputs: &[&Path]) -> Result<(), WriteError> {
    let Ok(o) = fs::canonicalize(out) else {
        return Ok(());
    };
    match inputs
        .iter()
        .find(|i| fs::canonicalize(i).is_ok_and(|c| c == o))
    {
        Some(i) => Err(WriteError::OverwritesInput {
            output: out.to_path_buf(),
            input: i.to_path_buf(),
        }),
        None => Ok(()),
    }
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh temporary name for `name` in `dir`.
fn temp_name(dir: &Path, name: &str) -> PathBuf {
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

fn file_name(path: &Path) -> Result<String, WriteError> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| WriteError::NotAFileName(path.to_path_buf()))
}

/// Writes a new file `tmp` (failing if it exists) with what `write` writes, buffered.
fn write_temp(
    tmp: &Path,
    write: &mut dyn FnMut(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let f = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
    write(&mut w)?;
    // Flushed, not synced: the rename that follows is what keeps a partial file from ever
    // standing at `path` (an error or a killed process leaves only the temporary file, which
    // the caller removes). Waiting for the disk (`sync_all`) would make a 165 MB output take
    // 0.2 s longer for a guarantee against power loss only, which compilers and the usual
    // command-line tools leave to the file system too.
    w.into_inner()
        .map(drop)
        .map_err(std::io::IntoInnerError::into_error)
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError + '_ {
    move |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
///
/// # Errors
/// [`WriteError::IsDirectory`], [`WriteError::NotAFileName`], or [`WriteError::Io`] (the
/// temporary file removed).
///
/// ```
/// let dir = std::env::temp_dir().join(format!("shapemorph-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// shapemorph_svg::write_atomic(&dir.join("a.txt"), b"whole").unwrap();
/// assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"whole");
/// assert!(shapemorph_svg::write_atomic(&dir, b"x").is_err()); // a directory
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes, through a buffered writer: the output is streamed
/// to the temporary file rather than built in memory first. An error from `write` (or the
/// disk) removes the temporary file: no partial output is left.
///
/// # Errors
/// As [`write_atomic`]; an error of `write` is a [`WriteError::Io`].
///
/// ```
/// use std::io::Write;
/// let dir = std::env::temp_dir().join(format!("shapemorph-doc-with-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let failed = shapemorph_svg::write_atomic_with(&dir.join("b.txt"), |w| {
///     w.write_all(b"half")?;
///     Err(std::io::Error::other("stopped"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0); // nothing left behind
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic_with(
    path: &Path,
    mut write: impl FnMut(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    if path.is_dir() {
        return Err(WriteError::IsDirectory(path.to_path_buf()));
    }
    let tmp = temp_name(parent_of(path), &file_name(path)?);
    write_temp(&tmp, &mut write)
        .and_then(|()| fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = fs::remove_file(&tmp);
            io_error(path)(e)
        })
}

/// Writes named files into the directory `dir` (created when missing), none over one of
/// `inputs`. A new directory is built under a temporary name and renamed into place; into an
/// existing one every file is written to a temporary name first and renamed only once all of
/// them are written.
///
/// # Errors
/// [`WriteError::NotADirectory`], [`WriteError::OverwritesInput`],
/// [`WriteError::NotAFileName`], or [`WriteError::Io`] (the temporary files removed).
///
/// ```
/// let dir = std::env::temp_dir().join(format!("shapemorph-doc-dir-{}", std::process::id()));
/// let files = [("a.svg".to_owned(), "<svg/>".to_owned())];
/// shapemorph_svg::write_dir_atomic(&dir, &files, &[]).unwrap();
/// assert_eq!(std::fs::read_to_string(dir.join("a.svg")).unwrap(), "<svg/>");
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_dir_atomic(
    dir: &Path,
    files: &[(String, String)],
    inputs: &[&Path],
) -> Result<(), WriteError> {
    if dir.exists() && !dir.is_dir() {
        return Err(WriteError::NotADirectory(dir.to_path_buf()));
    }
    if dir.is_dir() {
        return write_into_dir(dir, files, inputs);
    }
    let tmp = temp_name(parent_of(dir), &file_name(dir)?);
    let res = (|| -> std::io::Result<()> {
        fs::create_dir(&tmp)?;
        for (name, text) in files {
            write_temp(&tmp.join(name), &mut |w| w.write_all(text.as_bytes()))?;
        }
        fs::rename(&tmp, dir)
    })();
    res.map_err(|e| {
        let _ = fs::remove_dir_all(&tmp);
        io_error(dir)(e)
    })
}

/// [`write_dir_atomic`] into an existing directory.
fn write_into_dir(
    dir: &Path,
    files: &[(String, String)],
    inputs: &[&Path],
) -> Result<(), WriteError> {
    for (name, _) in files {
        refuse_overwrite(&dir.join(name), inputs)?;
    }
    let clean = |temps: &[(PathBuf, PathBuf)]| {
        for (t, _) in temps {
            let _ = fs::remove_file(t);
        }
    };
    let mut temps: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
    for (name, text) in files {
        let tmp = temp_name(dir, name);
        if let Err(e) = write_temp(&tmp, &mut |w| w.write_all(text.as_bytes())) {
            let _ = fs::remove_file(&tmp);
            clean(&temps);
            return Err(io_error(&dir.join(name))(e));
        }
        temps.push((tmp, dir.join(name)));
    }
    for (k, (tmp, dest)) in temps.iter().enumerate() {
        if let Err(e) = fs::rename(tmp, dest) {
            clean(&temps[k..]);
            return Err(io_error(dest)(e));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory under the temporary one, removed when dropped.
    struct Scratch(PathBuf);

    impl Scratch {
        fn new(tag: &str) -> Scratch {
            let p = std::env::temp_dir()
                .join(format!("shapemorph-svg-files-{}-{tag}", std::process::id()));
            let _ = fs::remove_dir_all(&p);
            fs::create_dir_all(&p).unwrap();
            Scratch(p)
        }
    }

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn formats_round_trip_their_names() {
        for f in Format::ALL {
            assert_eq!(Format::from_name(f.name()), Some(f));
        }
        assert_eq!(Format::from_name("SVG"), None);
        assert_eq!(
            Format::from_extension(Path::new("a.Svg")),
            Some(Format::Svg)
        );
        assert_eq!(Format::from_extension(Path::new("a")), None);
    }

    #[test]
    fn an_existing_directory_gets_the_files_and_nothing_else() {
        let s = Scratch::new("into");
        fs::write(s.0.join("keep.txt"), "old").unwrap();
        let files = vec![
            ("a.svg".to_owned(), "A".to_owned()),
            ("b.svg".to_owned(), "B".to_owned()),
        ];
        write_dir_atomic(&s.0, &files, &[]).unwrap();
        assert_eq!(names(&s.0), ["a.svg", "b.svg", "keep.txt"]);
        assert_eq!(fs::read_to_string(s.0.join("b.svg")).unwrap(), "B");
    }

    #[test]
    fn a_frame_over_an_input_is_refused_before_any_is_written() {
        let s = Scratch::new("refuse");
        let input = s.0.join("b.svg");
        fs::write(&input, "input").unwrap();
        let files = vec![
            ("a.svg".to_owned(), "A".to_owned()),
            ("b.svg".to_owned(), "B".to_owned()),
        ];
        let e = write_dir_atomic(&s.0, &files, &[&input]).unwrap_err();
        assert!(matches!(e, WriteError::OverwritesInput { .. }), "{e}");
        assert!(e.is_bad_path());
        assert_eq!(names(&s.0), ["b.svg"]);
        assert_eq!(fs::read_to_string(&input).unwrap(), "input");
    }

    #[test]
    fn a_file_where_a_directory_goes_is_refused() {
        let s = Scratch::new("notdir");
        let f = s.0.join("f");
        fs::write(&f, "x").unwrap();
        let e = write_dir_atomic(&f, &[], &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("the output {} exists and is not a directory", f.display())
        );
    }

    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let s = Scratch::new("old");
        let p = s.0.join("out.svg");
        fs::write(&p, "old").unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"new")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert!(!e.is_bad_path());
        assert!(std::error::Error::source(&e).is_some());
        assert_eq!(names(&s.0), ["out.svg"]);
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
    }

    #[test]
    fn frame_names_widen_past_a_thousand() {
        let tri = |_| vec![Point::ORIGIN, Point::new(1.0, 0.0), Point::new(0.0, 1.0)];
        let frames = Frames::uniform_single(1001, true, tri);
        let Rendered::Dir(files) = render(
            Format::Frames,
            frames,
            [None, None],
            "",
            &WriteOptions::default(),
        ) else {
            panic!("frames render to a directory");
        };
        assert_eq!(files[0].0, "frame-0000.svg");
        assert_eq!(files[1000].0, "frame-1000.svg");
    }
}
