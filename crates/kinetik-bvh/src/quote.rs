//! Quoting input in error messages without echoing megabytes of it (the same rule as
//! kinetik-urdf's).

use std::borrow::Cow;

/// Quoted input (a name, a value, a token) up to this many characters is shown whole.
pub(crate) const QUOTE_MAX: usize = 48;

/// Characters kept of longer input, which is followed by `… (N bytes)`.
const QUOTE_KEEP: usize = 40;

/// `text` itself if it has at most [`QUOTE_MAX`] characters, else its first 40 characters and
/// `… (N bytes)`, so that a 10 MB token in a file does not become a 10 MB error message.
pub(crate) fn clip(text: &str) -> Cow<'_, str> {
    if text.len() <= QUOTE_MAX || text.char_indices().nth(QUOTE_MAX).is_none() {
        return Cow::Borrowed(text);
    }
    let cut = text.char_indices().nth(QUOTE_KEEP).map_or(text.len(), |(i, _)| i);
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
