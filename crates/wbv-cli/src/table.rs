//! Plain-text tables for people: a header with units, aligned columns (numbers to the right,
//! text to the left).

/// A table of text cells; a column of numbers is right-aligned, any other left-aligned.
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headings.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Table {
        Table { header: header.into_iter().map(Into::into).collect(), rows: Vec::new() }
    }

    /// Appends a row.
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(cells.into_iter().map(Into::into).collect());
    }

    /// The table as text, one line per row.
    pub fn render(&self) -> String {
        let ncol = self.header.len();
        let width: Vec<usize> =
            (0..ncol).map(|c| self.rows.iter().chain(std::iter::once(&self.header)).map(|r| r.get(c).map_or(0, |s| s.chars().count())).max().unwrap_or(0)).collect();
        let numeric: Vec<bool> = (0..ncol)
            .map(|c| {
                c > 0
                    && self.rows.iter().filter_map(|r| r.get(c)).all(|s| {
                        let t = s.trim_start_matches(['−', '-', '+', '>', '<', ' ']);
                        t.is_empty() || t == "–" || t.starts_with(|ch: char| ch.is_ascii_digit()) || t == "inf" || t == "never"
                    })
            })
            .collect();
        let line = |r: &Vec<String>| {
            let cells: Vec<String> = (0..ncol)
                .map(|c| {
                    let s = r.get(c).cloned().unwrap_or_default();
                    let pad = width[c].saturating_sub(s.chars().count());
                    if numeric[c] {
                        format!("{}{s}", " ".repeat(pad))
                    } else {
                        format!("{s}{}", " ".repeat(pad))
                    }
                })
                .collect();
            cells.join("  ").trim_end().to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * ncol.saturating_sub(1)));
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }
}
