//! Quoting input in error messages without echoing megabytes of it: one rule for the URDF and
//! BVH loaders and the CLI (issue 12: a 10 MB field was echoed whole).

use std::borrow::Cow;

/// Quoted input (a name, a value, a token) up to this many characters is shown whole.
pub const QUOTE_MAX: usize = 48;

/// Characters kept of longer input, which is followed by `… (N bytes)`.
const QUOTE_KEEP: usize = 40;

/// `text` itself if it has at most [`QUOTE_MAX`] characters, else its first 40 characters and
/// `… (N bytes)`, so that a 10 MB token in a file does not become a 10 MB error message.
pub fn clip(text: &str) -> Cow<'_, str> {
    clip_to(text, QUOTE_MAX, QUOTE_KEEP)
}

/// `text` itself if it has at most `max` characters, else its first `keep` and `… (N bytes)`.
pub fn clip_to(text: &str, max: usize, keep: usize) -> Cow<'_, str> {
    if text.len() <= max || text.char_indices().nth(max).is_none() {
        return Cow::Borrowed(text);
    }
    let cut = text.char_indices().nth(keep).map_or(text.len(), |(i, _)| i);
    Cow::Owned(format!("{}… ({} bytes)", &text[..cut], text.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_text_is_kept_and_long_text_is_cut_on_a_char_boundary() {
        assert_eq!(clip("panda_joint1"), "panda_joint1");
        let name = "a".repeat(QUOTE_MAX);
        assert_eq!(clip(&name), name.as_str());
        // 49 two-byte characters (98 bytes): cut to 40 characters.
        let long = "é".repeat(QUOTE_MAX + 1);
        assert_eq!(clip(&long), format!("{}… (98 bytes)", "é".repeat(40)));
        let huge = "x".repeat(10_000_000);
        assert_eq!(clip(&huge).len(), 40 + "… (10000000 bytes)".len());
    }
}
