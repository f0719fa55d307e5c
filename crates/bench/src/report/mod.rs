//! Reports: markdown tables and SVG plots, written to the `--out` folder.

pub mod plot;

use crate::experiments::{Args, Res};

/// Writes a report `name` into the `--out` folder and says so on standard error.
///
/// # Errors
/// When the file cannot be written.
pub fn write(args: &Args, name: &str, text: &str) -> Res<()> {
    let p = args.out.join(name);
    std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    eprintln!("wrote {}", p.display());
    Ok(())
}
