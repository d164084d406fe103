//! SRDF `<disable_collisions>` pairs: read in file order with everything else ignored, and each
//! bad input a typed error naming the file and line (and the link, when it is unknown).

mod common;

use common::assert_mentions;

use kinetik_urdf::{LoadOptions, Urdf, UrdfError, load_srdf, parse_srdf, parse_str};

fn urdf() -> Urdf {
    parse_str(
        r#"<robot name="two">
  <link name="a"/> <link name="b"/> <link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>"#,
        &LoadOptions::default(),
    )
    .unwrap()
}

/// Writes `xml` to a fresh file under the temp dir and reads it as an SRDF for [`urdf`].
fn load(name: &str, xml: &str) -> (tempfile::TempPath, Result<Vec<(String, String)>, UrdfError>) {
    let path = common::temp_file("srdf", name, xml);
    let r = load_srdf(&path, &urdf());
    (path, r)
}

#[test]
fn pairs_are_read_in_file_order_and_other_elements_ignored() {
    // The elements a MoveIt Setup Assistant SRDF holds around the pairs.
    let xml = r#"<?xml version="1.0"?>
<robot name="two">
  <group name="arm"><chain base_link="a" tip_link="c"/></group>
  <group_state name="home" group="arm"><joint name="ab" value="0"/></group_state>
  <end_effector name="ee" parent_link="c" group="arm"/>
  <virtual_joint name="v" type="fixed" parent_frame="world" child_link="a"/>
  <disable_collisions link1="a" link2="b" reason="Adjacent"/>
  <!-- a comment -->
  <disable_collisions link1="c" link2="a" reason="Never"/>
  <disable_collisions link1="b" link2="c"/>
</robot>"#;
    let pairs = parse_srdf(xml, &urdf()).unwrap();
    let want = [("a", "b"), ("c", "a"), ("b", "c")].map(|(x, y)| (x.to_owned(), y.to_owned()));
    assert_eq!(pairs, want);
    assert_eq!(parse_srdf("<robot name=\"two\"/>", &urdf()).unwrap(), []);
    // From a file, the same.
    let (_, r) = load("ok.srdf", xml);
    assert_eq!(r.unwrap(), want);
}

#[test]
fn an_unknown_link_is_an_error_naming_it_its_attribute_and_line() {
    let xml = "<robot name=\"two\">\n<disable_collisions link1=\"a\" link2=\"b\"/>\n<disable_collisions link1=\"a\" link2=\"ghost\"/>\n</robot>\n";
    let (path, r) = load("ghost.srdf", xml);
    let e = r.unwrap_err();
    assert!(
        matches!(&e, UrdfError::SrdfUnknownLink { attribute: "link2", link, robot, at } if link == "ghost" && robot == "two" && at.line == Some(3)),
        "{e:?}"
    );
    assert_mentions(
        &e,
        &[&path.display().to_string(), "(line 3)", "link2=\"ghost\"", "no link `ghost`", "robot `two`"],
    );
    let e = parse_srdf("<robot>\n\n<disable_collisions link1=\"x\" link2=\"a\"/></robot>", &urdf()).unwrap_err();
    assert!(matches!(&e, UrdfError::SrdfUnknownLink { attribute: "link1", .. }), "{e:?}");
    assert_mentions(&e, &["(line 3)", "`x`"]);
}

#[test]
fn a_missing_link_attribute_is_an_error_on_its_line() {
    let (path, r) =
        load("half.srdf", "<robot name=\"two\">\n\n\n<disable_collisions link1=\"a\" reason=\"Never\"/>\n</robot>\n");
    let e = r.unwrap_err();
    assert!(matches!(&e, UrdfError::Invalid { at, .. } if at.line == Some(4)), "{e:?}");
    assert_mentions(&e, &[&path.display().to_string(), "(line 4)", "<disable_collisions>", "`link2`"]);
}

#[test]
fn malformed_or_foreign_documents_are_errors_naming_file_and_line() {
    let (path, r) =
        load("broken.srdf", "<robot name=\"two\">\n<disable_collisions link1=\"a\" link2=\"b\">\n</robot>\n");
    let e = r.unwrap_err();
    assert!(matches!(&e, UrdfError::Xml { at, .. } if at.line == Some(3)), "{e:?}");
    assert_mentions(&e, &[&path.display().to_string(), "(line 3)", "`<disable_collisions>` opened on line 2"]);
    let (path, r) = load("html.srdf", "\n<html/>");
    let e = r.unwrap_err();
    assert!(matches!(&e, UrdfError::Xml { at, .. } if at.line == Some(2)), "{e:?}");
    assert_mentions(&e, &[&path.display().to_string(), "<html>", "an SRDF document's root is <robot>"]);
    for bad in ["", "not xml", "<robot>", "<robot><disable_collisions link1='a' link2='b'></robot>"] {
        assert!(matches!(parse_srdf(bad, &urdf()), Err(UrdfError::Xml { .. })), "{bad:?}");
    }
    let deep = format!("<robot>{}{}</robot>", "<x>".repeat(100), "</x>".repeat(100));
    assert!(matches!(parse_srdf(&deep, &urdf()), Err(UrdfError::TooDeep { .. })));
}

#[test]
fn unreadable_files_name_the_path() {
    let path = std::env::temp_dir().join("kinetik-urdf-no-such-dir/no-such.srdf");
    let e = load_srdf(&path, &urdf()).unwrap_err();
    assert!(matches!(e, UrdfError::SrdfIo { .. }), "{e:?}");
    assert_mentions(&e, &["SRDF", &path.display().to_string()]);
    // Not UTF-8: the line of the first bad byte.
    let dir = tempfile::Builder::new().prefix("kinetik-urdf-srdf-").tempdir().unwrap();
    let bin = dir.path().join("latin1.srdf");
    std::fs::write(&bin, b"<robot>\n<!-- caf\xe9 -->\n</robot>").unwrap();
    let e = load_srdf(&bin, &urdf()).unwrap_err();
    assert!(matches!(&e, UrdfError::Xml { at, .. } if at.line == Some(2)), "{e:?}");
    assert_mentions(&e, &[&bin.display().to_string(), "UTF-8"]);
}
