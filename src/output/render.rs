//! PNG snapshots of the grains, drawn in-process (no system libraries): an orthographic
//! view along a coordinate axis or from a three-quarter direction, each grain a shaded
//! disc, drawn far to near so that nearer grains hide farther ones, over the edges of the
//! walls' triangles in light grey. Colours by species or by a coordinate at a reference
//! time (blue low, red high), as the source paper's figures.

use std::path::Path;

use super::{OutputError, write_atomic};
use crate::math::Vec3;
use crate::model::View;

/// A picture to draw: grains (centre, radius, colour) and wall edges (segments).
pub struct Scene<'a> {
    /// Grain centres (m).
    pub centres: &'a [Vec3],
    /// Radii (m).
    pub radii: &'a [f64],
    /// Colour of each grain (RGB).
    pub colours: &'a [[u8; 3]],
    /// Wall edges (m), drawn under the grains.
    pub edges: &'a [[Vec3; 2]],
}

/// Colours of species 0, 1, 2, ... (then repeating).
pub const SPECIES_COLOURS: [[u8; 3]; 6] = [
    [52, 101, 164],
    [204, 40, 40],
    [245, 194, 17],
    [78, 154, 6],
    [117, 80, 123],
    [46, 52, 54],
];

/// Blue (u = 0) through white-ish to red (u = 1): a diverging map for coordinates.
pub fn cool_warm(u: f64) -> [u8; 3] {
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.5
    };
    let (a, m, b) = (
        [59.0, 76.0, 192.0],
        [221.0, 221.0, 221.0],
        [180.0, 4.0, 38.0],
    );
    let mix =
        |p: [f64; 3], q: [f64; 3], t: f64| [0, 1, 2].map(|k| (p[k] + (q[k] - p[k]) * t) as u8);
    if u < 0.5 {
        mix(a, m, 2.0 * u)
    } else {
        mix(m, b, 2.0 * u - 1.0)
    }
}

/// The edges worth drawing of a triangle mesh seen from `view`: open edges, creases (the
/// faces on its two sides more than 25° apart) and the silhouette (one side facing the
/// viewer, the other away), so a drum shows its rims, lifters and outline, not its facets.
pub fn feature_edges(verts: &[Vec3], tris: &[[u32; 3]], view: View) -> Vec<[Vec3; 2]> {
    let back = camera(view).2;
    let mut faces: std::collections::HashMap<(u32, u32), Vec<Vec3>> = Default::default();
    for t in tris {
        let [a, b, c] = t.map(|k| verts[k as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        for k in 0..3 {
            let (p, q) = (t[k], t[(k + 1) % 3]);
            faces.entry((p.min(q), p.max(q))).or_default().push(n);
        }
    }
    let crease = 25f64.to_radians().cos();
    faces
        .into_iter()
        .filter(|(_, n)| {
            n.len() != 2
                || n[0].dot(n[1]).abs() < crease
                || (n[0].dot(back) > 0.0) != (n[1].dot(back) > 0.0)
        })
        .map(|((p, q), _)| [verts[p as usize], verts[q as usize]])
        .collect()
}

/// Screen axes (right, up) and the towards-the-viewer direction of `view`.
fn camera(view: View) -> (Vec3, Vec3, Vec3) {
    match view {
        View::Along(0) => (Vec3::Y, Vec3::Z, Vec3::X),
        View::Along(1) => (Vec3::X, Vec3::Z, -Vec3::Y),
        View::Along(_) => (Vec3::X, Vec3::Y, Vec3::Z),
        View::ThreeQuarter => {
            let back = Vec3::new(1.0, -1.0, 0.8).normalize();
            let right = Vec3::Z.cross(back).normalize();
            (right, back.cross(right), back)
        }
    }
}

/// Draw `scene` from `view` into a `size` × `size` RGB image.
pub fn draw(scene: &Scene<'_>, view: View, size: u32) -> Vec<u8> {
    let (right, up, back) = camera(view);
    let n = size as usize;
    let mut img = vec![255u8; n * n * 3];
    // the picture's extent: every grain and wall edge, with a margin
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut take = |p: Vec3, r: f64| {
        let s = [p.dot(right), p.dot(up)];
        for k in 0..2 {
            lo[k] = lo[k].min(s[k] - r);
            hi[k] = hi[k].max(s[k] + r);
        }
    };
    for (c, r) in scene.centres.iter().zip(scene.radii) {
        take(*c, *r);
    }
    for e in scene.edges {
        take(e[0], 0.0);
        take(e[1], 0.0);
    }
    if !(lo[0].is_finite() && hi[0].is_finite()) {
        return img;
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
    let px = 0.92 * n as f64 / span;
    let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let to_px = |p: Vec3| {
        (
            n as f64 / 2.0 + (p.dot(right) - mid[0]) * px,
            n as f64 / 2.0 - (p.dot(up) - mid[1]) * px,
        )
    };
    for e in scene.edges {
        line(&mut img, n, to_px(e[0]), to_px(e[1]), [200, 200, 200]);
    }
    let mut order: Vec<usize> = (0..scene.centres.len()).collect();
    order.sort_by(|&a, &b| {
        let (da, db) = (scene.centres[a].dot(back), scene.centres[b].dot(back));
        da.total_cmp(&db)
    });
    // light from the upper left, in front
    let light = Vec3::new(-0.45, 0.55, 0.7).normalize();
    for i in order {
        let (cx, cy) = to_px(scene.centres[i]);
        let r = (scene.radii[i] * px).max(0.7);
        disc(&mut img, n, (cx, cy, r), scene.colours[i], light);
    }
    img
}

/// A shaded disc (centre and radius in pixels) of colour `c`.
fn disc(img: &mut [u8], n: usize, (cx, cy, r): (f64, f64, f64), c: [u8; 3], light: Vec3) {
    let (x0, x1) = (
        (cx - r).floor().max(0.0) as usize,
        (cx + r).ceil().min(n as f64 - 1.0),
    );
    let (y0, y1) = (
        (cy - r).floor().max(0.0) as usize,
        (cy + r).ceil().min(n as f64 - 1.0),
    );
    if x1 < 0.0 || y1 < 0.0 {
        return;
    }
    for y in y0..=y1 as usize {
        for x in x0..=x1 as usize {
            let (u, v) = ((x as f64 + 0.5 - cx) / r, (cy - y as f64 - 0.5) / r);
            let d2 = u * u + v * v;
            if d2 > 1.0 {
                continue;
            }
            let normal = Vec3::new(u, v, (1.0 - d2).sqrt());
            let shade = 0.35 + 0.65 * normal.dot(light).max(0.0);
            // a dark rim keeps touching grains of one colour apart
            let rim = if d2 > 0.85 { 0.75 } else { 1.0 };
            let k = 3 * (y * n + x);
            for ch in 0..3 {
                img[k + ch] = (f64::from(c[ch]) * shade * rim).min(255.0) as u8;
            }
        }
    }
}

/// A one-pixel line (DDA).
fn line(img: &mut [u8], n: usize, a: (f64, f64), b: (f64, f64), c: [u8; 3]) {
    let steps = (b.0 - a.0)
        .abs()
        .max((b.1 - a.1).abs())
        .ceil()
        .min(4.0 * n as f64) as usize;
    for s in 0..=steps {
        let t = if steps == 0 {
            0.0
        } else {
            s as f64 / steps as f64
        };
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        if x >= 0.0 && y >= 0.0 && (x as usize) < n && (y as usize) < n {
            let k = 3 * (y as usize * n + x as usize);
            img[k..k + 3].copy_from_slice(&c);
        }
    }
}

/// `rgb` (`size` × `size`) as PNG bytes.
pub fn png_bytes(rgb: &[u8], size: u32) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, size, size);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // encoding into memory fails only on a size mismatch, which cannot happen here
        if let Ok(mut w) = enc.write_header() {
            let _ = w.write_image_data(rgb);
        }
    }
    out
}

/// Draw `scene` and write it to `path` as a PNG, atomically.
pub fn write_snapshot(
    path: &Path,
    scene: &Scene<'_>,
    view: View,
    size: u32,
) -> Result<(), OutputError> {
    write_atomic(path, &png_bytes(&draw(scene, view, size), size))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grain_is_drawn_where_it_is_in_its_colour_and_a_nearer_one_hides_it() {
        let centres = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.001),
            Vec3::new(1.0, 1.0, 0.0),
        ];
        let scene = Scene {
            centres: &centres,
            radii: &[0.1, 0.1, 0.1],
            colours: &[[255, 0, 0], [0, 0, 255], [0, 255, 0]],
            edges: &[],
        };
        let img = draw(&scene, View::Along(2), 200);
        // the first two overlap on screen; the second is nearer (higher z) and on top
        let (x, y) = (
            200.0 / 2.0 + (0.0 - 0.5) * 0.92 * 200.0 / 1.2,
            200.0 / 2.0 + 0.5 * 0.92 * 200.0 / 1.2,
        );
        let k = 3 * (y as usize * 200 + x as usize);
        assert!(
            img[k + 2] > 100 && img[k] < 50,
            "blue on top: {:?}",
            &img[k..k + 3]
        );
        // some pixels are green, the rest of the frame white
        assert!(img.chunks(3).any(|p| p[1] > 100 && p[0] < 50 && p[2] < 50));
        assert!(img.chunks(3).filter(|p| p == &[255, 255, 255]).count() > 30_000);
        // PNG round trip
        let bytes = png_bytes(&img, 200);
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let r = dec.read_info().unwrap();
        assert_eq!(r.info().width, 200);
    }
}
