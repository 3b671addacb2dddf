//! Syntax errors located for a reader: serde's TOML errors carry a byte span; this turns it
//! into a line, a column and the key path (`lights[2].attenuation`) in force there.

use std::path::Path;

use crate::{ErrorKind, SceneError};

/// A TOML or schema error (serde's), located: line and column, and the key path in force.
pub(crate) fn syntax_error(text: &str, file: &Path, error: toml::de::Error) -> SceneError {
    let position = error.span().map(|span| line_column(text, span.start));
    // serde's messages name the key for unknown fields and wrong types; give the path too.
    let key = error.span().and_then(|span| key_path_at(text, span.start));
    SceneError {
        file: file.to_path_buf(),
        key,
        position,
        message: error.message().to_string(),
        kind: ErrorKind::BadInput,
    }
}

/// 1-based line and column of a byte offset.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The table path in force at a byte offset (`[[lights]]` → `lights[k]`), plus the key on
/// that line, for syntax-level errors.
fn key_path_at(text: &str, offset: usize) -> Option<String> {
    let mut table = String::new();
    let mut counts: std::collections::HashMap<String, usize> = Default::default();
    let mut key = None;
    let mut position = 0;
    for line in text.split_inclusive('\n') {
        let start = position;
        position += line.len();
        let trimmed = line.trim();
        if start > offset {
            break;
        }
        if let Some(name) = trimmed.strip_prefix("[[").and_then(|t| t.split("]]").next()) {
            let name = name.trim().to_string();
            let k = counts.entry(name.clone()).or_insert(0);
            // A nested array of tables indexes its parent's last element.
            table = format!("{}[{}]", name.replace('.', "[last]."), *k);
            *k += 1;
            key = None;
        } else if let Some(name) = trimmed.strip_prefix('[').and_then(|t| t.split(']').next()) {
            let name = name.trim();
            table = match name.rsplit_once('.') {
                Some((parent, child)) => match counts.get(parent) {
                    Some(k) => format!("{parent}[{}].{child}", k - 1),
                    None => name.to_string(),
                },
                None => name.to_string(),
            };
            key = None;
        } else if let Some((k, _)) = trimmed.split_once('=') {
            if position > offset {
                key = Some(k.trim().to_string());
            }
        }
    }
    match (table.is_empty(), key) {
        (true, None) => None,
        (true, Some(k)) => Some(k),
        (false, None) => Some(table),
        (false, Some(k)) => Some(format!("{table}.{k}")),
    }
}
