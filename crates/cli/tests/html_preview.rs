//! The HTML preview in headless Chromium: moving the slider (here: opening the page at
//! `?t=0.7`, which sets the slider and dispatches its `input` event) changes the drawn path.
//! Skipped, with a message, where /usr/bin/chromium is not installed.

mod common;

use std::path::Path;

use common::*;

/// The DOM of `page` after its scripts ran.
fn dump_dom(page: &Path, query: &str, profile: &Path) -> String {
    dump_dom_after(page, query, profile, None)
}

/// The value of attribute `name` on the element whose `id` is `id`.
fn attr_of(dom: &str, id: &str, name: &str) -> String {
    let start = dom
        .find(&format!("id=\"{id}\""))
        .unwrap_or_else(|| panic!("no #{id} in the DOM"));
    let tag_start = dom[..start].rfind('<').unwrap();
    let tag_end = start + dom[start..].find('>').unwrap();
    let tag = &dom[tag_start..tag_end];
    let k = tag
        .find(&format!(" {name}=\""))
        .unwrap_or_else(|| panic!("no {name} on #{id}: {tag}"))
        + name.len()
        + 3;
    let len = tag[k..].find('"').unwrap();
    tag[k..k + len].to_owned()
}

#[test]
fn slider_changes_the_drawn_path() {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: chromium not installed ({CHROMIUM} is absent)");
        return;
    }
    let dir = TempDir::new("html");
    let page = dir.path("preview.html");
    ok(&run([
        "morph".as_ref(),
        example("cat.svg").as_os_str(),
        example("horse.svg").as_os_str(),
        "-o".as_ref(),
        page.as_os_str(),
        "--format".as_ref(),
        "html".as_ref(),
        "--frames".as_ref(),
        "11".as_ref(),
    ]));
    let html = std::fs::read_to_string(&page).unwrap();
    let data = html
        .split("<script type=\"application/json\" id=\"frames\">")
        .nth(1)
        .unwrap();
    let data: serde_json::Value =
        serde_json::from_str(data.split("</script>").next().unwrap()).unwrap();
    let d = |k: usize| data["frames"][k]["d"].as_str().unwrap().to_owned();
    let profile = dir.path("profile");

    let at0 = dump_dom(&page, "?t=0", &profile);
    let at07 = dump_dom(&page, "?t=0.7", &profile);
    let at1 = dump_dom(&page, "#t=1", &profile);
    // The script ran: it marks the frame it drew.
    assert_eq!(attr_of(&at0, "shape", "data-frame"), "0");
    assert_eq!(attr_of(&at07, "shape", "data-frame"), "7");
    assert_eq!(attr_of(&at1, "shape", "data-frame"), "10");
    // The drawn path is the frame the slider points at, and it moved.
    assert_eq!(attr_of(&at0, "shape", "d"), d(0));
    assert_eq!(attr_of(&at07, "shape", "d"), d(7));
    assert_eq!(attr_of(&at1, "shape", "d"), d(10));
    assert_ne!(d(0), d(7));
    assert!(
        at07.contains("t = 0.700"),
        "the readout did not follow the slider"
    );
}

#[test]
fn play_button_moves_the_frames() {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: chromium not installed ({CHROMIUM} is absent)");
        return;
    }
    let dir = TempDir::new("html-play");
    let page = dir.path("preview.html");
    ok(&run([
        "morph".as_ref(),
        example("hand-open.svg").as_os_str(),
        example("hand-spread.svg").as_os_str(),
        "-o".as_ref(),
        page.as_os_str(),
        "--format".as_ref(),
        "html".as_ref(),
        "--frames".as_ref(),
        "20".as_ref(),
    ]));
    // 2 s per pass over 19 steps: about 105 ms a frame; after 1 s of virtual time the page
    // has moved several frames on and the button offers to pause.
    let dom = dump_dom_after(&page, "?play", &dir.path("profile"), Some(1000));
    let frame: usize = attr_of(&dom, "shape", "data-frame").parse().unwrap();
    assert!(
        frame >= 3,
        "the play button did not advance the frames (frame {frame})"
    );
    assert!(
        dom.contains(">Pause</button>"),
        "the button did not switch to Pause"
    );
}

/// A screenshot of `file` after `budget_ms` of virtual time.
fn screenshot(file: &Path, png: &Path, profile: &Path, budget_ms: u32) -> Vec<u8> {
    succeed(
        chromium(profile)
            .arg("--window-size=420,420")
            .arg(format!("--virtual-time-budget={budget_ms}"))
            .arg(format!("--screenshot={}", png.display()))
            .arg(format!("file://{}", file.display())),
    );
    std::fs::read(png).unwrap()
}

#[test]
fn animated_svg_plays_in_the_browser() {
    if !Path::new(CHROMIUM).exists() {
        println!("skipped: chromium not installed ({CHROMIUM} is absent)");
        return;
    }
    let dir = TempDir::new("svg-plays");
    let anim = dir.path("anim.svg");
    ok(&run([
        "morph".as_ref(),
        example("letter-L.svg").as_os_str(),
        example("letter-T.svg").as_os_str(),
        "-o".as_ref(),
        anim.as_os_str(),
        "--frames".as_ref(),
        "10".as_ref(),
    ]));
    let profile = dir.path("profile");
    // One pass takes 2 s: the picture half way through differs from the one at the start.
    let start = screenshot(&anim, &dir.path("a.png"), &profile, 10);
    let middle = screenshot(&anim, &dir.path("b.png"), &profile, 1000);
    assert!(!start.is_empty() && !middle.is_empty());
    assert_ne!(start, middle, "the animated SVG does not move");
}
