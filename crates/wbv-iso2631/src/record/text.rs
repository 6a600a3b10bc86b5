//! Delimited text read fast: big byte chunks split into lines with `memchr`, fields split by
//! hand, numbers parsed with `fast-float2`. Memory is one chunk (plus the longest line), and
//! every line keeps its exact 1-based number.

use std::io::{self, Read};
use std::ops::Range;

/// Bytes read from the file at a time.
pub(crate) const CHUNK: usize = 1 << 20;
/// Longest line accepted, bytes: a record's line is a few hundred bytes at most, and a file
/// without line breaks must not be read into memory whole.
pub(crate) const MAX_LINE: usize = 1 << 20;

/// A line longer than [`MAX_LINE`].
#[derive(Debug)]
pub(crate) struct LineTooLong {
    pub line: u64,
}

/// Lines of a byte stream, one chunk in memory.
pub(crate) struct LineReader<R> {
    src: R,
    pub(crate) buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// Number of the last line returned (1-based; 0 before the first).
    pub(crate) line: u64,
    first: bool,
    /// Bytes read from the source so far.
    read: u64,
}

impl<R: Read> LineReader<R> {
    pub(crate) fn new(src: R) -> Self {
        LineReader { src, buf: vec![0; CHUNK], start: 0, end: 0, eof: false, line: 0, first: true, read: 0 }
    }

    /// The next line without its line break (and without a UTF-8 byte-order mark on the first),
    /// as a range of `self.buf` valid until the next call; `Ok(None)` at the end.
    pub(crate) fn next_line(&mut self) -> io::Result<Result<Option<Range<usize>>, LineTooLong>> {
        loop {
            if let Some(i) = memchr::memchr(b'\n', &self.buf[self.start..self.end]) {
                let mut r = self.start..self.start + i;
                self.start += i + 1;
                return Ok(Ok(Some(self.finish_line(&mut r))));
            }
            if self.eof {
                if self.start == self.end {
                    return Ok(Ok(None));
                }
                let mut r = self.start..self.end;
                self.start = self.end;
                return Ok(Ok(Some(self.finish_line(&mut r))));
            }
            // Move the partial line to the front and fill the rest.
            if self.start > 0 {
                self.buf.copy_within(self.start..self.end, 0);
                self.end -= self.start;
                self.start = 0;
            }
            if self.end > MAX_LINE {
                return Ok(Err(LineTooLong { line: self.line + 1 }));
            }
            if self.end == self.buf.len() {
                let grown = (self.buf.len() * 2).max(64);
                self.buf.resize(grown, 0);
            }
            let n = loop {
                match self.src.read(&mut self.buf[self.end..]) {
                    Ok(n) => break n,
                    Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err(e),
                }
            };
            if n == 0 {
                self.eof = true;
            }
            self.end += n;
            self.read += n as u64;
        }
    }

    /// Byte offset in the source of the next line.
    pub(crate) fn position(&self) -> u64 {
        self.read - (self.end - self.start) as u64
    }

    fn finish_line(&mut self, r: &mut Range<usize>) -> Range<usize> {
        self.line += 1;
        if r.end > r.start && self.buf[r.end - 1] == b'\r' {
            r.end -= 1;
        }
        if self.first {
            self.first = false;
            if self.buf[r.start..r.end].starts_with(&[0xEF, 0xBB, 0xBF]) {
                r.start += 3;
            }
        }
        r.clone()
    }
}

/// True for a line to skip: blank, or a comment starting with '#'.
#[inline]
pub(crate) fn is_skipped(line: &[u8]) -> bool {
    match line.iter().position(|b| !matches!(b, b' ' | b'\t')) {
        None => true,
        Some(i) => line[i] == b'#',
    }
}

/// The field delimiter of a header line: the most frequent of ';', tab and ',' outside
/// quotes (ties in that order); `None` when there is none (a single column).
pub(crate) fn detect_delimiter(header: &[u8]) -> Option<u8> {
    let mut counts = [0usize; 3];
    let mut quoted = false;
    for &b in header {
        match b {
            b'"' => quoted = !quoted,
            b';' if !quoted => counts[0] += 1,
            b'\t' if !quoted => counts[1] += 1,
            b',' if !quoted => counts[2] += 1,
            _ => {}
        }
    }
    let cands = [b';', b'\t', b','];
    let best = (0..3).max_by_key(|&i| (counts[i], 3 - i))?;
    (counts[best] > 0).then_some(cands[best])
}

#[inline]
fn trim(mut s: &[u8]) -> &[u8] {
    while let [b' ' | b'\t' | b'\r', rest @ ..] = s {
        s = rest;
    }
    while let [rest @ .., b' ' | b'\t' | b'\r'] = s {
        s = rest;
    }
    s
}

/// Splits a line into field ranges, honouring double quotes (a quoted field may hold the
/// delimiter; `""` inside quotes is a quote). Ranges exclude the outer quotes and surrounding
/// blanks. Used for the header and for any line the fast path cannot take.
pub(crate) fn split_fields(line: &[u8], delim: u8, out: &mut Vec<Range<usize>>) {
    out.clear();
    let mut i = 0;
    loop {
        // Skip leading blanks (but not a tab delimiter).
        while i < line.len() && (line[i] == b' ' || (line[i] == b'\t' && delim != b'\t')) {
            i += 1;
        }
        if i < line.len() && line[i] == b'"' {
            let s = i + 1;
            let mut j = s;
            while j < line.len() {
                if line[j] == b'"' {
                    if j + 1 < line.len() && line[j + 1] == b'"' {
                        j += 2;
                        continue;
                    }
                    break;
                }
                j += 1;
            }
            out.push(s..j.min(line.len()));
            // Whatever follows the closing quote up to the delimiter is dropped.
            match memchr::memchr(delim, &line[j.min(line.len())..]) {
                Some(k) => i = j + k + 1,
                None => return,
            }
        } else {
            let rest = &line[i..];
            match memchr::memchr(delim, rest) {
                Some(k) => {
                    let f = trim(&rest[..k]);
                    let s = i + (f.as_ptr() as usize - rest.as_ptr() as usize);
                    out.push(s..s + f.len());
                    i += k + 1;
                }
                None => {
                    let f = trim(rest);
                    let s = i + (f.as_ptr() as usize - rest.as_ptr() as usize);
                    out.push(s..s + f.len());
                    return;
                }
            }
        }
        if i > line.len() {
            return;
        }
    }
}

/// What a cell holds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Cell {
    /// A number (possibly NaN or infinite, as written).
    Number(f64),
    /// Nothing (blank).
    Empty,
    /// Not a number.
    Bad,
}

/// Parses a trimmed cell; with `decimal_comma` a ',' is read as the decimal point. Sets
/// `*saw_comma` when one was.
#[inline]
pub(crate) fn parse_cell(cell: &[u8], decimal_comma: bool, saw_comma: &mut bool) -> Cell {
    let cell = trim(cell);
    if cell.is_empty() {
        return Cell::Empty;
    }
    if let Ok(v) = fast_float2::parse::<f64, _>(cell) {
        return Cell::Number(v);
    }
    if decimal_comma && cell.len() <= 64 {
        if let Some(k) = memchr::memchr(b',', cell) {
            let mut tmp = [0u8; 64];
            tmp[..cell.len()].copy_from_slice(cell);
            tmp[k] = b'.';
            if let Ok(v) = fast_float2::parse::<f64, _>(&tmp[..cell.len()]) {
                *saw_comma = true;
                return Cell::Number(v);
            }
        }
    }
    Cell::Bad
}

/// Powers of ten exactly representable as f64 (10^0 to 10^22).
const POW10: [f64; 23] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];

/// The fast path for the plain decimals loggers write ("-0.123456", "9,81" with a decimal
/// comma): reads a number starting at `line[pos]` up to the next `delim` or the end of the
/// line and returns it with the position of that delimiter (or the end); sets `*saw_comma`
/// when the decimal separator was a comma. `None` for anything
/// else (an exponent, more than 19 digits, text, an empty field), which the caller then reads
/// with the general path.
///
/// Exact: with at most 19 digits the significand m is an integer below 10^19; when m ≤ 2^53
/// both m and 10^k (k ≤ 19) are exact doubles and one IEEE division rounds m/10^k correctly
/// (Clinger's fast path, as `fast-float2` uses too). Larger significands take the general path.
#[inline]
pub(crate) fn scan_decimal(line: &[u8], mut pos: usize, delim: u8, decimal_comma: bool, saw_comma: &mut bool) -> Option<(f64, usize)> {
    let n = line.len();
    while pos < n && line[pos] == b' ' {
        pos += 1;
    }
    let neg = pos < n && line[pos] == b'-';
    if pos < n && (line[pos] == b'-' || line[pos] == b'+') {
        pos += 1;
    }
    let mut m: u64 = 0;
    let start = pos;
    while pos < n && line[pos].is_ascii_digit() {
        m = m.wrapping_mul(10).wrapping_add((line[pos] - b'0') as u64);
        pos += 1;
    }
    let mut digits = pos - start;
    let mut frac = 0usize;
    if pos < n && (line[pos] == b'.' || (decimal_comma && line[pos] == b',' && delim != b',')) {
        if line[pos] == b',' {
            *saw_comma = true;
        }
        pos += 1;
        let f0 = pos;
        while pos < n && line[pos].is_ascii_digit() {
            m = m.wrapping_mul(10).wrapping_add((line[pos] - b'0') as u64);
            pos += 1;
        }
        frac = pos - f0;
        digits += frac;
    }
    if digits == 0 || digits > 19 || m > (1u64 << 53) {
        return None;
    }
    while pos < n && line[pos] == b' ' {
        pos += 1;
    }
    if pos < n && line[pos] != delim {
        return None;
    }
    let v = m as f64 / POW10[frac];
    Some((if neg { -v } else { v }, pos))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A source that hands out at most `k` bytes a read, as a pipe may.
    struct Trickle<'a>(&'a [u8], usize);
    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            let n = self.1.min(buf.len()).min(self.0.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    fn lines(text: &[u8], chunk: usize) -> Vec<(u64, Vec<u8>)> {
        let mut r = LineReader::new(Trickle(text, chunk));
        r.buf = vec![0; chunk];
        let mut out = Vec::new();
        while let Some(range) = r.next_line().unwrap().unwrap() {
            out.push((r.line, r.buf[range].to_vec()));
        }
        out
    }

    #[test]
    fn lines_keep_their_numbers_across_chunk_boundaries() {
        let text = b"\xEF\xBB\xBFa,b\r\n1,2\n\n# c\n3,4";
        for chunk in [1, 2, 3, 5, 64] {
            let got = lines(text, chunk);
            let want: Vec<(u64, Vec<u8>)> = vec![(1, b"a,b".to_vec()), (2, b"1,2".to_vec()), (3, b"".to_vec()), (4, b"# c".to_vec()), (5, b"3,4".to_vec())];
            assert_eq!(got, want, "chunk {chunk}");
        }
    }

    #[test]
    fn a_line_longer_than_the_limit_is_refused_not_held() {
        let text = vec![b'1'; MAX_LINE + 10];
        let mut r = LineReader::new(&text[..]);
        assert!(matches!(r.next_line().unwrap(), Err(LineTooLong { line: 1 })));
        assert!(r.buf.len() <= 2 * CHUNK);
    }

    #[test]
    fn delimiter_is_the_most_frequent_outside_quotes() {
        assert_eq!(detect_delimiter(b"t;x;y;z"), Some(b';'));
        assert_eq!(detect_delimiter(b"t,x,y,z"), Some(b','));
        assert_eq!(detect_delimiter(b"t\tx\ty"), Some(b'\t'));
        assert_eq!(detect_delimiter(b"\"a,b\";\"c,d\""), Some(b';'));
        assert_eq!(detect_delimiter(b"z"), None);
    }

    #[test]
    fn fields_split_with_quotes_and_blanks() {
        let mut v = Vec::new();
        let line = b" \"a;b\" ; c ;;\"d\"\"e\"";
        split_fields(line, b';', &mut v);
        let got: Vec<&[u8]> = v.iter().map(|r| &line[r.clone()]).collect();
        assert_eq!(got, vec![&b"a;b"[..], b"c", b"", b"d\"\"e"]);
    }

    #[test]
    fn the_decimal_fast_path_agrees_with_the_standard_library_or_declines() {
        for text in
            ["0.719588", "-9.845474", "1234.567", "0", "-0", "+3.5", "17.", ".25", "0.30000000000000004", "9007199254740993", "1e3", "abc", "", "-", "1.2.3", "12 ", " 7"]
        {
            let line = format!("{text};5");
            match scan_decimal(line.as_bytes(), 0, b';', true, &mut false) {
                Some((v, end)) => {
                    let want: f64 = text.trim().parse().unwrap();
                    assert_eq!(v.to_bits(), want.to_bits(), "{text}");
                    assert_eq!(&line[end..], ";5");
                }
                // Declined: a significand above 2^53, an exponent, or not a number.
                None => {
                    let sig: u128 = text.chars().filter(char::is_ascii_digit).collect::<String>().parse().unwrap_or(u128::MAX);
                    assert!(sig > 1 << 53 || text.contains('e') || text.trim().parse::<f64>().is_err(), "{text}");
                }
            }
        }
        let mut comma = false;
        assert_eq!(scan_decimal(b"0,5;1", 0, b';', true, &mut comma), Some((0.5, 3)));
        assert!(comma);
        // With ',' as the delimiter a comma ends the field.
        assert_eq!(scan_decimal(b"0,5,1", 0, b',', true, &mut comma), Some((0.0, 1)));
        assert_eq!(scan_decimal(b"0,5;1", 0, b';', false, &mut comma), None);
    }

    #[test]
    fn cells_with_decimal_commas() {
        let mut saw = false;
        assert_eq!(parse_cell(b" 1,25 ", true, &mut saw), Cell::Number(1.25));
        assert!(saw);
        let mut saw = false;
        assert_eq!(parse_cell(b"1,25", false, &mut saw), Cell::Bad);
        assert_eq!(parse_cell(b"-3.5e-2", false, &mut saw), Cell::Number(-0.035));
        assert_eq!(parse_cell(b"+.5", false, &mut saw), Cell::Number(0.5));
        assert_eq!(parse_cell(b"  ", false, &mut saw), Cell::Empty);
        assert!(matches!(parse_cell(b"NaN", false, &mut saw), Cell::Number(v) if v.is_nan()));
        assert_eq!(parse_cell(b"1.2.3", true, &mut saw), Cell::Bad);
        assert!(!saw);
    }
}
