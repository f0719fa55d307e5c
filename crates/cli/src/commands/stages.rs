//! `shapemorph stages`: the stage types a spec can name.

use shapemorph::Pipeline;

use crate::schema::to_json;
use crate::Failure;

/// Lists the stage types, sorted by kind and tag, as text or JSON.
pub(super) fn run(json: bool) -> Result<(), Failure> {
    // Name both bundled pipelines so that every bundled stage crate is linked in.
    let _ = std::hint::black_box(shapemorph::flubber_pipeline as fn() -> Pipeline);
    let _ = std::hint::black_box(shapemorph::default_pipeline as fn() -> Pipeline);
    let stages = shapemorph::stage::stages();
    if json {
        print!("{}", to_json(&stages)?);
        return Ok(());
    }
    let width = stages.iter().map(|s| s.tag.len()).max().unwrap_or(0);
    for s in &stages {
        println!("{:<12} {:<width$}  {}", s.kind.section(), s.tag, s.summary);
    }
    Ok(())
}
