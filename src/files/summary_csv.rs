//! Reading a sweep's `summary.csv` back (docs/sweeps.md, "Output directory") for the Analysis
//! tab's import: RFC 4180 cells, bounded and total — any text gives a table or a message, never a
//! panic.
//!
//! A small reader of its own rather than the `csv` crate: the web bundle is at its size budget
//! (docs/web.md), and the format read is the one `summary.csv` is written in (`csv_text`: quotes
//! only around cells with a comma, quote or line break).
//!
//! Bounds: the text is at most [`limits::DOCUMENT_BYTES`] (the import reads no more), and the
//! table at most [`limits::SUMMARY_CELLS`] cells (rows × columns), counted before each row is
//! kept; every row must have the header's number of cells.
//!
//! Lines starting with `#` before the header are comments, kept in [`SummaryTable::comments`]
//! (`summary.csv` has none; the Analysis tab's shipped results, `assets/analysis/`, name their
//! provenance in one — pandas reads them with `comment="#"`). At most [`MAX_COMMENT_LINES`].

use crate::sim::limits;

/// Most comment lines before the header (more is not a summary table).
pub const MAX_COMMENT_LINES: usize = 100;

/// A parsed `summary.csv`: the header and the rows, cells unquoted.
#[derive(Debug, Clone, PartialEq)]
pub struct SummaryTable {
    /// The comment lines before the header, without their `#` and the space after it.
    pub comments: Vec<String>,
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each with `header.len()` cells.
    pub rows: Vec<Vec<String>>,
}

impl SummaryTable {
    /// Parses `text` (module documentation); the error names the line.
    pub fn parse(text: &str) -> Result<Self, String> {
        limits::DOCUMENT_BYTES
            .check("summary.csv", text.len() as u64)
            .map_err(|e| e.to_string())?;
        let mut records = Records {
            rest: text,
            line: 1,
        };
        let comments = records.comments()?;
        let header = records
            .next_record()?
            .ok_or_else(|| "summary.csv is empty: no header line".to_owned())?;
        if header.iter().all(String::is_empty) {
            return Err("line 1: the header has no column names".to_owned());
        }
        let width = header.len() as u64;
        let mut rows = Vec::new();
        let mut cells = width;
        while let Some((line, row)) = records.next_numbered()? {
            if row.len() == 1 && row[0].is_empty() {
                continue; // a blank line
            }
            if row.len() != header.len() {
                return Err(format!(
                    "line {line}: {} cells, but the header has {}",
                    row.len(),
                    header.len()
                ));
            }
            cells += width;
            limits::SUMMARY_CELLS
                .check("summary.csv", cells)
                .map_err(|e| e.to_string())?;
            rows.push(row);
        }
        Ok(Self {
            comments,
            header,
            rows,
        })
    }

    /// The index of the column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The columns with at least one finite number (the ones worth plotting).
    pub fn numeric_columns(&self) -> Vec<usize> {
        (0..self.header.len())
            .filter(|&c| self.rows.iter().any(|r| number(&r[c]).is_some()))
            .collect()
    }

    /// `(x, y)` of every row where both cells are finite numbers, with the row's index.
    pub fn xy(&self, x: usize, y: usize) -> Vec<(usize, [f64; 2])> {
        self.rows
            .iter()
            .enumerate()
            .filter_map(|(i, r)| Some((i, [number(r.get(x)?)?, number(r.get(y)?)?])))
            .collect()
    }
}

/// A cell as a finite number (`true`/`false` are not numbers; empty cells are missing).
pub fn number(cell: &str) -> Option<f64> {
    cell.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The records of a CSV text, one at a time.
struct Records<'a> {
    rest: &'a str,
    line: usize,
}

impl Records<'_> {
    /// The `#` lines at the start, each without its `#` and one following space.
    fn comments(&mut self) -> Result<Vec<String>, String> {
        let mut out = Vec::new();
        while let Some(rest) = self.rest.strip_prefix('#') {
            if out.len() == MAX_COMMENT_LINES {
                return Err(format!(
                    "line {}: more than {MAX_COMMENT_LINES} comment lines before the header",
                    self.line
                ));
            }
            let (line, next) = rest.split_once('\n').unwrap_or((rest, ""));
            let line = line.strip_suffix('\r').unwrap_or(line);
            out.push(line.strip_prefix(' ').unwrap_or(line).to_owned());
            self.rest = next;
            self.line += 1;
        }
        Ok(out)
    }

    fn next_numbered(&mut self) -> Result<Option<(usize, Vec<String>)>, String> {
        let line = self.line;
        Ok(self.next_record()?.map(|r| (line, r)))
    }

    /// The next record, or `None` at the end of the text.
    fn next_record(&mut self) -> Result<Option<Vec<String>>, String> {
        if self.rest.is_empty() {
            return Ok(None);
        }
        let start_line = self.line;
        let mut cells = Vec::new();
        let mut cell = String::new();
        let mut chars = self.rest.char_indices().peekable();
        let mut in_quotes = false;
        let mut consumed = self.rest.len();
        while let Some((i, c)) = chars.next() {
            match (in_quotes, c) {
                (true, '"') if chars.peek().is_some_and(|&(_, n)| n == '"') => {
                    chars.next();
                    cell.push('"');
                }
                (true, '"') => in_quotes = false,
                (true, c) => {
                    if c == '\n' {
                        self.line += 1;
                    }
                    cell.push(c);
                }
                (false, '"') if cell.is_empty() => in_quotes = true,
                (false, ',') => cells.push(std::mem::take(&mut cell)),
                (false, '\n') => {
                    consumed = i + 1;
                    break;
                }
                (false, '\r') if chars.peek().is_some_and(|&(_, n)| n == '\n') => {}
                (false, c) => cell.push(c),
            }
        }
        if in_quotes {
            return Err(format!(
                "line {start_line}: a quoted cell is not closed before the end of the file"
            ));
        }
        self.line += 1;
        self.rest = &self.rest[consumed.min(self.rest.len())..];
        cells.push(cell);
        Ok(Some(cells))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_what_the_summary_writer_writes() {
        let text = "index,label,x\n0,\"kind=a,d=0.2\",1.5\r\n1,\"say \"\"hi\"\"\",\n\n";
        let t = SummaryTable::parse(text).unwrap();
        assert_eq!(t.header, ["index", "label", "x"]);
        assert_eq!(t.rows[0], ["0", "kind=a,d=0.2", "1.5"]);
        assert_eq!(t.rows[1], ["1", "say \"hi\"", ""]);
        assert_eq!(t.numeric_columns(), [0, 2]);
        assert_eq!(t.xy(0, 2), [(0, [0.0, 1.5])]);
        assert_eq!(t.column("x"), Some(2));
        assert!(t.comments.is_empty());
    }

    #[test]
    fn comment_lines_before_the_header_are_kept() {
        let t = SummaryTable::parse("# made by x; horizon_s=40\r\n#\nindex,x\n0,#1\n").unwrap();
        assert_eq!(t.comments, ["made by x; horizon_s=40", ""]);
        assert_eq!(t.header, ["index", "x"]);
        assert_eq!(t.rows, [["0", "#1"]]);
        let many = "#\n".repeat(MAX_COMMENT_LINES + 1) + "a\n";
        let e = SummaryTable::parse(&many).unwrap_err();
        assert!(
            e.starts_with("line 101: more than 100 comment lines"),
            "{e}"
        );
        let e = SummaryTable::parse("# only a comment\n").unwrap_err();
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn malformed_text_is_a_message() {
        assert!(SummaryTable::parse("").unwrap_err().contains("empty"));
        let ragged = SummaryTable::parse("a,b\n1,2\n3\n").unwrap_err();
        assert_eq!(ragged, "line 3: 1 cells, but the header has 2");
        let open = SummaryTable::parse("a,b\n1,\"2\n").unwrap_err();
        assert!(
            open.starts_with("line 2: a quoted cell is not closed"),
            "{open}"
        );
    }

    #[test]
    fn the_cell_count_is_bounded() {
        let width = 100;
        let header = vec!["c"; width].join(",");
        let row = vec!["1"; width].join(",");
        let rows = (limits::SUMMARY_CELLS.max / width as u64) as usize;
        let text = format!("{header}\n{}", format!("{row}\n").repeat(rows));
        let e = SummaryTable::parse(&text).unwrap_err();
        assert!(e.contains("must be ≤ 2000000"), "{e}");
    }

    #[test]
    fn arbitrary_bytes_never_panic() {
        // A fixed pseudo-random corpus of short texts over the characters that matter.
        let alphabet = ['a', '1', ',', '"', '\n', '\r', '.', '-', 'é'];
        let mut state = 0x1234_5678_u64;
        for _ in 0..5000 {
            let len = (state % 40) as usize;
            let text: String = (0..len)
                .map(|_| {
                    state = state
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1);
                    alphabet[(state >> 33) as usize % alphabet.len()]
                })
                .collect();
            if let Ok(t) = SummaryTable::parse(&text) {
                assert!(t.rows.iter().all(|r| r.len() == t.header.len()), "{text:?}");
            }
        }
    }
}
