//! Preparing a study: every variant built and validated, then written as run folders
//! with the files schedulers read.
//!
//! `DIR/runs/NNNN/scenario.json` (a complete scenario: mesh paths made absolute),
//! `DIR/sweep.json` (the design: run id → parameter values), `DIR/jobs.txt` (one `mixdem
//! run` line per run, for `parallel -j N < jobs.txt`) and `DIR/slurm.sh` (a job array, one
//! task a run). Nothing is written unless every variant is a valid scenario.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::SweepError;
use super::design::points;
use super::spec::Spec;
use crate::output::write_atomic;

/// One run of a study.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunEntry {
    /// Its id, the run folder's name (`0003`), zero-based as Slurm's array index.
    pub id: String,
    /// Its parameter values, by column name, in the parameters' order.
    pub values: serde_json::Map<String, Value>,
}

/// The study as `sweep.json` holds it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Prepared {
    /// Format version (1).
    pub version: u32,
    /// The spec file (absolute).
    pub spec: PathBuf,
    /// The base scenario (absolute).
    pub base: PathBuf,
    /// The parameters' column names and pointers, in order.
    pub parameters: Vec<(String, String)>,
    /// The runs.
    pub runs: Vec<RunEntry>,
    /// Checkpoint interval of each run (s), if any.
    pub checkpoint_every_s: Option<f64>,
}

impl Prepared {
    /// Read `DIR/sweep.json`.
    pub fn read(dir: &Path) -> Result<Prepared, SweepError> {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path).map_err(|e| SweepError::io(&path, e))?;
        serde_json::from_str(&text).map_err(|e| SweepError::Collect {
            path,
            message: format!("not a mixdem sweep.json ({e}); prepare it with mixdem sweep"),
        })
    }

    /// A run's folder.
    pub fn run_dir(dir: &Path, id: &str) -> PathBuf {
        dir.join("runs").join(id)
    }
}

/// The folder names of runs: four digits, more when there are over 10,000.
fn run_id(k: usize, n: usize) -> String {
    let width = n.saturating_sub(1).to_string().len().max(4);
    format!("{k:0width$}")
}

/// Set `pointer` in `doc` to `value` (`null` removes it); its parent must exist, and an
/// array index must be in it.
fn set(doc: &mut Value, pointer: &str, value: &Value) -> Result<(), String> {
    if pointer.is_empty() {
        return Err("the empty pointer is the whole scenario".into());
    }
    let (parent, last) = pointer.rsplit_once('/').unwrap_or(("", pointer));
    let key = last.replace("~1", "/").replace("~0", "~");
    let Some(p) = doc.pointer_mut(parent) else {
        return Err(format!(
            "{parent:?} is not in the base scenario (a pointer's parent must exist)"
        ));
    };
    match p {
        Value::Object(m) => {
            if value.is_null() {
                m.remove(&key);
            } else {
                m.insert(key, value.clone());
            }
            Ok(())
        }
        Value::Array(a) => match key.parse::<usize>() {
            Ok(i) if i < a.len() => {
                a[i] = value.clone();
                Ok(())
            }
            _ => Err(format!(
                "{key:?} is not an index of {parent:?}, which holds {} items",
                a.len()
            )),
        },
        other => Err(format!(
            "{parent:?} is a {} in the base scenario, not an object or a list",
            match other {
                Value::String(_) => "string",
                Value::Number(_) => "number",
                Value::Bool(_) => "boolean",
                _ => "null",
            }
        )),
    }
}

/// Make each wall's relative mesh file absolute (from the base scenario's folder), so the
/// variant reads the same mesh from its run folder.
fn absolute_meshes(doc: &mut Value, base_folder: &Path) {
    let Some(walls) = doc.get_mut("walls").and_then(Value::as_array_mut) else {
        return;
    };
    for w in walls {
        if let Some(Value::String(f)) = w.pointer_mut("/mesh/file")
            && Path::new(f.as_str()).is_relative()
        {
            let p = base_folder.join(f.as_str());
            *f = std::fs::canonicalize(&p)
                .unwrap_or(p)
                .to_string_lossy()
                .into_owned();
        }
    }
}

/// Quote for a POSIX shell.
pub fn sh_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn absolute(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| {
        std::env::current_dir()
            .map(|d| d.join(p))
            .unwrap_or_else(|_| p.to_path_buf())
    })
}

/// The `mixdem run` command of run `id` (`mixdem` the executable, `threads` per run).
pub fn run_command(exe: &str, dir: &Path, id: &str, threads: &str, ck: Option<f64>) -> String {
    let run = Prepared::run_dir(dir, id);
    let mut line = format!(
        "{exe} run {} --out {} --quiet --threads {threads}",
        sh_quote(&run.join("scenario.json").to_string_lossy()),
        sh_quote(&run.to_string_lossy()),
    );
    if let Some(c) = ck {
        line.push_str(&format!(" --checkpoint-every {c}"));
    }
    line
}

/// Build, validate and write the study of `spec_path` into `dir`; `exe` is the mixdem
/// executable the job lines call (overridable there by `$MIXDEM`).
pub fn prepare(spec_path: &Path, dir: &Path, exe: &Path) -> Result<Prepared, SweepError> {
    let spec = Spec::read(spec_path)?;
    let base = absolute(&spec.base_path(spec_path));
    let text = std::fs::read_to_string(&base).map_err(|e| SweepError::Invalid {
        path: spec_path.to_path_buf(),
        field: "base".into(),
        message: format!("= {:?}: {e} ({})", spec.base, base.display()),
        fix: "give the base scenario's path relative to the spec's folder".into(),
    })?;
    // the base itself first: its errors are its own, not a variant's
    crate::scenario::load_str(&text, &base).map_err(|e| SweepError::Invalid {
        path: spec_path.to_path_buf(),
        field: "base".into(),
        message: format!("is not a valid scenario: {e}"),
        fix: "fix the base scenario (mixdem check shows the same)".into(),
    })?;
    let doc: Value = serde_json::from_str(&text).map_err(|e| SweepError::io(&base, e.into()))?;
    let base_folder = base.parent().unwrap_or(Path::new("")).to_path_buf();
    let name = doc
        .get("name")
        .and_then(Value::as_str)
        .map(str::to_string)
        .unwrap_or_else(|| {
            base.file_stem()
                .map_or("run".into(), |s| s.to_string_lossy().into_owned())
        });
    let dir = absolute(dir);
    let pts = points(&spec);
    let columns: Vec<String> = spec.parameters.iter().map(|p| p.column()).collect();
    let mut variants = Vec::with_capacity(pts.len());
    for (k, values) in pts.iter().enumerate() {
        let id = run_id(k, pts.len());
        let described = spec
            .parameters
            .iter()
            .zip(values)
            .map(|(p, v)| format!("{} = {v}", p.pointer))
            .collect::<Vec<_>>()
            .join(", ");
        let fail = |message: String| SweepError::Variant {
            run: id.clone(),
            values: described.clone(),
            message,
        };
        let mut v = doc.clone();
        for (i, f) in spec.fixed.iter().enumerate() {
            set(&mut v, &f.pointer, &f.value)
                .map_err(|m| fail(format!("fixed[{i}].pointer {:?}: {m}", f.pointer)))?;
        }
        for (i, (p, x)) in spec.parameters.iter().zip(values).enumerate() {
            set(&mut v, &p.pointer, x)
                .map_err(|m| fail(format!("parameters[{i}].pointer {:?}: {m}", p.pointer)))?;
        }
        absolute_meshes(&mut v, &base_folder);
        if let Some(m) = v.as_object_mut() {
            m.insert("name".into(), Value::from(format!("{name}_{id}")));
        }
        let text = serde_json::to_string_pretty(&v).expect("a JSON value serializes") + "\n";
        let path = Prepared::run_dir(&dir, &id).join("scenario.json");
        let unwritten = "nothing was written: change the value in the spec, or the base";
        let model = crate::scenario::load_str(&text, &path)
            .map_err(|e| fail(format!("{e} ({unwritten})")))?;
        // a fixed time step above the stability limit passes `check` but a run refuses it
        // (the study's runs are not --allow-unstable): refused here, before any runs
        let laws = crate::contact::PairTable::new(&model);
        crate::run::timestep::choose(&model, &laws, false)
            .map_err(|e| fail(format!("{}: {e} ({unwritten})", path.display())))?;
        let entry = RunEntry {
            id: id.clone(),
            values: columns
                .iter()
                .cloned()
                .zip(values.iter().cloned())
                .collect(),
        };
        variants.push((entry, path, text));
    }
    // a folder of another study is not mixed with this one
    for (e, path, text) in &variants {
        if let Ok(old) = std::fs::read_to_string(path)
            && old != *text
        {
            return Err(SweepError::Invalid {
                path: spec_path.to_path_buf(),
                field: format!("run {}", e.id),
                message: format!(
                    "differs from the scenario already in {} (another study, or the spec changed)",
                    path.display()
                ),
                fix: "write the study into another --out folder, or remove the old one".into(),
            });
        }
    }
    let write = |path: &Path, bytes: &[u8]| -> Result<(), SweepError> {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| SweepError::io(parent, e))?;
        }
        write_atomic(path, bytes).map_err(|e| SweepError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(e.to_string()),
        })
    };
    for (_, path, text) in &variants {
        if !path.exists() {
            write(path, text.as_bytes())?;
        }
    }
    let prepared = Prepared {
        version: 1,
        spec: absolute(spec_path),
        base,
        parameters: spec
            .parameters
            .iter()
            .map(|p| (p.column(), p.pointer.clone()))
            .collect(),
        runs: variants.into_iter().map(|(e, _, _)| e).collect(),
        checkpoint_every_s: spec.checkpoint_every_s,
    };
    let json = serde_json::to_string_pretty(&prepared).expect("the study serializes") + "\n";
    write(&dir.join("sweep.json"), json.as_bytes())?;
    let exe = format!(
        "\"${{MIXDEM:-{}}}\"",
        exe.to_string_lossy().replace('"', "\\\"")
    );
    let mut jobs = String::new();
    for r in &prepared.runs {
        jobs.push_str(&run_command(
            &exe,
            &dir,
            &r.id,
            "1",
            spec.checkpoint_every_s,
        ));
        jobs.push('\n');
    }
    write(&dir.join("jobs.txt"), jobs.as_bytes())?;
    write(
        &dir.join("slurm.sh"),
        slurm(&exe, &dir, &prepared, spec.checkpoint_every_s).as_bytes(),
    )?;
    Ok(prepared)
}

/// The Slurm job array: task i runs run i.
fn slurm(exe: &str, dir: &Path, p: &Prepared, ck: Option<f64>) -> String {
    let n = p.runs.len();
    let width = p.runs.first().map_or(4, |r| r.id.len());
    let runs = sh_quote(&dir.join("runs").to_string_lossy());
    let ck = ck.map_or(String::new(), |c| format!(" --checkpoint-every {c}"));
    format!(
        r#"#!/usr/bin/env bash
# A Slurm job array of the study in {dir}: task i runs run i (runs/NNNN).
# Submit with: sbatch {slurm}   (set the partition, time and CPUs below to your cluster's)
#SBATCH --job-name=mixdem-sweep
#SBATCH --array=0-{last}
#SBATCH --cpus-per-task=1
#SBATCH --output={runs}/%a.slurm.log
set -euo pipefail
id=$(printf '%0{width}d' "${{SLURM_ARRAY_TASK_ID:?not a Slurm array task}}")
run={runs}/$id
exec {exe} run "$run/scenario.json" --out "$run" --quiet --threads "${{SLURM_CPUS_PER_TASK:-1}}"{ck}
"#,
        dir = dir.display(),
        slurm = sh_quote(&dir.join("slurm.sh").to_string_lossy()),
        last = n.saturating_sub(1),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pointer_sets_adds_and_removes_and_names_what_is_missing() {
        let mut d: Value = serde_json::json!({"a": {"b": [1, 2]}, "c": 3});
        set(&mut d, "/a/b/1", &Value::from(5)).unwrap();
        set(&mut d, "/a/new", &Value::from("x")).unwrap();
        set(&mut d, "/c", &Value::Null).unwrap();
        assert_eq!(d, serde_json::json!({"a": {"b": [1, 5], "new": "x"}}));
        assert!(
            set(&mut d, "/a/b/2", &Value::from(1))
                .unwrap_err()
                .contains("holds 2")
        );
        assert!(
            set(&mut d, "/x/y", &Value::from(1))
                .unwrap_err()
                .contains("\"/x\"")
        );
        assert!(
            set(&mut d, "/a/new/z", &Value::from(1))
                .unwrap_err()
                .contains("string")
        );
    }

    #[test]
    fn shell_quoting_keeps_plain_paths_and_quotes_the_rest() {
        assert_eq!(sh_quote("/a/b-1.json"), "/a/b-1.json");
        assert_eq!(sh_quote("a b"), "'a b'");
        assert_eq!(sh_quote("it's"), r"'it'\''s'");
        assert_eq!(run_id(3, 12), "0003");
        assert_eq!(run_id(3, 20_000), "00003");
    }
}
