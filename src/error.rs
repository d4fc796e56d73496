//! Errors of the library. Every message names the field and the bad value.
use thiserror::Error;

/// An error raised by delam.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A user-supplied value is out of range or inconsistent.
    #[error("invalid input: {field} = {value}: {expected}")]
    InvalidInput {
        /// Key path of the field, e.g. `materials.T300.nu12`.
        field: String,
        /// The offending value, as written.
        value: String,
        /// What was expected instead.
        expected: String,
    },
    /// A file could not be read or parsed.
    #[error("{file}: {message}")]
    File {
        /// Path of the file.
        file: String,
        /// What went wrong (for TOML: line, column and the offending key or value).
        message: String,
    },
    /// A computation broke down (inverted element, non-finite value, ...).
    #[error("computation failed: {0}")]
    Computation(String),
}

impl Error {
    /// Shorthand for [`Error::InvalidInput`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl ToString,
        expected: impl Into<String>,
    ) -> Self {
        Error::InvalidInput {
            field: field.into(),
            value: readable_number(value.to_string()),
            expected: expected.into(),
        }
    }
}

impl Error {
    /// Prefix the field of an input error with the file it came from.
    pub fn in_file(self, file: &str) -> Self {
        match self {
            Error::InvalidInput {
                field,
                value,
                expected,
            } => Error::InvalidInput {
                field: format!("{file}: {field}"),
                value,
                expected,
            },
            other => other,
        }
    }

    /// Process exit code: 2 for bad input, 1 for a failed computation.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::InvalidInput { .. } | Error::File { .. } => 2,
            Error::Computation(_) => 1,
        }
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// A number as the user would write it: Rust prints 1e308 as 309 digits; such a value (more
/// than 16 characters that parse as a number) is shown in exponent form.
fn readable_number(text: String) -> String {
    match text.parse::<f64>() {
        Ok(x) if text.len() > 16 && x.is_finite() => format!("{x:e}"),
        _ => text,
    }
}

/// An operating-system error in the user's terms: what went wrong, without Rust's or the
/// kernel's codes ("File exists (os error 17)" becomes "it already exists").
pub fn io_reason(e: &std::io::Error) -> String {
    use std::io::ErrorKind;
    match e.kind() {
        ErrorKind::NotFound => "no such file or folder".into(),
        ErrorKind::PermissionDenied => "permission denied".into(),
        ErrorKind::AlreadyExists => "it already exists".into(),
        ErrorKind::InvalidData => "it is not text (invalid UTF-8)".into(),
        ErrorKind::UnexpectedEof => "the file ends early".into(),
        _ => {
            let text = e.to_string();
            match text.find(" (os error") {
                Some(i) => text[..i].to_string(),
                None => text,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn huge_numbers_are_shown_in_exponent_form() {
        let e = super::Error::invalid("v", 1e308, "small");
        assert!(e.to_string().contains("v = 1e308:"), "{e}");
        let e = super::Error::invalid("v", 51.5, "small");
        assert!(e.to_string().contains("v = 51.5:"), "{e}");
    }

    #[test]
    fn io_errors_read_without_os_codes() {
        let e = std::io::Error::from_raw_os_error(17);
        assert_eq!(super::io_reason(&e), "it already exists");
        let e = std::io::Error::from_raw_os_error(21);
        assert!(
            !super::io_reason(&e).contains("os error"),
            "{}",
            super::io_reason(&e)
        );
    }
}
