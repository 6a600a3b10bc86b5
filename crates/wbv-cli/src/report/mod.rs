//! The report: one self-contained HTML page (inline SVG and CSS, no scripts, no network) that
//! tells the whole story of a run, pictures first.

pub mod assessment;
pub mod schematic;
pub mod seat_test;
pub mod simulation;
pub mod views;
pub mod zone_chart;

use crate::plot::{svg, Chart};
use anyhow::Result;

use std::fmt::Write;

/// A page being built: sections in reading order.
pub struct Report {
    title: String,
    sections: Vec<Section>,
}

struct Section {
    id: String,
    title: String,
    body: String,
}

/// Escapes text for HTML (and XML) content and attributes.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// An HTML table; cells are text (escaped here).
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut s = String::from("<table>\n<thead><tr>");
    for h in header {
        let _ = write!(s, "<th>{}</th>", esc(h));
    }
    s.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        s.push_str("<tr>");
        for c in r {
            let _ = write!(s, "<td>{}</td>", esc(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// Strips the XML prolog of an SVG document so it can be inlined in HTML.
pub fn inline_svg(svg: &str) -> String {
    match svg.find("<svg") {
        Some(i) => svg[i..].to_string(),
        None => svg.to_string(),
    }
}

const CSS: &str = "body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em}h2{font-size:1.25em;border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\
table{border-collapse:collapse;margin:.8em 0}th,td{border:1px solid #ccc;padding:.25em .6em;text-align:right}\
th:first-child,td:first-child{text-align:left}thead{background:#f3f3f3}\
.note{background:#fff8e1;border-left:4px solid #f0b400;padding:.4em .8em}\
.verdict{font-size:1.15em;background:#eef2f6;border-left:6px solid #5a7a9a;padding:.5em .8em}.verdict.ok{background:#eef6ee;border-color:#3a8a3a}.verdict.action{background:#fff4e0;border-color:#e08a00}.verdict.limit{background:#fdecec;border-color:#c02020}\
pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:.9em}figure{margin:1em 0}svg{max-width:100%;height:auto}\
nav ul{columns:2}";

impl Report {
    /// An empty report with a page title.
    pub fn new(title: &str) -> Report {
        Report { title: title.to_string(), sections: Vec::new() }
    }

    /// Appends a section; `body` is HTML.
    pub fn section(&mut self, id: &str, title: &str, body: String) {
        self.sections.push(Section { id: id.to_string(), title: title.to_string(), body });
    }

    /// The whole page. It is also well-formed XML, so it can be checked by an XML parser.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\" xmlns=\"http://www.w3.org/1999/xhtml\">\n<head>\n<meta charset=\"utf-8\"/>\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<h1>{}</h1>\n",
            esc(&self.title),
            esc(&self.title)
        );
        s.push_str("<nav><ul>\n");
        for sec in &self.sections {
            let _ = writeln!(s, "<li><a href=\"#{}\">{}</a></li>", esc(&sec.id), esc(&sec.title));
        }
        s.push_str("</ul></nav>\n");
        for sec in &self.sections {
            let _ = write!(s, "<section id=\"{}\">\n<h2>{}</h2>\n{}\n</section>\n", esc(&sec.id), esc(&sec.title), sec.body);
        }
        s.push_str("<footer><p>Written by wbv ");
        s.push_str(env!("CARGO_PKG_VERSION"));
        s.push_str(". SI units throughout.</p></footer>\n</body>\n</html>\n");
        s
    }
}

/// A named chart, inlined in the page and also written as a file.
pub struct Figure {
    pub file_stem: String,
    pub svg: String,
}

/// Collects the figures of a page; with `png_dir` also renders each as PNG (embedded font).
pub struct Figures<'p> {
    pub list: Vec<Figure>,
    pub png_dir: Option<&'p std::path::Path>,
}

impl Figures<'_> {
    /// Renders `chart`, keeps it under `stem`, and returns the SVG for inlining.
    pub fn add(&mut self, chart: &Chart, stem: &str, width: u32, height: u32) -> Result<String> {
        let s = svg(chart, width, height)?;
        if let Some(dir) = self.png_dir {
            crate::plot::write_png(chart, &dir.join(format!("{stem}.png")), width, height)?;
        }
        self.list.push(Figure { file_stem: stem.to_string(), svg: s.clone() });
        Ok(inline_svg(&s))
    }
}
