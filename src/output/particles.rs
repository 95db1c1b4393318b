//! Per-grain snapshots `particles/NNNNNN.csv`.

use std::fmt::Write as _;
use std::path::Path;

use super::{OutputError, write_atomic};
use crate::dynamics::GrainState;
use crate::math::Quat;

/// Write the snapshot of `s` to `path` (columns with SI units in the header).
pub fn write_particles(path: &Path, s: &GrainState) -> Result<(), OutputError> {
    write_atomic(path, particles_csv(s).as_bytes())
}

/// The snapshot of `s` as CSV text (columns with SI units in the header). A scene with
/// clumps has five more columns: the grain's clump (−1 for a free sphere) and the clump's
/// orientation, the unit quaternion (w, x, y, z) of the rotation from its template's frame
/// to the world (identity for a free sphere).
pub fn particles_csv(s: &GrainState) -> String {
    let clumps = !s.clumps.is_empty();
    let mut out = String::with_capacity(200 * (s.len() + 1));
    out.push_str("id,species,r_m,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s");
    out.push_str(if clumps { ",clump,qw,qx,qy,qz\n" } else { "\n" });
    for i in s.present_grains() {
        let (x, v, w) = (s.x[i], s.v[i], s.w[i]);
        let _ = write!(
            out,
            "{i},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            s.species[i], s.radius[i], x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z
        );
        if clumps {
            let q = if s.free(i) { Quat::IDENTITY } else { s.q[i] };
            let _ = write!(
                out,
                ",{},{:e},{:e},{:e},{:e}",
                clump_id(s, i),
                q.w,
                q.x,
                q.y,
                q.z
            );
        }
        out.push('\n');
    }
    out
}

/// Grain `i`'s clump as written out: its index, or −1 for a free sphere.
pub fn clump_id(s: &GrainState, i: usize) -> i64 {
    if s.free(i) { -1 } else { s.clump[i] as i64 }
}
