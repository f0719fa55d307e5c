//! What an embedder does: a partial pipeline spec inside its own TOML configuration, a stage
//! of its own, SVG icons read and morphed one source against many targets on 4 threads, the
//! spec saved back as written, errors reported with anyhow. Run by .ci/run with -D warnings
//! (its argument: the repository's `examples/shapes`).

use anyhow::Context as _;
use serde::{Deserialize, Serialize};
use shapemorph::stage::{unlisted_stages, Feature, FeatureDetector, FeatureKind, SampledContour};
use shapemorph::*;

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct EveryNth {
    step: usize,
}

shapemorph::stage::register_stage!(Detector, "embedder/every-nth", "every step-th sample");

#[typetag::serde(name = "embedder/every-nth")]
impl FeatureDetector for EveryNth {
    fn validate(&self) -> Result<(), SpecError> {
        if self.step == 0 {
            return Err(SpecError::new("step", "must be at least 1"));
        }
        Ok(())
    }

    fn detect(&self, c: &SampledContour) -> Result<Vec<Feature>, Error> {
        let n = c.len();
        let mut idx: Vec<usize> = (0..n).step_by(self.step).collect();
        if !c.is_closed() && idx.last() != Some(&(n - 1)) {
            idx.push(n - 1);
        }
        let virt = |index| Feature { index, kind: FeatureKind::Virtual, strength: 0.0 };
        Ok(idx.into_iter().map(virt).collect())
    }
}

#[derive(Deserialize)]
struct Config {
    frames: usize,
    pipeline: Pipeline,
}

const CONFIG: &str = "frames = 5\n\n[pipeline.sampling]\nsamples = 400\n\n[pipeline.contours]\nplacement = \"independent\"\n";

fn main() -> anyhow::Result<()> {
    let dir = std::env::args().nth(1).context("usage: shapemorph-embedder EXAMPLES/SHAPES")?;
    let config: Config = toml::from_str(CONFIG)?;
    // The spec saved back is what the configuration set.
    let saved = config.pipeline.to_minimal_toml()?;
    assert_eq!(saved, "[sampling]\nsamples = 400\n\n[contours]\nplacement = \"independent\"\n");
    assert_eq!(Pipeline::from_toml(&saved)?, config.pipeline);

    let read = |name: &str| -> anyhow::Result<Shape> {
        let path = format!("{dir}/{name}.svg");
        let bytes = std::fs::read(&path).with_context(|| path.clone())?;
        Ok(svg::read_svg(&bytes)?.shape()?)
    };
    let source = config.pipeline.analyze_shape(&read("cat")?)?;
    let names = ["dog", "horse", "hand-open", "letter-L", "letter-V", "ring", "digit-8", "keyhole"];
    let targets = names.iter().map(|n| read(n)).collect::<anyhow::Result<Vec<_>>>()?;
    let counts: Vec<usize> = std::thread::scope(|s| {
        let chunks: Vec<_> = targets
            .chunks(targets.len().div_ceil(4))
            .map(|chunk| {
                let (p, source) = (&config.pipeline, &source);
                s.spawn(move || {
                    chunk
                        .iter()
                        .map(|t| {
                            let m = p.morph_shape_analyses(source, &p.analyze_shape(t)?)?;
                            Ok(m.frame(0.5).len())
                        })
                        .collect::<Result<Vec<usize>, Error>>()
                })
            })
            .collect();
        chunks.into_iter().flat_map(|h| h.join().expect("no panic").expect("morphs")).collect()
    });
    assert_eq!(counts.len(), names.len());

    // The stage of its own, named from a spec.
    let own = Pipeline::from_toml("[detector]\ntype = \"embedder/every-nth\"\nstep = 16\n")?;
    let cat = read("cat")?;
    let m = own.morph_shapes(&cat, &cat)?;
    assert!(m.frame(1.0).len() == cat.len());
    assert!(unlisted_stages().is_empty());

    // Errors print once through anyhow.
    let bad = Pipeline::from_toml("[contours]\npairs = \"0=70\"\n")?;
    let report = format!("{:#}", anyhow::Error::new(bad.morph_shapes(&cat, &cat).unwrap_err()));
    assert_eq!(report.matches("target contour 70").count(), 1, "{report}");

    // The standard `core` is not hidden by the glob import.
    let (mut a, mut b) = (config.frames, 0);
    core::mem::swap(&mut a, &mut b);
    println!("embedder: {} targets morphed, spec saved as {} bytes", counts.len(), saved.len());
    Ok(())
}
