//! `morph` draws in the inputs' own paints and frame: path data unchanged from the build
//! before (on the bundled examples), line icons as strokes with their widths and caps,
//! `currentColor` kept, colours interpolated, `--style preview` in the preview look, paint
//! servers noted and bad stroke widths refused.

mod common;

use std::path::Path;

use common::*;

/// FNV-1a, 64 bits.
fn fnv(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The value of attribute `name` in the attribute text `attrs` of one tag.
fn attr<'a>(attrs: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let k = attrs.find(&key)? + key.len();
    let len = attrs[k..].find('"')?;
    Some(&attrs[k..k + len])
}

/// The tags `<name ...>` of `svg`, each as its attribute text.
fn tags<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
    let open = format!("<{name} ");
    svg.match_indices(&open)
        .map(|(i, _)| {
            let rest = &svg[i + open.len() - 1..];
            &rest[..rest.find('>').unwrap_or(rest.len())]
        })
        .collect()
}

/// The path data of an SVG: every path's `d` and every `<animate>` of `d`'s values, in
/// document order, one a line.
fn path_data(svg: &str) -> String {
    let mut parts: Vec<(usize, &str)> = Vec::new();
    for (i, _) in svg.match_indices('<') {
        let rest = &svg[i..];
        let tag = &rest[..rest.find('>').unwrap_or(rest.len())];
        if tag.starts_with("<path ") {
            if let Some(d) = attr(tag, "d") {
                parts.push((i, d));
            }
        } else if tag.starts_with("<animate ") && attr(tag, "attributeName") == Some("d") {
            parts.push((i, attr(tag, "values").unwrap()));
        }
    }
    parts.iter().map(|p| p.1).collect::<Vec<_>>().join("\n")
}

/// The frame data of an HTML preview.
fn html_frames(html: &str) -> serde_json::Value {
    let data = html
        .split("<script type=\"application/json\" id=\"frames\">")
        .nth(1)
        .unwrap()
        .split("</script>")
        .next()
        .unwrap();
    serde_json::from_str(data).unwrap()
}

fn morph(src: &Path, tgt: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "morph".as_ref(),
        src.as_os_str(),
        tgt.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ];
    args.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    run(args)
}

/// The path data of every output is byte-identical to the build before the outputs took the
/// inputs' paints and frame (recorded in tests/data): only paint and frame attributes moved.
#[test]
fn path_data_is_the_build_befores() {
    let table = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/path-data-7cc0fb2.txt"),
    )
    .unwrap();
    let rows: Vec<Vec<&str>> = table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(' ').collect())
        .collect();
    assert!(rows.len() > 200, "{} rows", rows.len());
    // Every frames and html row, and a third of the svg ones (the whole table takes a
    // minute in a debug build; every row was compared once when it was recorded).
    let rows: Vec<Vec<&str>> = rows
        .into_iter()
        .enumerate()
        .filter(|(k, r)| r[2] != "svg" || k % 3 == 0)
        .map(|(_, r)| r)
        .collect();
    let dir = TempDir::new("path-data");
    let check = |k: usize, row: &Vec<&str>| {
        let (a, b, format, expected) = (row[0], row[1], row[2], row[3]);
        let out = dir.path(&format!("{k}-{a}-{b}.{format}"));
        ok(&morph(
            &example(&format!("{a}.svg")),
            &example(&format!("{b}.svg")),
            &out,
            // The build before had no pose term: its frames are `--pose free`'s.
            &["--format", format, "--frames", "12", "--pose", "free"],
        ));
        let data = match format {
            "svg" => path_data(&std::fs::read_to_string(&out).unwrap()),
            "frames" => {
                let mut names: Vec<_> = std::fs::read_dir(&out)
                    .unwrap()
                    .map(|e| e.unwrap().path())
                    .collect();
                names.sort();
                names
                    .iter()
                    .map(|p| path_data(&std::fs::read_to_string(p).unwrap()))
                    .collect::<Vec<_>>()
                    .join("\n")
            }
            _ => html_frames(&std::fs::read_to_string(&out).unwrap())["frames"]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f["d"].as_str().unwrap().to_owned())
                .collect::<Vec<_>>()
                .join("\n"),
        };
        assert_eq!(
            format!("{:016x}", fnv(&data)),
            expected,
            "{a} into {b} as {format}: the path data moved"
        );
    };
    // Two threads: the runs are independent.
    std::thread::scope(|s| {
        let (even, odd): (Vec<_>, Vec<_>) = rows.iter().enumerate().partition(|(k, _)| k % 2 == 0);
        let check = &check;
        s.spawn(move || even.iter().for_each(|(k, r)| check(*k, r)));
        odd.iter().for_each(|(k, r)| check(*k, r));
    });
}

const LINE_A: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24"
  fill="none" stroke="currentColor" stroke-width="2" stroke-linecap="round" stroke-linejoin="round">
  <path d="M4 4L20 4L20 20"/>
  <path d="M8 14v.5"/>
</svg>"#;

const LINE_B: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24"
  fill="none" stroke="currentColor" stroke-width="2" stroke-linecap="round" stroke-linejoin="round">
  <path d="M4 20C4 10 10 4 20 4"/>
  <path d="M16 14v.5"/>
</svg>"#;

/// A line icon stays a line icon: strokes of width 2 with round caps and joins in
/// `currentColor`, unfilled, in the icons' own frame; its dot (`v.5`) is a path of its own.
#[test]
fn line_icons_stay_strokes_in_their_frame() {
    let dir = TempDir::new("line-icons");
    let (a, b) = (dir.write("a.svg", LINE_A), dir.write("b.svg", LINE_B));
    let out = dir.path("out.svg");
    ok(&morph(&a, &b, &out, &["--frames", "5"]));
    let svg = std::fs::read_to_string(&out).unwrap();
    let root = tags(&svg, "svg")[0];
    assert_eq!(attr(root, "viewBox"), Some("0 0 24 24"), "{root}");
    assert_eq!(
        (attr(root, "width"), attr(root, "height")),
        (Some("24"), Some("24"))
    );
    let paths = tags(&svg, "path");
    assert_eq!(paths.len(), 2, "{svg}");
    for p in &paths {
        assert_eq!(attr(p, "fill"), Some("none"), "{p}");
        assert_eq!(attr(p, "stroke"), Some("currentColor"), "{p}");
        assert_eq!(attr(p, "stroke-width"), Some("2"), "{p}");
        assert_eq!(attr(p, "stroke-linecap"), Some("round"), "{p}");
        assert_eq!(attr(p, "stroke-linejoin"), Some("round"), "{p}");
        // Open as drawn: no `z`.
        assert!(!attr(p, "d").unwrap().contains(['z', 'Z']), "{p}");
    }
    // Nothing in the paint moves: no <animate> but the path data's.
    for a in tags(&svg, "animate") {
        assert_eq!(attr(a, "attributeName"), Some("d"), "{a}");
    }
    // The dot is a dot all the way: a short stroke whose length stays about 0.5.
    let dot = attr(paths[1], "d").unwrap();
    assert_eq!(dot, "M8 14l0 .5", "{svg}");
    let values = attr(tags(&svg, "animate")[1], "values").unwrap();
    for d in values.split(';') {
        let (x, y) = d[1..].split_once('l').unwrap().1.split_once(' ').unwrap();
        let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
        assert!((x.hypot(y) - 0.5).abs() < 0.05, "{d}");
    }
    // The HTML preview draws the same paths, and moves each through its frames.
    let page = dir.path("page.html");
    ok(&morph(
        &a,
        &b,
        &page,
        &["--frames", "5", "--format", "html"],
    ));
    let html = std::fs::read_to_string(&page).unwrap();
    assert_eq!(tags(&html, "path").len(), 2);
    let v = html_frames(&html);
    assert_eq!(v["frames"][4]["d"].as_array().unwrap().len(), 2);
    assert_eq!(v["frames"][0]["d"][1], "M8 14l0 .5");
    // The preview look, as before this work: a dark hairline.
    let preview = dir.path("preview.svg");
    ok(&morph(
        &a,
        &b,
        &preview,
        &["--frames", "5", "--style", "preview"],
    ));
    let svg = std::fs::read_to_string(&preview).unwrap();
    let paths = tags(&svg, "path");
    assert_eq!(paths.len(), 1);
    assert_eq!(attr(paths[0], "stroke"), Some("#1d3557"));
    assert_eq!(attr(paths[0], "fill"), Some("none"));
    assert_eq!(attr(paths[0], "stroke-linejoin"), Some("round"));
}

/// Fill colours move from the source's to the target's (here in the frame files); a
/// second element of the target, which appears, takes its own paint; each input's frame is
/// the union of the two view boxes.
#[test]
fn colours_are_interpolated_and_appearing_parts_take_the_targets() {
    let dir = TempDir::new("colours");
    let a = dir.write(
        "a.svg",
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
        <rect x="10" y="10" width="80" height="80" fill="#000000"/></svg>"##,
    );
    let b = dir.write(
        "b.svg",
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 120 100">
        <circle cx="50" cy="50" r="40" fill="#c80064" fill-opacity="0.5"/>
        <path d="M100 10L110 30" fill="none" stroke="#0000ff" stroke-width="3" stroke-dasharray="2 1"/></svg>"##,
    );
    let out = dir.path("frames");
    ok(&morph(
        &a,
        &b,
        &out,
        &["--frames", "3", "--format", "frames"],
    ));
    let frame = |k: usize| std::fs::read_to_string(out.join(format!("frame-00{k}.svg"))).unwrap();
    for k in 0..3 {
        let svg = frame(k);
        let root = tags(&svg, "svg")[0];
        assert_eq!(attr(root, "viewBox"), Some("0 0 120 100"), "{root}");
        assert_eq!(
            (attr(root, "width"), attr(root, "height")),
            (Some("400"), Some("333"))
        );
    }
    let paths = |k: usize| {
        let svg = frame(k);
        tags(&svg, "path")
            .iter()
            .map(|p| (*p).to_owned())
            .collect::<Vec<_>>()
    };
    let (first, middle, last) = (paths(0), paths(1), paths(2));
    assert_eq!(first.len(), 2);
    assert_eq!(attr(&first[0], "fill"), Some("#000000"));
    assert_eq!(attr(&first[0], "fill-opacity"), None);
    assert_eq!(attr(&middle[0], "fill"), Some("#640032"));
    assert_eq!(attr(&middle[0], "fill-opacity"), Some("0.75"));
    assert_eq!(attr(&last[0], "fill"), Some("#c80064"));
    assert_eq!(attr(&last[0], "fill-opacity"), Some("0.5"));
    // The line appears: the target's stroke throughout, fading in.
    for (p, o) in [
        (&first[1], Some("0")),
        (&middle[1], Some("0.5")),
        (&last[1], None),
    ] {
        assert_eq!(attr(p, "fill"), Some("none"), "{p}");
        assert_eq!(attr(p, "stroke"), Some("#0000ff"), "{p}");
        assert_eq!(attr(p, "stroke-width"), Some("3"), "{p}");
        assert_eq!(attr(p, "stroke-dasharray"), Some("2 1"), "{p}");
        assert_eq!(attr(p, "stroke-opacity"), o, "{p}");
    }
}

/// A gradient falls back to the preview colour with a note naming the element; a negative
/// or non-finite stroke width is an error naming it, and no output is written.
#[test]
fn paint_servers_are_noted_and_bad_widths_refused() {
    let dir = TempDir::new("paint-bad");
    let grad = dir.write(
        "grad.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
        <defs><linearGradient id="g"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/></linearGradient></defs>
        <rect id="box" width="10" height="10" fill="url(#g)"/></svg>"#,
    );
    let plain = dir.write(
        "plain.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><circle cx="5" cy="5" r="4"/></svg>"#,
    );
    let out = dir.path("out.svg");
    let o = morph(&grad, &plain, &out, &["--frames", "2"]);
    let err = stderr(&o);
    ok(&o);
    assert!(
        err.contains("grad.svg: <rect id=\"box\"> (element 5): fill url(#g) is a gradient"),
        "{err}"
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("values=\"#4f7cc9;#000000;#4f7cc9\""), "{svg}");
    for (k, width) in ["-1", "NaN", "inf"].iter().enumerate() {
        let bad = dir.write(
            &format!("bad{k}.svg"),
            &format!(
                r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><g><path stroke="red" style="stroke-width: {width}" d="M1 1L9 9"/></g></svg>"#
            ),
        );
        let out = dir.path(&format!("bad{k}-out.svg"));
        let o = morph(&bad, &plain, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(&format!(
                "<path> (element 2) has stroke-width \"{width}\": a stroke width must be a finite number, 0 or more"
            )),
            "{err}"
        );
        assert!(!out.exists());
    }
}

/// The Lottie output strokes what is stroked: a Lottie stroke of the input's width, round
/// caps and joins, no fill.
#[test]
fn lottie_strokes_line_icons() {
    let dir = TempDir::new("lottie-line");
    let (a, b) = (dir.write("a.svg", LINE_A), dir.write("b.svg", LINE_B));
    let out = dir.path("out.json");
    ok(&morph(
        &a,
        &b,
        &out,
        &["--frames", "3", "--format", "lottie"],
    ));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // The icons' frame, 24 units scaled to 512 pixels (Lottie's size for small drawings).
    assert_eq!(
        (v["w"].as_f64(), v["h"].as_f64()),
        (Some(512.0), Some(512.0))
    );
    let groups = v["layers"][0]["shapes"][0]["it"].as_array().unwrap();
    // Two paths and the transform.
    assert_eq!(groups.len(), 3);
    for g in &groups[..2] {
        let items = g["it"].as_array().unwrap();
        let kinds: Vec<&str> = items.iter().map(|i| i["ty"].as_str().unwrap()).collect();
        assert_eq!(kinds, ["sh", "st", "tr"]);
        let st = &items[1];
        assert_eq!(st["w"]["k"], 2.0);
        assert_eq!(st["lc"], 2);
        assert_eq!(st["lj"], 2);
        assert_eq!(st["c"]["k"], serde_json::json!([0, 0, 0, 1]));
    }
}

/// Point lists have no frame of their own: the frames' bounding box with a margin, as
/// before, in the preview look.
#[test]
fn point_lists_keep_the_bounding_box() {
    let dir = TempDir::new("point-lists");
    let a = dir.write("a.json", "[[0, 0], [10, 0], [10, 10], [0, 10]]");
    let b = dir.write("b.json", "[[0, 0], [10, 0], [5, 10]]");
    let out = dir.path("out.svg");
    ok(&morph(&a, &b, &out, &["--frames", "3"]));
    let svg = std::fs::read_to_string(&out).unwrap();
    let root = tags(&svg, "svg")[0];
    // The frames reach a little past the inputs (the triangle turns as it comes), and the
    // box has a margin of 5% on every side: it starts before 0, its larger side 400 pixels.
    let vb: Vec<f64> = attr(root, "viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(
        vb[0] < -0.5 && vb[1] < -0.5 && vb[2] > 11.0 && vb[3] > 11.0,
        "{root}"
    );
    assert!(
        attr(root, "width") == Some("400") || attr(root, "height") == Some("400"),
        "{root}"
    );
    let paths = tags(&svg, "path");
    assert_eq!(paths.len(), 1);
    assert_eq!(attr(paths[0], "fill"), Some("#4f7cc9"));
}
