//! Reading SVG and point lists: basic shapes, transforms, view boxes, subpaths, errors.

use shapemorph::kurbo::{Point, Shape as _};
use shapemorph_svg::{read_point_list, read_shape, read_svg, sniff, InputError, InputKind};

fn svg(body: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"200\" height=\"200\">{body}</svg>")
}

fn bbox(body: &str) -> (f64, f64, f64, f64) {
    let s = read_svg(svg(body).as_bytes()).unwrap();
    let r = s.path().bounding_box();
    (r.x0, r.y0, r.x1, r.y1)
}

fn close(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64), tol: f64) -> bool {
    (a.0 - b.0).abs() <= tol
        && (a.1 - b.1).abs() <= tol
        && (a.2 - b.2).abs() <= tol
        && (a.3 - b.3).abs() <= tol
}

#[test]
fn basic_shapes_become_closed_outlines() {
    let cases = [
        (
            "<rect x=\"10\" y=\"20\" width=\"30\" height=\"40\"/>",
            (10.0, 20.0, 40.0, 60.0),
            30.0 * 40.0,
        ),
        (
            "<circle cx=\"50\" cy=\"60\" r=\"10\"/>",
            (40.0, 50.0, 60.0, 70.0),
            std::f64::consts::PI * 100.0,
        ),
        (
            "<ellipse cx=\"50\" cy=\"60\" rx=\"20\" ry=\"10\"/>",
            (30.0, 50.0, 70.0, 70.0),
            std::f64::consts::PI * 200.0,
        ),
        (
            "<polygon points=\"0,0 10,0 10,10\"/>",
            (0.0, 0.0, 10.0, 10.0),
            50.0,
        ),
        // A filled polyline is filled as if closed.
        (
            "<polyline points=\"0,0 10,0 10,10\"/>",
            (0.0, 0.0, 10.0, 10.0),
            50.0,
        ),
        // An arc: a half disc of radius 10 above the chord from (0, 10) to (20, 10).
        (
            "<path d=\"M0 10 A10 10 0 0 1 20 10 Z\"/>",
            (0.0, 0.0, 20.0, 10.0),
            std::f64::consts::PI * 50.0,
        ),
    ];
    for (body, want, area) in cases {
        let s = read_svg(svg(body).as_bytes()).unwrap();
        assert!(s.closed, "{body}");
        assert!(close(bbox(body), want, 1e-3), "{body}: {:?}", bbox(body));
        // Circles and arcs are cubic approximations: area within 0.1%.
        assert!(
            (s.taken.area - area).abs() <= area * 1e-3,
            "{body}: area {}",
            s.taken.area
        );
        let c = s.contour().unwrap();
        assert!(c.is_closed());
    }
}

#[test]
fn stroked_polyline_is_open() {
    let s = read_svg(
        svg("<polyline fill=\"none\" stroke=\"black\" points=\"0,0 10,0 10,10\"/>").as_bytes(),
    )
    .unwrap();
    assert!(!s.closed);
    assert!((s.taken.length - 20.0).abs() < 1e-9);
    assert!(!s.contour().unwrap().is_closed());
}

#[test]
fn transforms_are_applied() {
    let b = bbox("<g transform=\"translate(100 50)\"><rect transform=\"scale(2)\" x=\"1\" y=\"2\" width=\"3\" height=\"4\"/></g>");
    assert!(close(b, (102.0, 54.0, 108.0, 62.0), 1e-9), "{b:?}");
    // A rotation by 90 degrees about the origin: (x, y) -> (-y, x).
    let b = bbox("<rect transform=\"rotate(90)\" x=\"10\" y=\"0\" width=\"20\" height=\"5\"/>");
    assert!(close(b, (-5.0, 10.0, 0.0, 30.0), 1e-4), "{b:?}");
}

#[test]
fn coordinates_stay_in_the_view_box_user_space() {
    // The view box is drawn at twice its size; the coordinates read back are the file's.
    let text = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"300\" viewBox=\"10 20 200 150\"><rect x=\"30\" y=\"40\" width=\"50\" height=\"60\"/></svg>";
    let s = read_svg(text.as_bytes()).unwrap();
    let r = s.path().bounding_box();
    assert!(
        close((r.x0, r.y0, r.x1, r.y1), (30.0, 40.0, 80.0, 100.0), 1e-4),
        "{r:?}"
    );
    // Non-uniform viewport with the default xMidYMid meet: still the file's coordinates.
    let text = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"500\" height=\"100\" viewBox=\"0 0 100 100\"><rect x=\"30\" y=\"40\" width=\"50\" height=\"60\"/></svg>";
    let r = read_svg(text.as_bytes()).unwrap().path().bounding_box();
    assert!(
        close((r.x0, r.y0, r.x1, r.y1), (30.0, 40.0, 80.0, 100.0), 1e-4),
        "{r:?}"
    );
    let text = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"500\" height=\"100\" viewBox=\"0 0 100 100\" preserveAspectRatio=\"none\"><rect x=\"30\" y=\"40\" width=\"50\" height=\"60\"/></svg>";
    let r = read_svg(text.as_bytes()).unwrap().path().bounding_box();
    assert!(
        close((r.x0, r.y0, r.x1, r.y1), (30.0, 40.0, 80.0, 100.0), 1e-4),
        "{r:?}"
    );
}

#[test]
fn decimals_come_back_as_written() {
    let s = read_svg(svg("<polygon points=\"0.1,0.2 10.3,0.2 10.3,7.7\"/>").as_bytes()).unwrap();
    let pts: Vec<Point> = s
        .path()
        .elements()
        .iter()
        .filter_map(|e| e.end_point())
        .collect();
    assert_eq!(pts[0], Point::new(0.1, 0.2));
    assert_eq!(pts[1], Point::new(10.3, 0.2));
    assert_eq!(pts[2], Point::new(10.3, 7.7));
}

#[test]
fn largest_closed_subpath_is_taken_and_the_rest_reported() {
    let body = "<path d=\"M0 0 H10 V10 H0 Z M20 0 H60 V40 H20 Z\"/><rect x=\"100\" y=\"100\" width=\"5\" height=\"5\"/><path fill=\"none\" stroke=\"black\" d=\"M0 100 L190 100\"/>";
    let s = read_svg(svg(body).as_bytes()).unwrap();
    assert_eq!(s.taken.index, 1);
    assert!((s.taken.area - 1600.0).abs() < 1e-9);
    assert_eq!(s.subpath_count(), 4);
    let left: Vec<usize> = s.left_out.iter().map(|l| l.index).collect();
    assert_eq!(left, vec![0, 2, 3]);
    let note = s.left_out_note().unwrap();
    assert_eq!(
        note,
        "left out 3 of 4 subpaths (#0 area 100 in <path> (element 1), #2 area 25 in <rect> (element 2), \
         #3 open, length 190 in <path> (element 3)); took #1 (closed, area 1600) in <path> (element 1)"
    );
    // A single subpath: nothing to say.
    assert_eq!(
        read_svg(svg("<rect width=\"1\" height=\"1\"/>").as_bytes())
            .unwrap()
            .left_out_note(),
        None
    );
}

#[test]
fn svg_without_a_shape_is_an_error() {
    for body in [
        "",
        "<text x=\"10\" y=\"10\">hello</text>",
        "<image href=\"data:image/png;base64,iVBORw0KGgo=\" width=\"10\" height=\"10\"/>",
        "<defs><rect width=\"10\" height=\"10\"/></defs>",
    ] {
        let e = read_svg(svg(body).as_bytes()).unwrap_err();
        assert_eq!(e, InputError::NoShape, "{body}");
        assert!(e.to_string().contains("no shape"), "{e}");
    }
}

#[test]
fn not_svg_is_an_error() {
    let e = read_svg(b"<html><body>hi</body>").unwrap_err();
    assert!(
        matches!(e, InputError::NotSvg(_) | InputError::NoShape),
        "{e:?}"
    );
    let e = read_svg(b"<svg").unwrap_err();
    assert!(matches!(e, InputError::NotSvg(_)), "{e:?}");
    assert!(e.to_string().starts_with("not a valid SVG file"), "{e}");
    let e = read_svg(&[0x3c, 0xff, 0xfe]).unwrap_err();
    assert_eq!(e, InputError::NotUtf8 { offset: 1 });
    assert_eq!(
        read_shape(b"hello", None, false).unwrap_err(),
        InputError::UnknownFormat
    );
}

#[test]
fn sniffing() {
    assert_eq!(sniff(b"  <svg/>"), Some(InputKind::Svg));
    assert_eq!(sniff(b"\n[[0,0]]"), Some(InputKind::PointList));
    assert_eq!(sniff(b"\xEF\xBB\xBF[[0,0]]"), Some(InputKind::PointList));
    assert_eq!(sniff(b"{}"), None);
    let s = read_shape(b"[[0,0],[4,0],[4,3]]", None, false).unwrap();
    assert!(s.closed);
    assert!((s.taken.area - 6.0).abs() < 1e-12);
    let s = read_shape(b"[[0,0],[4,0],[4,3]]", None, true).unwrap();
    assert!(!s.closed);
    assert!((s.taken.length - 7.0).abs() < 1e-12);
}

#[test]
fn point_lists() {
    let s = read_point_list(" [ [0, 0], [1.5, -2e1] ,[3,4] ] \n", true).unwrap();
    assert_eq!(
        s.points.as_deref().unwrap()[0],
        &[
            Point::new(0.0, 0.0),
            Point::new(1.5, -20.0),
            Point::new(3.0, 4.0)
        ]
    );
    let c = s.contour().unwrap();
    assert!(c.is_closed());
}

#[test]
fn point_list_errors_name_the_point() {
    let cases: [(&str, &str); 12] = [
        (
            "[[0, 0], [1, 0], [NaN, 1]]",
            "point 2: the x coordinate is `NaN`, not a finite number",
        ),
        (
            "[[0, 0], [1, Infinity], [0, 1]]",
            "point 1: the y coordinate is `Infinity`",
        ),
        (
            "[[0, 0], [1, -Infinity], [0, 1]]",
            "point 1: the y coordinate is `-Infinity`",
        ),
        (
            "[[0, 0], [1, 1e999], [0, 1]]",
            "point 1: the y coordinate is `1e999`",
        ),
        (
            "[[0, 0], [1, 0, 2], [0, 1]]",
            "point 1 (line 1, column 10): a point has 2 coordinates `[x, y]`, this one has 3",
        ),
        (
            "[[0, 0], [1], [0, 1]]",
            "point 1 (line 1, column 10): a point has 2 coordinates `[x, y]`, this one has 1",
        ),
        (
            "[[0, 0], {\"x\": 1}, [0, 1]]",
            "point 1 (line 1, column 10): expected a point `[x, y]`",
        ),
        (
            "[[0, 0],\n [1, \"a\"]]",
            "point 1 (line 2, column 6): expected a number for y",
        ),
        (
            "[[0, 0], [1, 2]",
            "point 1 (line 1, column 16): expected `,` or `]` after the point",
        ),
        (
            "{\"points\": []}",
            "point list (line 1, column 1): expected a JSON array",
        ),
        ("[[0, 0]] x", "unexpected text after the point list"),
        (
            "[[0, 0], [01, 2]]",
            "point 1 (line 1, column 11): `01` is not a number (for x)",
        ),
    ];
    for (text, want) in cases {
        let e = read_point_list(text, true).unwrap_err();
        assert!(
            e.to_string().contains(want),
            "{text}: got `{e}`, want `{want}`"
        );
    }
    assert!(matches!(
        read_point_list("[[0, 0], [1, 0], [nan, 1]]", true).unwrap_err(),
        InputError::NonFinite {
            point: 2,
            coordinate: "x",
            ..
        }
    ));
    // Empty and degenerate lists are contour errors.
    assert!(read_point_list("[]", true)
        .unwrap_err()
        .to_string()
        .contains("empty"));
    let two = read_point_list("[[0,0],[1,1]]", true).unwrap();
    assert!(two
        .contour()
        .unwrap_err()
        .to_string()
        .contains("at least 3 distinct points"));
}

#[test]
fn use_and_css_are_resolved() {
    // A `use` of a rect from `defs`, moved by x/y; the defs copy itself is not drawn.
    let b = bbox("<defs><rect id=\"r\" width=\"10\" height=\"20\"/></defs><use href=\"#r\" x=\"30\" y=\"40\"/>");
    assert!(close(b, (30.0, 40.0, 40.0, 60.0), 1e-9), "{b:?}");
    // CSS `display: none` hides the larger shape, so the smaller one is taken.
    let s = read_svg(
        svg("<style>.hidden { display: none }</style><rect class=\"hidden\" width=\"100\" height=\"100\"/><rect x=\"1\" y=\"2\" width=\"3\" height=\"4\"/>")
            .as_bytes(),
    )
    .unwrap();
    assert!((s.taken.area - 12.0).abs() < 1e-9);
    assert_eq!(s.subpath_count(), 1);
}

#[test]
fn sliced_view_box_maps_back_too() {
    let text = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"300\" height=\"100\" viewBox=\"0 0 100 100\" preserveAspectRatio=\"xMaxYMin slice\"><rect x=\"30\" y=\"40\" width=\"50\" height=\"60\"/></svg>";
    let r = read_svg(text.as_bytes()).unwrap().path().bounding_box();
    assert!(
        close((r.x0, r.y0, r.x1, r.y1), (30.0, 40.0, 80.0, 100.0), 1e-4),
        "{r:?}"
    );
}

#[test]
fn no_panic_on_garbled_input() {
    use shapemorph_fixtures::Lcg;
    let alphabet: Vec<char> = "[]0123456789.,-+eENaIinfty \n{}\"x".chars().collect();
    let mut rng = Lcg(7);
    for _ in 0..3000 {
        let len = rng.below(0, 40);
        let text: String = (0..len)
            .map(|_| alphabet[rng.below(0, alphabet.len())])
            .collect();
        match read_point_list(&text, true) {
            Ok(s) => assert!(s.points.unwrap().iter().flatten().all(|p| p.is_finite())),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    // Every prefix of a real SVG file reads or fails cleanly.
    let cat = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/shapes/cat.svg"
    ))
    .unwrap();
    for end in (0..cat.len()).step_by(23) {
        let _ = read_svg(&cat[..end]);
        let _ = read_shape(&cat[..end], None, false);
    }
    // And so does the point parser on every prefix of a valid list.
    let list = "[[0, 0], [10.5, -3e2], [4, 7]]";
    for end in 0..list.len() {
        assert!(
            read_point_list(&list[..end], true).is_err(),
            "{}",
            &list[..end]
        );
    }
}

/// Found by the `svg` fuzz target: an arc of radius 2.2e62 drawn the long way round made usvg
/// (through kurbo's arc to cubics) allocate 24 GB. Now refused before usvg sees it.
#[test]
fn fuzz_svg_giant_arc_is_refused() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 200"><path d="M 15 100 A 85 85 0 1 1 185 100 A 85 222222222222222222222222222222222222222222222222222222222222285 0 1 1 15 100 Z M 70 128 Q 108 156 140 118 Q 1120 14 70 128 Z"/></svg>"#;
    let e = shapemorph_svg::read_svg(svg.as_bytes()).unwrap_err();
    assert!(matches!(e, InputError::ArcTooLarge { .. }), "{e}");
    assert!(
        e.to_string()
            .starts_with("<path> (element 1) has an arc of radius 2.2"),
        "{e}"
    );
    // An ordinary arc still reads.
    let ok = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 15 100 A 85 85 0 1 1 185 100 A 85 85 0 1 1 15 100 Z"/></svg>"#;
    assert_eq!(
        shapemorph_svg::read_svg(ok.as_bytes())
            .unwrap()
            .subpaths
            .len(),
        1
    );
}

/// Found by the `svg` fuzz target: an arc of radii 10 and 14 whose end point is 7.8e36 away
/// (SVG scales the radii up to half the chord) ran usvg for minutes. Refused too.
#[test]
fn fuzz_svg_far_arc_end_is_refused() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 62 78 A 10 14 0 1 0 82 78 A 10 14 0 1 0 7777777777777777777777777777777777777762 78 Z"/></svg>"#;
    let e = shapemorph_svg::read_svg(svg.as_bytes()).unwrap_err();
    assert!(matches!(e, InputError::ArcTooLarge { .. }), "{e}");
    // Relative arcs add up from the current point.
    let rel = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 l 5e9 0 a 1 1 0 1 0 -3e9 0 z"/></svg>"#;
    assert!(shapemorph_svg::read_svg(rel.as_bytes()).is_err());
    let near = r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 l 50 0 a 1 1 0 1 0 -30 0 z"/></svg>"#;
    assert!(shapemorph_svg::read_svg(near.as_bytes()).is_ok());
}

#[test]
fn input_errors_are_std_errors_printed_once() {
    fn std_error<E: std::error::Error + Send + Sync + 'static>() {}
    std_error::<shapemorph_svg::InputError>();
    use std::error::Error as _;
    // The message holds the wrapped error's, so the chain ends there: a report that walks
    // it prints the contour's message once.
    let e = shapemorph_svg::InputError::from(shapemorph::ContourError::Empty);
    assert_eq!(e.to_string(), "not a usable contour: the shape is empty");
    assert!(e.source().is_none());
}

/// Every SVG error and note about a subpath names its element: by id, or by tag and index.
#[test]
fn svg_errors_and_notes_name_the_element() {
    // Path data that stops at NaN draws nothing: the error says so, not "no shape".
    let nan = svg(r#"<path id="blob" d="M0 0 L NaN 0 L 5 5 Z"/>"#);
    let e = read_svg(nan.as_bytes()).unwrap_err();
    assert!(
        matches!(e, shapemorph_svg::InputError::PathData { .. }),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.contains("<path id=\"blob\">") && text.contains("path data"),
        "{text}"
    );
    // A degenerate outline, the only one: named by its tag and index.
    let flat = svg(r#"<g><polygon points="0,0 5,0 0,0"/></g>"#);
    let e = read_svg(flat.as_bytes()).unwrap().shape().unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("<polygon> (element 2) (subpath 0) is not a usable contour: "),
        "{text}"
    );
    // A degenerate subpath left out beside a good one: the note names it.
    let two = svg(r#"<rect width="9" height="9"/><path id="speck" d="M20 20 L20 20 Z"/>"#);
    let input = read_svg(two.as_bytes()).unwrap();
    let note = input.dropped_note().unwrap();
    assert!(note.contains("#1 in <path id=\"speck\">: "), "{note}");
    assert_eq!(input.element(0), Some("<rect> (element 1)"));
    // An element of the file's own id pattern or none at all still reads the same shape.
    let plain = read_svg(svg(r#"<rect width="9" height="9"/>"#).as_bytes()).unwrap();
    assert!((plain.taken.area - 81.0).abs() < 1e-9);
}
