//! Fixed-capacity names for joints, links and frames (no heap).

use core::fmt;

/// Longest name, in bytes, that a [`Name`] holds.
pub const NAME_CAPACITY: usize = 63;

/// A joint, link or frame name stored inline (at most [`NAME_CAPACITY`] bytes of UTF-8).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Name {
    buf: [u8; NAME_CAPACITY],
    len: u8,
}

impl Name {
    /// The empty name.
    pub const EMPTY: Name = Name {
        buf: [0; NAME_CAPACITY],
        len: 0,
    };

    /// Store `s`, or `None` if it is longer than [`NAME_CAPACITY`] bytes.
    #[must_use]
    pub fn new(s: &str) -> Option<Name> {
        let bytes = s.as_bytes();
        if bytes.len() > NAME_CAPACITY {
            return None;
        }
        let mut buf = [0u8; NAME_CAPACITY];
        buf[..bytes.len()].copy_from_slice(bytes);
        Some(Name {
            buf,
            len: bytes.len() as u8,
        })
    }

    /// Store `s`, cutting it at a character boundary if it is too long (for error messages).
    #[must_use]
    pub fn truncated(s: &str) -> Name {
        let mut end = s.len().min(NAME_CAPACITY);
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        Name::new(&s[..end]).unwrap_or(Name::EMPTY)
    }

    /// The name as a string slice.
    #[must_use]
    pub fn as_str(&self) -> &str {
        // Only ever filled from a `&str` cut at a character boundary.
        core::str::from_utf8(&self.buf[..self.len as usize]).unwrap_or("")
    }
}

impl Default for Name {
    fn default() -> Self {
        Name::EMPTY
    }
}

impl core::ops::Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<str> for Name {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}
