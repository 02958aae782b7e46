//! JSON errors in the words of the file's reader: serde names Rust's integer types (`expected
//! u32`) and calls a whole number too large for 64 bits a "floating point"; a user who typed
//! `"size": 1180591620717411303424` wants to read the range the field takes.

/// `error`'s message with Rust's integer types named by their ranges.
pub fn json_error_words(error: &serde_json::Error) -> String {
    let mut text = error.to_string();
    for (name, range) in [
        ("u8", "0 to 255"),
        ("u16", "0 to 65535"),
        ("u32", "0 to 4294967295"),
        ("u64", "0 to 18446744073709551615"),
        ("usize", "0 to 18446744073709551615"),
        ("i32", "-2147483648 to 2147483647"),
        ("i64", "-9223372036854775808 to 9223372036854775807"),
    ] {
        let expected = format!("expected {name}");
        if let Some(at) = text.find(&expected) {
            let after = at + expected.len();
            // Only the whole word: `expected u32` but not `expected u32s`.
            if text[after..].starts_with(|c: char| c.is_alphanumeric()) {
                continue;
            }
            text.replace_range(at..after, &format!("expected a whole number from {range}"));
            text = text.replacen(
                "invalid type: floating point",
                "invalid value: the number",
                1,
            );
            break;
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(json: &str) -> String {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Settings {
            size: u32,
        }
        json_error_words(&serde_json::from_str::<Settings>(json).unwrap_err())
    }

    #[test]
    fn integer_fields_are_named_by_their_range() {
        let huge = words(r#"{"size": 1180591620717411303424}"#);
        assert!(
            huge.starts_with(
                "invalid value: the number `1.1805916207174113e+21`, expected a whole number \
                 from 0 to 4294967295 at line 1"
            ),
            "{huge}"
        );
        let negative = words(r#"{"size": -3}"#);
        assert!(
            negative.starts_with(
                "invalid value: integer `-3`, expected a whole number from 0 to 4294967295"
            ),
            "{negative}"
        );
        assert!(!words(r#"{"size": 1.5}"#).contains("u32"));
        // Other errors keep serde's words.
        assert!(words(r#"{"size": 1"#).starts_with("EOF while parsing"));
    }
}
