//! The schema page against the loader: its example parses, and every key the loader accepts
//! (serde lists them when it meets an unknown one) appears on the page.

use std::path::Path;

use crate::file::SceneFile;

const PAGE: &str = include_str!("../../schema.md");

/// The page's TOML blocks.
fn blocks() -> Vec<&'static str> {
    PAGE.split("```toml\n").skip(1).map(|b| &b[..b.find("```").unwrap()]).collect()
}

#[test]
fn the_example_parses() {
    let example = blocks()[0];
    // The example lists each light type once and one object: as written it is one file.
    SceneFile::parse(example, Path::new("schema.toml")).unwrap_or_else(|e| panic!("{e}"));
    for more in &blocks()[1..] {
        SceneFile::parse(more, Path::new("schema.toml")).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// The keys serde expects in the table that `prefix` opens, from the error an unknown key gives.
fn expected_keys(prefix: &str) -> Vec<String> {
    let text = format!("{prefix}no_such_key_here = 1\n");
    let error = SceneFile::parse(&text, Path::new("keys.toml")).unwrap_err().to_string();
    let list = error.split("expected one of").nth(1).unwrap_or_else(|| panic!("{prefix}: {error}"));
    list.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

#[test]
fn every_key_the_loader_accepts_is_on_the_page() {
    let tables = [
        ("top level", ""),
        ("[output]", "[output]\n"),
        ("[camera]", "[camera]\n"),
        ("[[lights]]", "[[lights]]\ntype = \"point\"\n"),
        ("[[objects]]", "[[objects]]\nmesh = \"cube\"\n"),
        ("[objects.material]", "[[objects]]\nmesh = \"cube\"\n[objects.material]\n"),
    ];
    let mut missing = Vec::new();
    for (table, prefix) in tables {
        let keys = expected_keys(prefix);
        assert!(keys.len() > 2, "{table}: {keys:?}");
        for key in keys {
            let written = [
                format!("\n{key} ="),
                format!("\n# {key} ="),
                format!("`{key}`"),
                format!("`{key} ="),
                format!("[{key}]"),
                format!(".{key}]"),
            ];
            if !written.iter().any(|w| PAGE.contains(w.as_str())) {
                missing.push(format!("{table} `{key}`"));
            }
        }
    }
    assert!(missing.is_empty(), "not on the schema page: {}", missing.join(", "));
}
