//! `mixdem validate`: the reference cases of validation.md, each measured on every backend
//! and checked against its closed form within a stated tolerance.
//!
//! Cases (validation.md §4–5):
//! - Chung & Ooi (2011) tests 1–2, elastic Hertz: δ_max, F_max and t_c of two glass and two
//!   limestone spheres, and of Al- and Mg-alloy spheres on a plane, within 1% at
//!   dt = t_c/50 (the table's values have four digits; the step error is ~0.1%);
//! - test 3, Hertz–Mindlin with damping from e: the realised e of Al-oxide and cast-iron
//!   spheres on a plane for e = 0.2…1, within 1%;
//! - test 4, oblique impacts of an Al-oxide sphere on an Al-alloy plane: on the sliding
//!   branch (tan θ ≥ 3.5 μ(1+e), θ ≥ 32.5°) the rebound spin and the tangential
//!   restitution within 2% of the rigid-body formulas; below it the sign of the contact
//!   point's tangential velocity after over before: kept at 1° (the contact sticks
//!   throughout and turns through about one full tangential oscillation), reversed by
//!   micro-slip at 10° and 20°;
//! - an incline: a sphere rolls at 5/7 g sin θ below the friction limit and slides at
//!   g (sin θ − μ_d cos θ) above it, within 1% (the closed forms hold for a rigid contact;
//!   the soft one's rolling resistance from its tilted overlap is far below that).
//! - tests 5–8: whether the tangential force stays at μ F_n for the whole contact, against
//!   the rigid-body limit (Ψ1 ≥ 7, ω0 ≥ 4.2 rad/s); on the sliding branch the rigid-body
//!   impulses within 2% (test 5: Δv_x = μ(1+e) V_n and R Δω = 2.5 μ(1+e) V_n; tests 6–8:
//!   ω' = ω0 − 2.5 μ(1+e) V_n / R and v_t' = μ(1+e) V_n); on the sticking branch the
//!   reversal of the contact point's tangential velocity (Ψ2 < 0; v_t − R ω < 0 after).
//!
//! - energy: the elastic gas of `gas.rs`, kinetic energy between collisions within 1e-3 of
//!   its start over 1e5 steps (validation.md §6).
//!
//! - the angle of repose (full suite only; `repose.rs`): a heap poured from a funnel onto a
//!   plate, at rest; its angle rises by at least 3° when μ_s goes from 0.5 to 1.0 and when
//!   μ_r goes from 0.1 to 0.3 (measured: +6–8° and +11°; the angle of one heap scatters by
//!   about ±0.8° between fills, so 3° is four times that);
//! - drum regimes against the Froude number (full suite only; `drum.rs`): at Fr = 1e-3 the
//!   bed rolls (under 5% of the grains in flight, the bed at the bottom), at 0.3 it
//!   cataracts (over 15% in flight, thrown from a bed still at the bottom), at 3 it
//!   centrifuges (a ring: its centre of mass within 0.1 R of the axis, turning with the
//!   wall at over 0.9 ω). The bounds are the regimes' definitions, placed between the
//!   measured values (in flight: 2.4% at 1e-3, 4.2% at 1e-2, 16% at 0.1, 27% at 0.3, 37% at
//!   0.6, 6.6% at 3).
//!
//! - cohesion (full suite only; `cohesive_bulk.rs`): the shipped cohesive drum's dynamic
//!   angle rises by at least 2° from Bo = 0 to 1 and from 1 to 10; the shipped wet heap is
//!   at least 3° steeper than the same heap dry (the scatter of one heap's angle, ±0.8°).
//!
//! - silo discharge (with `--silo` only: one run takes minutes; `silo.rs`): the paper's
//!   silo at μ = 0.1 and D0 = 0.10, 0.12, 0.14 m against LIGGGHTS 3.8 on the same case,
//!   each W within 5% and k (C = 0.58) within 0.1. The full sweeps are `compare/silo/`.

use crate::model::{NormalLawKind, TangentialLawKind};
use crate::run::BackendKind;

pub use super::validate_report::{error_over_tolerance, table, write_csv, write_png};

use super::build::{laws, material, rigid};
use super::cases::{
    CHUNG_OOI_1_2, CHUNG_OOI_3, ChungOoiCase, INCLINE_MU, impact, incline_roll, oblique_impact,
    oblique_reference,
};

/// How a measured value is judged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// |measured − expected| ≤ this × |expected|.
    Relative(f64),
    /// The measured value must be below zero (a sign change).
    Negative,
    /// The measured value must be above zero (no sign change).
    Positive,
    /// The measured value must be at least this (a bound, e.g. Coulomb's).
    AtLeast(f64),
    /// The measured value must be at most this (an error bound).
    AtMost(f64),
}

/// One checked quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The case, e.g. "Chung-Ooi T1 glass".
    pub case: String,
    /// Backend.
    pub backend: BackendKind,
    /// What is measured, with its unit, e.g. "t_c_us".
    pub quantity: String,
    /// Measured value.
    pub measured: f64,
    /// Expected value (0 for a sign check).
    pub expected: f64,
    /// The tolerance.
    pub tolerance: Tolerance,
}

impl Check {
    /// Whether the measurement is within its tolerance.
    pub fn pass(&self) -> bool {
        match self.tolerance {
            Tolerance::Relative(t) => {
                (self.measured - self.expected).abs() <= t * self.expected.abs()
            }
            Tolerance::Negative => self.measured < 0.0,
            Tolerance::Positive => self.measured > 0.0,
            Tolerance::AtMost(m) => self.measured <= m,
            Tolerance::AtLeast(m) => self.measured >= m,
        }
    }

    /// The tolerance as printed ("1%" or "< 0").
    pub fn tolerance_text(&self) -> String {
        match self.tolerance {
            Tolerance::Relative(t) => format!("{}%", 100.0 * t),
            Tolerance::Negative => "< 0".into(),
            Tolerance::Positive => "> 0".into(),
            Tolerance::AtMost(m) => format!("<= {m:e}"),
            Tolerance::AtLeast(m) => format!(">= {m}"),
        }
    }
}

/// Run the suite on `backends` (`quick`: fewer points per curve); `progress` sees each
/// check as it is made.
pub fn suite(
    quick: bool,
    backends: &[BackendKind],
    mut progress: impl FnMut(&Check),
) -> Vec<Check> {
    let mut out = Vec::new();
    let mut add = |c: Check| {
        progress(&c);
        out.push(c);
    };
    for &b in backends {
        chung_ooi_1_2(b, &mut add);
        chung_ooi_3(quick, b, &mut add);
        chung_ooi_4(quick, b, &mut add);
        chung_ooi_5_8(quick, b, &mut add);
        incline(b, &mut add);
        energy(quick, b, &mut add);
        if !quick {
            repose(b, &mut add);
            drum(b, &mut add);
            cohesive(b, &mut add);
        }
    }
    out
}

fn check(
    case: &str,
    backend: BackendKind,
    quantity: &str,
    measured: f64,
    expected: f64,
    tol: Tolerance,
) -> Check {
    Check {
        case: case.into(),
        backend,
        quantity: quantity.into(),
        measured,
        expected,
        tolerance: tol,
    }
}

/// Tests 1–2 (validation.md §4 table).
fn chung_ooi_1_2(b: BackendKind, add: &mut impl FnMut(Check)) {
    let elastic = laws(NormalLawKind::Hertz, TangentialLawKind::None, true);
    for c in CHUNG_OOI_1_2 {
        let ChungOoiCase {
            name,
            young_pa: e,
            poisson: nu,
            density: rho,
            r,
            v,
            wall,
            delta_um: d_ref,
            f_kn: f_ref,
            t_c_us: t_ref,
        } = c;
        let mats = vec![material("m", e, nu, rho, 1.0, 0.0, 0.0), rigid()];
        let got = impact(mats, elastic.clone(), r, v, wall, t_ref * 1e-6 / 50.0, b);
        let case = format!("Chung-Ooi {name}");
        let tol = Tolerance::Relative(0.01);
        add(check(
            &case,
            b,
            "delta_max_um",
            got.delta_max * 1e6,
            d_ref,
            tol,
        ));
        add(check(&case, b, "f_max_kN", got.f_max * 1e-3, f_ref, tol));
        add(check(&case, b, "t_c_us", got.t_c * 1e6, t_ref, tol));
    }
}

/// Test 3: the requested restitution is realised.
fn chung_ooi_3(quick: bool, b: BackendKind, add: &mut impl FnMut(Check)) {
    let es: &[f64] = if quick {
        &[0.2, 0.6, 1.0]
    } else {
        &[0.2, 0.4, 0.6, 0.8, 1.0]
    };
    let damped = laws(NormalLawKind::HertzMindlin, TangentialLawKind::None, true);
    for c in CHUNG_OOI_3 {
        for &e in es {
            let mats = vec![
                material("m", c.young_pa, c.poisson, c.density, e, 0.0, 0.0),
                rigid(),
            ];
            let dt = c.t_c_us * 1e-6 / 50.0;
            let got = impact(mats, damped.clone(), c.r, c.v, c.wall, dt, b);
            let name = c.name;
            let case = format!("Chung-Ooi T3 {name} e={e}");
            add(check(&case, b, "e", got.e, e, Tolerance::Relative(0.01)));
        }
    }
}

/// Test 4: the sliding branch against the rigid-body formulas, the sticking branch's sign.
fn chung_ooi_4(quick: bool, b: BackendKind, add: &mut impl FnMut(Check)) {
    let sliding: &[f64] = if quick {
        &[45.0, 70.0]
    } else {
        &[40.0, 50.0, 60.0, 70.0, 80.0]
    };
    let r = 0.0025;
    for &theta in sliding {
        let (w, ratio) = oblique_impact(theta, 0.2, b);
        let (w_ref, ratio_ref) = oblique_reference(theta);
        let case = format!("Chung-Ooi T4 theta={theta}");
        add(check(
            &case,
            b,
            "omega_rad_s",
            w,
            w_ref,
            Tolerance::Relative(0.02),
        ));
        add(check(
            &case,
            b,
            "vt_out_over_vt_in",
            ratio,
            ratio_ref,
            Tolerance::Relative(0.02),
        ));
    }
    // the sticking branch (validation.md §4): at 1° the contact sticks throughout, and after
    // about one full tangential oscillation of the stuck contact (Hertz–Mindlin stick with
    // these materials, integrated alone: +0.94 undamped) its point keeps its direction; at
    // 10° and 20° micro-slip reverses it. 5° is between the two (+0.68, not checked).
    let sticking: &[(f64, Tolerance)] = if quick {
        &[(10.0, Tolerance::Negative)]
    } else {
        &[
            (1.0, Tolerance::Positive),
            (10.0, Tolerance::Negative),
            (20.0, Tolerance::Negative),
        ]
    };
    for &(theta, tol) in sticking {
        let (w, ratio) = oblique_impact(theta, 0.2, b);
        // the contact point's tangential velocity after the impact, v_x − R ω_y, over its
        // value before
        let v_t = 3.9 * theta.to_radians().sin();
        let cp = (ratio * v_t - r * w) / v_t;
        let case = format!("Chung-Ooi T4 theta={theta}");
        add(check(
            &case,
            b,
            "contact_point_vt_out_over_in",
            cp,
            0.0,
            tol,
        ));
    }
}

/// Tests 5–8 on their sliding branches, against the rigid-body formulas (2%).
fn chung_ooi_5_8(quick: bool, b: BackendKind, add: &mut impl FnMut(Check)) {
    use super::chung_ooi::{Partner, impact as spin, sliding_reference};
    let tol = Tolerance::Relative(0.02);
    // test 5: steel, R = 10 µm, V_n = 5 m/s, e = 1, μ = 0.3; Ψ1 = V_t/(μ V_n) ≥ 7 slides
    let steel = material("steel", 208e9, 0.30, 7850.0, 1.0, 0.3, 0.3);
    let (r, v_n, mu) = (1e-5, 5.0, 0.3);
    // Ψ1 = 4 and 6 stick for part of the contact (rigid limit: Ψ1 < 7), where compliance
    // reverses the contact point (Ψ2 < 0); 8 and up slide throughout. On the sliding branch
    // the two rigid-body impulse formulas are checked, Δv_x = μ(1+e) V_n and R Δω =
    // 2.5 μ(1+e) V_n, rather than Ψ2 = Ψ1 − 7 itself: the torque arm is R − δ/2 (the contact
    // point is at the overlap's mid-plane), which leaves R Δω short by the force-weighted
    // mean δ/2R (0.5% here), and Ψ2 near the limit amplifies that (+2.7% at Ψ1 = 8).
    let vts: &[f64] = if quick {
        &[15.0]
    } else {
        &[6.0, 9.0, 12.0, 15.0, 21.0]
    };
    for &vt in vts {
        let got = spin(steel.clone(), r, v_n, vt, 0.0, Partner::Plane, 0.2, b);
        let psi1 = vt / (mu * v_n);
        let psi2 = (got.v_x - r * got.w_y) / (mu * v_n);
        let case = format!("Chung-Ooi T5 steel psi1={psi1}");
        let slides = psi1 >= 7.0;
        add(gross_sliding(&case, b, got.slid_throughout, slides));
        if slides {
            let dv = mu * 2.0 * v_n;
            add(check(&case, b, "dv_x_m_s", vt - got.v_x, dv, tol));
            add(check(&case, b, "r_dw_m_s", r * got.w_y, 2.5 * dv, tol));
        } else if psi1 > 2.0 {
            add(check(&case, b, "psi2", psi2, 0.0, Tolerance::Negative));
        }
    }
    // tests 6–8: R = 0.1 m, V_n = 0.2 m/s, e = 0.5, μ = 0.4; ω0 ≥ 4.2 rad/s slides
    let al = material("Al alloy", 70e9, 0.33, 2700.0, 0.5, 0.4, 0.4);
    let nylon = material("nylon", 2.5e9, 0.40, 1000.0, 0.5, 0.4, 0.4);
    let copper = material("copper", 120e9, 0.35, 8900.0, 0.5, 0.4, 0.4);
    // ω0 = 3 and 4 rad/s stick for part of the contact (rigid limit 4.2 rad/s), where
    // compliance reverses the contact point's tangential velocity; 5 and up slide throughout
    let w0s: &[f64] = if quick {
        &[3.0, 14.0]
    } else {
        &[3.0, 4.0, 5.0, 7.0, 14.0, 21.0]
    };
    let runs = [
        ("T6", Partner::Plane, [&al, &nylon]),
        ("T7", Partner::Twin, [&al, &copper]),
        ("T8", Partner::Heavy, [&al, &nylon]),
    ];
    for (test, partner, mats) in runs {
        for m in mats {
            for &w0 in w0s {
                let got = spin(m.clone(), 0.1, 0.2, 0.0, w0, partner, 0.2, b);
                let want = sliding_reference(0.1, 0.2, 0.0, w0, 0.5, 0.4, partner);
                let case = format!("Chung-Ooi {test} {} w0={w0}", m.name);
                add(gross_sliding(&case, b, got.slid_throughout, want.is_some()));
                match want {
                    Some(want) => {
                        add(check(&case, b, "omega_rad_s", got.w_y, want.w_y, tol));
                        add(check(&case, b, "v_t_out_m_s", got.v_x, want.v_x, tol));
                    }
                    None => {
                        // the contact point's velocity after over before (−R ω0)
                        let cp = (got.v_x - 0.1 * got.w_y) / (-0.1 * w0);
                        let q = "contact_point_vt_out_over_in";
                        add(check(&case, b, q, cp, 0.0, Tolerance::Negative));
                    }
                }
            }
        }
    }
}

/// Whether the tangential force stayed at μ F_n for the whole contact (1) or not (0),
/// against the rigid-body regime (`slides`).
fn gross_sliding(case: &str, b: BackendKind, measured: bool, slides: bool) -> Check {
    let (m, e) = (f64::from(u8::from(measured)), f64::from(u8::from(slides)));
    check(case, b, "slides_throughout", m, e, Tolerance::Relative(0.0))
}

/// The incline: rolling below the friction limit tan θ < 3.5 μ_s, sliding above it.
fn incline(b: BackendKind, add: &mut impl FnMut(Check)) {
    let (g, mu) = (9.81, INCLINE_MU);
    for theta in [20.0f64, 30.0, 60.0, 70.0] {
        let th = theta.to_radians();
        let rolls = th.tan() < 3.5 * mu;
        let expected = if rolls {
            5.0 / 7.0 * g * th.sin()
        } else {
            g * (th.sin() - mu * th.cos())
        };
        let case = format!(
            "incline theta={theta} ({})",
            if rolls { "rolls" } else { "slides" }
        );
        let a = incline_roll(theta, 0.2, b);
        add(check(
            &case,
            b,
            "a_m_s2",
            a,
            expected,
            Tolerance::Relative(0.01),
        ));
    }
}

/// The elastic gas: kinetic energy between collisions within 1e-3 of its start (1e5
/// steps; 2e4 in the quick subset).
fn energy(quick: bool, b: BackendKind, add: &mut impl FnMut(Check)) {
    let steps = if quick { 20_000 } else { 100_000 };
    let g = super::gas::elastic_gas(steps, b);
    let case = format!("elastic gas {steps} steps");
    add(check(
        &case,
        b,
        "max_ke_deviation",
        g.max_dev,
        0.0,
        Tolerance::AtMost(1e-3),
    ));
}

/// The angle of repose rises with μ_s and with μ_r (see the module's doc).
fn repose(b: BackendKind, add: &mut impl FnMut(Check)) {
    use super::repose::{GRAINS, REST_KE_PER_GRAIN_J, pour};
    let mut heap = |mu_s, mu_r| {
        let h = pour(mu_s, mu_r, GRAINS, 7, 2.5, 0.5, b);
        let case = format!("repose mu_s={mu_s} mu_r={mu_r}");
        let rest = Tolerance::AtMost(REST_KE_PER_GRAIN_J);
        add(check(
            &case,
            b,
            "ke_per_grain_J",
            h.ke_per_grain_j,
            0.0,
            rest,
        ));
        h.angle_deg
    };
    let base = heap(0.5, 0.1);
    let rough = heap(1.0, 0.1);
    let rolling = heap(0.5, 0.3);
    let rise = Tolerance::AtLeast(3.0);
    add(check(
        "repose mu_s 0.5->1.0",
        b,
        "angle_rise_deg",
        rough - base,
        0.0,
        rise,
    ));
    add(check(
        "repose mu_r 0.1->0.3",
        b,
        "angle_rise_deg",
        rolling - base,
        0.0,
        rise,
    ));
}

/// Drum regimes at Fr = 1e-3, 0.3 and 3 (see the module's doc).
fn drum(b: BackendKind, add: &mut impl FnMut(Check)) {
    use super::drum::drum_at_froude;
    let rolling = drum_at_froude(1e-3, 3.0, 0.5, b);
    let case = "drum Fr=0.001 (rolling)";
    add(check(
        case,
        b,
        "airborne_fraction",
        rolling.airborne,
        0.0,
        Tolerance::AtMost(0.05),
    ));
    let bottom = Tolerance::AtLeast(0.3);
    add(check(
        case,
        b,
        "com_offset_over_R",
        rolling.com_offset_over_r,
        0.0,
        bottom,
    ));
    let cataract = drum_at_froude(0.3, 2.0, 0.5, b);
    let case = "drum Fr=0.3 (cataracting)";
    add(check(
        case,
        b,
        "airborne_fraction",
        cataract.airborne,
        0.0,
        Tolerance::AtLeast(0.15),
    ));
    add(check(
        case,
        b,
        "com_offset_over_R",
        cataract.com_offset_over_r,
        0.0,
        bottom,
    ));
    let ring = drum_at_froude(3.0, 2.0, 0.5, b);
    let case = "drum Fr=3 (centrifuging)";
    add(check(
        case,
        b,
        "com_offset_over_R",
        ring.com_offset_over_r,
        0.0,
        Tolerance::AtMost(0.1),
    ));
    add(check(
        case,
        b,
        "co_rotation",
        ring.co_rotation,
        0.0,
        Tolerance::AtLeast(0.9),
    ));
}

/// The cohesive drum's angle rises with the Bond number, and the wet heap is steeper
/// than the dry one (see `cohesive_bulk.rs`).
fn cohesive(b: BackendKind, add: &mut impl FnMut(Check)) {
    use super::cohesive_bulk::{drum_angle, heap};
    let angles = [0.0, 1.0, 10.0].map(|bo| drum_angle(bo, b));
    for (k, (from, to)) in [(0, 1), (1, 10)].into_iter().enumerate() {
        add(check(
            &format!("cohesive drum Bo {from}->{to}"),
            b,
            "angle_rise_deg",
            angles[k + 1] - angles[k],
            0.0,
            Tolerance::AtLeast(COHESIVE_DRUM_RISE_DEG),
        ));
    }
    let (dry, wet) = (heap(false, b), heap(true, b));
    for (name, h) in [("heap dry", &dry), ("heap wet", &wet)] {
        // a heap formed (its angle, for the record) and at rest when measured
        add(check(
            name,
            b,
            "angle_deg",
            h.angle_deg,
            0.0,
            Tolerance::Positive,
        ));
        let rest = Tolerance::AtMost(super::repose::REST_KE_PER_GRAIN_J);
        add(check(
            name,
            b,
            "ke_per_grain_J",
            h.ke_per_grain_j,
            0.0,
            rest,
        ));
    }
    for (k, a) in angles.iter().enumerate() {
        let bo = [0, 1, 10][k];
        let case = format!("cohesive drum Bo {bo}");
        add(check(&case, b, "angle_deg", *a, 0.0, Tolerance::Positive));
    }
    add(check(
        "heap dry->wet",
        b,
        "angle_rise_deg",
        wet.angle_deg - dry.angle_deg,
        0.0,
        Tolerance::AtLeast(3.0),
    ));
}

/// The least rise of the cohesive drum's angle between Bond numbers (degrees).
const COHESIVE_DRUM_RISE_DEG: f64 = 2.0;

/// The silo case (see `silo.rs`) on `backends`.
pub fn silo_suite(backends: &[BackendKind], mut progress: impl FnMut(&Check)) -> Vec<Check> {
    use super::silo::{LIGGGHTS_K, LIGGGHTS_W, discharge, k_of};
    let mut out = Vec::new();
    for &b in backends {
        let mut runs = Vec::new();
        let (mut rho, mut d) = (0.0, 0.0);
        for (d0, w_ref) in LIGGGHTS_W {
            let (rate, r, dm) = discharge(d0, b);
            (rho, d) = (r, dm);
            runs.push((d0, rate.w_kg_s));
            let case = format!("silo mu=0.1 D0={d0}");
            let c = check(
                &case,
                b,
                "W_kg_s",
                rate.w_kg_s,
                w_ref,
                Tolerance::Relative(0.05),
            );
            progress(&c);
            out.push(c);
        }
        // k within 0.1 of LIGGGHTS' (as a relative tolerance on its value)
        let tol = Tolerance::Relative(0.1 / LIGGGHTS_K);
        let c = check(
            "silo mu=0.1 Beverloo",
            b,
            "k_C0.58",
            k_of(&runs, rho, d),
            LIGGGHTS_K,
            tol,
        );
        progress(&c);
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_check_passes_only_within_its_tolerance() {
        let c = |m: f64, t| check("c", BackendKind::Kernel, "q", m, 2.0, t);
        assert!(c(2.019, Tolerance::Relative(0.01)).pass());
        assert!(!c(2.021, Tolerance::Relative(0.01)).pass());
        assert!(!c(1.979, Tolerance::Relative(0.01)).pass());
        assert!(c(-0.1, Tolerance::Negative).pass());
        assert!(!c(0.0, Tolerance::Negative).pass());
        assert!(!c(f64::NAN, Tolerance::Relative(0.01)).pass());
    }
}
