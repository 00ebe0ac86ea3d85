//! How deep the elements of an XML text nest, found by a linear scan before the text reaches
//! the URDF parser, whose recursion a deeply nested file would otherwise exhaust the stack with.

/// The deepest element nesting in `text` (the root element alone is 1). Comments, CDATA
/// sections, processing instructions and declarations do not count, nor do `>` characters
/// inside quoted attribute values. Malformed text gives some count; the parser refuses it.
pub(super) fn max_depth(text: &str) -> usize {
    let bytes = text.as_bytes();
    let (mut i, mut depth, mut deepest) = (0, 0usize, 0usize);
    while let Some(offset) = bytes[i..].iter().position(|&b| b == b'<') {
        i += offset;
        let rest = &bytes[i..];
        let skip_to = |end: &[u8]| {
            rest.windows(end.len())
                .position(|w| w == end)
                .map_or(bytes.len(), |p| i + p + end.len())
        };
        if rest.starts_with(b"<!--") {
            i = skip_to(b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(b">");
        } else {
            // An element tag: to its closing '>', outside quotes.
            let mut quote = None;
            let mut j = i + 1;
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (Some(q), b) if b == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
            } else if j < bytes.len() && bytes[j - 1] != b'/' {
                depth += 1;
                deepest = deepest.max(depth);
            } else {
                deepest = deepest.max(depth + 1);
            }
            i = j.min(bytes.len());
        }
        if i >= bytes.len() {
            break;
        }
    }
    deepest
}

#[cfg(test)]
mod tests {
    use super::max_depth;

    #[test]
    fn depth_counts_elements_only() {
        assert_eq!(max_depth(""), 0);
        assert_eq!(max_depth("<a/>"), 1);
        assert_eq!(
            max_depth("<?xml version=\"1.0\"?><a><b><c/></b><b/></a>"),
            3
        );
        assert_eq!(
            max_depth("<a><!-- <b><c> --><![CDATA[<d><e>]]><f x=\"1>2\"/></a>"),
            2
        );
        assert_eq!(
            max_depth(&format!("{}{}", "<a>".repeat(50), "</a>".repeat(50))),
            50
        );
        assert_eq!(max_depth("<a><b"), 2);
    }
}
