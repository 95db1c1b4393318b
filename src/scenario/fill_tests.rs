//! Unit tests of grain creation (lattice counts, random insertion, size and species rules).

use super::*;

fn cube(edge: f64) -> Region {
    Region::Cuboid {
        min: Vec3::ZERO,
        max: Vec3::splat(edge),
    }
}

#[test]
fn lattice_count_in_box() {
    // 0.1 m box, d = 0.01, spacing 0.0101: (0.1 - 0.01) / 0.0101 = 8.9 -> 9 per axis.
    let p = lattice(&cube(0.1), 0.0101, 0.005, None).unwrap();
    assert_eq!(p.len(), 729);
    for q in &p {
        assert!(q.min_element() >= 0.005 - 1e-12 && q.max_element() <= 0.095 + 1e-12);
    }
    // exact fit: 10 grains of d = 0.01 along each axis of a 0.1 m box
    assert_eq!(lattice(&cube(0.1), 0.01, 0.005, None).unwrap().len(), 1000);
}

#[test]
fn lattice_count_takes_bottom_layers_first() {
    let p = lattice(&cube(0.1), 0.0101, 0.005, Some(100)).unwrap();
    assert_eq!(p.len(), 100);
    // first layer 81 points at z = 0.005, then 19 in the second layer
    assert_eq!(p.iter().filter(|q| (q.z - 0.005).abs() < 1e-12).count(), 81);
    assert!(p[0].x < p[1].x && p[0].y == p[1].y);
    assert_eq!(
        lattice(&cube(0.1), 0.0101, 0.005, Some(730)),
        Err(FillError::TooFewPoints {
            found: 729,
            wanted: 730
        })
    );
}

#[test]
fn lattice_in_cylinder_stays_inside() {
    let region = Region::Cylinder {
        base: Vec3::ZERO,
        axis: Vec3::Z,
        radius: 0.05,
        height: 0.02,
    };
    let p = lattice(&region, 0.01, 0.005, None).unwrap();
    // rho = 0.045: rows j = -4..4 with half widths 2,3,4,4,4,4,4,3,2 -> 69 per layer, 2 layers
    assert_eq!(p.len(), 138);
    for q in &p {
        assert!(q.truncate().length() <= 0.045 + 1e-12);
        assert!(q.z >= 0.005 - 1e-12 && q.z <= 0.015 + 1e-12);
    }
    // a huge lattice with a count is generated lazily
    let big = Region::Cylinder {
        base: Vec3::ZERO,
        axis: Vec3::X,
        radius: 1e4,
        height: 1e4,
    };
    assert_eq!(lattice(&big, 0.01, 0.005, Some(10)).unwrap().len(), 10);
    assert_eq!(
        lattice(&big, 0.01, 0.005, None),
        Err(FillError::TooManyPoints)
    );
}

#[test]
fn lattice_too_small_region() {
    assert_eq!(
        lattice(&cube(0.005), 0.0101, 0.005, None),
        Err(FillError::NothingFits { diameter: 0.01 })
    );
}

#[test]
fn random_insertion_has_no_overlaps_and_is_reproducible() {
    let region = cube(0.1);
    let dist = SizeDist::Uniform {
        min: 0.004,
        max: 0.006,
    };
    let run = |seed| {
        let mut rng = Rng::new(seed);
        let mut d = dist.sample(2000, &mut rng);
        d.sort_by(|a, b| b.total_cmp(a));
        let p = random(&region, &d, &mut rng, &|_, _| false).unwrap();
        (p, d)
    };
    let (p, d) = run(3);
    let r: Vec<f64> = d.iter().map(|d| d / 2.0).collect();
    assert_eq!(p.len(), 2000);
    assert_eq!(first_overlap(&p, &r), None);
    // brute force as well
    for i in 0..p.len() {
        assert!((p[i] - Vec3::splat(r[i])).min_element() >= -1e-12);
        assert!((p[i] + Vec3::splat(r[i])).max_element() <= 0.1 + 1e-12);
        for j in 0..i {
            assert!(p[i].distance(p[j]) >= r[i] + r[j] - 1e-12);
        }
    }
    assert_eq!(run(3).0, p);
    assert_ne!(run(4).0, p);
}

#[test]
fn random_insertion_reports_how_many_fit() {
    // ~30% solid fraction of 1 cm grains in a 5 cm box: about 72 grains; insertion cannot
    // reach it, so it stops after its attempt budget.
    let d = vec![0.01; 72];
    match random(&cube(0.05), &d, &mut Rng::new(1), &|_, _| false) {
        Err(FillError::CouldPlaceOnly { placed, wanted }) => {
            assert!(placed > 10 && placed < 72, "placed {placed}");
            assert_eq!(wanted, 72);
        }
        other => panic!("expected CouldPlaceOnly, got {other:?}"),
    }
    assert!(matches!(
        random(&cube(0.05), &vec![0.01; 1000], &mut Rng::new(1), &|_, _| {
            false
        }),
        Err(FillError::TooDense { .. })
    ));
}

#[test]
fn random_in_cylinder_is_inside() {
    let region = Region::Cylinder {
        base: Vec3::new(1.0, 2.0, 3.0),
        axis: Vec3::Y,
        radius: 0.05,
        height: 0.1,
    };
    let d = vec![0.01; 300];
    let p = random(&region, &d, &mut Rng::new(9), &|_, _| false).unwrap();
    for q in &p {
        let rel = *q - Vec3::new(1.0, 2.0, 3.0);
        assert!(rel.y >= 0.005 - 1e-12 && rel.y <= 0.095 + 1e-12);
        assert!(Vec3::new(rel.x, 0.0, rel.z).length() <= 0.045 + 1e-12);
    }
}

#[test]
fn mass_fractions_become_number_fractions() {
    // equal masses of 1 mm and 2 mm grains: 8 times as many small grains
    let f = mass_to_number_fractions(&[0.001, 0.002], &[0.5, 0.5]);
    assert!((f[0] - 8.0 / 9.0).abs() < 1e-12 && (f[1] - 1.0 / 9.0).abs() < 1e-12);
    let dist = SizeDist::Discrete {
        diameters: vec![0.001, 0.002],
        number_fractions: f,
    };
    let d = dist.sample(900, &mut Rng::new(5));
    assert_eq!(d.iter().filter(|&&x| x == 0.001).count(), 800);
    assert_eq!(dist.max_diameter(), 0.002);
}

#[test]
fn exact_labels_match_fractions() {
    let labels = exact_labels(&[0.5, 0.25, 0.25], 10, &mut Rng::new(2));
    let count = |k| labels.iter().filter(|&&l| l == k).count();
    assert_eq!(labels.len(), 10);
    assert_eq!(count(0), 5);
    assert_eq!(count(1) + count(2), 5);
    assert!(count(1) >= 2 && count(2) >= 2);
}

#[test]
fn species_split_and_fractions() {
    let positions: Vec<Vec3> = (0..10)
        .map(|i| Vec3::new(i as f64 - 4.5, 0.0, 0.0))
        .collect();
    let split = SpeciesRule::Split {
        axis: 0,
        at: 0.0,
        below: 0,
        above: 1,
    };
    let s = assign_species(&split, &positions, &mut Rng::new(1));
    assert_eq!(s, vec![0, 0, 0, 0, 0, 1, 1, 1, 1, 1]);
    let at_plane = assign_species(&split, &[Vec3::ZERO], &mut Rng::new(1));
    assert_eq!(at_plane, vec![1]);
    let fractions = SpeciesRule::Fractions(vec![(0, 0.3), (1, 0.7)]);
    let s = assign_species(&fractions, &positions, &mut Rng::new(1));
    assert_eq!(s.iter().filter(|&&x| x == 1).count(), 7);
    assert_eq!(s, assign_species(&fractions, &positions, &mut Rng::new(1)));
}

#[test]
fn first_overlap_finds_pair() {
    let p = vec![
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.0, 0.01),
        Vec3::new(0.011, 0.0, 0.0),
    ];
    let r = vec![0.005; 4];
    // grain 2 touches grain 0 exactly; grain 3 is clear of everything
    assert_eq!(first_overlap(&p, &r), None);
    let mut p2 = p.clone();
    p2[3] = Vec3::new(1.009, 0.0, 0.0);
    assert_eq!(first_overlap(&p2, &r), Some((1, 3)));
}
