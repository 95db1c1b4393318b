//! Cohesive contacts through the engine against closed forms: JKR impacts (Thornton &
//! Ning 1998), ...

use mixdem::experiments::cohesion::*;
use mixdem::run::BackendKind;

/// Elastic JKR impacts stick below Thornton & Ning's sticking velocity and rebound above
/// it: at 0.5 V_s and 2 V_s, then the threshold by bisection within 5% of V_s (the
/// issue's bound: the time step, 1/200 of the Hertz contact time, resolves the neck's
/// snap to a step), for two grains and a grain on a wall, on both backends.
#[test]
fn jkr_impacts_stick_below_the_sticking_velocity_and_rebound_above() {
    let w = 0.05;
    for wall in [false, true] {
        let (l, g) = jkr_case(w, wall);
        let vs = sticking_velocity(&l, &g);
        for backend in [BackendKind::Kernel, BackendKind::Rapier] {
            assert!(
                jkr_sticks(w, 0.5 * vs, wall, backend),
                "wall={wall} {backend:?}: 0.5 V_s"
            );
            assert!(
                !jkr_sticks(w, 2.0 * vs, wall, backend),
                "wall={wall} {backend:?}: 2 V_s"
            );
        }
        let v = jkr_threshold(w, wall, BackendKind::Kernel, (0.5 * vs, 2.0 * vs));
        eprintln!(
            "wall={wall}: threshold {v:.6e} m/s, V_s {vs:.6e} m/s, {:+.3}%",
            100.0 * (v / vs - 1.0)
        );
        assert!(
            (v / vs - 1.0).abs() < 0.05,
            "wall={wall}: threshold {v} against V_s {vs}"
        );
    }
}
