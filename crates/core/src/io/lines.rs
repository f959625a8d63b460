//! The lines of a text mesh file, read as a stream so that memory follows the line, not the
//! file. A line ends with LF (Unix), CRLF (Windows) or a lone CR (classic Mac OS, and some
//! exporters still write it), so every editor's files read the same and line numbers match
//! what an editor shows.
//!
//! Text formats hold no NUL byte. One means a binary file under a text extension or a damaged
//! end (a crash while writing can leave zeros, and a sparse file reads as gigabytes of them): the
//! reader stops there instead of reading on.

use std::io::{self, BufRead};

use super::{MeshFormat, MeshIoError};

pub(super) struct Lines<R> {
    reader: R,
    line: Vec<u8>,
    /// The number of the line returned last.
    number: usize,
    /// The last line ended with CR, so an LF that follows belongs to it.
    after_cr: bool,
}

pub(super) enum LineError {
    Io(io::Error),
    /// The line with this number holds a NUL byte.
    Binary(usize),
}

impl<R: BufRead> Lines<R> {
    /// Lines numbered from `first_number` (1 for a whole file).
    pub(super) fn new(reader: R, first_number: usize) -> Self {
        Self {
            reader,
            line: Vec::new(),
            number: first_number - 1,
            after_cr: false,
        }
    }

    /// The next line without its line ending, and its number; `None` at the end of the file.
    pub(super) fn next_line(&mut self) -> Result<Option<(usize, &[u8])>, LineError> {
        self.line.clear();
        let mut ended = false;
        loop {
            let buffer = match self.reader.fill_buf() {
                Ok(buffer) => buffer,
                Err(error) if error.kind() == io::ErrorKind::Interrupted => continue,
                Err(error) => return Err(LineError::Io(error)),
            };
            let Some(&first) = buffer.first() else {
                break;
            };
            let start = usize::from(std::mem::take(&mut self.after_cr) && first == b'\n');
            let rest = &buffer[start..];
            let end = rest.iter().position(|&byte| byte == b'\n' || byte == b'\r');
            // Checked per buffer, so that a file of zeros without line ends stops here too.
            if rest[..end.unwrap_or(rest.len())].contains(&0) {
                return Err(LineError::Binary(self.number + 1));
            }
            match end {
                Some(end) => {
                    self.line.extend_from_slice(&rest[..end]);
                    self.after_cr = rest[end] == b'\r';
                    self.reader.consume(start + end + 1);
                    ended = true;
                    break;
                }
                None => {
                    self.line.extend_from_slice(rest);
                    let consumed = buffer.len();
                    self.reader.consume(consumed);
                }
            }
        }
        if !ended && self.line.is_empty() {
            return Ok(None);
        }
        self.number += 1;
        Ok(Some((self.number, &self.line)))
    }
}

/// `line` up to its `#` comment (OBJ and OFF comments run to the end of the line).
pub(super) fn without_comment(line: &[u8]) -> &[u8] {
    line.split(|&byte| byte == b'#').next().unwrap_or_default()
}

/// The whitespace-separated tokens of `statement`.
pub(super) fn tokens(statement: &[u8]) -> impl Iterator<Item = &[u8]> {
    statement
        .split(u8::is_ascii_whitespace)
        .filter(|token| !token.is_empty())
}

/// `token` as a number or an index; `None` when it is not one (or not UTF-8).
pub(super) fn parse_token<T: std::str::FromStr>(token: &[u8]) -> Option<T> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

impl LineError {
    pub(super) fn into_mesh_io_error(
        self,
        file: &std::path::Path,
        format: MeshFormat,
    ) -> MeshIoError {
        match self {
            Self::Io(source) => MeshIoError::Read {
                file: file.to_owned(),
                source,
            },
            Self::Binary(line) => MeshIoError::Malformed {
                file: file.to_owned(),
                format,
                detail: format!(
                    "line {line} holds binary data (a NUL byte), but {format} is a text format: \
                     this is another kind of file, or its end is damaged (a crash while writing \
                     can leave zeros)"
                ),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &[u8]) -> Vec<(usize, String)> {
        // A one-byte buffer puts every CR at a buffer's end, where the LF after it is not yet seen.
        let mut lines = Lines::new(io::BufReader::with_capacity(1, text), 1);
        let mut all = Vec::new();
        while let Some((number, line)) = lines.next_line().ok().flatten() {
            all.push((number, String::from_utf8_lossy(line).into_owned()));
        }
        all
    }

    #[test]
    fn lf_crlf_and_lone_cr_each_end_one_line() {
        let expected: Vec<(usize, String)> = ["a", "", "b", "c"]
            .iter()
            .enumerate()
            .map(|(i, text)| (i + 1, (*text).to_owned()))
            .collect();
        for text in [
            &b"a\n\nb\nc"[..],
            b"a\r\n\r\nb\r\nc\r\n",
            b"a\r\rb\rc\r",
            b"a\r\n\rb\nc",
        ] {
            assert_eq!(lines(text), expected, "{text:?}");
        }
        assert!(lines(b"").is_empty());
    }

    #[test]
    fn a_nul_byte_stops_the_reader_at_its_line() {
        let mut lines = Lines::new(&b"v 0 0 0\nv 1\0 0 0\n"[..], 1);
        assert!(matches!(lines.next_line(), Ok(Some((1, _)))));
        assert!(matches!(lines.next_line(), Err(LineError::Binary(2))));
    }
}
