//! Tests of `plot`.
use super::*;

/// A fresh empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mixdem-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Check the PNG signature and IHDR chunk; return (width, height).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.len() > 33, "file too short");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    assert_eq!((bytes[24], bytes[25]), (8, 2), "8-bit RGB");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

fn two_panel_figure() -> Figure {
    let lin = Panel {
        title: "Mixing index vs time".into(),
        x_label: "time t [s]".into(),
        y_label: "Lacey index M [-]".into(),
        series: vec![
            Series {
                label: "dt = 1e-5 s".into(),
                points: (0..=40)
                    .map(|i| {
                        let t = f64::from(i) * 0.05;
                        (t, 1.0 - (-3.0 * t).exp())
                    })
                    .collect(),
            },
            Series {
                label: "dt = 2e-5 s".into(),
                points: (0..=40)
                    .map(|i| {
                        let t = f64::from(i) * 0.05;
                        (t, 1.0 - (-2.5 * t).exp() + 0.02 * (7.0 * t).sin())
                    })
                    .collect(),
            },
            Series {
                label: "constant".into(),
                points: vec![(0.0, 0.5), (2.0, 0.5)],
            },
        ],
        ..Panel::default()
    };
    let log = Panel {
        title: "Convergence".into(),
        x_label: "time step dt [s]".into(),
        y_label: "relative error [-]".into(),
        log_x: true,
        log_y: true,
        series: vec![
            Series {
                label: "overlap error".into(),
                points: (0..8)
                    .map(|i| {
                        let dt = 1e-6 * 2f64.powi(i);
                        (dt, 3e2 * dt * dt.sqrt())
                    })
                    .collect(),
            },
            Series {
                label: "energy error (with a NaN and a 0)".into(),
                points: vec![
                    (1e-6, 1e-7),
                    (2e-6, f64::NAN),
                    (4e-6, 2e-6),
                    (8e-6, 0.0),
                    (1.6e-5, 3e-5),
                    (3.2e-5, 1e-4),
                    (6.4e-5, 5e-4),
                ],
            },
        ],
        markers: vec![(1e-5, 3e2 * 1e-5 * 1e-5f64.sqrt(), "default".into())],
    };
    Figure {
        title: "mixdem plot test".into(),
        panels: vec![lin, log],
        columns: 2,
        panel_size_px: (520, 380),
    }
}

#[test]
fn writes_two_panel_png_of_expected_size() {
    let dir = temp_dir("two");
    let path = dir.join("fig.png");
    write_png(&two_panel_figure(), &path).unwrap();
    assert_eq!(png_size(&path), (2 * 520, 380 + TITLE_BAND_PX));
    let mut part = path.as_os_str().to_owned();
    part.push(".part");
    assert!(!PathBuf::from(part).exists(), "temporary file left behind");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn grid_size_follows_columns_and_title() {
    let dir = temp_dir("grid");
    let path = dir.join("grid.png");
    let mut fig = two_panel_figure();
    fig.title.clear();
    fig.columns = 1;
    fig.panels.push(Panel::default());
    write_png(&fig, &path).unwrap();
    assert_eq!(png_size(&path), (520, 3 * 380));
    fig.columns = 0; // counts as 1
    write_png(&fig, &path).unwrap();
    assert_eq!(png_size(&path), (520, 3 * 380));
    fig.columns = 99; // counts as the number of panels
    write_png(&fig, &path).unwrap();
    assert_eq!(png_size(&path), (3 * 520, 380));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_data_does_not_panic() {
    let dir = temp_dir("bad");
    let nasty = vec![
        Vec::new(),
        vec![(f64::NAN, f64::NAN)],
        vec![(f64::INFINITY, 1.0), (1.0, f64::NEG_INFINITY)],
        vec![(1.0, 1.0)],
        vec![(0.0, 0.0), (0.0, 0.0)],
        vec![(-5.0, -5.0), (-1.0, 0.0)],
        vec![(1.0, 1.0), (1.0 + 1e-15, 1.0 - 1e-15)],
        vec![(1e-310, 1e-310), (2e-310, 3e-310)],
        vec![(f64::MAX, f64::MIN), (1e300, -1e300), (-1e300, 1e300)],
        vec![(f64::MIN_POSITIVE, 1e308), (1e308, f64::MIN_POSITIVE)],
        vec![(1e20, 7.0), (1e20, 7.0)],
        vec![(3.0, 100.0), (3.5, 110.0)],
        (0..20_000)
            .map(|i| (f64::from(i), (f64::from(i) * 0.01).sin()))
            .collect(),
    ];
    let mut panels = Vec::new();
    for (i, pts) in nasty.iter().enumerate() {
        for (log_x, log_y) in [(false, false), (true, true), (false, true), (true, false)] {
            panels.push(Panel {
                title: format!("case {i}"),
                x_label: "x".into(),
                y_label: "y".into(),
                log_x,
                log_y,
                series: vec![
                    Series {
                        label: "nasty".into(),
                        points: pts.clone(),
                    },
                    Series {
                        label: String::new(),
                        points: Vec::new(),
                    },
                ],
                markers: vec![
                    (f64::NAN, 1.0, "nan".into()),
                    (pts.first().map_or(0.0, |p| p.0), 1.0, "m".into()),
                ],
            });
        }
    }
    let long = "a very long label ".repeat(40);
    panels.push(Panel {
        title: long.clone(),
        x_label: long.clone(),
        y_label: "ünïcødé ✓ 日本 🙂".into(),
        series: (0..40)
            .map(|k| Series {
                label: long.clone(),
                points: vec![(0.0, f64::from(k)), (1.0, -f64::from(k))],
            })
            .collect(),
        markers: vec![(0.5, 0.0, long.clone()), (1.0, 39.0, String::new())],
        log_x: false,
        log_y: false,
    });
    let n = panels.len();
    let fig = Figure {
        title: String::new(),
        panels,
        columns: 4,
        panel_size_px: (MIN_PANEL_PX.0, MIN_PANEL_PX.1),
    };
    let path = dir.join("bad.png");
    write_png(&fig, &path).unwrap();
    assert_eq!(
        png_size(&path),
        (4 * MIN_PANEL_PX.0, n.div_ceil(4) as u32 * MIN_PANEL_PX.1)
    );

    let empty = Figure {
        title: "nothing".into(),
        panels: Vec::new(),
        columns: 3,
        panel_size_px: (300, 200),
    };
    write_png(&empty, &path).unwrap();
    assert_eq!(png_size(&path), (300, 200 + TITLE_BAND_PX));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sizes_and_paths_are_errors() {
    let dir = temp_dir("err");
    let mut fig = two_panel_figure();
    fig.panel_size_px = (10, 10);
    let path = dir.join("small.png");
    let err = write_png(&fig, &path).unwrap_err();
    assert!(matches!(err, PlotError::Size { .. }), "{err}");
    assert!(err.to_string().contains("small.png"));
    fig.panel_size_px = (u32::MAX, u32::MAX);
    assert!(matches!(
        write_png(&fig, &path),
        Err(PlotError::Size { .. })
    ));
    fig.panel_size_px = (400, 300);
    let missing = dir.join("no-such-dir").join("fig.png");
    let err = write_png(&fig, &missing).unwrap_err();
    assert!(matches!(err, PlotError::Write(_)), "{err}");
    assert!(err.to_string().contains("fig.png"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tick_labels_are_readable() {
    let t = linear_ticks(-0.05, 1.05, 5);
    assert_eq!(t.labels, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    let t = axis_ticks(-6.2, -3.1, true, 6);
    assert_eq!(t.labels, ["1e\u{2212}6", "1e\u{2212}5", "1e\u{2212}4"]);
    let t = axis_ticks(-1.1, 1.1, false, 4);
    assert_eq!(t.labels, ["\u{2212}1.0", "\u{2212}0.5", "0", "0.5", "1.0"]);
    let t = log_ticks(2.0, 2.05, 5);
    assert!(t.bold.len() >= 2, "{:?}", t.labels);
    assert_eq!(format_sig(2.5e-7, 3), "2.5e-7");
    assert_eq!(format_tick(200000.0, 100000.0, 1e6), "2e5");
}
