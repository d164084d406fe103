//! The hand-written tokenizer and the (iterative, so deep files cannot overflow the stack)
//! parser.

use std::collections::HashMap;
use std::path::PathBuf;

use kinetik_core::LENGTH_LIMIT;

use crate::error::{At, BvhError};
use crate::quote::clip;
use crate::{Bvh, BvhJoint, Channel, MAX_CHANNELS, MAX_DEPTH, MAX_JOINTS, MaxPosition};

/// A whitespace-separated token (`{` and `}` are always tokens of their own) and its line.
#[derive(Debug, Clone, Copy)]
struct Tok<'a> {
    text: &'a str,
    line: usize,
}

/// Splits text into lines (`\n`, `\r\n` or a lone `\r`) and lines into tokens, lazily.
#[derive(Debug, Clone, Copy)]
struct Lexer<'a> {
    /// Text after the current line.
    rest: &'a str,
    /// What is left of the current line.
    cur: &'a str,
    /// 1-based number of the current line.
    line: usize,
    /// No line after the current one.
    done: bool,
}

impl<'a> Lexer<'a> {
    fn new(text: &'a str) -> Self {
        let mut l = Lexer { rest: text, cur: "", line: 0, done: false };
        l.advance_line();
        l
    }

    /// Moves to the next line; `false` at the end of the text.
    fn advance_line(&mut self) -> bool {
        if self.done {
            self.cur = "";
            return false;
        }
        match self.rest.find(['\n', '\r']) {
            Some(i) => {
                self.cur = &self.rest[..i];
                let skip = if self.rest[i..].starts_with("\r\n") { 2 } else { 1 };
                self.rest = &self.rest[i + skip..];
                if self.rest.is_empty() {
                    self.done = true;
                }
            }
            None => {
                self.cur = self.rest;
                self.rest = "";
                self.done = true;
            }
        }
        self.line += 1;
        true
    }

    fn next_token(&mut self) -> Option<Tok<'a>> {
        loop {
            let t = self.cur.trim_start();
            if t.is_empty() {
                if !self.advance_line() {
                    return None;
                }
                continue;
            }
            let end = if t.starts_with(['{', '}']) {
                1
            } else {
                t.find(|c: char| c.is_whitespace() || c == '{' || c == '}').unwrap_or(t.len())
            };
            self.cur = &t[end..];
            return Some(Tok { text: &t[..end], line: self.line });
        }
    }
}

fn is(tok: &Tok<'_>, keyword: &str) -> bool {
    tok.text.eq_ignore_ascii_case(keyword)
}

/// A joint while its body is being read.
struct Draft {
    joint: BvhJoint,
    has_offset: bool,
    has_channels: bool,
    /// The column of its first channel in a MOTION row of the file as written.
    file_column: usize,
}

struct Parser<'a> {
    lx: Lexer<'a>,
    file: Option<PathBuf>,
}

impl<'a> Parser<'a> {
    fn at(&self, line: usize) -> At {
        At { file: self.file.clone(), line: Some(line) }
    }

    fn eof(&self, expected: impl Into<String>) -> BvhError {
        BvhError::UnexpectedEof { expected: expected.into(), at: self.at(self.lx.line.max(1)) }
    }

    fn syntax(&self, tok: Tok<'_>, expected: impl Into<String>) -> BvhError {
        BvhError::Syntax { found: tok.text.to_owned(), expected: expected.into(), at: self.at(tok.line) }
    }

    fn next(&mut self, expected: &str) -> Result<Tok<'a>, BvhError> {
        match self.lx.next_token() {
            Some(t) => Ok(t),
            None => Err(self.eof(expected)),
        }
    }

    fn expect(&mut self, keyword: &str, expected: &str) -> Result<Tok<'a>, BvhError> {
        let t = self.next(expected)?;
        if is(&t, keyword) { Ok(t) } else { Err(self.syntax(t, expected)) }
    }

    fn number(&self, tok: Tok<'_>, what: impl FnOnce() -> String) -> Result<f64, BvhError> {
        match tok.text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(BvhError::NonFinite { what: what(), token: tok.text.to_owned(), at: self.at(tok.line) }),
            Err(_) => Err(BvhError::InvalidNumber { what: what(), token: tok.text.to_owned(), at: self.at(tok.line) }),
        }
    }

    /// A finite number within ±[`LENGTH_LIMIT`]: an OFFSET or a position-channel value.
    fn length(&self, tok: Tok<'_>, what: impl Fn() -> String) -> Result<f64, BvhError> {
        let v = self.number(tok, &what)?;
        if v.abs() > LENGTH_LIMIT {
            return Err(BvhError::OutOfRange { what: what(), value: v, limit: LENGTH_LIMIT, at: self.at(tok.line) });
        }
        Ok(v)
    }

    /// `owner` is already quoted (clipped), e.g. ``joint `Knee` ``.
    fn offset(&mut self, owner: &str) -> Result<[f64; 3], BvhError> {
        let mut v = [0.0; 3];
        for (k, c) in ["x", "y", "z"].iter().enumerate() {
            let what = || format!("OFFSET {c} of {owner}");
            let t = self.next(&what())?;
            v[k] = self.length(t, what)?;
        }
        Ok(v)
    }

    /// The name after `ROOT`/`JOINT`: the rest of the keyword's line up to a brace (words
    /// joined by one space), or, if that is empty, the next token.
    fn name(&mut self, keyword: Tok<'_>) -> Result<String, BvhError> {
        let cur = self.lx.cur;
        let end = cur.find(['{', '}']).unwrap_or(cur.len());
        let words: Vec<&str> = cur[..end].split_whitespace().collect();
        if !words.is_empty() {
            self.lx.cur = &cur[end..];
            return Ok(words.join(" "));
        }
        let expected = format!("a joint name after `{}`", clip(keyword.text));
        let t = self.next(&expected)?;
        if t.text == "{" || t.text == "}" {
            return Err(self.syntax(t, expected));
        }
        Ok(t.text.to_owned())
    }

    /// Reads the count and names after `CHANNELS`; `before` channels come earlier in the file.
    fn channels(&mut self, d: &mut Draft, before: usize) -> Result<(), BvhError> {
        let name = d.joint.name.clone();
        let t = self.next(&format!("the CHANNELS count of joint `{}`", clip(&name)))?;
        let n = match t.text.parse::<usize>() {
            Ok(n) if n <= 6 => n,
            _ => return Err(BvhError::ChannelCount { joint: name, token: t.text.to_owned(), at: self.at(t.line) }),
        };
        if before + n > MAX_CHANNELS {
            return Err(BvhError::TooLarge {
                element: format!("joint `{}`", clip(&name)),
                what: "more channels than kinetik_bvh::MAX_CHANNELS (kinetik_core::MAX_DOF, a rig's parameter cap)",
                max: MAX_CHANNELS,
                at: self.at(t.line),
            });
        }
        for _ in 0..n {
            let t = self.next(&format!("a channel name of joint `{}`", clip(&name)))?;
            let Some(ch) = Channel::from_name(t.text) else {
                return Err(BvhError::UnknownChannel { joint: name, token: t.text.to_owned(), at: self.at(t.line) });
            };
            if d.joint.channels.contains(&ch) {
                return Err(BvhError::DuplicateChannel { joint: name, token: t.text.to_owned(), at: self.at(t.line) });
            }
            d.joint.channels.push(ch);
        }
        Ok(())
    }

    fn end_site(&mut self, parent: &str) -> Result<[f64; 3], BvhError> {
        let owner = format!("End Site of `{}`", clip(parent));
        self.expect("Site", "`Site` after `End`")?;
        self.expect("{", &format!("`{{` opening the {owner}"))?;
        let mut offset = None;
        loop {
            let t = self.next(&format!("OFFSET or `}}` in the {owner}"))?;
            if is(&t, "OFFSET") && offset.is_none() {
                offset = Some(self.offset(&owner)?);
            } else if t.text == "}" {
                return offset.ok_or_else(|| BvhError::MissingOffset { joint: owner, at: self.at(t.line) });
            } else {
                return Err(self.syntax(t, format!("OFFSET or `}}` in the {owner}")));
            }
        }
    }

    fn parse(mut self) -> Result<Bvh, BvhError> {
        let first = self.next("HIERARCHY")?;
        let mut root_kw = if is(&first, "HIERARCHY") { self.expect("ROOT", "ROOT")? } else { first };
        if !is(&root_kw, "ROOT") {
            return Err(self.syntax(root_kw, "HIERARCHY"));
        }
        let mut drafts: Vec<Draft> = Vec::new();
        let mut by_name: HashMap<String, usize> = HashMap::new();
        let mut stack: Vec<usize> = Vec::new();
        let mut file_columns = 0usize;
        // Joints and End Sites so far, for MAX_JOINTS.
        let mut nodes = 0usize;
        loop {
            // Open a root, then read bodies until its closing brace.
            let mut opening = Some((root_kw, None));
            while let Some((kw, parent)) = opening.take() {
                let name = self.name(kw)?;
                // Refused before the joint is stored, so a hostile file allocates nothing more.
                let too_large = |what, max| BvhError::TooLarge {
                    element: format!("joint `{}`", clip(&name)),
                    what,
                    max,
                    at: self.at(kw.line),
                };
                if stack.len() >= MAX_DEPTH {
                    return Err(too_large("joints nested deeper than kinetik_bvh::MAX_DEPTH", MAX_DEPTH));
                }
                nodes += 1;
                if nodes > MAX_JOINTS {
                    return Err(too_large("more joints and End Sites than kinetik_bvh::MAX_JOINTS", MAX_JOINTS));
                }
                if let Some(&first) = by_name.get(&name) {
                    return Err(BvhError::DuplicateJoint {
                        name,
                        at: self.at(kw.line),
                        first_line: drafts[first].joint.line,
                    });
                }
                self.expect("{", &format!("`{{` after {} `{}`", kw.text, clip(&name)))?;
                by_name.insert(name.clone(), drafts.len());
                stack.push(drafts.len());
                drafts.push(Draft {
                    joint: BvhJoint {
                        name,
                        parent,
                        offset: [0.0; 3],
                        channels: Vec::new(),
                        end_sites: Vec::new(),
                        column: 0,
                        line: kw.line,
                    },
                    has_offset: false,
                    has_channels: false,
                    file_column: 0,
                });
                while let Some(&top) = stack.last() {
                    let jname = drafts[top].joint.name.clone();
                    let expected = || {
                        format!(
                            "OFFSET, CHANNELS, JOINT, End Site or `}}` closing joint `{}` (opened on line {})",
                            clip(&jname),
                            drafts[top].joint.line
                        )
                    };
                    let Some(t) = self.lx.next_token() else {
                        return Err(self.eof(expected()));
                    };
                    if (is(&t, "OFFSET") && drafts[top].has_offset) || (is(&t, "CHANNELS") && drafts[top].has_channels)
                    {
                        return Err(self.syntax(
                            t,
                            format!("one {} per joint (joint `{}` already has one)", t.text, clip(&jname)),
                        ));
                    } else if is(&t, "OFFSET") {
                        drafts[top].joint.offset = self.offset(&format!("joint `{}`", clip(&jname)))?;
                        drafts[top].has_offset = true;
                    } else if is(&t, "CHANNELS") {
                        let d = &mut drafts[top];
                        d.has_channels = true;
                        d.file_column = file_columns;
                        self.channels(d, file_columns)?;
                        file_columns += d.joint.channels.len();
                    } else if is(&t, "JOINT") {
                        opening = Some((t, Some(top)));
                        break;
                    } else if is(&t, "End") {
                        nodes += 1;
                        if nodes > MAX_JOINTS {
                            return Err(BvhError::TooLarge {
                                element: format!("End Site of `{}`", clip(&jname)),
                                what: "more joints and End Sites than kinetik_bvh::MAX_JOINTS",
                                max: MAX_JOINTS,
                                at: self.at(t.line),
                            });
                        }
                        let e = self.end_site(&jname)?;
                        drafts[top].joint.end_sites.push(e);
                    } else if t.text == "}" {
                        if !drafts[top].has_offset {
                            return Err(BvhError::MissingOffset { joint: jname, at: self.at(t.line) });
                        }
                        stack.pop();
                    } else {
                        return Err(self.syntax(t, expected()));
                    }
                }
            }
            // The root is closed: another root, or the motion.
            let t = self.next("ROOT or MOTION")?;
            if is(&t, "ROOT") {
                root_kw = t;
            } else if is(&t, "MOTION") {
                break;
            } else {
                return Err(self.syntax(t, "ROOT or MOTION after the hierarchy"));
            }
        }

        // Canonical columns: joints in file (pre-)order, each joint's channels contiguous.
        let mut column = 0;
        let mut canon_to_file = Vec::with_capacity(file_columns);
        for d in &mut drafts {
            d.joint.column = column;
            column += d.joint.channels.len();
            canon_to_file.extend(d.file_column..d.file_column + d.joint.channels.len());
        }
        let joints: Vec<BvhJoint> = drafts.into_iter().map(|d| d.joint).collect();
        let channels = column;

        // MOTION header.
        let (frames_line, frames_value) = self.label("Frames:")?;
        let declared = match frames_value.parse::<usize>() {
            Ok(n) => n,
            Err(_) => {
                return Err(BvhError::InvalidNumber {
                    what: "Frames:".into(),
                    token: frames_value.to_owned(),
                    at: self.at(frames_line),
                });
            }
        };
        let (time_line, time_value) = self.label("Frame Time:")?;
        let frame_time = self.number(Tok { text: time_value, line: time_line }, || "Frame Time:".into())?;
        if frame_time < 0.0 {
            return Err(BvhError::InvalidNumber {
                what: "Frame Time: (must be ≥ 0)".into(),
                token: time_value.to_owned(),
                at: self.at(time_line),
            });
        }
        if let Some(t) = self.lx.cur.split_whitespace().next() {
            return Err(BvhError::Syntax {
                found: t.to_owned(),
                expected: "the end of the `Frame Time:` line (frame rows start on the next line)".into(),
                at: self.at(self.lx.line),
            });
        }

        // Rows: one per non-blank line.
        let channel_name = |col: usize| -> String {
            let j = joints.iter().rposition(|j| j.column <= col && col < j.column + j.channels.len()).unwrap_or(0);
            let j = &joints[j];
            crate::channel_joint_name(&j.name, j.channels[col - j.column])
        };
        let mut file_to_canon = vec![0usize; channels];
        for (canon, &file) in canon_to_file.iter().enumerate() {
            file_to_canon[file] = canon;
        }
        // Sized by what the rest of the text can hold (a value and a separator are at least two
        // bytes), never by the header: `Frames: 999999999999` alone must not allocate.
        let room = (self.lx.cur.len() + self.lx.rest.len()) / 2 + 1;
        let mut data: Vec<f64> = Vec::with_capacity(channels.saturating_mul(declared).min(room));
        let mut is_position = vec![false; channels];
        for j in &joints {
            for (k, c) in j.channels.iter().enumerate() {
                is_position[j.column + k] = !c.is_rotation();
            }
        }
        let mut max_position: Option<MaxPosition> = None;
        let mut row = vec![0.0; channels];
        let mut rows = 0usize;
        // Without channels a frame is an empty line; they are counted so that `Frames:` cannot
        // claim more frames than the file holds.
        let mut blank_rows = 0usize;
        while self.lx.advance_line() {
            let line = self.lx.line;
            let text = self.lx.cur;
            if text.trim().is_empty() {
                blank_rows += 1;
                continue;
            }
            if rows == declared {
                return Err(BvhError::FrameCount {
                    declared,
                    found: format!("line {line} holds one more frame row"),
                    at: self.at(frames_line),
                });
            }
            let mut n = 0usize;
            for tok in text.split_whitespace() {
                if n == channels {
                    let got = text.split_whitespace().count();
                    return Err(BvhError::RowLength {
                        frame: rows,
                        expected: channels,
                        got,
                        detail: format!("`{}` is one value too many", clip(tok)),
                        at: self.at(line),
                    });
                }
                let col = file_to_canon[n];
                let what = || format!("frame {rows}, channel `{}`", clip(&channel_name(col)));
                let tok = Tok { text: tok, line };
                // Rotations may be any finite number of degrees; positions are lengths.
                let v = if is_position[col] { self.length(tok, what)? } else { self.number(tok, what)? };
                if is_position[col] && max_position.is_none_or(|m| v.abs() > m.value) {
                    max_position = Some(MaxPosition { value: v.abs(), frame: rows, column: col, line: Some(line) });
                }
                row[col] = v;
                n += 1;
            }
            if n < channels {
                return Err(BvhError::RowLength {
                    frame: rows,
                    expected: channels,
                    got: n,
                    detail: format!("no value for channel `{}`", clip(&channel_name(file_to_canon[n]))),
                    at: self.at(line),
                });
            }
            data.extend_from_slice(&row);
            rows += 1;
        }
        if channels == 0 && blank_rows < declared {
            return Err(BvhError::FrameCount {
                declared,
                found: format!("the hierarchy has no channels and the file ends after {blank_rows} (empty) frame rows"),
                at: self.at(frames_line),
            });
        }
        if rows != declared && channels > 0 {
            return Err(BvhError::FrameCount {
                declared,
                found: format!("the file ends after {rows} frame rows"),
                at: self.at(frames_line),
            });
        }
        let mut bvh = Bvh::from_parts(self.file, joints, frame_time, declared, data);
        bvh.max_position = max_position;
        Ok(bvh)
    }

    /// Reads a label such as `Frame Time:` however it is split into tokens (`Frame Time:`,
    /// `Frame Time :`, `Frame Time:0.03`, any letter case) and returns the line and text of its
    /// value.
    fn label(&mut self, label: &str) -> Result<(usize, &'a str), BvhError> {
        let want: String = label.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_ascii_lowercase();
        let mut have = String::new();
        let mut first_line = None;
        loop {
            let t = self.next(&format!("`{label} …`"))?;
            first_line.get_or_insert(t.line);
            let lower = t.text.to_ascii_lowercase();
            let joined = format!("{have}{lower}");
            if want.starts_with(&joined) {
                have = joined;
                if have == want {
                    let v = self.next(&format!("the value of `{label}`"))?;
                    return Ok((v.line, v.text));
                }
            } else if joined.starts_with(&want) && want.starts_with(&have) {
                // The value is glued to the label: `Frames:12`. Both strings are ASCII-lowered
                // copies of the token, so the split point is a char boundary of the token.
                let cut = want.len() - have.len();
                if t.text.is_char_boundary(cut) {
                    return Ok((t.line, &t.text[cut..]));
                }
                return Err(self.syntax(t, format!("`{label}`")));
            } else {
                return Err(self.syntax(t, format!("`{label}`")));
            }
        }
    }
}

/// Parses BVH text; `file` is only used in error messages and kept in the result.
pub(crate) fn parse(text: &str, file: Option<PathBuf>) -> Result<Bvh, BvhError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    Parser { lx: Lexer::new(text), file }.parse()
}

/// 1-based line of the text's end (the line a byte appended to `prefix` would be on).
pub(crate) fn line_after(prefix: &str) -> usize {
    let b = prefix.as_bytes();
    let mut line = 1;
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            line += 1;
            if b[i] == b'\r' && b.get(i + 1) == Some(&b'\n') {
                i += 1;
            }
        }
        i += 1;
    }
    line
}
