//! Crash-safe output folders. A command writes into a staging folder beside its target
//! (`<target>.partial-<pid>`); when every file is written, a `manifest.json` naming the run and
//! its files is added and the staging folder is renamed onto the target (an earlier run's
//! folder there is moved aside first and then removed). A run that is killed leaves the target
//! as it was (an earlier complete run, or nothing) and the staging folder marked by its name
//! (one that never finished writing is removed by a later command writing to the same target,
//! once that process is gone and the folder untouched for ten minutes);
//! an interrupted or failed run is completed and committed with its status in the manifest and
//! the summary. File names are joined to the folder only through [`OutputDir::file`], which
//! refuses anything but a plain file name, so no output lands outside the folder. An existing
//! folder is replaced only when it is empty or an earlier output folder of keel's holding just
//! the files its manifest lists; an `--out` that is a link to a folder is written through.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// An output folder being written.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    files: Vec<String>,
    committed: bool,
}

impl Drop for OutputDir {
    /// A folder dropped without [`OutputDir::commit`] (the command failed before it had a
    /// record to keep) leaves nothing behind.
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

fn output_error(what: &Path, reason: impl std::fmt::Display) -> Error {
    Error::Output {
        what: what.display().to_string(),
        reason: reason.to_string(),
    }
}

impl OutputDir {
    /// Checks the target (a folder or nothing; its parent must be creatable) and creates the
    /// staging folder. Called before any work, so a bad `--out` costs nothing.
    pub fn create(target: &Path) -> Result<OutputDir> {
        Self::create_for(target, "--out")
    }

    /// [`OutputDir::create`] for a folder given by the option `option` (named in errors,
    /// e.g. `--mesh-out`).
    pub fn create_for(target: &Path, option: &str) -> Result<OutputDir> {
        // Every check below is about the folder the path names once it is created: a link to a
        // folder is written through (the link stays; staging beside that folder keeps the
        // final rename on one file system), and `new/../x` is `x`.
        let resolved = resolve_for(target, option)?;
        let target = resolved.as_path();
        if target.exists() && !target.is_dir() {
            return Err(Error::input(
                option,
                format!("{} exists and is not a folder", target.display()),
            ));
        }
        if target.is_dir() && !replaceable(target) {
            return Err(Error::input(
                option,
                format!(
                    "{} holds files that keel did not write (it would replace the whole folder): choose a new or empty folder, or an earlier output folder",
                    target.display()
                ),
            ));
        }
        let name = target
            .file_name()
            .ok_or_else(|| Error::input(option, "the path must end in a folder name"))?
            .to_string_lossy()
            .to_string();
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        std::fs::create_dir_all(&parent).map_err(|e| output_error(&parent, e))?;
        remove_stale_staging(&parent, &name);
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| output_error(&staging, e))?;
        }
        std::fs::create_dir(&staging).map_err(|e| output_error(&staging, e))?;
        Ok(OutputDir {
            target: target.to_path_buf(),
            staging,
            files: Vec::new(),
            committed: false,
        })
    }

    /// The folder the outputs end up in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The path of a new file in the staging folder. `name` must be a plain file name (no
    /// separators, not `.` or `..`).
    pub fn file(&mut self, name: &str) -> Result<PathBuf> {
        let plain = !name.is_empty()
            && name != "."
            && name != ".."
            && !name.contains(['/', '\\', '\0'])
            && Path::new(name).components().count() == 1;
        if !plain {
            return Err(output_error(
                &self.target.join(name),
                "not a plain file name inside the output folder",
            ));
        }
        if !self.files.iter().any(|f| f == name) {
            self.files.push(name.to_string());
        }
        Ok(self.staging.join(name))
    }

    /// Writes a text file.
    pub fn write_text(&mut self, name: &str, text: &str) -> Result<()> {
        let path = self.file(name)?;
        std::fs::write(&path, text).map_err(|e| output_error(&self.target.join(name), e))
    }

    /// Writes `manifest.json` (the command, its status and the files) and renames the staging
    /// folder onto the target.
    pub fn commit(mut self, command: &str, status: &str) -> Result<PathBuf> {
        let manifest = serde_json::json!({
            "written_by": format!("keel {} {command}", env!("CARGO_PKG_VERSION")),
            "status": status,
            "files": self.files,
        });
        let text = serde_json::to_string_pretty(&manifest).expect("a manifest serialises");
        self.write_text("manifest.json", &text)?;
        let old = self.staging.with_file_name(format!(
            ".{}.old-{}",
            self.target
                .file_name()
                .unwrap_or_default()
                .to_string_lossy(),
            std::process::id()
        ));
        let mut moved_aside = false;
        if self.target.exists() {
            // Checked again: what stands there now must still be ours to replace (a folder
            // made there since `create` is kept, and this run's record stays in staging).
            if !self.target.is_dir() || !replaceable(&self.target) {
                // The record stays where the message says (not removed on drop).
                self.committed = true;
                return Err(output_error(
                    &self.target,
                    format!(
                        "appeared while the command ran and is not an earlier output folder of keel's: it is kept, and this run's files are in {}",
                        self.staging.display()
                    ),
                ));
            }
            std::fs::rename(&self.target, &old).map_err(|e| output_error(&self.target, e))?;
            moved_aside = true;
        }
        std::fs::rename(&self.staging, &self.target).map_err(|e| output_error(&self.target, e))?;
        self.committed = true;
        // Only what this commit moved aside, and only while it is still an output of keel's.
        if moved_aside && replaceable(&old) {
            let _ = std::fs::remove_dir_all(&old);
        }
        Ok(self.target.clone())
    }
}

/// Removes what killed runs left beside the target `name` in `parent`: staging folders
/// (`.{name}.partial-PID`) that hold no manifest (the run never finished writing: a staging
/// folder with its manifest is a complete record, which may be the only one when a run was
/// killed during its final renames, and is kept, like every `.old-` folder), of a process that
/// no longer exists, untouched for ten minutes (a run on another host that shares the folder
/// keeps writing). Only where the system says which processes exist (`/proc`); at most the
/// first 2,000 entries of `parent` are looked at (a sweep's `series/` holds one per case).
fn remove_stale_staging(parent: &Path, name: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    let own = std::process::id().to_string();
    let prefix = format!(".{name}.partial-");
    let quiet = |p: &Path| {
        let old = |m: std::fs::Metadata| {
            m.modified()
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() >= 600)
        };
        std::fs::symlink_metadata(p).is_ok_and(old)
            && std::fs::read_dir(p).is_ok_and(|es| {
                es.flatten().all(|e| {
                    e.metadata().is_ok_and(old) && e.file_type().is_ok_and(|t| t.is_file())
                })
            })
    };
    for e in entries.flatten().take(2000) {
        let file = e.file_name().to_string_lossy().to_string();
        let Some(pid) = file.strip_prefix(&prefix) else {
            continue;
        };
        let dead = !pid.is_empty()
            && pid.bytes().all(|b| b.is_ascii_digit())
            && pid != own
            && !Path::new("/proc").join(pid).exists();
        // Only folders (never a link: its target is not ours).
        let path = e.path();
        if dead
            && e.file_type().is_ok_and(|t| t.is_dir())
            && !path.join("manifest.json").exists()
            && quiet(&path)
        {
            let _ = std::fs::remove_dir_all(&path);
        }
    }
}

/// The folder an output path names, absolute and with no `.`, `..` or links in it. Each
/// component is resolved against what exists (a link is followed, so a link to a folder
/// names that folder); a component that does not exist yet is kept as it is, and a `..`
/// after it takes it off again, as it will be once the folders are created. Without this,
/// `new/../../x` would be checked while `new` did not exist (so that `x` looked absent) and
/// name `x` as soon as `new` was created. Errors are [`Error::Input`] naming `--out`.
pub fn resolve(target: &Path) -> Result<PathBuf> {
    resolve_for(target, "--out")
}

/// [`resolve`] for a folder given by the option `option` (named in errors).
pub fn resolve_for(target: &Path, option: &str) -> Result<PathBuf> {
    use std::path::Component;
    if target.as_os_str().is_empty() {
        return Err(Error::input(option, "an empty path"));
    }
    let abs = if target.is_absolute() {
        target.to_path_buf()
    } else {
        std::env::current_dir()
            .map_err(|e| Error::input(option, format!("no working directory: {e}")))?
            .join(target)
    };
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => out.push(c.as_os_str()),
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            Component::Normal(name) => {
                out.push(name);
                if std::fs::symlink_metadata(&out).is_ok_and(|m| m.file_type().is_symlink()) {
                    out = std::fs::canonicalize(&out).map_err(|e| {
                        Error::input(
                            option,
                            format!(
                                "{}: {} is a link to nothing usable: {e}",
                                target.display(),
                                out.display()
                            ),
                        )
                    })?;
                }
            }
        }
    }
    if out.parent().is_none() {
        return Err(Error::input(
            option,
            format!("{} names the root folder", target.display()),
        ));
    }
    // Every existing ancestor must be a folder (else the folders cannot be created).
    if let Some(file) = out
        .ancestors()
        .skip(1)
        .find(|a| std::fs::metadata(a).is_ok_and(|m| !m.is_dir()))
    {
        return Err(Error::input(
            option,
            format!(
                "{}: {} is a file, not a folder",
                target.display(),
                file.display()
            ),
        ));
    }
    Ok(out)
}

/// Whether a folder may be replaced by a new output folder: it is empty, or it is an output
/// folder of one of keel's commands other than a sweep (its `manifest.json` was written by
/// keel) holding nothing but the files that manifest lists. Anything else (a folder of
/// scenes and specs, a working directory, a folder with a file added since, a folder with
/// subfolders, a sweep's folder) is refused rather than deleted.
fn replaceable(dir: &Path) -> bool {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return false;
    };
    let mut names = Vec::new();
    for e in entries {
        let Ok(e) = e else { return false };
        if !e.file_type().is_ok_and(|t| t.is_file()) {
            return false; // a folder, a link or a device: never ours
        }
        names.push(e.file_name().to_string_lossy().to_string());
    }
    if names.is_empty() {
        return true;
    }
    let Some(manifest) = read_manifest(dir) else {
        return false;
    };
    let by_keel = manifest["written_by"]
        .as_str()
        .is_some_and(|w| w.starts_with("keel ") && !w.ends_with(" sweep"));
    let listed: Vec<&str> = manifest["files"]
        .as_array()
        .map(|f| f.iter().filter_map(|n| n.as_str()).collect())
        .unwrap_or_default();
    by_keel
        && names
            .iter()
            .all(|n| n == "manifest.json" || listed.contains(&n.as_str()))
}

/// Fails with an output error naming the file, column and row when a value is not finite:
/// no writer puts NaN or infinity into a file.
pub fn check_finite(what: &Path, header: &[&str], row: usize, values: &[f64]) -> Result<()> {
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(output_error(
            what,
            format!(
                "non-finite value {} in column {} of row {row}: not written",
                values[k],
                header.get(k).copied().unwrap_or("?")
            ),
        ));
    }
    Ok(())
}

/// Writes a file atomically: into a temporary file beside it, then renamed over it, so a
/// reader (or a resumed run) sees the old file or the new one, never a part.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| output_error(path, "not a file name"))?
        .to_string_lossy()
        .to_string();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| output_error(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| output_error(path, e))
}

/// The files and folders a sweep writes (all a sweep folder may hold).
pub fn is_sweep_output(name: &str) -> bool {
    matches!(
        name,
        "manifest.json"
            | SWEEP_LOCK
            | "sweep.json"
            | "cases.csv"
            | "timing.csv"
            | "operability.csv"
            | "operability.png"
            | "workability.json"
            | "workability.png"
            | "cases"
            | "series"
    ) || (name.starts_with("operability_heading_") && name.ends_with(".png"))
        || is_temp_file(name)
}

/// `v` as pretty JSON, every zero written without a sign (as in the CSV files: serde writes
/// −0.0 as `-0.0`, which says nothing a reader needs and reads as a small negative value).
pub fn json_pretty<T: serde::Serialize + ?Sized>(v: &T) -> String {
    unsigned_zeros(serde_json::to_string_pretty(v).expect("keel's records serialise"))
}

/// [`json_pretty`] on one line.
pub fn json_line<T: serde::Serialize + ?Sized>(v: &T) -> String {
    unsigned_zeros(serde_json::to_string(v).expect("keel's records serialise"))
}

/// JSON text with each number token `-0.0` (serde's −0) written `0.0`; strings are left alone.
fn unsigned_zeros(text: String) -> String {
    if !text.contains("-0.0") {
        return text;
    }
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let (mut in_string, mut escaped, mut from) = (false, false, 0);
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
        } else if c == b'"' {
            in_string = true;
        } else if b[i..].starts_with(b"-0.0")
            && !b
                .get(i + 4)
                .is_some_and(|n| n.is_ascii_digit() || matches!(n, b'e' | b'E'))
        {
            out.push_str(&text[from..i]);
            from = i + 1; // drop the sign
        }
        i += 1;
    }
    out.push_str(&text[from..]);
    out
}

/// The file in a sweep's folder that the sweep writing there holds an advisory lock on (it
/// stays after the sweep; the lock goes with the process).
pub const SWEEP_LOCK: &str = "sweep.lock";

/// Whether a folder may be used for a sweep's outputs: it does not exist, is empty, or is an
/// earlier sweep's (a `manifest.json` written by keel's sweep, and nothing but a sweep's
/// files).
pub fn sweep_folder_ok(dir: &Path) -> bool {
    if !dir.exists() {
        return true;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return false;
    };
    let Ok(entries) = entries.collect::<std::io::Result<Vec<_>>>() else {
        return false;
    };
    // Empty, or all but its lock (a sweep stopped before its first manifest).
    if entries
        .iter()
        .all(|e| e.file_name() == SWEEP_LOCK && e.file_type().is_ok_and(|t| t.is_file()))
    {
        return true;
    }
    // By name and by kind: `cases` and `series` folders, every other entry a regular file
    // (a folder or a link named like a sweep's file is the user's).
    let kinds_ok = entries.iter().all(|e| {
        let n = e.file_name().to_string_lossy().to_string();
        let t = e.file_type();
        if n == "cases" || n == "series" {
            t.is_ok_and(|t| t.is_dir())
        } else {
            t.is_ok_and(|t| t.is_file()) && is_sweep_output(&n)
        }
    });
    let ours = read_manifest(dir)
        .and_then(|v| {
            v["written_by"]
                .as_str()
                .map(|s| s.starts_with("keel ") && s.ends_with(" sweep"))
        })
        .unwrap_or(false);
    ours && kinds_ok && sweep_parts_ok(dir)
}

/// The `manifest.json` of folder `dir`, if it reads as JSON with no key given twice: one with
/// a key given twice is not one keel wrote (serde would keep the last `files`, which might
/// list a user's file).
fn read_manifest(dir: &Path) -> Option<serde_json::Value> {
    std::fs::read_to_string(dir.join("manifest.json"))
        .ok()
        .filter(|t| crate::spec::check_duplicate_keys(t, "manifest.json").is_ok())
        .and_then(|t| serde_json::from_str(&t).ok())
}

/// `name` is `.<file>.tmp-<digits>`: a file being written by [`write_atomic`].
fn is_temp_file(name: &str) -> bool {
    name.starts_with('.')
        && name
            .rsplit_once(".tmp-")
            .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

/// The subfolders of an earlier sweep's folder hold only what a sweep writes there: `cases/`
/// its case files (`<32 hex digits>.json`, and files being written), `series/` its
/// `case_<k>` folders (each an output folder of keel's holding just its manifest's files) and
/// their staging folders. A file of the user's in either (notes, a subfolder, a link) makes
/// the folder not the sweep's to replace.
fn sweep_parts_ok(dir: &Path) -> bool {
    let listing = |sub: &str| -> Option<Vec<std::fs::DirEntry>> {
        let p = dir.join(sub);
        match std::fs::symlink_metadata(&p) {
            Err(_) => Some(Vec::new()),
            Ok(m) if m.is_dir() => std::fs::read_dir(&p).ok()?.map(|e| e.ok()).collect(),
            Ok(_) => None,
        }
    };
    // A series folder being written or moved aside: `.case_<k>.partial-<pid>` or
    // `.case_<k>.old-<pid>`, holding only files.
    let staged = |e: &std::fs::DirEntry| {
        let n = e.file_name().to_string_lossy().to_string();
        let named = n.strip_prefix(".case_").is_some_and(|r| {
            let (k, pid) = match r.split_once(".partial-").or_else(|| r.split_once(".old-")) {
                Some(x) => x,
                None => return false,
            };
            let digits = |x: &str| !x.is_empty() && x.bytes().all(|b| b.is_ascii_digit());
            digits(k) && digits(pid)
        });
        named
            && std::fs::read_dir(e.path()).is_ok_and(|es| {
                es.flatten()
                    .all(|f| f.file_type().is_ok_and(|t| t.is_file()))
            })
    };
    let (Some(cases), Some(series)) = (listing("cases"), listing("series")) else {
        return false;
    };
    let case_file = |e: &std::fs::DirEntry| {
        let n = e.file_name().to_string_lossy().to_string();
        let hashed = n
            .strip_suffix(".json")
            .is_some_and(|h| h.len() == 32 && h.bytes().all(|b| b.is_ascii_hexdigit()));
        e.file_type().is_ok_and(|t| t.is_file()) && (hashed || is_temp_file(&n))
    };
    let series_dir = |e: &std::fs::DirEntry| {
        let n = e.file_name().to_string_lossy().to_string();
        let numbered = n
            .strip_prefix("case_")
            .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
        e.file_type().is_ok_and(|t| t.is_dir())
            && ((numbered && replaceable(&e.path())) || staged(e))
    };
    cases.iter().all(case_file) && series.iter().all(series_dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_lose_their_sign_and_nothing_else_changes() {
        let v = serde_json::json!({
            "a": -0.0, "b": [-0.0, -0.05, -0.0e0, 1.0, -0.0], "c": "x -0.0, \"-0.0\" \\ -0.0",
            "d": { "e": -0.0 }, "f": -0.001
        });
        let text = json_pretty(&v);
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        let zero = |p: &str| {
            let x = back.pointer(p).unwrap().as_f64().unwrap();
            x == 0.0 && x.is_sign_positive()
        };
        assert!(
            ["/a", "/b/0", "/b/2", "/b/4", "/d/e"]
                .iter()
                .all(|p| zero(p)),
            "{text}"
        );
        assert_eq!(back["b"][1], -0.05);
        assert_eq!(back["f"], -0.001);
        assert_eq!(back["c"], v["c"], "strings are left alone");
        let line = json_line(&v);
        // (−0.001 stays: it starts as "-0.0".)
        let signed = [":-0.0,", ":-0.0}", "[-0.0,", ",-0.0,", ",-0.0]"];
        assert!(signed.iter().all(|t| !line.contains(t)), "{line}");
        assert!(line.contains(":-0.001"), "{line}");
        // Text as written by hand: an exponent after -0.0 keeps the number whole.
        assert_eq!(
            unsigned_zeros(r#"[-0.0,-0.05,-0.0e-7,"-0.0",-0.0]"#.to_string()),
            r#"[0.0,-0.05,-0.0e-7,"-0.0",0.0]"#
        );
    }
}
