//! Per-grain snapshots `particles/NNNNNN.csv`.

use std::fmt::Write as _;
use std::path::Path;

use super::{OutputError, write_atomic};
use crate::dynamics::GrainState;

/// Write the snapshot of `s` to `path` (columns with SI units in the header).
pub fn write_particles(path: &Path, s: &GrainState) -> Result<(), OutputError> {
    write_atomic(path, particles_csv(s).as_bytes())
}

/// The snapshot of `s` as CSV text (columns with SI units in the header).
pub fn particles_csv(s: &GrainState) -> String {
    let mut out = String::with_capacity(160 * (s.len() + 1));
    out.push_str("id,species,r_m,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s\n");
    for i in s.present_grains() {
        let (x, v, w) = (s.x[i], s.v[i], s.w[i]);
        let _ = writeln!(
            out,
            "{i},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            s.species[i], s.radius[i], x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z
        );
    }
    out
}
