//! What the fuzz tests share (the measured-data readers' here, the CLI batch's by path): how many
//! cases to run, the tokens CSV readers branch on, and the inputs: arbitrary bytes, a soup of
//! tokens, or a valid file with a few tokens spliced in (and, optionally, cut short).

use proptest::prelude::*;

/// The number of inputs: `$PITTED_FUZZ_CASES`, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PITTED_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Tokens every CSV reader of the project branches on: numbers of every form, signs,
/// separators, quotes, line ends, the byte-order mark, invalid UTF-8 and the angle columns.
pub const CSV_TOKENS: &[&[u8]] = &[
    b"0",
    b"1",
    b"2",
    b"5",
    b"9",
    b"10",
    b"30",
    b"45",
    b"89",
    b"90",
    b"91",
    b"180",
    b"-",
    b"+",
    b".",
    b"e",
    b"E",
    b"-30",
    b"0.5",
    b"1e308",
    b"1e-320",
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"3.14159",
    b"1.5707963",
    b"-0",
    b",",
    b",",
    b",",
    b" ",
    b"\t",
    b"\n",
    b"\n",
    b"\r\n",
    b"\r",
    b"\"",
    b"\"\"",
    b"#",
    b"\xEF\xBB\xBF",
    b"\xFF",
    b"\xC3",
    b"\xCE\xB8",
    b"theta_i",
    b"phi_i",
    b"theta_o",
    b"phi_o",
    b"note",
    b"x",
];

/// The inputs of one fuzz test.
pub struct Inputs {
    /// [`CSV_TOKENS`] and the reader's own (its column names).
    pub tokens: Vec<&'static [u8]>,
    /// A file the reader accepts, into which tokens are spliced.
    pub valid: &'static [u8],
    /// The most tokens in a soup.
    pub soup: usize,
    /// The most arbitrary bytes.
    pub bytes: usize,
    /// Whether a spliced file is sometimes cut short.
    pub truncate: bool,
}

impl Inputs {
    /// [`CSV_TOKENS`] with `own` added, the other settings as given.
    pub fn new(own: &[&'static [u8]], valid: &'static [u8], soup: usize, bytes: usize) -> Inputs {
        Inputs {
            tokens: [CSV_TOKENS, own].concat(),
            valid,
            soup,
            bytes,
            truncate: false,
        }
    }

    /// Arbitrary bytes, or a soup of tokens, or the valid file with a few tokens spliced in.
    pub fn strategy(&self) -> impl Strategy<Value = Vec<u8>> {
        let token = || prop::sample::select(self.tokens.clone());
        let soup = prop::collection::vec(token(), 0..self.soup).prop_map(|t| t.concat());
        let (valid, truncate) = (self.valid, self.truncate);
        let spliced = (
            prop::collection::vec((any::<prop::sample::Index>(), token()), 0..4),
            any::<prop::sample::Index>(),
        )
            .prop_map(move |(edits, cut)| {
                let mut v = valid.to_vec();
                for (at, token) in edits {
                    let k = at.index(v.len() + 1);
                    v.splice(k..k, token.iter().copied());
                }
                // sometimes the file ends early
                if truncate && cut.index(4) == 0 {
                    v.truncate(cut.index(v.len() + 1));
                }
                v
            });
        prop_oneof![
            prop::collection::vec(any::<u8>(), 0..self.bytes),
            soup,
            spliced
        ]
    }
}
