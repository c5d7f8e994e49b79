//! The bundled example models (`examples/**/*.toml`) the fuzzer mutates, with the
//! side files beside them and the names the option generators need (sensors,
//! actuators, controllers, controls, coil count).

use std::path::{Path, PathBuf};

use crate::spec::ModelKind;

/// One bundled example model.
#[derive(Debug, Clone)]
pub struct Example {
    /// Path relative to the examples directory, with `/` separators
    /// (`"lti/state_space.toml"`).
    pub rel: String,
    /// The file name (`"state_space.toml"`): the name the model gets in the run
    /// directory, so that relative references keep working.
    pub file_name: String,
    /// What it holds.
    pub kind: ModelKind,
    /// Its bytes.
    pub bytes: Vec<u8>,
    /// Other (non-TOML) files of the same folder (`A.npy`): name and bytes.
    pub side_files: Vec<(String, Vec<u8>)>,
    /// Names of `[[sensor]]` tables.
    pub sensors: Vec<String>,
    /// Names of `[[actuator]]` tables.
    pub actuators: Vec<String>,
    /// Names of `[[controller]]` tables.
    pub controllers: Vec<String>,
    /// Control names of an actuator's `[selection]`.
    pub controls: Vec<String>,
    /// Number of LGMSS coils.
    pub coils: usize,
}

/// The examples, sorted by relative path (so a seed means the same inputs on every
/// machine with the same examples).
#[derive(Debug, Clone)]
pub struct Examples {
    /// The examples.
    pub all: Vec<Example>,
}

impl Examples {
    /// Reads every `*.toml` below `dir`.
    ///
    /// # Errors
    /// When the directory cannot be read or holds no example.
    pub fn load(dir: &Path) -> Result<Examples, String> {
        let mut files = Vec::new();
        walk(dir, &mut files).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
        files.sort();
        let mut all = Vec::new();
        for path in files {
            if path.extension().and_then(|e| e.to_str()) != Some("toml") {
                continue;
            }
            let bytes =
                std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            let rel = path
                .strip_prefix(dir)
                .unwrap_or(&path)
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect::<Vec<_>>()
                .join("/");
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let table: Option<toml::Table> = text.parse().ok();
            let kind = classify(&rel, table.as_ref());
            let folder = path.parent().unwrap_or(dir);
            let mut side_files = Vec::new();
            if let Ok(entries) = std::fs::read_dir(folder) {
                let mut names: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
                names.sort();
                for p in names {
                    let is_toml = p.extension().and_then(|e| e.to_str()) == Some("toml");
                    if p.is_file() && !is_toml {
                        if let (Some(name), Ok(b)) = (p.file_name(), std::fs::read(&p)) {
                            side_files.push((name.to_string_lossy().into_owned(), b));
                        }
                    }
                }
            }
            let names = |key: &str| -> Vec<String> {
                table
                    .as_ref()
                    .and_then(|t| t.get(key))
                    .and_then(|v| v.as_array())
                    .map(|a| {
                        a.iter()
                            .filter_map(|e| e.get("name").and_then(|n| n.as_str()))
                            .map(str::to_string)
                            .collect()
                    })
                    .unwrap_or_default()
            };
            let controls = table
                .as_ref()
                .and_then(|t| t.get("selection"))
                .and_then(|s| s.get("controls"))
                .and_then(|c| c.as_array())
                .map(|a| {
                    a.iter()
                        .filter_map(|e| e.as_str().map(str::to_string))
                        .collect()
                })
                .unwrap_or_default();
            let coils = table
                .as_ref()
                .and_then(|t| t.get("lgmss"))
                .and_then(|l| l.get("ring"))
                .and_then(|r| r.as_array())
                .map(|rings| {
                    rings
                        .iter()
                        .filter_map(|r| r.get("angles_deg").and_then(|a| a.as_array()))
                        .map(Vec::len)
                        .sum()
                })
                .unwrap_or(0);
            all.push(Example {
                file_name: path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "model.toml".into()),
                rel,
                kind,
                bytes,
                side_files,
                sensors: names("sensor"),
                actuators: names("actuator"),
                controllers: names("controller"),
                controls,
                coils,
            });
        }
        if all.is_empty() {
            return Err(format!("no *.toml example below {}", dir.display()));
        }
        Ok(Examples { all })
    }

    /// The examples of one kind.
    pub fn of_kind(&self, kind: ModelKind) -> Vec<&Example> {
        self.all.iter().filter(|e| e.kind == kind).collect()
    }

    /// The example at `rel`.
    pub fn get(&self, rel: &str) -> Option<&Example> {
        self.all.iter().find(|e| e.rel == rel)
    }
}

fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let p = entry?.path();
        if p.is_dir() {
            walk(&p, out)?;
        } else {
            out.push(p);
        }
    }
    Ok(())
}

/// The kind from the folder name, else from the first table naming one (as
/// `ambkit report` decides).
fn classify(rel: &str, table: Option<&toml::Table>) -> ModelKind {
    match rel.split('/').next() {
        Some("lti") => return ModelKind::Lti,
        Some("actuators") => return ModelKind::Actuator,
        Some("design") => return ModelKind::Design,
        Some("rotor") => return ModelKind::Rotor,
        Some("lgmss") => return ModelKind::Lgmss,
        _ => {}
    }
    let Some(t) = table else {
        return ModelKind::Lti;
    };
    if t.contains_key("rotor") {
        ModelKind::Rotor
    } else if t.contains_key("lgmss") {
        ModelKind::Lgmss
    } else if t.contains_key("actuator") {
        ModelKind::Actuator
    } else if t.contains_key("requirements") {
        ModelKind::Design
    } else {
        ModelKind::Lti
    }
}
