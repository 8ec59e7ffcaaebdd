//! Where each key of a scene file is: toml's spans by dotted path, and the line and column
//! of a byte offset, and where a parse error is.

/// The 1-based line and column of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Where a toml parse error is, as a byte offset, and its message. The parser finds an
/// unclosed multi-line string where the file ends: the offset is then where it opens, which
/// is where the mistake is.
pub fn toml_error(text: &str, e: &toml::de::Error) -> (usize, String) {
    let offset = e.span().map_or(0, |s| s.start);
    let message = e.message().trim().to_string();
    match unclosed_multi_line_string(text, offset).filter(|_| message.contains("multi-line")) {
        Some(open) => (open, format!("{message}: the multi-line string that opens here is never closed")),
        None => (offset, message),
    }
}

/// Where the multi-line string (`"""` or `'''`) still open at `offset` began, if one is: its
/// delimiters before `offset` are odd in number. (A delimiter inside another string would
/// fool this; it only adds a location to the parser's own message.)
fn unclosed_multi_line_string(text: &str, offset: usize) -> Option<usize> {
    let before = text.get(..offset.min(text.len()))?;
    ["\"\"\"", "'''"].into_iter().find_map(|delimiter| {
        let opens: Vec<usize> = before.match_indices(delimiter).map(|(i, _)| i).collect();
        (opens.len() % 2 == 1).then(|| opens.last().copied()).flatten()
    })
}

/// Where each key of a scene file is, by dotted path (`n`, `warp.y.b`,
/// `integrate.methods.2`, the second method), from toml's own spans: a name inside a WGSL
/// string is never mistaken for a key.
pub(super) struct KeySpans(Vec<(String, usize)>);

impl KeySpans {
    pub(super) fn new(text: &str) -> KeySpans {
        fn walk(prefix: &str, table: &toml::de::DeTable, out: &mut Vec<(String, usize)>) {
            for (key, value) in table {
                let path = if prefix.is_empty() {
                    key.get_ref().to_string()
                } else {
                    format!("{prefix}.{}", key.get_ref())
                };
                out.push((path.clone(), key.span().start));
                match value.get_ref() {
                    toml::de::DeValue::Table(t) => walk(&path, t, out),
                    toml::de::DeValue::Array(items) => {
                        for (i, item) in items.iter().enumerate() {
                            let element = format!("{path}.{}", i + 1);
                            out.push((element.clone(), item.span().start));
                            if let toml::de::DeValue::Table(t) = item.get_ref() {
                                walk(&element, t, out);
                            }
                        }
                    }
                    _ => {}
                }
            }
        }
        let mut out = Vec::new();
        if let Ok(root) = toml::de::DeTable::parse(text) {
            walk("", root.get_ref(), &mut out);
        }
        KeySpans(out)
    }

    pub(super) fn find(&self, path: &str) -> Option<usize> {
        self.0.iter().find(|(p, _)| p == path).map(|(_, at)| *at)
    }
}

/// Where in the [integrate] section starting at `at` an error points: the method it
/// numbers, or the key it names, else the section header.
pub(super) fn integrate_error_offset(keys: &KeySpans, at: usize, message: &str) -> usize {
    if let Some((k, rest)) = message
        .strip_prefix("method ")
        .and_then(|m| m.split_once(": "))
        .and_then(|(k, rest)| Some((k.parse::<usize>().ok()?, rest)))
    {
        let method = format!("integrate.methods.{k}");
        // The key inside the method the message names: pdf_scale = ..., or a parameter of
        // its pdf.
        let parameter = rest.split_once("parameter '").and_then(|(_, p)| p.split('\'').next());
        let key = ["pdf_scale", "estimator", "sampler"]
            .iter()
            .find(|key| rest.starts_with(*key))
            .map(|key| format!("{method}.{key}"))
            .or_else(|| parameter.map(|p| format!("{method}.pdf.{p}")))
            .or_else(|| {
                rest.starts_with("unknown distribution").then(|| format!("{method}.pdf.distribution"))
            });
        return key.and_then(|key| keys.find(&key)).or(keys.find(&method)).unwrap_or(at);
    }
    ["samples", "seeds", "dim", "range", "exact", "integrand", "f"]
        .iter()
        .find(|key| message.starts_with(*key) || message.contains(&format!("{key} =")))
        .and_then(|key| keys.find(&format!("integrate.{key}")))
        .unwrap_or(at)
}
