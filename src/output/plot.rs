//! Placeholder until the plotting module lands.
#![allow(missing_docs)]
pub struct Series { pub label: String, pub points: Vec<(f64, f64)> }
pub struct Panel { pub title: String, pub x_label: String, pub y_label: String, pub log_x: bool, pub log_y: bool, pub series: Vec<Series>, pub markers: Vec<(f64, f64, String)> }
pub struct Figure { pub title: String, pub panels: Vec<Panel>, pub columns: usize, pub panel_size_px: (u32, u32) }
#[derive(Debug, thiserror::Error)]
#[error("plotting is not available yet")]
pub struct PlotError;
pub fn write_png(_fig: &Figure, _path: &std::path::Path) -> Result<(), PlotError> { Err(PlotError) }
