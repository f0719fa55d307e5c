//! Reading inputs and writing outputs: every output goes to a temporary file in the same
//! directory first and is renamed into place, so a failure leaves nothing behind.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use shapemorph::Shape;
use shapemorph_svg::{read_shape, Input, InputKind};

use crate::Failure;

/// Reads a shape file (or standard input for `-`): SVG or JSON point list by extension
/// (`.svg`, `.json`), otherwise by its first character. With `largest`, says on stderr which
/// subpaths are left out.
///
/// Also the input as a shape of every contour when it is one (not with `largest`), each
/// subpath validated once for both the note and the shape.
pub fn read_input(
    path: &Path,
    open: bool,
    largest: bool,
) -> Result<(Input, Option<Shape>), Failure> {
    let (input, whole, note) = read_input_quietly(path, open, largest)?;
    if let Some(note) = note {
        eprintln!("{note}");
    }
    Ok((input, whole))
}

/// [`read_input`] without printing: the note line it would print, if any, is returned (for
/// inputs read in parallel, whose notes are printed in order afterwards).
pub fn read_input_quietly(
    path: &Path,
    open: bool,
    largest: bool,
) -> Result<(Input, Option<Shape>, Option<String>), Failure> {
    let data = read_bytes(path)?;
    let kind = match ext(path).as_deref() {
        Some("json") => Some(InputKind::PointList),
        Some("svg") => Some(InputKind::Svg),
        _ => None,
    };
    let shape = read_shape(&data, kind, open)
        .map_err(|e| Failure::BadInput(format!("{}: {e}", shown(path))))?;
    let (note, whole) = if largest {
        (shape.left_out_note(), None)
    } else {
        match shape.shape_and_dropped() {
            Ok((whole, dropped)) => (shape.note_on(&dropped), Some(whole)),
            // The error is reported where the shape is asked for.
            Err(_) => (shape.dropped_note(), None),
        }
    };
    let note = note.map(|note| format!("shapemorph: note: {}: {note}", shown(path)));
    Ok((shape, whole, note))
}

/// Whether `path` is `-`: standard input as an input, standard output as an output.
pub fn is_stdio(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Set once standard input has been read (it can be read once).
static STDIN_TAKEN: AtomicBool = AtomicBool::new(false);

/// Reads a file, or standard input for `-` (once: a second `-` is bad input); a missing or
/// unreadable file is bad input.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, Failure> {
    if is_stdio(path) {
        if STDIN_TAKEN.swap(true, Ordering::SeqCst) {
            return Err(Failure::BadInput(
                "standard input can be read once: give `-` for at most one input".into(),
            ));
        }
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut data).map_err(|e| {
            Failure::BadInput(format!("cannot read standard input: {}", io_reason(&e)))
        })?;
        return Ok(data);
    }
    if path.is_dir() {
        return Err(Failure::BadInput(format!(
            "{}: is a directory, not a file",
            path.display()
        )));
    }
    fs::read(path).map_err(|e| {
        Failure::BadInput(format!("cannot read {}: {}", path.display(), io_reason(&e)))
    })
}

/// A path as messages name it (`standard input` for `-`).
pub fn shown(path: &Path) -> String {
    if is_stdio(path) {
        "standard input".into()
    } else {
        path.display().to_string()
    }
}

/// The lower-case extension of a path.
pub fn ext(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}

/// Refuses an output path that is one of the inputs (compared as canonical paths).
pub fn refuse_overwrite(out: &Path, inputs: &[&Path]) -> Result<(), Failure> {
    if is_stdio(out) {
        return Ok(());
    }
    let Ok(o) = fs::canonicalize(out) else {
        // An output that does not exist yet cannot be an input.
        return Ok(());
    };
    for i in inputs {
        if let Ok(c) = fs::canonicalize(i) {
            if c == o {
                return Err(Failure::BadInput(format!(
                    "the output {} is the input {}; refusing to overwrite an input",
                    out.display(),
                    i.display()
                )));
            }
        }
    }
    Ok(())
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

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

fn file_name(path: &Path) -> Result<String, Failure> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| Failure::BadInput(format!("{}: not a file name", path.display())))
}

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

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename; to
/// standard output for `-`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes, through a buffered writer: the output is streamed
/// to the temporary file (or standard output) rather than built in memory first. An error
/// from `write` (or the disk) removes the temporary file: no partial output is left.
pub fn write_atomic_with(
    path: &Path,
    mut write: impl FnMut(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Failure> {
    if is_stdio(path) {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
        return match write(&mut out).and_then(|()| out.flush()) {
            // The reader went away (`| head`): nothing more to say.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            Err(e) => Err(Failure::Other(format!(
                "cannot write standard output: {}",
                io_reason(&e)
            ))),
            Ok(()) => Ok(()),
        };
    }
    if path.is_dir() {
        return Err(Failure::BadInput(format!(
            "the output {} is a directory",
            path.display()
        )));
    }
    let tmp = temp_name(parent_of(path), &file_name(path)?);
    let res = write_temp(&tmp, &mut write).and_then(|()| fs::rename(&tmp, path));
    res.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        Failure::Other(format!(
            "cannot write {}: {}",
            path.display(),
            io_reason(&e)
        ))
    })
}

/// Writes named files into the directory `dir` (created when missing). A new directory is
/// built under a temporary name and renamed into place; into an existing one every file is
/// written to a temporary name first and renamed only once all of them are written.
pub fn write_dir_atomic(
    dir: &Path,
    files: &[(String, String)],
    inputs: &[&Path],
) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::BadInput(format!(
            "the output {} exists and is not a directory (--format frames writes a directory)",
            dir.display()
        )));
    }
    if dir.is_dir() {
        for (name, _) in files {
            refuse_overwrite(&dir.join(name), inputs)?;
        }
        let mut temps: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
        for (name, text) in files {
            let tmp = temp_name(dir, name);
            if let Err(e) = write_temp(&tmp, &mut |w| w.write_all(text.as_bytes())) {
                let _ = fs::remove_file(&tmp);
                for (t, _) in &temps {
                    let _ = fs::remove_file(t);
                }
                return Err(Failure::Other(format!(
                    "cannot write {}: {}",
                    dir.join(name).display(),
                    io_reason(&e)
                )));
            }
            temps.push((tmp, dir.join(name)));
        }
        for (k, (tmp, dest)) in temps.iter().enumerate() {
            if let Err(e) = fs::rename(tmp, dest) {
                for (t, _) in &temps[k..] {
                    let _ = fs::remove_file(t);
                }
                return Err(Failure::Other(format!(
                    "cannot write {}: {}",
                    dest.display(),
                    io_reason(&e)
                )));
            }
        }
        return Ok(());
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
        Failure::Other(format!("cannot write {}: {}", dir.display(), io_reason(&e)))
    })
}
