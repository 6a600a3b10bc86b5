//! TEMPORARY stub until the real plotting module lands.
#![allow(dead_code)]
pub struct Series<'a> { pub label: &'a str, pub x: &'a [f64], pub y: &'a [f64] }
pub enum Scale { Linear, Log10 }
pub struct Chart<'a> { pub title: &'a str, pub x_label: &'a str, pub y_label: &'a str, pub x_scale: Scale, pub y_scale: Scale, pub series: Vec<Series<'a>>, pub x_range: Option<(f64,f64)>, pub y_range: Option<(f64,f64)> }
pub fn write_svg(_chart: &Chart, path: &std::path::Path, _w: u32, _h: u32) -> anyhow::Result<()> { std::fs::write(path, "<svg xmlns=\"http://www.w3.org/2000/svg\"/>")?; Ok(()) }
