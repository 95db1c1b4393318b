//! Markers and legends of the plots.

use super::*;

/// Draw the highlight markers as rings, then their labels beside them, each label in the
/// first of four places around its ring (right or left first, by the side of the plot)
/// that stays inside the plot and clear of the other rings and labels.
pub(super) fn draw_markers(
    area: &Area<'_>,
    markers: &[(f64, f64, String)],
    to_pixel: impl Fn((f64, f64)) -> (i32, i32),
) -> Result<(), String> {
    const RING: i32 = 7;
    const GAP: i32 = 11;
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    let style: TextStyle = ("sans-serif", 13).into_font().color(&BLACK);
    let style = style.pos(Pos::new(HPos::Left, VPos::Top));
    let at: Vec<(i32, i32)> = markers.iter().map(|m| to_pixel((m.0, m.1))).collect();
    // Boxes to keep clear: [x0, y0, x1, y1] in plot pixels.
    let mut taken: Vec<[i32; 4]> = at
        .iter()
        .map(|&(x, y)| [x - RING - 1, y - RING - 1, x + RING + 1, y + RING + 1])
        .collect();
    for &p in &at {
        area.draw(&Circle::new(p, RING as u32, BLACK.stroke_width(2)))
            .map_err(msg)?;
        area.draw(&Circle::new(p, 2, BLACK.filled())).map_err(msg)?;
    }
    for ((_, _, label), &(x, y)) in markers.iter().zip(&at) {
        let label = fit_text(area, label, &style, (aw / 2).max(1) as u32);
        if label.is_empty() {
            continue;
        }
        let (tw, th) = area
            .estimate_text_size(&label, &style)
            .map(|(w, h)| (w as i32, h as i32))
            .unwrap_or(((label.chars().count() as i32).saturating_mul(8), 13));
        let (right, left) = (x + GAP, x - GAP - tw);
        let (above, below) = (y - 4 - th, y + 4);
        let mut spots = [(right, above), (right, below), (left, above), (left, below)];
        if x > aw * 6 / 10 {
            spots.rotate_left(2);
        }
        let fits = |&(sx, sy): &(i32, i32)| {
            let b = [sx - 2, sy - 1, sx + tw + 2, sy + th + 1];
            let inside = b[0] >= 0 && b[1] >= 0 && b[2] <= aw && b[3] <= ah;
            let clear = taken
                .iter()
                .all(|t| b[2] <= t[0] || t[2] <= b[0] || b[3] <= t[1] || t[3] <= b[1]);
            inside && clear
        };
        let (sx, sy) = spots.iter().copied().find(fits).unwrap_or(spots[0]);
        let b = [sx - 2, sy - 1, sx + tw + 2, sy + th + 1];
        taken.push(b);
        area.draw(&Rectangle::new(
            [(b[0], b[1]), (b[2], b[3])],
            WHITE.mix(0.75).filled(),
        ))
        .map_err(msg)?;
        area.draw_text(&label, &style, (sx, sy)).map_err(msg)?;
    }
    Ok(())
}

/// Draw a point marker of `shape` centred at pixel `at` of `area`.
pub(super) fn draw_glyph(
    area: &Area<'_>,
    at: (i32, i32),
    shape: Shape,
    color: RGBColor,
) -> Result<(), String> {
    let (x, y) = at;
    match shape {
        Shape::Circle => area.draw(&Circle::new(at, 3, color.filled())),
        Shape::Triangle => area.draw(&TriangleMarker::new(at, 4, color.filled())),
        Shape::Square => area.draw(&Rectangle::new(
            [(x - 3, y - 3), (x + 3, y + 3)],
            color.filled(),
        )),
    }
    .map_err(msg)
}

/// Draw the legend box in the plot corner that hides the least data.
pub(super) fn draw_legend(
    area: &Area<'_>,
    entries: &[(String, RGBColor, Shape)],
    mapped: &Mapped,
    x_range: (f64, f64),
    y_range: (f64, f64),
    font: &TextStyle<'_>,
) -> Result<(), String> {
    const PAD: i32 = 6;
    const SWATCH: i32 = 22;
    const INSET: i32 = 6;
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    let size = |t: &str| {
        area.estimate_text_size(t, font)
            .map(|(w, h)| (w as i32, h as i32))
            .unwrap_or(((t.chars().count() as i32).saturating_mul(7), 12))
    };
    let row_h = entries
        .iter()
        .map(|e| size(&e.0).1)
        .max()
        .unwrap_or(12)
        .max(10)
        + 5;
    // As many rows as fit; the rest are summarised in a last row.
    let max_rows = ((ah - 2 * INSET - 2 * PAD) / row_h).max(1) as usize;
    let max_text_w = (aw - 2 * INSET - 3 * PAD - SWATCH).max(1) as u32;
    let mut rows: Vec<(String, Option<(RGBColor, Shape)>)> = entries
        .iter()
        .map(|(l, c, s)| (fit_text(area, l, font, max_text_w), Some((*c, *s))))
        .collect();
    if rows.len() > max_rows {
        let hidden = rows.len() - (max_rows - 1);
        rows.truncate(max_rows - 1);
        rows.push((format!("… and {hidden} more"), None));
    }
    let text_w = rows.iter().map(|r| size(&r.0).0).max().unwrap_or(0);
    let box_w = (PAD + SWATCH + PAD + text_w + PAD)
        .min(aw - 2 * INSET)
        .max(1);
    let box_h = (PAD + rows.len() as i32 * row_h + PAD)
        .min(ah - 2 * INSET)
        .max(1);
    let frac = (
        f64::from(box_w + INSET) / f64::from(aw.max(1)),
        f64::from(box_h + INSET) / f64::from(ah.max(1)),
    );
    let (right, upper) = legend_corner(mapped, x_range, y_range, frac);
    let x0 = if right { aw - INSET - box_w } else { INSET };
    let y0 = if upper { INSET } else { ah - INSET - box_h };
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        WHITE.mix(0.88).filled(),
    ))
    .map_err(msg)?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + box_w, y0 + box_h)],
        RGBColor(160, 160, 160),
    ))
    .map_err(msg)?;
    let text_style = font
        .clone()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (label, glyph)) in rows.iter().enumerate() {
        let cy = y0 + PAD + k as i32 * row_h + row_h / 2;
        let sx = x0 + PAD;
        if let Some((color, shape)) = glyph {
            area.draw(&PathElement::new(
                vec![(sx, cy), (sx + SWATCH, cy)],
                color.stroke_width(2),
            ))
            .map_err(msg)?;
            draw_glyph(area, (sx + SWATCH / 2, cy), *shape, *color)?;
        }
        area.draw_text(label, &text_style, (sx + SWATCH + PAD, cy))
            .map_err(msg)?;
    }
    Ok(())
}
