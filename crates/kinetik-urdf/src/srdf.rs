//! SRDF files (MoveIt's semantic robot description): the `<disable_collisions>` pairs.

use std::path::{Path, PathBuf};

use crate::{At, Urdf, UrdfError, xml};

/// Reads an SRDF file's `<disable_collisions link1=".." link2=".." reason=".."/>` pairs, in file
/// order, as `(link1, link2)`; other elements (groups, end effectors, virtual joints, …) and
/// `reason` are ignored, but the whole document must be well-formed XML with a `<robot>` root.
///
/// Errors name the file and line: [`UrdfError::SrdfIo`], [`UrdfError::Xml`],
/// [`UrdfError::TooDeep`], [`UrdfError::Invalid`] for a missing `link1` or `link2`, and
/// [`UrdfError::SrdfUnknownLink`] for a link that `urdf` does not define.
pub fn load_srdf(path: impl AsRef<Path>, urdf: &Urdf) -> Result<Vec<(String, String)>, UrdfError> {
    let path = path.as_ref();
    let text = crate::read_utf8(path, |source| UrdfError::SrdfIo { path: path.to_owned(), source })?;
    parse(&text, Some(path.to_owned()), urdf)
}

/// [`load_srdf`] on a document held in a string.
pub fn parse_srdf(xml: &str, urdf: &Urdf) -> Result<Vec<(String, String)>, UrdfError> {
    parse(xml, None, urdf)
}

fn parse(src: &str, file: Option<PathBuf>, urdf: &Urdf) -> Result<Vec<(String, String)>, UrdfError> {
    let lines = xml::LineIndex::new(src);
    let root = crate::parse_robot_xml(src, &lines, &file, "an SRDF document")?;
    let mut pairs = Vec::new();
    for el in root.children.iter().filter(|e| e.name == "disable_collisions") {
        let at = At { file: file.clone(), line: Some(lines.line(el.start)) };
        let mut names = [String::new(), String::new()];
        for (name, attribute) in names.iter_mut().zip(["link1", "link2"]) {
            let Some(link) = el.attr(attribute) else {
                return Err(UrdfError::Invalid {
                    element: "<disable_collisions>".into(),
                    at,
                    message: format!("missing attribute `{attribute}`"),
                });
            };
            if !urdf.link_index.contains_key(link) {
                return Err(UrdfError::SrdfUnknownLink {
                    attribute,
                    link: link.to_owned(),
                    robot: urdf.name.clone(),
                    at,
                });
            }
            *name = link.to_owned();
        }
        let [a, b] = names;
        pairs.push((a, b));
    }
    Ok(pairs)
}
