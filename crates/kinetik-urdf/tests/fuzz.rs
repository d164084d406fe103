//! Malformed input never panics: arbitrary strings, arbitrary bytes, and random damage to the
//! real Panda file all give `Ok` or `Err`. Every `Ok` must then build its whole tree (or fail
//! cleanly) too, and every rig built must give finite FK at its zero and mid poses; every
//! `Err`'s message stays short, whatever the input (issue 12).

use kinetik_core::{Kinematics, Rig};
use kinetik_urdf::{LoadOptions, UrdfError, parse_str};
use proptest::prelude::*;

const PANDA: &str = include_str!("data/panda.urdf");

/// An accepted rig is within kinetik-core's ranges, so FK is finite at its zero and mid poses.
fn check_rig(r: Result<Rig, UrdfError>) {
    let rig = match r {
        Ok(rig) => rig,
        Err(e) => return check_error(&e),
    };
    let mut k = Kinematics::new(&rig);
    for q in [rig.zero_pose(), rig.mid_pose()] {
        k.update(&rig, &q).unwrap_or_else(|e| panic!("a rig refuses its own pose {q:?}: {e}"));
        for f in k.frames() {
            assert!(f.to_homogeneous().iter().all(|x| x.is_finite()), "FK not finite at {q:?}: {f}");
        }
    }
}

/// Quoted input is cut (48 characters at most per quote), so messages stay short.
fn check_error(e: &UrdfError) {
    let msg = e.to_string();
    assert!(msg.len() < 1024, "a {}-byte message: {}", msg.len(), &msg[..1024]);
}

/// Every link of an accepted file has a finite attachment on the whole tree and on the chains
/// from (a few) links to each leaf, whose bases need not be the root.
fn check_attachments(urdf: &kinetik_urdf::Urdf) {
    let mut rigs: Vec<Rig> = urdf.whole_tree().into_iter().collect();
    for base in urdf.link_names().take(4) {
        rigs.extend(urdf.leaf_links().filter_map(|leaf| urdf.chain(base, leaf).ok()));
    }
    for rig in &rigs {
        for link in urdf.link_names() {
            let (_, t) = urdf.attachment(rig, link).unwrap_or_else(|| panic!("no attachment for link {link:?}"));
            assert!(t.to_homogeneous().iter().all(|x| x.is_finite()), "attachment of {link:?} not finite: {t}");
        }
    }
}

fn exercise(xml: &str) {
    for options in [LoadOptions::default(), LoadOptions { floating_as_fixed: true, ..Default::default() }] {
        match parse_str(xml, &options) {
            Ok(urdf) => {
                check_attachments(&urdf);
                check_rig(urdf.whole_tree());
                let root = urdf.root_link().to_owned();
                let leaves: Vec<String> = urdf.leaf_links().map(str::to_owned).collect();
                for leaf in &leaves {
                    check_rig(urdf.chain(&root, leaf));
                }
                let tips: Vec<&str> = leaves.iter().map(String::as_str).collect();
                check_rig(urdf.chains(&root, &tips));
            }
            Err(e) => check_error(&e),
        }
    }
}

/// Strings made of URDF-ish pieces, which reach far deeper than uniform noise.
fn urdfish() -> impl Strategy<Value = String> {
    let piece = prop_oneof![
        Just("<robot name=\"r\">".to_string()),
        Just("</robot>".to_string()),
        Just("<link name=\"a\"/>".to_string()),
        Just("<link name=\"b\">".to_string()),
        Just("</link>".to_string()),
        Just("<joint name=\"j\" type=\"revolute\">".to_string()),
        Just("<joint name=\"k\" type=\"continuous\">".to_string()),
        Just("<joint name=\"f\" type=\"floating\">".to_string()),
        Just("</joint>".to_string()),
        Just("<parent link=\"a\"/>".to_string()),
        Just("<child link=\"b\"/>".to_string()),
        Just("<child link=\"a\"/>".to_string()),
        Just("<origin xyz=\"0 0 1\" rpy=\"0 1e308 -0\"/>".to_string()),
        Just("<axis xyz=\"0 0 0\"/>".to_string()),
        // Huge and extreme numbers, deep nesting (the cap is 64), a long token (issue 12).
        Just("<origin xyz=\"1e308 -1e100 1e100\" rpy=\"1e300 -1e308 1.7976931348623157e308\"/>".to_string()),
        Just("<origin xyz=\"1e100 1e100 -1e100\"/>".to_string()),
        Just("<axis xyz=\"0 1e200 1e200\"/>".to_string()),
        Just("<axis xyz=\"1e-300 0 0\"/>".to_string()),
        Just("<limit lower=\"-1e308\" upper=\"1e308\" effort=\"1\" velocity=\"1\"/>".to_string()),
        Just("<limit lower=\"-1e100\" upper=\"1e100\" effort=\"1\" velocity=\"1\"/>".to_string()),
        Just("<joint name=\"p\" type=\"prismatic\">".to_string()),
        Just("<mimic joint=\"p\" multiplier=\"1e308\" offset=\"-1e308\"/>".to_string()),
        Just("<x>".repeat(70)),
        Just("</x>".repeat(70)),
        Just("n".repeat(3000)),
        Just("<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>".to_string()),
        Just("<mimic joint=\"j\" multiplier=\"-1\"/>".to_string()),
        Just("<mimic joint=\"k\"/>".to_string()),
        Just("<!-- c -->".to_string()),
        // Collision elements, good and bad.
        Just("<collision>".to_string()),
        Just("</collision>".to_string()),
        Just("<geometry>".to_string()),
        Just("</geometry>".to_string()),
        Just("<sphere radius=\"0.1\"/>".to_string()),
        Just("<sphere radius=\"-1e308\"/>".to_string()),
        Just("<box size=\"1 NaN 1e101\"/>".to_string()),
        Just("<cylinder radius=\"1e100\" length=\"1e100\"/>".to_string()),
        Just("<mesh filename=\"package://p/m.stl\" scale=\"1e100 -1e100 1e-300\"/>".to_string()),
        Just("<mesh filename=\"\" scale=\"0 1\"/>".to_string()),
        Just("&amp;&#0;&#x110000;".to_string()),
        "[ -~]{0,8}",
    ];
    prop::collection::vec(piece, 0..24).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_strings_never_panic(s in any::<String>()) {
        exercise(&s);
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn urdf_like_strings_never_panic(s in urdfish()) {
        exercise(&s);
    }

    #[test]
    fn damaged_panda_files_never_panic(
        at in 0..PANDA.len(),
        len in 0usize..40,
        insert in "[<>/=\"' a-z0-9.-]{0,6}",
    ) {
        // Cut `len` bytes at `at` (on char boundaries) and splice in a few XML-ish characters.
        let mut start = at;
        while !PANDA.is_char_boundary(start) { start -= 1; }
        let mut end = (start + len).min(PANDA.len());
        while !PANDA.is_char_boundary(end) { end -= 1; }
        let damaged = format!("{}{}{}", &PANDA[..start], insert, &PANDA[end..]);
        exercise(&damaged);
    }

    #[test]
    fn truncated_panda_files_never_panic(at in 0..PANDA.len()) {
        let mut end = at;
        while !PANDA.is_char_boundary(end) { end -= 1; }
        exercise(&PANDA[..end]);
    }
}

#[test]
fn deep_nesting_does_not_overflow_the_stack() {
    let deep = format!("<robot>{}{}</robot>", "<a>".repeat(200_000), "</a>".repeat(200_000));
    // Well-formed, no links: an error, not a crash.
    assert!(parse_str(&deep, &LoadOptions::default()).is_err());
}
