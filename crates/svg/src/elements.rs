//! The SVG elements a shape's subpaths come from, named for errors and notes: by `id` when the
//! element has one, else by its tag and its index among the document's elements.
//!
//! usvg keeps the `id` of every path it makes (basic shapes included) but not the tag or the
//! place of the element, so before usvg reads the document every shape element without an
//! `id` is given one of its own, by which its subpaths are traced back.

use std::collections::BTreeMap;

use shapemorph::kurbo;

/// Elements that draw an outline.
const SHAPES: [&str; 7] = [
    "path", "rect", "circle", "ellipse", "line", "polyline", "polygon",
];

/// The id given to the shape element of document index `k` that has none.
fn own_id(k: usize) -> String {
    format!("shapemorph-element-{k}")
}

/// What [`mark`] found in a document.
#[derive(Debug, Default)]
pub(crate) struct Marked {
    /// The document with an id on every shape element (unchanged when it does not parse).
    pub text: String,
    /// Each shape element's name, by the id usvg will report.
    pub names: BTreeMap<String, String>,
    /// The first path data that stops at an error, with its element's name and the error.
    pub bad_data: Option<(String, String)>,
}

/// The name of an element: `<path id="leaf">`, or `<rect> (element 4)` by its index among
/// the document's elements in document order, from 0.
fn name(tag: &str, id: Option<&str>, index: usize) -> String {
    match id {
        Some(id) => format!("<{tag} id=\"{id}\">"),
        None => format!("<{tag}> (element {index})"),
    }
}

/// Gives every shape element without an `id` one, and names them all.
pub(crate) fn mark(text: &str) -> Marked {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    let Ok(doc) = roxmltree::Document::parse_with_options(text, opts) else {
        return Marked {
            text: text.to_owned(),
            ..Marked::default()
        };
    };
    let mut names = BTreeMap::new();
    let mut inserts: Vec<(usize, String)> = Vec::new();
    let mut bad_data = None;
    for (index, node) in doc.descendants().filter(|n| n.is_element()).enumerate() {
        let tag = node.tag_name().name();
        if !SHAPES.contains(&tag) {
            continue;
        }
        let id = node.attribute("id").filter(|id| !id.is_empty());
        let shown = name(tag, id, index);
        if bad_data.is_none() {
            if let Some(d) = node.attribute("d").filter(|_| tag == "path") {
                if let Some(Err(e)) = svgtypes::PathParser::from(d).find(Result::is_err) {
                    bad_data = Some((shown.clone(), e.to_string()));
                }
            }
        }
        let key = match id {
            Some(id) => id.to_owned(),
            None => {
                let own = own_id(index);
                // After `<` and the tag as written (with any prefix).
                let start = node.range().start + 1;
                let len = text[start..]
                    .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
                    .unwrap_or(0);
                inserts.push((start + len, format!(" id=\"{own}\"")));
                own
            }
        };
        names.entry(key).or_insert(shown);
    }
    let mut out = String::with_capacity(text.len() + inserts.len() * 32);
    let mut at = 0;
    for (pos, attr) in inserts {
        out.push_str(&text[at..pos]);
        out.push_str(&attr);
        at = pos;
    }
    out.push_str(&text[at..]);
    Marked {
        text: out,
        names,
        bad_data,
    }
}

/// The name of the element of every subpath `collect` found, in the same order: the tree
/// walked as `collect_group` walks it, each visible path's subpaths counted by the same
/// splitting. `None` for every subpath when the counts disagree.
pub(crate) fn origins(
    root: &usvg::Group,
    names: &BTreeMap<String, String>,
    subpaths: usize,
) -> Vec<Option<String>> {
    fn walk(g: &usvg::Group, names: &BTreeMap<String, String>, out: &mut Vec<Option<String>>) {
        for node in g.children() {
            match node {
                usvg::Node::Group(child) => walk(child, names, out),
                usvg::Node::Path(p) if p.is_visible() => {
                    let mut found = Vec::new();
                    crate::read::split_subpaths(
                        p.data(),
                        kurbo::Affine::IDENTITY,
                        p.fill().is_some(),
                        &mut found,
                    );
                    let shown = names.get(p.id()).cloned().or_else(|| {
                        (!p.id().is_empty()).then(|| format!("<path id=\"{}\">", p.id()))
                    });
                    out.extend(std::iter::repeat_n(shown, found.len()));
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::with_capacity(subpaths);
    walk(root, names, &mut out);
    if out.len() != subpaths {
        return vec![None; subpaths];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elements_without_an_id_get_one_and_every_shape_is_named() {
        let text = r#"<svg xmlns="http://www.w3.org/2000/svg"><g><rect width="1" height="1"/></g><path id="leaf" d="M0 0L1 0L0 1Z"/><svg:circle xmlns:svg="http://www.w3.org/2000/svg" r="1"/></svg>"#;
        let m = mark(text);
        assert_eq!(
            m.text,
            r#"<svg xmlns="http://www.w3.org/2000/svg"><g><rect id="shapemorph-element-2" width="1" height="1"/></g><path id="leaf" d="M0 0L1 0L0 1Z"/><svg:circle id="shapemorph-element-4" xmlns:svg="http://www.w3.org/2000/svg" r="1"/></svg>"#
        );
        assert_eq!(m.names["shapemorph-element-2"], "<rect> (element 2)");
        assert_eq!(m.names["leaf"], "<path id=\"leaf\">");
        assert_eq!(m.names["shapemorph-element-4"], "<circle> (element 4)");
        assert!(m.bad_data.is_none());
        let bad = mark(
            r#"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L NaN 0 L 5 5 Z"/></svg>"#,
        );
        let (element, _) = bad.bad_data.unwrap();
        assert_eq!(element, "<path> (element 1)");
    }
}
