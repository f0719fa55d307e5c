//! The outputs drawn for real: headless Chromium renders each input and the morph's first
//! (and last) keyframe at 96 pixels and the pixels are compared, for a line icon and a stroke
//! into an outline (Lucide), a filled icon and shapes with holes (Font Awesome), from the npm
//! registry (versions pinned
//! in `tests/icons/package-lock.json`, installed by `.ci/run`). Skipped, with a message,
//! where Chromium or the icons are not installed.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// Where `npm ci --prefix crates/cli/tests/icons` puts the icons.
fn icons() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/icons/node_modules")
}

fn lucide(name: &str) -> PathBuf {
    icons().join(format!("lucide-static/icons/{name}.svg"))
}

fn fontawesome(style: &str, name: &str) -> PathBuf {
    icons().join(format!(
        "@fortawesome/fontawesome-free/svgs/{style}/{name}.svg"
    ))
}

fn installed() -> bool {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: chromium not installed ({CHROMIUM} is absent)");
        return false;
    }
    if !lucide("cat").exists() || !fontawesome("solid", "cat").exists() {
        println!(
            "skipped: the icons are not installed ({} is absent; `npm ci --prefix crates/cli/tests/icons` installs them)",
            icons().display()
        );
        return false;
    }
    true
}

/// The value of attribute `name` in the attribute text `tag`.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let k = tag.find(&key)? + key.len();
    Some(&tag[k..k + tag[k..].find('"')?])
}

/// `svg` with its root element shown 96 pixels square in `view_box` (its own when `None`):
/// the root's width, height and view box replaced.
fn at_96(svg: &str, view_box: Option<&str>) -> String {
    let start = svg.find("<svg").expect("an <svg> root");
    let end = start + svg[start..].find('>').unwrap();
    let root = &svg[start..end];
    let own = attr(&root.replace(['\n', '\t'], " "), "viewBox").map(str::to_owned);
    let vb = view_box.map(str::to_owned).or(own).expect("a view box");
    let mut kept = String::from("<svg");
    let flat = root[4..].replace(['\n', '\t'], " ");
    // Attributes are `name="value"` pairs; keep all but the three replaced.
    let mut rest = flat.trim();
    while let Some(eq) = rest.find("=\"") {
        let name = rest[..eq].trim();
        let close = eq + 2 + rest[eq + 2..].find('"').unwrap();
        if !matches!(name, "width" | "height" | "viewBox") {
            kept.push(' ');
            kept.push_str(&rest[..=close].trim_start().replace('\n', " "));
        }
        rest = rest[close + 1..].trim_start();
    }
    kept.push_str(&format!(" width=\"96\" height=\"96\" viewBox=\"{vb}\""));
    format!("{kept}{}", &svg[end..])
}

/// For each pair of SVG texts, the number of pixels (of 96 x 96, drawn on white) whose colour
/// differs by more than a quarter of the range in some channel, as headless Chromium draws
/// them.
fn pixel_differences(dir: &TempDir, pairs: &[(String, String)]) -> Vec<usize> {
    let texts: Vec<[String; 2]> = pairs.iter().map(|(a, b)| [a.clone(), b.clone()]).collect();
    let page = dir.path("pixels.html");
    let html = format!(
        r#"<!doctype html><html><body><pre id="out"></pre><script>
const pairs = {pairs};
async function pixels(text) {{
  const url = URL.createObjectURL(new Blob([text], {{type: 'image/svg+xml'}}));
  const img = new Image();
  img.src = url;
  await img.decode();
  const c = document.createElement('canvas');
  c.width = 96; c.height = 96;
  const g = c.getContext('2d');
  g.fillStyle = '#fff';
  g.fillRect(0, 0, 96, 96);
  g.drawImage(img, 0, 0, 96, 96);
  return g.getImageData(0, 0, 96, 96).data;
}}
(async () => {{
  const counts = [];
  for (const [a, b] of pairs) {{
    try {{
      const [p, q] = [await pixels(a), await pixels(b)];
      let n = 0;
      for (let i = 0; i < p.length; i += 4) {{
        const d = Math.max(Math.abs(p[i] - q[i]), Math.abs(p[i + 1] - q[i + 1]), Math.abs(p[i + 2] - q[i + 2]));
        if (d > 64) n++;
      }}
      counts.push(n);
    }} catch (e) {{
      counts.push(-1);
    }}
  }}
  const out = document.getElementById('out');
  out.id = 'result';
  out.textContent = JSON.stringify(counts);
}})();
</script></body></html>"#,
        pairs = serde_json::to_string(&texts).unwrap(),
    );
    std::fs::write(&page, html).unwrap();
    let dom = dump_dom_after(&page, "", &dir.path("profile"), Some(20000));
    let text = dom
        .split("<pre id=\"result\">")
        .nth(1)
        .unwrap_or_else(|| panic!("the comparison did not finish: {dom}"))
        .split("</pre>")
        .next()
        .unwrap();
    let counts: Vec<i64> = serde_json::from_str(text).unwrap();
    assert!(
        counts.iter().all(|&c| c >= 0),
        "Chromium could not draw an image: {counts:?}"
    );
    counts.into_iter().map(|c| c as usize).collect()
}

/// The first and last frames of `src` into `tgt` (as `--format frames` writes them), each
/// with the input it should look like, all at 96 pixels in the output's frame.
fn ends(dir: &TempDir, tag: &str, src: &Path, tgt: &Path) -> Vec<(String, String)> {
    let out = dir.path(&format!("frames-{tag}"));
    ok(&run([
        "morph".as_ref(),
        src.as_os_str(),
        tgt.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
        "--format".as_ref(),
        "frames".as_ref(),
        "--frames".as_ref(),
        "5".as_ref(),
    ]));
    let read = |p: &Path| std::fs::read_to_string(p).unwrap();
    let (first, last) = (
        read(&out.join("frame-000.svg")),
        read(&out.join("frame-004.svg")),
    );
    let start = first.find("<svg").unwrap();
    let root = &first[start..start + first[start..].find('>').unwrap()];
    let vb = attr(root, "viewBox").unwrap().to_owned();
    vec![
        (at_96(&read(src), Some(&vb)), at_96(&first, None)),
        (at_96(&read(tgt), Some(&vb)), at_96(&last, None)),
    ]
}

/// At most 1% of the 9216 pixels.
const WITHIN: usize = 92;

#[test]
fn first_and_last_keyframes_look_like_the_inputs() {
    if !installed() {
        return;
    }
    let dir = TempDir::new("pixels");
    let cases = [
        // A line icon: strokes of width 2, round caps, dots (the eyes).
        ("line", lucide("cat"), lucide("dog")),
        // A stroke into an outline: the star cut open where the matcher says.
        ("open-closed", lucide("heart"), lucide("star")),
        // Filled icons of one frame.
        (
            "filled",
            fontawesome("solid", "cat"),
            fontawesome("solid", "dog"),
        ),
        // Shapes with holes, in the union of two frames (512 and 448 wide).
        (
            "holes",
            fontawesome("regular", "face-smile"),
            fontawesome("regular", "square"),
        ),
    ];
    let mut pairs = Vec::new();
    for (tag, a, b) in &cases {
        pairs.extend(ends(&dir, tag, a, b));
    }
    let counts = pixel_differences(&dir, &pairs);
    // The comparison sees differences: an input against the other end differs widely.
    let (cat, dog) = (&pairs[0].0, &pairs[1].0);
    let control = pixel_differences(&dir, &[(cat.clone(), dog.clone())]);
    assert!(control[0] > 5 * WITHIN, "{control:?}");
    println!("pixels differing at the ends: {counts:?} (the two inputs: {control:?})");
    for (k, n) in counts.iter().enumerate() {
        let (tag, ..) = &cases[k / 2];
        let end = if k % 2 == 0 {
            "source and first"
        } else {
            "target and last"
        };
        assert!(
            *n <= WITHIN,
            "{tag}: {end} frame differ in {n} of 9216 pixels (counts {counts:?})"
        );
    }
}

/// The goal of the issue, measured (under a minute): random pairs of Lucide and Font
/// Awesome icons, as a user would try them; every pair morphs and its ends are within 1% of
/// the pixels of the inputs. Run with `cargo test -p shapemorph-cli --test pixels --
/// --ignored --nocapture`.
#[test]
#[ignore = "a measurement, under a minute"]
fn random_icon_pairs() {
    if !installed() {
        return;
    }
    let list = |dir: PathBuf| {
        let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "svg"))
            .collect();
        v.sort();
        v
    };
    let lucide_icons = list(icons().join("lucide-static/icons"));
    let fa_icons = list(icons().join("@fortawesome/fontawesome-free/svgs/solid"));
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = |n: usize| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % n as u64) as usize
    };
    let mut picks: Vec<(PathBuf, PathBuf)> = Vec::new();
    for _ in 0..60 {
        let (a, b) = (next(lucide_icons.len()), next(lucide_icons.len()));
        picks.push((lucide_icons[a].clone(), lucide_icons[b].clone()));
    }
    for _ in 0..30 {
        let (a, b) = (next(fa_icons.len()), next(fa_icons.len()));
        picks.push((fa_icons[a].clone(), fa_icons[b].clone()));
    }
    let dir = TempDir::new("pixels-random");
    let mut pairs = Vec::new();
    let mut names = Vec::new();
    let mut refused = Vec::new();
    for (k, (a, b)) in picks.iter().enumerate() {
        let out = dir.path(&format!("probe-{k}.svg"));
        let o = run([
            "morph".as_ref(),
            a.as_os_str(),
            b.as_os_str(),
            "-o".as_ref(),
            out.as_os_str(),
            "--frames".as_ref(),
            "2".as_ref(),
        ]);
        let name = format!(
            "{} -> {}",
            a.file_stem().unwrap().to_string_lossy(),
            b.file_stem().unwrap().to_string_lossy()
        );
        if !o.status.success() {
            refused.push(format!("{name}: {}", stderr(&o).trim()));
            continue;
        }
        pairs.extend(ends(&dir, &k.to_string(), a, b));
        names.push(name);
    }
    let counts = pixel_differences(&dir, &pairs);
    let mut over = Vec::new();
    for (k, n) in counts.iter().enumerate() {
        if *n > WITHIN {
            over.push(format!(
                "{} ({}): {n} pixels",
                names[k / 2],
                if k % 2 == 0 { "first" } else { "last" }
            ));
        }
    }
    println!(
        "{} of {} pairs morphed; {} of {} ends within 1% of the pixels",
        names.len(),
        picks.len(),
        counts.len() - over.len(),
        counts.len()
    );
    println!("refused:\n  {}", refused.join("\n  "));
    println!("over 1%:\n  {}", over.join("\n  "));
}
