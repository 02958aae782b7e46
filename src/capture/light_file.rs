//! The RTI light file `dirs.lp`: a count line, then `FILENAME lx ly lz` per image.
//!
//! Real files disagree with themselves: counts that differ from the rows, trailing spaces,
//! blank lines. The rows are the truth; a wrong count is a warning, not an error.

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::LightDirection;
use crate::error::{Error, Result};

/// One row of a light file.
#[derive(Debug, Clone, PartialEq)]
pub struct LightFileEntry {
    /// The image's path as written in the file, relative to the file's folder.
    pub file: PathBuf,
    /// Direction toward the light as written (unit length in well-formed files).
    pub direction: Vec3,
    /// That direction as angles.
    pub light: LightDirection,
}

/// A parsed light file and what it noticed on the way.
#[derive(Debug, Clone, PartialEq)]
pub struct LightFile {
    pub entries: Vec<LightFileEntry>,
    pub warnings: Vec<String>,
}

/// Reads and parses a light file.
pub fn read_light_file(path: &Path) -> Result<LightFile> {
    let text = crate::io::input_file::read_text_file(path, "a light file (dirs.lp)")?;
    parse_light_file(&text, path)
}

/// Parses the text of a light file; `path` only names it in messages.
pub fn parse_light_file(text: &str, path: &Path) -> Result<LightFile> {
    let error = |line: usize, message: String| Error::LightFile {
        path: path.to_path_buf(),
        line,
        message,
    };
    // Editors on Windows start UTF-8 files with a byte-order mark; it is not part of the count.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(index, line)| (index + 1, line.trim()))
        .filter(|(_, line)| !line.is_empty());

    let (count_line, count_text) = lines
        .next()
        .ok_or_else(|| error(1, "the file is empty: expected a count line".into()))?;
    let declared_count: usize = count_text.parse().map_err(|_| {
        error(
            count_line,
            format!("expected the number of images, found {count_text:?}"),
        )
    })?;

    let mut entries = Vec::new();
    let mut named_on = std::collections::HashMap::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split_whitespace().collect();
        if fields.len() != 4 {
            return Err(error(
                line,
                format!(
                    "expected `FILENAME lx ly lz`, found {} fields in {row:?}",
                    fields.len()
                ),
            ));
        }
        let mut components = [0.0f64; 3];
        for (component, text) in components.iter_mut().zip(&fields[1..]) {
            *component = text
                .parse::<f64>()
                .ok()
                .filter(|value| value.is_finite())
                .ok_or_else(|| {
                    error(
                        line,
                        format!("expected a finite number for the light direction, found {text:?}"),
                    )
                })?;
        }
        // Only the direction matters: a row beyond f32's range (9.8e307) is scaled into it.
        let largest = components.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        let scale = if largest > f32::MAX as f64 {
            1.0 / largest
        } else {
            1.0
        };
        let direction = Vec3::from(components.map(|c| (c * scale) as f32));
        let file = PathBuf::from(fields[0]);
        if let Some(first) = named_on.get(&file) {
            return Err(error(
                line,
                format!(
                    "{} is already named on line {first}: expected each image once (one light \
                     per photograph)",
                    file.display()
                ),
            ));
        }
        named_on.insert(file.clone(), line);
        let light = LightDirection::from_vector(direction)
            .filter(|_| direction.abs().max_element() >= 1e-6)
            .ok_or_else(|| {
                error(
                    line,
                    "the light direction is the zero vector: expected a unit vector".into(),
                )
            })?;
        entries.push(LightFileEntry {
            file,
            direction,
            light,
        });
    }

    let mut warnings = Vec::new();
    if entries.len() != declared_count {
        warnings.push(format!(
            "{}: the count line says {declared_count} images but {} rows follow; using the rows",
            path.display(),
            entries.len()
        ));
    }
    Ok(LightFile { entries, warnings })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn survives_trailing_spaces_blank_lines_and_a_wrong_count() {
        let text = "3   \n\na.jpg 0 0 1\n\n b.jpg 0.5 0 0.866 \n";
        let parsed = parse_light_file(text, Path::new("dirs.lp")).unwrap();
        assert_eq!(parsed.entries.len(), 2);
        assert_eq!(parsed.entries[1].file, PathBuf::from("b.jpg"));
        assert_eq!(parsed.warnings.len(), 1);
    }

    #[test]
    fn one_image_named_twice_is_refused_and_a_huge_finite_row_is_a_direction() {
        let twice = "2\na.jpg 0 0 1\na.jpg 0.5 0 0.866\n";
        let message = parse_light_file(twice, Path::new("dirs.lp"))
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("line 3") && message.contains("line 2"),
            "{message}"
        );
        let huge = "1\na.jpg 9.8e307 0 9.8e307\n";
        let parsed = parse_light_file(huge, Path::new("dirs.lp")).unwrap();
        let elevation = parsed.entries[0].light.elevation_deg;
        assert!((elevation - 45.0).abs() < 1e-3, "{elevation}");
    }

    #[test]
    fn rejects_a_row_with_missing_numbers_naming_its_line() {
        let text = "2\na.jpg 0 0 1\nb.jpg 0 0\n";
        let message = parse_light_file(text, Path::new("dirs.lp"))
            .unwrap_err()
            .to_string();
        assert!(message.contains("line 3"), "{message}");
    }

    #[test]
    fn reads_a_byte_order_mark_and_vectors_whose_length_overflows() {
        let text = "\u{feff}2\na.jpg 3e38 0 3e38\nb.jpg 0.001 0 0.001\n";
        let parsed = parse_light_file(text, Path::new("dirs.lp")).unwrap();
        assert!(parsed.warnings.is_empty(), "{:?}", parsed.warnings);
        for entry in &parsed.entries {
            assert!((entry.light.elevation_deg - 45.0).abs() < 1e-3, "{entry:?}");
        }
    }

    #[test]
    fn rejects_a_count_that_is_not_a_number() {
        assert!(parse_light_file("lots\na.jpg 0 0 1\n", Path::new("x")).is_err());
        assert!(parse_light_file("", Path::new("x")).is_err());
        assert!(parse_light_file("1\na.jpg 0 nan 1\n", Path::new("x")).is_err());
    }
}
