//! Random mutations of a file's text for the loaders' fuzz tests: deleted ranges, inserted
//! bytes, swapped characters, truncation, duplicated lines.

use proptest::prelude::*;

/// The fuzz budget: cases per target, `TURSIOPS_FUZZ_CASES` or 4096 (what CI runs).
pub const DEFAULT_FUZZ_CASES: u32 = 4096;

/// The proptest configuration of every loader's fuzz target: [`DEFAULT_FUZZ_CASES`]
/// cases, or as many as `TURSIOPS_FUZZ_CASES` says.
#[must_use]
pub fn fuzz_config() -> ProptestConfig {
    let cases = std::env::var("TURSIOPS_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_FUZZ_CASES);
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

/// One edit of a text.
#[derive(Debug, Clone)]
pub enum Mutation {
    Delete(usize, usize),
    Insert(usize, String),
    Replace(usize, char),
    Truncate(usize),
    DuplicateLine(usize),
}

/// Any one edit.
pub fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (
            any::<usize>(),
            prop_oneof![
                Just("nan".to_string()),
                Just("-1e308".to_string()),
                Just("\"".to_string()),
                Just("]".to_string()),
                Just("<".to_string()),
                Just("1e999".to_string()),
                "\\PC{0,12}"
            ]
        )
            .prop_map(|(a, s)| Mutation::Insert(a, s)),
        (any::<usize>(), any::<char>()).prop_map(|(a, c)| Mutation::Replace(a, c)),
        any::<usize>().prop_map(Mutation::Truncate),
        any::<usize>().prop_map(Mutation::DuplicateLine),
    ]
}

/// `text` with the edits applied in turn.
pub fn apply(text: &str, muts: &[Mutation]) -> String {
    let mut s: Vec<char> = text.chars().collect();
    for m in muts {
        let n = s.len().max(1);
        match m {
            Mutation::Delete(a, k) => {
                let a = a % n;
                let b = (a + k).min(s.len());
                if a < b {
                    s.drain(a..b);
                }
            }
            Mutation::Insert(a, t) => {
                let a = a % (s.len() + 1);
                for (i, c) in t.chars().enumerate() {
                    s.insert(a + i, c);
                }
            }
            Mutation::Replace(a, c) => {
                if !s.is_empty() {
                    let a = a % s.len();
                    s[a] = *c;
                }
            }
            Mutation::Truncate(a) => s.truncate(a % n),
            Mutation::DuplicateLine(a) => {
                let text: String = s.iter().collect();
                let lines: Vec<&str> = text.lines().collect();
                if !lines.is_empty() {
                    let k = a % lines.len();
                    let mut out: Vec<&str> = lines.clone();
                    out.insert(k, lines[k]);
                    s = out.join("\n").chars().collect();
                }
            }
        }
    }
    s.into_iter().collect()
}
