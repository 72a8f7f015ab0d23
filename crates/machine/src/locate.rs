//! Mapping between byte spans in the source text and key paths, and byte offsets to line:column.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::path::{KeyPath, Segment};

/// A parsed document kept for locating keys.
pub(crate) struct Locator<'a> {
    root: &'a DeTable<'a>,
}

/// A key or value found in the document, with its span.
struct Candidate {
    path: KeyPath,
    span: Range<usize>,
    container: bool,
}

impl<'a> Locator<'a> {
    /// A locator over a parsed document.
    pub fn new(root: &'a DeTable<'a>) -> Locator<'a> {
        Locator { root }
    }

    /// The path of the innermost key or value whose span contains `span`.
    ///
    /// Keys and scalar values are preferred over tables and arrays, whose spans are less
    /// precise (a table may be spread over several headers).
    pub fn path_at(&self, span: &Range<usize>) -> Option<KeyPath> {
        let mut candidates = Vec::new();
        collect_table(self.root, &KeyPath::root(), &mut candidates);
        candidates
            .into_iter()
            .filter(|c| c.span.start <= span.start && span.end <= c.span.end)
            .min_by_key(|c| (c.container, c.span.len()))
            .map(|c| c.path)
    }

    /// The span of the key named by `path`, or of its longest prefix present in the file.
    pub fn span_of(&self, path: &KeyPath) -> Option<Range<usize>> {
        let mut table = Some(self.root);
        let mut value: Option<&Spanned<DeValue<'_>>> = None;
        let mut found = None;
        for segment in path.segments() {
            let next = match segment {
                Segment::Key(key) => table.and_then(|t| {
                    t.iter()
                        .find(|(k, _)| k.get_ref().as_ref() == key.as_str())
                        .map(|(k, v)| (k.span(), v))
                }),
                Segment::Index(i) => value
                    .and_then(|v| v.get_ref().as_array())
                    .and_then(|a| a.get(*i))
                    .map(|v| (v.span(), v)),
            };
            let Some((span, v)) = next else { break };
            found = Some(span);
            value = Some(v);
            table = v.get_ref().as_table();
        }
        found
    }
}

/// 1-based line and column (in characters) of a byte offset in `text`.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

fn collect_table(table: &DeTable<'_>, path: &KeyPath, out: &mut Vec<Candidate>) {
    for (key, value) in table.iter() {
        let path = path.key(key.get_ref());
        out.push(Candidate {
            path: path.clone(),
            span: key.span(),
            container: false,
        });
        collect_value(value, path, out);
    }
}

fn collect_value(value: &Spanned<DeValue<'_>>, path: KeyPath, out: &mut Vec<Candidate>) {
    let container = match value.get_ref() {
        DeValue::Table(table) => {
            collect_table(table, &path, out);
            true
        }
        DeValue::Array(array) => {
            for (i, item) in array.iter().enumerate() {
                collect_value(item, path.index(i), out);
            }
            true
        }
        _ => false,
    };
    out.push(Candidate {
        path,
        span: value.span(),
        container,
    });
}
