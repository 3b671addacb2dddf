//! The OBJ text parsed in parallel: cut at line ends into chunks, one chunk a thread.
//!
//! Two passes over the chunks, both in parallel:
//! 1. [`count_chunk`] counts what each chunk holds (lines, `v`/`vt`/`vn` lines, face corners,
//!    parts) without parsing a number, so that the [`Budget`](crate::Budget) is checked
//!    before anything is allocated, and each chunk learns how many `v`, `vt` and `vn` lines
//!    come before it (indices are relative to them);
//! 2. [`parse_chunk`] parses each chunk with those counts, checking every line by the rules
//!    of [`check_obj`](crate::check_obj) and with its messages. Each chunk stops at its first
//!    bad line, so the earliest chunk's error is the file's first.
//!
//! The faces are triangulated as fans; [`Chunk::events`] keeps where the `o`, `g` and
//! `usemtl` lines fall between the triangles, so that the file is split into parts as a
//! sequential reader would split it.

use glam::{Vec2, Vec3};

use crate::input::escape_control;

/// No `vt` or `vn` at a corner.
pub(crate) const NONE: u32 = u32::MAX;

/// A face corner: its 0-based `v`, `vt` and `vn` ([`NONE`] where absent).
pub(crate) type Corner = [u32; 3];

/// The `v`, `vt` and `vn` lines seen before a line.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Seen {
    pub v: i64,
    pub vt: i64,
    pub vn: i64,
}

/// Parses a face corner (`v`, `v/vt`, `v//vn`, `v/vt/vn`; negative indices count back from
/// the lines seen so far), checking that each index refers to a line before it.
pub(crate) fn parse_corner(corner: &str, seen: &Seen) -> Result<Corner, String> {
    let mut out = [NONE; 3];
    // Fields between slashes (a byte split: `/` is ASCII, so each field is a `str`).
    let mut rest = Some(corner);
    let mut parts = std::iter::from_fn(|| {
        let field = rest?;
        match field.as_bytes().iter().position(|&b| b == b'/') {
            Some(slash) => {
                rest = Some(&field[slash + 1..]);
                Some(&field[..slash])
            }
            None => {
                rest = None;
                Some(field)
            }
        }
    });
    let before = [("v", seen.v), ("vt", seen.vt), ("vn", seen.vn)];
    let mut k = 0;
    for part in parts.by_ref().take(3) {
        if k == 0 && part.is_empty() {
            break;
        }
        if !part.is_empty() {
            let (name, before) = before[k];
            let index: i64 = match small_integer(part.as_bytes()) {
                Some(index) => index,
                None => part.parse().map_err(|_| {
                    format!("`{}` in `{}` is not an index", escape_control(part), escape_control(corner))
                })?,
            };
            let resolved = if index < 0 { before + index } else { index - 1 };
            if index == 0 || resolved < 0 || resolved >= before {
                return Err(format!(
                    "{name} index {index} is out of range (the file has {before} `{name}` lines before this one)"
                ));
            }
            // `before` counts lines of a file within the budget: far below u32::MAX.
            out[k] = resolved as u32;
        }
        k += 1;
    }
    if k == 0 || parts.next().is_some() {
        return Err(format!("`{}` is not a face vertex (v, v/vt, v//vn or v/vt/vn)", escape_control(corner)));
    }
    Ok(out)
}

/// An optionally signed decimal integer of at most 18 digits (what `str::parse` reads, without
/// its overhead); `None` for anything else, which `str::parse` then reads or refuses.
fn small_integer(bytes: &[u8]) -> Option<i64> {
    let (negative, digits) = match bytes.first()? {
        b'-' => (true, &bytes[1..]),
        b'+' => (false, &bytes[1..]),
        _ => (false, bytes),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut value = 0i64;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        value = value * 10 + i64::from(d - b'0');
    }
    Some(if negative { -value } else { value })
}

/// The lines of a text, each with its end (`split_inclusive('\n')`, for short lines faster).
pub(crate) fn lines(text: &str) -> impl Iterator<Item = &str> {
    let bytes = text.as_bytes();
    let mut at = 0;
    std::iter::from_fn(move || {
        if at >= bytes.len() {
            return None;
        }
        let end = bytes[at..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| at + i + 1);
        // Cut after an ASCII `\n`: a character boundary.
        let line = &text[at..end];
        at = end;
        Some(line)
    })
}

/// Parses the numbers after the keyword: at least `minimum`, at most `maximum`, finite. Reads
/// at most `maximum + 1` fields, however long the line.
pub(crate) fn floats<'a>(
    fields: impl Iterator<Item = &'a str>,
    minimum: usize,
    maximum: usize,
    what: &str,
) -> Result<Vec<f32>, String> {
    let fields: Vec<&str> = fields.take(maximum + 1).collect();
    if fields.len() < minimum {
        return Err(format!("`{what}` needs {minimum} numbers, found {}", fields.len()));
    }
    if fields.len() > maximum {
        return Err(format!("`{what}` takes at most {maximum} numbers, found more"));
    }
    fields
        .iter()
        .map(|f| match f.parse::<f32>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => match f.parse::<f64>() {
                Ok(x) if x.is_finite() => Err(format!(
                    "`{what}` has `{}`, beyond the range of a 32-bit float (±3.4e38)",
                    escape_control(f)
                )),
                _ => Err(format!("`{what}` has a non-finite number `{}`", escape_control(f))),
            },
            Err(_) => Err(format!("`{what}` has `{}`, which is not a number", escape_control(f))),
        })
        .collect()
}

/// A `v` line's numbers checked: its position (divided by `w` where given) and its color.
pub(crate) fn parse_position<'a>(
    fields: impl Iterator<Item = &'a str>,
) -> Result<(Vec3, Option<Vec3>), String> {
    let numbers = floats(fields, 3, 6, "v")?;
    let p = Vec3::new(numbers[0], numbers[1], numbers[2]);
    match numbers.len() {
        3 => Ok((p, None)),
        4 if numbers[3] == 0.0 => Err("`v` has w = 0".into()),
        4 => Ok((p / numbers[3], None)),
        5 => Err("`v` takes 3 numbers, 4 (with w) or 6 (with a color), found 5".into()),
        _ => Ok((p, Some(Vec3::new(numbers[3], numbers[4], numbers[5])))),
    }
}

/// A line without its end, its comment (from `#`) and, on the file's first line, a byte-order
/// mark: the part the keywords read.
pub(crate) fn content(raw_with_end: &str, first_of_file: bool) -> &str {
    let mut raw = raw_with_end.trim_end_matches(['\n', '\r']);
    if first_of_file {
        raw = raw.trim_start_matches('\u{feff}');
    }
    match raw.as_bytes().iter().position(|&b| b == b'#') {
        // Before an ASCII `#`: a character boundary.
        Some(hash) => &raw[..hash],
        None => raw,
    }
}

/// The text cut into about `pieces` chunks of whole lines (each but the last ends with `\n`).
pub(crate) fn cut(text: &str, pieces: usize) -> Vec<&str> {
    let pieces = pieces.max(1);
    let target = text.len().div_ceil(pieces).max(1);
    let mut chunks = Vec::with_capacity(pieces);
    let mut rest = text;
    while !rest.is_empty() {
        let end = if rest.len() <= target {
            rest.len()
        } else {
            // The first line end at or after the target (a chunk may be one long line).
            rest.as_bytes()[target..].iter().position(|&b| b == b'\n').map_or(rest.len(), |i| target + i + 1)
        };
        let (chunk, after) = rest.split_at(end);
        chunks.push(chunk);
        rest = after;
    }
    chunks
}

/// What [`count_chunk`] finds in a chunk.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Counts {
    /// Lines (the pieces `split_inclusive('\n')` gives).
    pub lines: usize,
    /// `v`, `vt` and `vn` lines.
    pub seen: Seen,
    /// Face corners, and triangles after fan triangulation (a face of fewer than three
    /// corners counts none: the parse refuses it).
    pub corners: u64,
    pub triangles: u64,
    /// `o`, `g` and `usemtl` lines.
    pub parts: u64,
    /// The chunk's first `v` line (0-based within the chunk) and whether it has a color.
    pub first_position: Option<(usize, bool)>,
}

/// Counts a chunk's lines, `v`/`vt`/`vn` lines, corners and parts, parsing no number: one pass
/// over the bytes, reading each line as [`content`] and `split_ascii_whitespace` would (only a
/// face's fields, and the first `v`'s, are looked at past the keyword).
pub(crate) fn count_chunk(text: &str, file_start: bool) -> Counts {
    let bytes = text.as_bytes();
    let n = bytes.len();
    let mut counts = Counts::default();
    // The fields from `i` to the line's end or comment; `i` left at the line's `\n` or end.
    let fields = |i: &mut usize| -> u64 {
        let (mut count, mut inside) = (0, false);
        while *i < n && bytes[*i] != b'\n' && bytes[*i] != b'#' {
            let space = bytes[*i].is_ascii_whitespace();
            count += u64::from(!space && !inside);
            inside = !space;
            *i += 1;
        }
        count
    };
    let mut at = 0;
    while at < n {
        let number = counts.lines;
        counts.lines += 1;
        let mut i = at;
        if file_start && number == 0 {
            while bytes[i..].starts_with("\u{feff}".as_bytes()) {
                i += 3;
            }
        }
        while i < n && bytes[i] != b'\n' && bytes[i].is_ascii_whitespace() {
            i += 1;
        }
        let start = i;
        while i < n && !bytes[i].is_ascii_whitespace() && bytes[i] != b'#' {
            i += 1;
        }
        match &bytes[start..i] {
            b"v" => {
                if counts.first_position.is_none() {
                    counts.first_position = Some((number, fields(&mut i) == 6));
                }
                counts.seen.v += 1;
            }
            b"vt" => counts.seen.vt += 1,
            b"vn" => counts.seen.vn += 1,
            b"f" => {
                let corners = fields(&mut i);
                counts.corners += corners;
                counts.triangles += corners.saturating_sub(2);
            }
            b"o" | b"g" | b"usemtl" => counts.parts += 1,
            _ => {}
        }
        at = bytes[i..].iter().position(|&b| b == b'\n').map_or(n, |k| i + k + 1);
    }
    counts
}

/// Where a part boundary falls: before triangle `at` of its chunk.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Event {
    /// Triangles of the chunk before it.
    pub at: usize,
    /// What the line starts.
    pub kind: EventKind,
}

/// An `o`/`g` line (a new part's name) or a `usemtl` line (a material's name).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum EventKind {
    Name(String),
    Material(String),
}

/// A chunk parsed: its vertices, triangles and part boundaries, or the line it stops at.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    pub positions: Vec<Vec3>,
    pub colors: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub normals: Vec<Vec3>,
    pub triangles: Vec<[Corner; 3]>,
    pub events: Vec<Event>,
    /// `(line, name)` of each `mtllib` (1-based lines of the file).
    pub libraries: Vec<(usize, String)>,
    /// The first bad line (1-based) and what is wrong with it.
    pub error: Option<(usize, String)>,
}

/// Where a chunk sits in the file.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start {
    /// The file's 1-based number of the chunk's first line.
    pub line: usize,
    /// The lines seen before the chunk.
    pub seen: Seen,
    /// Whether the chunk starts the file (its first line may start with a byte-order mark).
    pub file_start: bool,
    /// The file's first `v` line (1-based) and whether it has a color: all or none must.
    pub first_position: Option<(usize, bool)>,
}

/// Parses a chunk (see the [module docs](self)), with room for what `counts` found.
pub(crate) fn parse_chunk(text: &str, start: Start, counts: &Counts) -> Chunk {
    let mut chunk = Chunk {
        positions: Vec::with_capacity(counts.seen.v as usize),
        colors: Vec::new(),
        uvs: Vec::with_capacity(counts.seen.vt as usize),
        normals: Vec::with_capacity(counts.seen.vn as usize),
        triangles: Vec::with_capacity(counts.triangles as usize),
        ..Chunk::default()
    };
    if start.first_position.is_some_and(|(_, colored)| colored) {
        chunk.colors.reserve(counts.seen.v as usize);
    }
    let mut seen = start.seen;
    let mut face: Vec<Corner> = Vec::new();
    for (number, raw) in lines(text).enumerate() {
        let line_no = start.line + number;
        let line = content(raw, start.file_start && number == 0);
        let mut fields = line.split_ascii_whitespace();
        let Some(keyword) = fields.next() else { continue };
        let result: Result<(), String> = (|| {
            match keyword {
                "v" => {
                    let (p, color) = parse_position(fields)?;
                    if let Some((first_line, first)) = start.first_position {
                        if first != color.is_some() {
                            return Err(format!(
                                "this `v` {} a color but the one on line {first_line} {}: all or none must",
                                if color.is_some() { "has" } else { "has no" },
                                if first { "has" } else { "has not" }
                            ));
                        }
                    }
                    chunk.positions.push(p);
                    if let Some(c) = color {
                        chunk.colors.push(c);
                    }
                    seen.v += 1;
                }
                "vt" => {
                    let numbers = floats(fields, 2, 3, "vt")?;
                    // OBJ's v points up; ilumina's v = 0 is the image's top row.
                    chunk.uvs.push(Vec2::new(numbers[0], 1.0 - numbers[1]));
                    seen.vt += 1;
                }
                "vn" => {
                    let n = floats(fields, 3, 3, "vn")?;
                    chunk.normals.push(Vec3::new(n[0], n[1], n[2]));
                    seen.vn += 1;
                }
                "f" | "l" => {
                    face.clear();
                    for corner in fields {
                        face.push(parse_corner(corner, &seen)?);
                    }
                    let least = if keyword == "f" { 3 } else { 2 };
                    if face.len() < least {
                        return Err(format!(
                            "{} needs at least {least} vertices, found {}",
                            if keyword == "f" { "a face" } else { "a line" },
                            face.len()
                        ));
                    }
                    // Lines are checked and left out; faces become fans.
                    if keyword == "f" {
                        for k in 2..face.len() {
                            chunk.triangles.push([face[0], face[k - 1], face[k]]);
                        }
                    }
                }
                "o" | "g" => {
                    let name = line.trim_start()[keyword.len()..].trim();
                    let name = if name.is_empty() { "unnamed_object" } else { name };
                    chunk
                        .events
                        .push(Event { at: chunk.triangles.len(), kind: EventKind::Name(name.to_string()) });
                }
                "usemtl" => {
                    let name = line.trim_start()[keyword.len()..].trim();
                    if name.is_empty() {
                        return Err("`usemtl` needs a material name".into());
                    }
                    chunk.events.push(Event {
                        at: chunk.triangles.len(),
                        kind: EventKind::Material(name.to_string()),
                    });
                }
                "mtllib" => {
                    let name = line.trim_start()[keyword.len()..].trim();
                    if name.is_empty() {
                        return Err("`mtllib` needs a file name".into());
                    }
                    chunk.libraries.push((line_no, name.to_string()));
                }
                _ => {}
            }
            Ok(())
        })();
        if let Err(message) = result {
            chunk.error = Some((line_no, message));
            return chunk;
        }
    }
    chunk
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_are_whole_lines_and_cover_the_text() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3";
        for pieces in 1..12 {
            let chunks = cut(text, pieces);
            assert_eq!(chunks.concat(), text);
            for c in &chunks[..chunks.len() - 1] {
                assert!(c.ends_with('\n'), "{c:?}");
            }
        }
        assert!(cut("", 4).is_empty());
        assert_eq!(cut("one long line without an end", 8), vec!["one long line without an end"]);
    }

    #[test]
    fn lines_are_those_of_split_inclusive() {
        for text in ["", "a", "a\n", "a\r\nb", "\n\n\nlast", "v 1 2 3\nf 1 1 1\n\n", "é\nü"] {
            assert_eq!(lines(text).collect::<Vec<_>>(), text.split_inclusive('\n').collect::<Vec<_>>());
        }
    }

    #[test]
    fn small_integers_read_as_str_parse_reads_them() {
        for text in [
            "0",
            "7",
            "-3",
            "+12",
            "123456789012345678",
            "1234567890123456789",
            "",
            "-",
            "1e3",
            "٣",
            "--1",
            " 1",
        ] {
            let fast = small_integer(text.as_bytes());
            if let Some(value) = fast {
                assert_eq!(Some(value), text.parse::<i64>().ok(), "{text}");
            }
            if text.parse::<i64>().is_err() {
                assert_eq!(fast, None, "{text}");
            }
        }
        assert_eq!(small_integer(b"1234567890123456789"), None, "past 18 digits: str::parse reads it");
    }

    #[test]
    fn counts_add_up_over_chunks() {
        let text = "\u{feff}v 0 0 0 1 0 0\nv 1 0 0 1 0 0 # c\nvt 0 0\nvn 0 0 1\n# v 9 9 9\no a\nf 1 2 1\nf 1 2 1 2 1\ng\nusemtl m\n";
        let whole = count_chunk(text, true);
        assert_eq!(whole.lines, 10);
        assert_eq!(whole.seen, Seen { v: 2, vt: 1, vn: 1 });
        assert_eq!((whole.corners, whole.triangles, whole.parts), (8, 4, 3));
        assert_eq!(whole.first_position, Some((0, true)));
        let chunks = cut(text, 4);
        let parts: Vec<Counts> = chunks.iter().enumerate().map(|(i, c)| count_chunk(c, i == 0)).collect();
        assert_eq!(parts.iter().map(|c| c.lines).sum::<usize>(), whole.lines);
        assert_eq!(parts.iter().map(|c| c.corners).sum::<u64>(), whole.corners);
        assert_eq!(parts.iter().map(|c| c.seen.v).sum::<i64>(), whole.seen.v);
    }

    /// What [`count_chunk`] must find, counted the plain way.
    fn counted_plainly(text: &str, file_start: bool) -> Counts {
        let mut counts = Counts::default();
        for (number, raw) in text.split_inclusive('\n').enumerate() {
            counts.lines += 1;
            let mut fields = content(raw, file_start && number == 0).split_ascii_whitespace();
            match fields.next() {
                Some("v") => {
                    if counts.first_position.is_none() {
                        counts.first_position = Some((number, fields.count() == 6));
                    }
                    counts.seen.v += 1;
                }
                Some("vt") => counts.seen.vt += 1,
                Some("vn") => counts.seen.vn += 1,
                Some("f") => {
                    let corners = fields.count() as u64;
                    counts.corners += corners;
                    counts.triangles += corners.saturating_sub(2);
                }
                Some("o" | "g" | "usemtl") => counts.parts += 1,
                _ => {}
            }
        }
        counts
    }

    #[test]
    fn the_byte_count_reads_lines_as_the_plain_count() {
        let pieces = [
            "v", "vt", "vn", "f", "o", "g", "usemtl", "#", " ", "\t", "\r", "\x0c", "1", "2/3", "\n", "x",
            "\u{feff}", "é",
        ];
        let mut random = crate::Random(7);
        for _ in 0..3000 {
            let length = (random.next_f32() * 24.0) as usize;
            let text: String = (0..length)
                .map(|_| pieces[(random.next_f32() * pieces.len() as f32) as usize % pieces.len()])
                .collect();
            for start in [true, false] {
                assert_eq!(count_chunk(&text, start), counted_plainly(&text, start), "{text:?}");
            }
        }
    }

    #[test]
    fn faces_become_fans_and_events_fall_between_them() {
        let text =
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 4//1 3//1\no second\nf -4 -3 -2\n";
        let counts = count_chunk(text, true);
        let start =
            Start { line: 1, seen: Seen::default(), file_start: true, first_position: Some((1, false)) };
        let chunk = parse_chunk(text, start, &counts);
        assert_eq!(chunk.error, None);
        assert_eq!(chunk.triangles.len(), 3);
        assert_eq!(chunk.triangles[1], [[0, NONE, 0], [3, NONE, 0], [2, NONE, 0]]);
        assert_eq!(chunk.triangles[2], [[0, NONE, NONE], [1, NONE, NONE], [2, NONE, NONE]]);
        assert_eq!(chunk.events, vec![Event { at: 2, kind: EventKind::Name("second".into()) }]);
    }

    #[test]
    fn a_chunk_resolves_indices_against_the_lines_before_it() {
        let start = Start {
            line: 11,
            seen: Seen { v: 5, vt: 0, vn: 0 },
            file_start: false,
            first_position: Some((1, false)),
        };
        let chunk = parse_chunk("f -1 -2 5\nf 1 2 6\n", start, &count_chunk("f -1 -2 5\nf 1 2 6\n", false));
        assert_eq!(chunk.triangles, vec![[[4, NONE, NONE], [3, NONE, NONE], [4, NONE, NONE]]]);
        let (line, message) = chunk.error.unwrap();
        assert_eq!(line, 12);
        assert_eq!(message, "v index 6 is out of range (the file has 5 `v` lines before this one)");
    }

    #[test]
    fn a_position_without_the_first_ones_color_is_refused() {
        let start = Start {
            line: 3,
            seen: Seen { v: 2, ..Seen::default() },
            file_start: false,
            first_position: Some((1, true)),
        };
        let chunk = parse_chunk("v 0 0 0 1 1 1\nv 0 0 0\n", start, &Counts::default());
        let (line, message) = chunk.error.unwrap();
        assert_eq!(line, 4);
        assert!(message.contains("on line 1 has"), "{message}");
    }
}
