//! Reading inputs and writing outputs: every output goes to a temporary file in the same
//! directory first and is renamed into place (shapemorph-svg's [`shapemorph_svg::write_atomic`]),
//! so a failure leaves nothing behind; `-` is standard input or output.

use std::fs;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use shapemorph::Shape;
use shapemorph_svg::{read_shape, Input, InputKind, Rendered, WriteError};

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
    shapemorph_svg::refuse_overwrite(out, inputs).map_err(failure)
}

/// A write error as the command reports it: the paths' fault is bad input.
fn failure(e: WriteError) -> Failure {
    match e {
        WriteError::NotADirectory(_) => {
            Failure::BadInput(format!("{e} (--format frames writes a directory)"))
        }
        WriteError::Io { path, source } => Failure::Other(format!(
            "cannot write {}: {}",
            path.display(),
            io_reason(&source)
        )),
        e => Failure::BadInput(e.to_string()),
    }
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
    shapemorph_svg::write_atomic_with(path, write).map_err(failure)
}

/// A rendered morph written to `out` (standard output for `-`, not for frames): see
/// [`shapemorph_svg::Rendered::write`].
pub fn write_rendered(out: &Path, rendered: &Rendered, inputs: &[&Path]) -> Result<(), Failure> {
    match rendered {
        Rendered::File(text) => write_atomic(out, text.as_bytes()),
        Rendered::Dir(_) => rendered.write(out, inputs).map_err(failure),
    }
}
