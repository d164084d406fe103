//! A small, non-validating XML scanner: element structure, attributes and source positions.
//!
//! It exists so that kinetik-urdf can (1) report line numbers — urdf-rs's errors carry none — and
//! (2) hand urdf-rs only the elements kinematics needs (`<joint>`s and bare `<link name>`s), so a
//! file is not rejected over a `<visual>` geometry urdf-rs does not know, a `<gazebo>` plugin or
//! a `<ros2_control>` block, and (3) give the `<collision>` elements of links to
//! [`collision`](crate::collision), which reads them itself. It checks well-formedness (tag nesting, quoting, attribute syntax,
//! the five predefined entities and character references) but not namespaces or DTDs. It is
//! iterative (no recursion), so hostile nesting depth cannot overflow the stack, and it never
//! panics: every index is taken at an ASCII delimiter, which is always a char boundary.

use crate::quote::clip;

/// One element: its name, attributes, children and where it is in the source.
#[derive(Debug, Clone)]
pub(crate) struct Element<'a> {
    /// The tag name as written (a prefix such as `xacro:` included).
    pub name: &'a str,
    /// Attributes in source order, values with entities decoded.
    pub attrs: Vec<(&'a str, String)>,
    /// Byte offset of the `<` that opens the element.
    pub start: usize,
    /// Byte offset just after the element's last `>`.
    pub end: usize,
    /// Child elements in source order (text, comments and CDATA are dropped; below
    /// [`KEPT_DEPTH`] levels, elements are not kept, except inside `<link><collision>`, down to
    /// [`COLLISION_DEPTH`]).
    pub children: Vec<Element<'a>>,
}

impl Element<'_> {
    /// The value of attribute `name`.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| *k == name).map(|(_, v)| v.as_str())
    }

    /// The first child element called `name`.
    pub fn child(&self, name: &str) -> Option<&Element<'_>> {
        self.children.iter().find(|c| c.name == name)
    }
}

/// A well-formedness error at a byte offset.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct XmlError {
    /// Byte offset where the problem was found.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
    /// The error is the nesting cap, not malformed XML.
    pub too_deep: bool,
}

fn err<T>(offset: usize, message: impl Into<String>) -> Result<T, XmlError> {
    Err(XmlError { offset, message: message.into(), too_deep: false })
}

/// Line (1-based) and column (1-based, in characters) of byte `offset` in `src`, counted from
/// the start (for a single error message; [`LineIndex`] answers many questions).
pub(crate) fn line_col(src: &str, offset: usize) -> (usize, usize) {
    LineIndex::new(src).line_col(src, offset)
}

/// The byte offsets where lines start, built once per document, so that the line of any offset
/// is a binary search instead of a count from the start (which made loading quadratic: 10 000
/// joints took 19 s).
#[derive(Debug, Clone)]
pub(crate) struct LineIndex {
    /// Offsets just after each `\n`; line `k + 2` starts at `starts[k]`.
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(src: &str) -> LineIndex {
        LineIndex { starts: src.bytes().enumerate().filter(|&(_, b)| b == b'\n').map(|(i, _)| i + 1).collect() }
    }

    /// 1-based line of byte `offset`.
    pub(crate) fn line(&self, offset: usize) -> usize {
        // The number of line starts at or before `offset`, plus the first line.
        self.starts.partition_point(|&s| s <= offset) + 1
    }

    /// 1-based line and column (in characters) of byte `offset` of `src` (the indexed text).
    pub(crate) fn line_col(&self, src: &str, offset: usize) -> (usize, usize) {
        let mut offset = offset.min(src.len());
        while !src.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line(offset);
        let line_start = if line == 1 { 0 } else { self.starts[line - 2] };
        (line, src[line_start..offset].chars().count() + 1)
    }
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n')
}

fn is_name_end(b: u8) -> bool {
    is_space(b) || matches!(b, b'/' | b'>' | b'=' | b'<' | b'"' | b'\'')
}

/// Decodes the predefined entities and character references in an attribute value.
fn decode(raw: &str, offset: usize) -> Result<String, XmlError> {
    if !raw.contains('&') {
        return Ok(raw.to_owned());
    }
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    let mut pos = offset;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        let Some(semi) = after.find(';') else {
            return err(pos + i, "`&` without a closing `;` in an attribute value");
        };
        let entity = &after[..semi];
        let qentity = clip(entity);
        let c = match entity {
            "lt" => '<',
            "gt" => '>',
            "amp" => '&',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code = if let Some(hex) = entity.strip_prefix("#x") {
                    u32::from_str_radix(hex, 16).ok()
                } else if let Some(dec) = entity.strip_prefix('#') {
                    dec.parse::<u32>().ok()
                } else {
                    None
                };
                match code.and_then(char::from_u32) {
                    Some(c) => c,
                    None => return err(pos + i, format!("unknown entity `&{qentity};`")),
                }
            }
        };
        out.push(c);
        pos += i + 2 + semi;
        rest = &after[semi + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Parses `src` and returns its root element. Elements nested deeper than `max_depth` (the root
/// is at depth 1) are an error at the first one too deep, before anything else sees the text.
pub(crate) fn parse(src: &str, max_depth: usize) -> Result<Element<'_>, XmlError> {
    let bytes = src.as_bytes();
    let mut i = if src.starts_with('\u{feff}') { 3 } else { 0 };
    // Open elements; the last is the innermost.
    let mut stack: Vec<Element<'_>> = Vec::new();
    let mut root: Option<Element<'_>> = None;
    let find = |from: usize, pat: &str| src.get(from..).and_then(|s| s.find(pat)).map(|k| from + k);
    while i < bytes.len() {
        if bytes[i] != b'<' {
            // Text: allowed inside elements (and ignored), only whitespace outside.
            let next = find(i, "<").unwrap_or(bytes.len());
            if stack.is_empty()
                && let Some(k) = src[i..next].find(|c: char| !c.is_whitespace())
            {
                let what = if root.is_some() { "after the root element" } else { "before the root element" };
                return err(i + k, format!("text {what}"));
            }
            i = next;
            continue;
        }
        let rest = &src[i..];
        if rest.starts_with("<?") {
            let Some(e) = find(i + 2, "?>") else { return err(i, "unclosed processing instruction `<?`") };
            i = e + 2;
        } else if rest.starts_with("<!--") {
            let Some(e) = find(i + 4, "-->") else { return err(i, "unclosed comment `<!--`") };
            i = e + 3;
        } else if rest.starts_with("<![CDATA[") {
            if stack.is_empty() {
                return err(i, "CDATA outside the root element");
            }
            let Some(e) = find(i + 9, "]]>") else { return err(i, "unclosed `<![CDATA[`") };
            i = e + 3;
        } else if rest.starts_with("<!") {
            if !stack.is_empty() || root.is_some() {
                return err(i, "markup declaration `<!` inside or after the root element");
            }
            // <!DOCTYPE ...>, possibly with an internal subset in brackets.
            let mut depth = 0usize;
            let mut j = i + 2;
            loop {
                match bytes.get(j) {
                    None => return err(i, "unclosed `<!` declaration"),
                    Some(b'[') => depth += 1,
                    Some(b']') => depth = depth.saturating_sub(1),
                    Some(b'>') if depth == 0 => break,
                    _ => {}
                }
                j += 1;
            }
            i = j + 1;
        } else if rest.starts_with("</") {
            let name_start = i + 2;
            let mut j = name_start;
            while j < bytes.len() && !is_name_end(bytes[j]) {
                j += 1;
            }
            let name = &src[name_start..j];
            let qname = clip(name);
            while j < bytes.len() && is_space(bytes[j]) {
                j += 1;
            }
            if bytes.get(j) != Some(&b'>') {
                return err(j, format!("expected `>` to end `</{qname}`"));
            }
            let Some(mut open) = stack.pop() else {
                return err(i, format!("closing tag `</{qname}>` with no open element"));
            };
            if open.name != name {
                let (line, _) = line_col(src, open.start);
                return err(
                    i,
                    format!("closing tag `</{qname}>` does not match `<{}>` opened on line {line}", clip(open.name)),
                );
            }
            open.end = j + 1;
            i = j + 1;
            close(open, &mut stack, &mut root, i)?;
        } else {
            // A start tag.
            if stack.is_empty() && root.is_some() {
                return err(i, "a second root element (a document has exactly one)");
            }
            let start = i;
            let mut j = i + 1;
            while j < bytes.len() && !is_name_end(bytes[j]) {
                j += 1;
            }
            if j == i + 1 {
                return err(i, "`<` not followed by a tag name");
            }
            let name = &src[i + 1..j];
            let qname = clip(name);
            let mut attrs: Vec<(&str, String)> = Vec::new();
            let self_closing;
            loop {
                while j < bytes.len() && is_space(bytes[j]) {
                    j += 1;
                }
                match bytes.get(j) {
                    None => return err(start, format!("unclosed start tag `<{qname}`")),
                    Some(b'>') => {
                        self_closing = false;
                        j += 1;
                        break;
                    }
                    Some(b'/') => {
                        if bytes.get(j + 1) != Some(&b'>') {
                            return err(j, format!("expected `/>` in `<{qname}`"));
                        }
                        self_closing = true;
                        j += 2;
                        break;
                    }
                    Some(_) => {}
                }
                let a = j;
                while j < bytes.len() && !is_name_end(bytes[j]) {
                    j += 1;
                }
                if j == a {
                    return err(j, format!("malformed attribute in `<{qname}`"));
                }
                let key = &src[a..j];
                let qkey = clip(key);
                while j < bytes.len() && is_space(bytes[j]) {
                    j += 1;
                }
                if bytes.get(j) != Some(&b'=') {
                    return err(j, format!("attribute `{qkey}` of `<{qname}>` has no `=\"value\"`"));
                }
                j += 1;
                while j < bytes.len() && is_space(bytes[j]) {
                    j += 1;
                }
                let quote = match bytes.get(j) {
                    Some(&q @ (b'"' | b'\'')) => q,
                    _ => return err(j, format!("value of attribute `{qkey}` of `<{qname}>` is not quoted")),
                };
                let v = j + 1;
                let Some(len) = src[v..].find(quote as char) else {
                    return err(j, format!("unterminated value of attribute `{qkey}` of `<{qname}>`"));
                };
                let raw = &src[v..v + len];
                if let Some(k) = raw.find('<') {
                    return err(v + k, format!("`<` in the value of attribute `{qkey}` of `<{qname}>`"));
                }
                if attrs.iter().any(|(k, _)| *k == key) {
                    return err(a, format!("attribute `{qkey}` given twice in `<{qname}>`"));
                }
                attrs.push((key, decode(raw, v)?));
                j = v + len + 1;
            }
            if stack.len() >= max_depth {
                return Err(XmlError {
                    offset: start,
                    message: format!("<{qname}> is nested deeper than {max_depth} elements"),
                    too_deep: true,
                });
            }
            let el = Element { name, attrs, start, end: j, children: Vec::new() };
            i = j;
            if self_closing {
                close(el, &mut stack, &mut root, i)?;
            } else {
                stack.push(el);
            }
        }
    }
    if let Some(open) = stack.last() {
        return err(
            src.len(),
            format!("end of file inside `<{}>` (opened on line {})", clip(open.name), line_col(src, open.start).0),
        );
    }
    root.ok_or(XmlError { offset: 0, message: "no root element".into(), too_deep: false })
}

/// How deep the returned tree goes: the root, its children and theirs (`<robot>`, `<joint>`,
/// `<origin>`). Deeper elements are checked for well-formedness and then dropped, which also keeps
/// the tree shallow enough that dropping it cannot overflow the stack.
const KEPT_DEPTH: usize = 3;

/// How deep the tree goes below `<robot><link><collision>`: two more levels, for
/// `<collision><origin>`, `<collision><geometry>` and the shape inside it (`<geometry><box>`).
const COLLISION_DEPTH: usize = 5;

/// Whether a child of the innermost open element of `stack` is kept in the tree: within
/// [`KEPT_DEPTH`], or within [`COLLISION_DEPTH`] inside a `<link>`'s `<collision>`.
fn kept(stack: &[Element<'_>]) -> bool {
    let depth = stack.len(); // the parent's depth, 1 for the root
    depth < KEPT_DEPTH
        || (depth < COLLISION_DEPTH
            && stack.get(1).is_some_and(|e| e.name == "link")
            && stack.get(2).is_some_and(|e| e.name == "collision"))
}

/// Attaches a finished element to its parent (if [`kept`]), or makes it the root.
fn close<'a>(
    el: Element<'a>,
    stack: &mut [Element<'a>],
    root: &mut Option<Element<'a>>,
    at: usize,
) -> Result<(), XmlError> {
    let keep = kept(stack);
    match stack.last_mut() {
        Some(parent) if keep => parent.children.push(el),
        Some(_) => {}
        None if root.is_none() => *root = Some(el),
        None => return err(at, "a second root element (a document has exactly one)"),
    }
    Ok(())
}

/// Escapes text for use inside a double-quoted attribute value.
pub(crate) fn escape_attr(v: &str) -> String {
    let mut out = String::with_capacity(v.len());
    for c in v.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structure_positions_and_entities() {
        let src = "<?xml version=\"1.0\"?>\n<!-- c -->\n<robot name='r &amp; &#x41;'>\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"fixed\"><![CDATA[<x>]]>text</joint>\n</robot>\n";
        let root = parse(src, 64).unwrap();
        assert_eq!(root.name, "robot");
        assert_eq!(root.attr("name"), Some("r & A"));
        assert_eq!(root.children.len(), 2);
        let j = &root.children[1];
        assert_eq!((j.name, j.attr("type")), ("joint", Some("fixed")));
        assert_eq!(line_col(src, j.start), (5, 3));
        assert!(src[j.start..j.end].starts_with("<joint") && src[j.start..j.end].ends_with("</joint>"));
    }

    #[test]
    fn only_collision_elements_keep_their_deeper_children() {
        let src = "<robot><link name=\"a\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual>\
                   <collision><origin xyz=\"1 2 3\"/><geometry><mesh filename=\"m.stl\"><x/></mesh></geometry></collision>\
                   </link><gazebo><plugin><p/></plugin></gazebo></robot>";
        let root = parse(src, 64).unwrap();
        let link = &root.children[0];
        let visual = link.child("visual").unwrap();
        assert!(visual.children.is_empty(), "a <visual>'s children are dropped");
        let collision = link.child("collision").unwrap();
        assert_eq!(collision.child("origin").unwrap().attr("xyz"), Some("1 2 3"));
        let mesh = collision.child("geometry").unwrap().child("mesh").unwrap();
        assert_eq!(mesh.attr("filename"), Some("m.stl"));
        assert!(mesh.children.is_empty(), "below the shape, elements are dropped");
        assert!(root.children[1].child("plugin").unwrap().children.is_empty());
    }

    #[test]
    fn malformed_documents_are_errors() {
        for bad in [
            "",
            "<a>",
            "<a></b>",
            "<a b></a>",
            "<a b=c></a>",
            "<a b=\"1\" b=\"2\"/>",
            "<a/><b/>",
            "x<a/>",
            "<a/>x",
            "<a x=\"&bogus;\"/>",
            "<!-- open",
            "</a>",
            "< a/>",
        ] {
            assert!(parse(bad, 64).is_err(), "{bad:?} parsed");
        }
    }
}
