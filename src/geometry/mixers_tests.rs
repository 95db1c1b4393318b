//! Tests of the mixer generators.

use super::*;
use crate::geometry::mesh_io::check_mesh;

/// Volume enclosed by a closed mesh (divergence theorem), signed: > 0 when its
/// triangles face outwards.
fn volume(m: &TriMeshData) -> f64 {
    m.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| m.vertices[k as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

#[test]
fn every_kind_builds_with_its_defaults_without_degenerate_or_misoriented_triangles() {
    for k in KINDS {
        let parts = generate(k.name, &BTreeMap::new()).unwrap();
        assert_eq!(parts.len(), k.parts.len(), "{}", k.name);
        for (part, m) in &parts {
            let r = check_mesh(m);
            assert!(
                r.degenerate.is_empty(),
                "{} {part}: {:?}",
                k.name,
                r.degenerate.len()
            );
            assert_eq!(r.inconsistent_orientation_edges, 0, "{} {part}", k.name);
            assert_eq!(r.non_manifold_edges, 0, "{} {part}", k.name);
        }
    }
}

#[test]
fn closed_vessels_enclose_their_volume_facing_inwards() {
    // facing inwards, the signed volume is minus the enclosed one; facets make it a
    // little smaller than the exact one (96 facets: −0.07% for a cylinder)
    let drum = generate_part("drum", "vessel", &BTreeMap::new()).unwrap();
    let exact = PI * 0.1 * 0.1 * 0.1;
    assert!(
        (-volume(&drum) / exact - 1.0).abs() < 2e-3,
        "{}",
        volume(&drum)
    );
    assert_eq!(check_mesh(&drum).open_edges, 0);
    let dc = generate_part("double_cone", "vessel", &BTreeMap::new()).unwrap();
    let cone = |r1: f64, r2: f64, h: f64| PI * h * (r1 * r1 + r1 * r2 + r2 * r2) / 3.0;
    let exact = PI * 0.01 * 0.08 + 2.0 * cone(0.1, 0.02, 0.1);
    assert!((-volume(&dc) / exact - 1.0).abs() < 3e-3, "{}", volume(&dc));
    // the V-blender: two legs joined along their seam, no hole between them
    let v = generate_part("v_blender", "vessel", &BTreeMap::new()).unwrap();
    assert_eq!(check_mesh(&v).open_edges, 0);
    assert!(volume(&v) < 0.0);
    let tote = generate_part("tote", "vessel", &BTreeMap::new()).unwrap();
    let exact = 0.2 * 0.2 * 0.15 + 0.1 / 3.0 * (0.04 + 0.0025 + 0.2 * 0.05);
    assert!(
        (-volume(&tote) / exact - 1.0).abs() < 1e-9,
        "{}",
        volume(&tote)
    );
}

#[test]
fn impellers_are_closed_solids_facing_out() {
    for kind in ["flat_blade", "ribbon"] {
        let m = generate_part(kind, "impeller", &BTreeMap::new()).unwrap();
        assert_eq!(check_mesh(&m).open_edges, 0, "{kind}");
        assert!(volume(&m) > 0.0, "{kind}");
    }
}

#[test]
fn bad_parameters_are_named() {
    let mut p = BTreeMap::new();
    p.insert("radius".to_string(), 0.1);
    let e = generate("drum", &p).unwrap_err().to_string();
    assert!(
        e.contains("no parameter \"radius\"") && e.contains("\"radius_m\""),
        "{e}"
    );
    let e = generate("blender", &BTreeMap::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"v_blender\""), "{e}");
    p.clear();
    p.insert("orifice_radius_m".to_string(), 0.2);
    let e = generate("silo", &p).unwrap_err().to_string();
    assert!(e.contains("orifice_radius_m = 0.2"), "{e}");
    let e = generate_part("drum", "impeller", &BTreeMap::new())
        .unwrap_err()
        .to_string();
    assert!(e.contains("its parts are \"vessel\""), "{e}");
}
