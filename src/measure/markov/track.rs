//! The sampled trajectories a Markov model is fitted to: every particle's centre at
//! regularly spaced sample times, with the turning vessel's pose at each, so that the
//! fit can place them in the lab frame or in the vessel's own.
//!
//! On disk (`markov_track.bin`, little-endian): the magic `MIXDEMTRACK1`, the length
//! (u64) and text of a JSON block (the run's model settings, [`Track::info`]), the
//! particle count n (u64), each particle's volume (f64, m³) and tracer flag (u8); then one record
//! per sample: t (f64, s), the vessel's rotation (f64 × 4, quaternion x y z w) and shift
//! (f64 × 3, m) — world = rot · vessel + shift —, and n centres (f32 × 3, m, NaN for a
//! particle that has left the scene). Records are whole and fixed-size, so a file cut
//! back to a checkpoint's length is a valid track.

use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use crate::math::{Quat, Vec3};
use crate::output::OutputError;
use crate::output::table::reopen_cut;

const MAGIC: &[u8; 12] = b"MIXDEMTRACK1";

/// Samples of every particle's centre.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track {
    /// The settings the run fitted with, as JSON text (what `mixdem markov` starts from).
    pub info: String,
    /// Volume of each particle (m³): the weight of its transitions.
    pub volume: Vec<f64>,
    /// Whether each particle is a tracer (the mixing index's tracer).
    pub tracer: Vec<bool>,
    /// Sample times (s), increasing, regularly spaced.
    pub times: Vec<f64>,
    /// The vessel's pose at each sample (rotation, shift); identity without a turning
    /// vessel.
    pub poses: Vec<(Quat, Vec3)>,
    /// Centres, sample after sample, n per sample (m, lab frame; NaN: gone).
    pub x: Vec<[f32; 3]>,
}

impl Track {
    /// Particles.
    pub fn len(&self) -> usize {
        self.volume.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.volume.is_empty()
    }

    /// Samples.
    pub fn samples(&self) -> usize {
        self.times.len()
    }

    /// The centres of sample `k`.
    pub fn sample(&self, k: usize) -> &[[f32; 3]] {
        let n = self.len();
        &self.x[k * n..(k + 1) * n]
    }

    /// Append a sample: time, vessel pose and the particles' centres (None: gone).
    pub fn push(&mut self, t: f64, pose: (Quat, Vec3), x: impl Iterator<Item = Option<Vec3>>) {
        self.times.push(t);
        self.poses.push(pose);
        let before = self.x.len();
        self.x.extend(x.map(|p| match p {
            Some(p) => p.as_vec3().to_array(),
            None => [f32::NAN; 3],
        }));
        debug_assert_eq!(self.x.len() - before, self.len());
    }

    /// The mean spacing of the samples (s), None with fewer than two.
    pub fn interval(&self) -> Option<f64> {
        let n = self.times.len();
        (n >= 2).then(|| (self.times[n - 1] - self.times[0]) / (n - 1) as f64)
    }

    /// Read a track file.
    pub fn read(path: &Path) -> Result<Track, OutputError> {
        let bad = |why: String| OutputError::new(path, std::io::Error::other(why));
        let mut bytes = Vec::new();
        File::open(path)
            .and_then(|mut f| f.read_to_end(&mut bytes))
            .map_err(|e| OutputError::new(path, e))?;
        if bytes.len() < 28 || &bytes[..12] != MAGIC {
            return Err(bad(
                "it is not a mixdem track (no MIXDEMTRACK1 header)".into()
            ));
        }
        let mut r = Reader { b: &bytes, at: 12 };
        let info_len = r.u64() as usize;
        if bytes.len() < 28 + info_len {
            return Err(bad(format!(
                "its header is cut short ({} bytes)",
                bytes.len()
            )));
        }
        let info = String::from_utf8_lossy(&bytes[20..20 + info_len]).into_owned();
        r.at += info_len;
        let n = r.u64() as usize;
        let head = 28 + info_len + n * 9;
        if bytes.len() < head {
            return Err(bad(format!(
                "its header is cut short ({} bytes)",
                bytes.len()
            )));
        }
        let mut t = Track {
            info,
            volume: (0..n).map(|_| r.f64()).collect(),
            ..Default::default()
        };
        t.tracer = (0..n).map(|_| r.u8() != 0).collect();
        let rec = record_bytes(n);
        let records = (bytes.len() - head) / rec;
        for _ in 0..records {
            let time = r.f64();
            let q = Quat::from_xyzw(r.f64(), r.f64(), r.f64(), r.f64());
            let s = Vec3::new(r.f64(), r.f64(), r.f64());
            t.times.push(time);
            t.poses.push((q, s));
            for _ in 0..n {
                t.x.push([r.f32(), r.f32(), r.f32()]);
            }
        }
        Ok(t)
    }
}

fn record_bytes(n: usize) -> usize {
    8 * 8 + 12 * n
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        a.copy_from_slice(&self.b[self.at..self.at + N]);
        self.at += N;
        a
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.take())
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
}

/// Appends samples to a track file as a run goes (and after a resume).
pub struct TrackWriter {
    path: PathBuf,
    out: BufWriter<File>,
    len: u64,
}

impl TrackWriter {
    /// Create the file with the track's info, particles' volumes and tracer flags.
    pub fn create(path: &Path, track: &Track) -> Result<Self, OutputError> {
        let (volume, tracer) = (&track.volume, &track.tracer);
        let f = File::create(path).map_err(|e| OutputError::new(path, e))?;
        let mut head = Vec::with_capacity(28 + track.info.len() + 9 * volume.len());
        head.extend_from_slice(MAGIC);
        head.extend_from_slice(&(track.info.len() as u64).to_le_bytes());
        head.extend_from_slice(track.info.as_bytes());
        head.extend_from_slice(&(volume.len() as u64).to_le_bytes());
        for v in volume {
            head.extend_from_slice(&v.to_le_bytes());
        }
        head.extend(tracer.iter().map(|&t| u8::from(t)));
        let mut w = TrackWriter {
            path: path.to_path_buf(),
            out: BufWriter::new(f),
            len: 0,
        };
        w.write(&head)?;
        Ok(w)
    }

    /// Go on with the file of a stopped run, cut back to the checkpoint's `bytes`.
    pub fn resume(path: &Path, bytes: u64) -> Result<Self, OutputError> {
        Ok(TrackWriter {
            path: path.to_path_buf(),
            out: reopen_cut(path, bytes)?,
            len: bytes,
        })
    }

    /// Bytes written so far.
    pub fn bytes(&self) -> u64 {
        self.len
    }

    /// Append the last sample of `track` (flushed: the file holds whole records).
    pub fn append_last(&mut self, track: &Track) -> Result<(), OutputError> {
        let k = track.samples() - 1;
        let mut rec = Vec::with_capacity(record_bytes(track.len()));
        let (q, s) = track.poses[k];
        for v in [track.times[k], q.x, q.y, q.z, q.w, s.x, s.y, s.z] {
            rec.extend_from_slice(&v.to_le_bytes());
        }
        for p in track.sample(k) {
            for c in p {
                rec.extend_from_slice(&c.to_le_bytes());
            }
        }
        self.write(&rec)
    }

    fn write(&mut self, b: &[u8]) -> Result<(), OutputError> {
        self.out
            .write_all(b)
            .and_then(|_| self.out.flush())
            .map_err(|e| OutputError::new(&self.path, e))?;
        self.len += b.len() as u64;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_track_reads_back_as_written_and_a_cut_file_resumes() {
        let dir = std::env::temp_dir().join(format!("mixdem_track_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.bin");
        let mut t = Track {
            info: "{\"a\": 1}".into(),
            volume: vec![1e-9, 2e-9],
            tracer: vec![true, false],
            ..Default::default()
        };
        let mut w = TrackWriter::create(&path, &t).unwrap();
        let pose = (Quat::from_rotation_z(0.3), Vec3::new(0.0, 1.0, 0.0));
        t.push(0.0, pose, [Some(Vec3::X), None].into_iter());
        w.append_last(&t).unwrap();
        let at = w.bytes();
        t.push(0.1, pose, [Some(Vec3::Y), Some(Vec3::Z)].into_iter());
        w.append_last(&t).unwrap();
        drop(w);
        let back = Track::read(&path).unwrap();
        assert_eq!(back.times, t.times);
        assert_eq!(back.poses, t.poses);
        assert_eq!(back.volume, t.volume);
        assert_eq!(back.tracer, t.tracer);
        assert_eq!(back.info, t.info);
        assert!(back.x[1][0].is_nan() && back.x[0] == [1.0, 0.0, 0.0]);
        // cut back to the first sample, then one more appended
        let mut w = TrackWriter::resume(&path, at).unwrap();
        let mut one = Track::read(&path).unwrap();
        one.times.truncate(1);
        one.poses.truncate(1);
        one.x.truncate(2);
        one.push(0.2, pose, [Some(Vec3::Z), Some(Vec3::Z)].into_iter());
        w.append_last(&one).unwrap();
        drop(w);
        let back = Track::read(&path).unwrap();
        assert_eq!(back.times, vec![0.0, 0.2]);
        std::fs::remove_dir_all(&dir).ok();
    }
}
