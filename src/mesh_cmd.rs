//! `mixdem mesh KIND [--param value ...] --out FILE.stl`: a generated mixer as STL.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use mixdem::geometry::mesh_io::{check_mesh, write_ascii_stl};
use mixdem::geometry::mixers::{self, KINDS};

/// List the kinds, or write the parts of `kind` with `params` (`--name value` pairs).
pub fn mesh(kind: Option<&str>, out: Option<&Path>, params: &[String]) -> anyhow::Result<ExitCode> {
    let Some(kind) = kind else {
        for k in KINDS {
            println!("{}: {} (parts: {})", k.name, k.doc, k.parts.join(", "));
            for (name, default, doc) in k.params {
                println!("    --{name} {default}    {doc}");
            }
        }
        return Ok(ExitCode::SUCCESS);
    };
    let (given, out_arg) = match parse(params) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("error: {e}");
            return Ok(ExitCode::from(2));
        }
    };
    let parts = match mixers::generate(kind, &given) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e} (`mixdem mesh` lists the kinds and their parameters)");
            return Ok(ExitCode::from(2));
        }
    };
    let out = out
        .map(Path::to_path_buf)
        .or(out_arg)
        .unwrap_or_else(|| PathBuf::from(format!("{kind}.stl")));
    let single = parts.len() == 1;
    for (part, m) in &parts {
        let path = if single {
            out.clone()
        } else {
            part_path(&out, part)
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let mut text = Vec::new();
        write_ascii_stl(m, &format!("{kind}_{part}"), &mut text)?;
        mixdem::output::write_atomic(&path, &text)
            .with_context(|| format!("writing {}", path.display()))?;
        let r = check_mesh(m);
        println!(
            "wrote {} ({} triangles, {} open edges{})",
            path.display(),
            m.triangles.len(),
            r.open_edges,
            if r.open_edges > 0 {
                ": an open vessel"
            } else {
                ""
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `out` with `_part` before its extension.
fn part_path(out: &Path, part: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}_{part}.stl"))
}

/// `--name value` pairs, and `--out FILE` among them (clap hands over everything after
/// the kind).
fn parse(args: &[String]) -> Result<(BTreeMap<String, f64>, Option<PathBuf>), String> {
    let mut out = BTreeMap::new();
    let mut file = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let Some(name) = a.strip_prefix("--") else {
            return Err(format!(
                "\"{a}\" is not a parameter: give --name value pairs"
            ));
        };
        let Some(v) = it.next() else {
            return Err(format!("--{name} has no value"));
        };
        if name == "out" {
            file = Some(PathBuf::from(v));
            continue;
        }
        let v: f64 = v
            .parse()
            .map_err(|_| format!("--{name} {v}: the value is not a number"))?;
        out.insert(name.to_string(), v);
    }
    Ok((out, file))
}
