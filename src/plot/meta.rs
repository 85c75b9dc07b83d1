//! Which design a file comes from: the design's share link written into
//! every export (a CSV comment line, SVG metadata, a PNG text chunk), and
//! sweep voltages written as the decimals the user asked for.
//!
//! Pure functions on text and bytes, so they are tested natively; the
//! browser's Export group calls them on what it is about to download.

/// The first line of an exported CSV file: a comment with the share link
/// (readers such as pandas skip it with `comment='#'`).
pub fn csv_link_comment(link: &str) -> String {
    format!("# design: {}\n", one_line(link))
}

/// `text` with line breaks replaced by spaces, so it cannot end a comment
/// or a header early.
fn one_line(text: &str) -> String {
    text.replace(['\r', '\n'], " ")
}

/// Escapes text for XML character data and attribute values.
fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The SVG document `svg` with a `<title>` and a `<metadata>` element
/// holding the share link, right after the opening `<svg …>` tag. An input
/// without an `<svg` tag is returned unchanged.
pub fn svg_with_link(svg: &str, title: &str, link: &str) -> String {
    let Some(start) = svg.find("<svg") else {
        return svg.to_string();
    };
    let Some(end) = svg[start..].find('>').map(|i| start + i + 1) else {
        return svg.to_string();
    };
    let link = xml_escape(&one_line(link));
    let insert = format!(
        "\n<title>{}</title>\n<metadata><dea:design xmlns:dea=\"https://github.com/dea-designer\" link=\"{link}\">{link}</dea:design></metadata>",
        xml_escape(title)
    );
    format!("{}{insert}{}", &svg[..end], &svg[end..])
}

/// CRC-32 (IEEE 802.3, reflected, as PNG uses) of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
        }
    }
    !crc
}

/// The PNG `png` with a `tEXt` chunk (`keyword`, `text`) inserted after
/// IHDR. The keyword is 1–79 Latin-1 characters; text that is not Latin-1
/// is written as `?`. None if `png` is not a PNG.
pub fn png_with_text(png: &[u8], keyword: &str, text: &str) -> Option<Vec<u8>> {
    const SIG: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    if png.len() < 33 || png[..8] != SIG || &png[12..16] != b"IHDR" {
        return None;
    }
    let ihdr_len = u32::from_be_bytes(png[8..12].try_into().ok()?) as usize;
    let after_ihdr = 8 + 12 + ihdr_len;
    if after_ihdr > png.len() {
        return None;
    }
    let latin1 = |s: &str| -> Vec<u8> {
        s.chars()
            .map(|c| {
                if (c as u32) < 256 && c != '\0' {
                    c as u8
                } else {
                    b'?'
                }
            })
            .collect()
    };
    let mut key = latin1(keyword);
    key.truncate(79);
    if key.is_empty() {
        return None;
    }
    let mut data = b"tEXt".to_vec();
    data.extend(&key);
    data.push(0);
    data.extend(latin1(text));
    let len = (data.len() - 4) as u32;
    let mut out = Vec::with_capacity(png.len() + data.len() + 8);
    out.extend(&png[..after_ihdr]);
    out.extend(len.to_be_bytes());
    out.extend(&data);
    out.extend(crc32(&data).to_be_bytes());
    out.extend(&png[after_ihdr..]);
    Some(out)
}

/// Decodes standard base64 (as in a `data:` URL); None on bad input.
pub fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let val = |c: u8| -> Option<u32> {
        Some(match c {
            b'A'..=b'Z' => u32::from(c - b'A'),
            b'a'..=b'z' => u32::from(c - b'a') + 26,
            b'0'..=b'9' => u32::from(c - b'0') + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        })
    };
    let bytes: Vec<u8> = text.bytes().filter(|c| !c.is_ascii_whitespace()).collect();
    let trimmed: &[u8] = {
        let mut end = bytes.len();
        while end > 0 && bytes[end - 1] == b'=' {
            end -= 1;
        }
        &bytes[..end]
    };
    if trimmed.len() % 4 == 1 {
        return None;
    }
    let mut out = Vec::with_capacity(trimmed.len() * 3 / 4);
    for chunk in trimmed.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            acc |= val(c)? << (18 - 6 * i);
        }
        let n = chunk.len() - 1;
        for i in 0..n {
            out.push((acc >> (16 - 8 * i)) as u8);
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_of_a_known_chunk() {
        // The IEND chunk's CRC is fixed by the PNG spec: AE 42 60 82.
        assert_eq!(crc32(b"IEND"), 0xAE42_6082);
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn png_text_chunk_goes_after_ihdr() {
        // A 1×1 PNG: signature, IHDR (13 bytes), IDAT, IEND.
        let png = base64_decode(
            "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==",
        )
        .unwrap();
        let out = png_with_text(&png, "dea:design", "http://x/?ver=1&V=5").unwrap();
        assert_eq!(&out[..33], &png[..33]);
        let len = u32::from_be_bytes(out[33..37].try_into().unwrap()) as usize;
        assert_eq!(&out[37..41], b"tEXt");
        let data = &out[41..41 + len];
        assert_eq!(data, b"dea:design\0http://x/?ver=1&V=5");
        let crc = u32::from_be_bytes(out[41 + len..45 + len].try_into().unwrap());
        assert_eq!(crc, crc32(&out[37..41 + len]));
        assert_eq!(&out[45 + len..], &png[33..]);
        assert!(png_with_text(b"not a png at all, not at all....", "k", "v").is_none());
    }

    #[test]
    fn base64_round_trips_known_text() {
        assert_eq!(base64_decode("aGVsbG8=").unwrap(), b"hello");
        assert_eq!(base64_decode("aGVsbG8h").unwrap(), b"hello!");
        assert!(base64_decode("a$==").is_none());
    }

    #[test]
    fn svg_gets_metadata_escaped() {
        let s = svg_with_link(
            "<svg width=\"1\">\n<rect/></svg>",
            "θ–V",
            "http://x/?a=1&b=<2>",
        );
        assert!(s.starts_with("<svg width=\"1\">\n<title>θ–V</title>"));
        assert!(s.contains("link=\"http://x/?a=1&amp;b=&lt;2&gt;\""));
        assert!(s.ends_with("<rect/></svg>"));
        assert_eq!(svg_with_link("nope", "t", "l"), "nope");
    }

    #[test]
    fn a_csv_comment_holds_the_link_on_one_line() {
        assert_eq!(
            csv_link_comment("http://x/?V=5\nx"),
            "# design: http://x/?V=5 x\n"
        );
    }
}
