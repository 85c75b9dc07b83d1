//! What a decode reports: the notices for what was not applied as given.

use std::fmt;

use super::state::{LinkState, FORMAT_VERSION, MAX_LINK_LEN, MAX_PAIRS};

/// Something in a link that was not applied as given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Notice {
    /// A key the format does not know; ignored.
    UnknownKey { key: String },
    /// A value that does not parse or is out of range; the default kept.
    Invalid {
        key: String,
        value: String,
        message: String,
        kept: String,
    },
    /// A key given more than once; the last value wins.
    Repeated { key: String },
    /// A newer format version than this build knows; read as current.
    Version { given: String },
    /// The link was too long (`pairs` false: `len` characters, over
    /// [`MAX_LINK_LEN`]) or had too many pairs (`pairs` true: `len` pairs,
    /// over [`MAX_PAIRS`]).
    TooLong { len: usize, pairs: bool },
    /// Pairs with an empty key (`=`, `==x`): ignored, counted.
    NoKey { count: usize },
}

impl Notice {
    /// The key concerned, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            Notice::UnknownKey { key } | Notice::Invalid { key, .. } | Notice::Repeated { key } => {
                Some(key)
            }
            Notice::Version { .. } => Some("ver"),
            Notice::TooLong { .. } | Notice::NoKey { .. } => None,
        }
    }
}

impl fmt::Display for Notice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Notice::UnknownKey { key } => write!(f, "unknown key `{key}` ignored"),
            Notice::Invalid { key, value, message, kept } => {
                write!(f, "{key} = {value}: {message}; kept {kept}")
            }
            Notice::Repeated { key } => write!(f, "{key} given more than once; used the last value"),
            Notice::Version { given } => write!(
                f,
                "link format version `{given}` is not known to this build; read as version {FORMAT_VERSION}"
            ),
            Notice::TooLong { len, pairs: false } => write!(
                f,
                "link rejected: {len} characters exceeds the limit of {MAX_LINK_LEN} characters; defaults used"
            ),
            Notice::TooLong { len, pairs: true } => write!(
                f,
                "link rejected: {len} pairs exceeds the limit of {MAX_PAIRS} pairs; defaults used"
            ),
            Notice::NoKey { count: 1 } => write!(f, "1 pair without a key ignored"),
            Notice::NoKey { count } => write!(f, "{count} pairs without a key ignored"),
        }
    }
}

/// A decoded link: the state to apply, and what was not applied.
#[derive(Clone, Debug, PartialEq)]
pub struct Decoded {
    pub state: LinkState,
    pub notices: Vec<Notice>,
}

impl Decoded {
    /// The first invalid value, for callers (the CLI) that refuse bad input.
    pub fn first_invalid(&self) -> Option<&Notice> {
        self.notices
            .iter()
            .find(|n| matches!(n, Notice::Invalid { .. } | Notice::TooLong { .. }))
    }
}
