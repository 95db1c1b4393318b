//! Reading a scenario file: JSON parsing, version check, typed decoding with field paths,
//! then validation into a [`Model`]; and the [`ScenarioError`] every step reports.

use std::path::{Path, PathBuf};

use crate::geometry::mesh_io::MeshError;
use crate::model::Model;

use super::file::ScenarioFile;
use super::validate;

/// The only scenario format version this build reads.
pub const FORMAT_VERSION: u64 = 1;

/// Why a scenario could not be loaded. Its `Display` is one line naming the file, the
/// position or field, what is wrong and, where there is one, how to fix it.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read the scenario file: {source}", path.display())]
    Io {
        /// The scenario file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not valid JSON.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        /// The scenario file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What the JSON parser found.
        message: String,
    },
    /// Valid JSON that does not match the format: a wrong type, an unknown or missing field,
    /// an unknown keyword.
    #[error("{}:{line}:{column}: {}: {message}", path.display(), shown_path(field_path))]
    Type {
        /// The scenario file.
        path: PathBuf,
        /// Line (1-based) where decoding stopped.
        line: usize,
        /// Column (1-based) where decoding stopped.
        column: usize,
        /// Field path such as `materials[0].poisson` (empty for the top level).
        field_path: String,
        /// What was wrong.
        message: String,
    },
    /// A well-formed value that makes no sense (out of range, unknown name, overlap, ...).
    #[error("{}: {field_path}{}{problem}. Fix: {fix}.", path.display(), joiner(problem))]
    Invalid {
        /// The scenario file.
        path: PathBuf,
        /// Field path such as `materials[0].poisson`.
        field_path: String,
        /// What is wrong: either `= VALUE ...` about the field's value (`= 0.6 is out of
        /// range: ...`), or a sentence about the field (`could place only ...`).
        problem: String,
        /// What to do about it.
        fix: String,
    },
    /// A mesh wall's file could not be loaded.
    #[error("{}: {field_path}: {source}", path.display())]
    Mesh {
        /// The scenario file.
        path: PathBuf,
        /// Field path of the mesh file, e.g. `walls[2].mesh.file` (the message shows the
        /// file's path resolved against the scenario's folder).
        field_path: String,
        /// The mesh loader's error (it names the mesh file).
        #[source]
        source: MeshError,
    },
    /// `version` is missing or not 1.
    #[error("{}", version_message(path, found.as_deref()))]
    Version {
        /// The scenario file.
        path: PathBuf,
        /// The version value as written (JSON text), `None` when the field is missing.
        found: Option<String>,
    },
}

fn shown_path(field_path: &str) -> &str {
    if field_path.is_empty() {
        "top level"
    } else {
        field_path
    }
}

fn joiner(problem: &str) -> &'static str {
    if problem.starts_with('=') { " " } else { ": " }
}

fn version_message(path: &Path, found: Option<&str>) -> String {
    match found {
        None => format!(
            "{}: \"version\" is missing. Fix: add \"version\": {FORMAT_VERSION} at the top level \
             of the file.",
            path.display()
        ),
        Some(v) => format!(
            "{}: version = {v} is not supported: this mixdem reads scenario format version \
             {FORMAT_VERSION}. Fix: write the file in the version-{FORMAT_VERSION} format and \
             set \"version\": {FORMAT_VERSION}.",
            path.display()
        ),
    }
}

impl ScenarioError {
    /// The field path the error is about (`materials[0].poisson`, `version`, ...), if any.
    pub fn field_path(&self) -> Option<&str> {
        match self {
            ScenarioError::Type { field_path, .. }
            | ScenarioError::Invalid { field_path, .. }
            | ScenarioError::Mesh { field_path, .. } => {
                (!field_path.is_empty()).then_some(field_path.as_str())
            }
            ScenarioError::Version { .. } => Some("version"),
            ScenarioError::Io { .. } | ScenarioError::Syntax { .. } => None,
        }
    }

    /// The scenario file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            ScenarioError::Io { path, .. }
            | ScenarioError::Syntax { path, .. }
            | ScenarioError::Type { path, .. }
            | ScenarioError::Invalid { path, .. }
            | ScenarioError::Mesh { path, .. }
            | ScenarioError::Version { path, .. } => path,
        }
    }
}

/// Read, check and build the scenario at `path` (mesh files are resolved relative to its
/// folder).
pub fn load_path(path: &Path) -> Result<Model, ScenarioError> {
    let bytes = std::fs::read(path).map_err(|source| ScenarioError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let text = match std::str::from_utf8(&bytes) {
        Ok(text) => text,
        Err(e) => {
            let (line, column) = line_column(&bytes[..e.valid_up_to()]);
            return Err(ScenarioError::Syntax {
                path: path.to_path_buf(),
                line,
                column,
                message: "invalid UTF-8 (save the file as UTF-8)".to_string(),
            });
        }
    };
    load_str(text, path)
}

/// Check and build a scenario from its text. `origin` is the file path used in messages, for
/// the default name and for resolving mesh paths.
pub fn load_str(text: &str, origin: &Path) -> Result<Model, ScenarioError> {
    let file = parse_str(text, origin)?;
    validate::build(&file, origin)
}

/// Decode a scenario's text into the file types without validating it further.
pub fn parse_str(text: &str, origin: &Path) -> Result<ScenarioFile, ScenarioError> {
    // a UTF-8 byte-order mark, as some editors write, is not part of the JSON
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| syntax_error(origin, text, &e))?;
    let Some(object) = value.as_object() else {
        return Err(ScenarioError::Type {
            path: origin.to_path_buf(),
            line: 1,
            column: 1,
            field_path: String::new(),
            message: "a scenario must be a JSON object `{ ... }`".to_string(),
        });
    };
    match object.get("version") {
        None => {
            return Err(ScenarioError::Version {
                path: origin.to_path_buf(),
                found: None,
            });
        }
        Some(v) if v.as_u64() == Some(FORMAT_VERSION) => {}
        Some(v) => {
            let mut found = v.to_string();
            if found.len() > 40 {
                let cut = (0..=37)
                    .rev()
                    .find(|&i| found.is_char_boundary(i))
                    .unwrap_or(0);
                found.truncate(cut);
                found.push_str("...");
            }
            return Err(ScenarioError::Version {
                path: origin.to_path_buf(),
                found: Some(found),
            });
        }
    }
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize::<_, ScenarioFile>(&mut de).map_err(|e| {
        let field_path = e.path().to_string();
        let inner = e.inner();
        ScenarioError::Type {
            path: origin.to_path_buf(),
            line: inner.line().max(1),
            column: inner.column().max(1),
            field_path: if field_path == "." {
                String::new()
            } else {
                field_path
            },
            message: with_shapes(&bare_message(inner)),
        }
    })
}

/// serde's `expected struct variant Type::Variant` (a variant written as a number or a
/// string where an object is needed) replaced by the shape users write, taken from the
/// JSON Schema: `expected an object: "mono": {"diameter_m": <number>}`.
fn with_shapes(message: &str) -> String {
    const STRUCT: &str = "expected struct ";
    const MARK: &str = "expected struct variant ";
    if let Some(at) = message.find(STRUCT)
        && !message[at..].starts_with(MARK)
    {
        let rest = &message[at + STRUCT.len()..];
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        return match struct_shape(&rest[..end]) {
            Some(shape) => format!(
                "{}expected an object: {shape}{}",
                &message[..at],
                &rest[end..]
            ),
            None => message.to_string(),
        };
    }
    let Some(at) = message.find(MARK) else {
        return message.to_string();
    };
    let rest = &message[at + MARK.len()..];
    let end = rest
        .find(|c: char| !(c.is_alphanumeric() || c == ':' || c == '_'))
        .unwrap_or(rest.len());
    let Some((ty, variant)) = rest[..end].split_once("::") else {
        return message.to_string();
    };
    match variant_shape(ty, &snake_case(variant)) {
        Some(shape) => format!(
            "{}expected an object: {shape}{}",
            &message[..at],
            &rest[end..]
        ),
        None => message.to_string(),
    }
}

/// `MonoSize` → `mono_size` (serde's `rename_all = "snake_case"`).
fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// `{"field": <type>, ...}` for the schema definition of the struct `ty`.
fn struct_shape(ty: &str) -> Option<String> {
    let schema = super::json_schema();
    let defs = schema.get("definitions").or_else(|| schema.get("$defs"))?;
    object_shape(defs, defs.get(ty)?)
}

/// `"variant": {"field": <type>, ...}` for the variant `variant` of the schema
/// definition `ty`.
fn variant_shape(ty: &str, variant: &str) -> Option<String> {
    let schema = super::json_schema();
    let defs = schema.get("definitions").or_else(|| schema.get("$defs"))?;
    let options = defs.get(ty)?;
    let list = options
        .get("oneOf")
        .or_else(|| options.get("anyOf"))?
        .as_array()?;
    let body = list.iter().find_map(|o| {
        o.get("properties")?
            .get(variant)
            .and_then(|v| resolve(defs, v))
    })?;
    Some(format!("\"{variant}\": {}", object_shape(defs, &body)?))
}

/// `v`, or the definition its `$ref` points to.
fn resolve(defs: &serde_json::Value, v: &serde_json::Value) -> Option<serde_json::Value> {
    match v.get("$ref").and_then(|r| r.as_str()) {
        Some(r) => defs.get(r.rsplit('/').next()?).cloned(),
        None => Some(v.clone()),
    }
}

/// `{"field": <type>, ...}` of an object schema: its required fields, or all when none
/// is required.
fn object_shape(defs: &serde_json::Value, body: &serde_json::Value) -> Option<String> {
    let resolve = |v: &serde_json::Value| resolve(defs, v);
    let props = body.get("properties").and_then(|p| p.as_object());
    let required: Vec<&str> = body
        .get("required")
        .and_then(|r| r.as_array())
        .map(|r| r.iter().filter_map(|v| v.as_str()).collect())
        .unwrap_or_default();
    let names: Vec<&str> = match props {
        Some(p) if required.is_empty() => p.keys().map(String::as_str).collect(),
        _ => required,
    };
    let fields: Vec<String> = names
        .iter()
        .map(|n| {
            let kind = props
                .and_then(|p| p.get(*n))
                .and_then(&resolve)
                .map_or("…".to_string(), |v| placeholder(&v));
            format!("\"{n}\": {kind}")
        })
        .collect();
    Some(format!("{{{}}}", fields.join(", ")))
}

/// A placeholder for a value of schema `v`: `<number>`, `[...]`, `"..."`, `{...}`.
fn placeholder(v: &serde_json::Value) -> String {
    let ty = match v.get("type") {
        Some(serde_json::Value::String(t)) => t.as_str(),
        Some(serde_json::Value::Array(ts)) => ts.first().and_then(|t| t.as_str()).unwrap_or(""),
        _ => "",
    };
    match ty {
        "number" => "<number>".into(),
        "integer" => "<integer>".into(),
        "boolean" => "<true or false>".into(),
        "string" => "\"...\"".into(),
        "array" => "[...]".into(),
        _ => "{...}".into(),
    }
}

fn syntax_error(origin: &Path, text: &str, e: &serde_json::Error) -> ScenarioError {
    let (line, column) = (e.line().max(1), e.column().max(1));
    let mut message = bare_message(e);
    if let Some(hint) = syntax_hint(text, line, column, &message) {
        message.push_str("; ");
        message.push_str(hint);
    }
    ScenarioError::Syntax {
        path: origin.to_path_buf(),
        line,
        column,
        message,
    }
}

/// A hint for the usual reasons a hand-written JSON file does not parse.
fn syntax_hint(text: &str, line: usize, column: usize, message: &str) -> Option<&'static str> {
    let at = text
        .split('\n')
        .nth(line - 1)
        .and_then(|l| l.as_bytes().get(column.saturating_sub(1)..))
        .unwrap_or_default();
    if at.starts_with(b"/") {
        Some("JSON does not allow comments")
    } else if at.starts_with(b"'") {
        Some("JSON strings and keys use double quotes")
    } else if [&b"NaN"[..], b"Infinity", b"-Infinity", b"inf"]
        .iter()
        .any(|w| at.starts_with(w))
    {
        Some("JSON has no NaN or Infinity; use a finite number")
    } else if message.starts_with("trailing comma") {
        Some("remove the comma after the last item")
    } else if message.starts_with("control character") {
        Some("is a closing quote missing?")
    } else if message.starts_with("number out of range") {
        Some("numbers must be finite f64 values (below about 1.8e308 in magnitude)")
    } else {
        None
    }
}

/// serde_json's message without its " at line L column C" suffix (we print `file:L:C:`).
fn bare_message(e: &serde_json::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at line ") {
        Some(i) if e.line() != 0 => text[..i].to_string(),
        _ => text,
    }
}

/// 1-based line and column just after `prefix`.
fn line_column(prefix: &[u8]) -> (usize, usize) {
    let line = 1 + prefix.iter().filter(|&&b| b == b'\n').count();
    let last = prefix
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    (line, prefix.len() - last + 1)
}
