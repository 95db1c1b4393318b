//! The Markov model's share of a run: every output from the reference time on samples
//! the particles' centres and the vessel's pose into the track (`markov_track.bin`,
//! appended as the run goes, cut back to a checkpoint's length on resume); at the end the
//! model is fitted and its files written (`measure::markov`). Nothing of it exists in a
//! run whose scenario has no `measures.markov`.

use std::path::{Path, PathBuf};

use crate::dynamics::Particles;
use crate::math::{Quat, Vec3};
use crate::measure::markov::{
    BOOTSTRAP, Options, TRACK_FILE, Track, TrackWriter, analyse, report, write_outputs,
};
use crate::model::{MarkovSpec, Model};
use crate::output::OutputError;

/// The track of a run and its file.
pub struct Recorder {
    spec: MarkovSpec,
    path: PathBuf,
    track: Track,
    writer: Option<TrackWriter>,
}

/// The fit's options for a run of `model` with reference time `t_ref` (s).
pub fn options(model: &Model, spec: &MarkovSpec, t_ref: f64) -> Options {
    Options {
        frame: spec.frame,
        cell_m: spec.cell_m,
        tau_s: spec.tau_s,
        period_s: spec.period_s,
        fit_s: spec.fit_window_s,
        until_s: spec.predict_until_s,
        threshold: model.measures.mixing.map_or(0.8, |m| m.threshold),
        t_ref,
        bootstrap: BOOTSTRAP,
        seed: model.control.seed,
    }
}

impl Recorder {
    /// The recorder of a run in `dir` (None without `measures.markov`); `resumed_bytes`:
    /// the track's length at the checkpoint a resumed run goes on from.
    pub fn new(
        model: &Model,
        dir: &Path,
        t_ref: f64,
        resumed_bytes: Option<u64>,
    ) -> Result<Option<Self>, OutputError> {
        let Some(spec) = model.measures.markov else {
            return Ok(None);
        };
        let path = dir.join(TRACK_FILE);
        let info = serde_json::to_string(&options(model, &spec, t_ref)).unwrap_or_default();
        let (track, writer) = match resumed_bytes {
            Some(b) if b > 0 => {
                let w = TrackWriter::resume(&path, b)?;
                let mut t = Track::read(&path)?;
                t.info = info;
                (t, Some(w))
            }
            _ => {
                // a new run: an old run's track would pass for this one's
                let _ = std::fs::remove_file(&path);
                (
                    Track {
                        info,
                        ..Default::default()
                    },
                    None,
                )
            }
        };
        Ok(Some(Recorder {
            spec,
            path,
            track,
            writer,
        }))
    }

    /// Bytes of the track file so far (for a checkpoint).
    pub fn bytes(&self) -> u64 {
        self.writer.as_ref().map_or(0, TrackWriter::bytes)
    }

    /// Sample the particles `p` at `t` (s); `tracer` and `volume` per particle (the first
    /// sample fixes them for the run).
    pub fn sample(
        &mut self,
        model: &Model,
        t: f64,
        p: &Particles,
        tracer: &[bool],
        volume: impl Fn(usize) -> f64,
    ) -> Result<(), OutputError> {
        if self.writer.is_none() {
            self.track.volume = (0..p.x.len()).map(volume).collect();
            self.track.tracer = tracer.to_vec();
            self.writer = Some(TrackWriter::create(&self.path, &self.track)?);
        }
        let pose = match self.spec.vessel.and_then(|k| model.walls[k].motion) {
            Some(m) => {
                let ps = m.pose(t);
                (ps.rot, ps.shift)
            }
            None => (Quat::IDENTITY, Vec3::ZERO),
        };
        let x = (0..p.x.len()).map(|k| p.present[k].then_some(p.x[k]));
        self.track.push(t, pose, x);
        match &mut self.writer {
            Some(w) => w.append_last(&self.track),
            None => Ok(()),
        }
    }

    /// Fit the model and write its files into `dir`: `run.json`'s `report.markov`, or
    /// the reason there is none. Without `record` the track file goes.
    pub fn finish(self, model: &Model, dir: &Path, t_ref: f64) -> serde_json::Value {
        let o = options(model, &self.spec, t_ref);
        let out = match analyse(&self.track, &o) {
            Ok(a) => match write_outputs(&a, dir) {
                Ok(()) => serde_json::to_value(report(&a)).unwrap_or_default(),
                Err(e) => serde_json::json!({ "error": e.to_string() }),
            },
            Err(e) => serde_json::json!({ "error": e.to_string() }),
        };
        drop(self.writer);
        if !self.spec.record {
            let _ = std::fs::remove_file(&self.path);
        }
        out
    }
}
