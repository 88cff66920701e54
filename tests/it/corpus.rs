//! The bad-input corpus: every case of `tests/corpus/cases.json` (a spec, a scene or a command
//! line; format in `tests/corpus/README.md`) run through the binary, which must exit with the
//! case's code, name the field or option in its message, not panic, not hang, and write nothing
//! outside the case's `{out}` folder. `tests/corpus/try_cases.py` runs the same cases with the
//! same logic against any built binary.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// How long one case may run.
const TIMEOUT: Duration = Duration::from_secs(20);

/// Text operations on the base file (the file is then used as text, not re-serialised).
const TEXT_OPS: [&str; 4] = ["replace", "truncate", "suffix", "insert_hex"];

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Replaces `{repo}`, `{tmp}`, `{out}` and `{file}`.
fn subst(s: &str, ctx: &[(&str, String)]) -> String {
    let mut s = s.to_string();
    for (k, v) in ctx {
        s = s.replace(&format!("{{{k}}}"), v);
    }
    s
}

fn subst_value(v: &Value, ctx: &[(&str, String)]) -> Value {
    match v {
        Value::String(s) => Value::String(subst(s, ctx)),
        Value::Array(a) => Value::Array(a.iter().map(|x| subst_value(x, ctx)).collect()),
        Value::Object(o) => Value::Object(
            o.iter()
                .map(|(k, x)| (k.clone(), subst_value(x, ctx)))
                .collect(),
        ),
        other => other.clone(),
    }
}

fn hex(s: &str) -> Result<Vec<u8>, String> {
    let s: String = s.chars().filter(|c| !c.is_whitespace()).collect();
    if !s.is_ascii() || !s.len().is_multiple_of(2) {
        return Err(format!("odd number of hex digits in {s:?}"));
    }
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).map_err(|e| format!("hex {s:?}: {e}")))
        .collect()
}

fn child_of<'a>(cur: &'a mut Value, k: &Value) -> Option<&'a mut Value> {
    match (cur, k) {
        (Value::Array(a), Value::Number(n)) => a.get_mut(n.as_u64()? as usize),
        (Value::Object(o), Value::String(s)) => o.get_mut(s),
        _ => None,
    }
}

/// Applies one `{"path": [...], "value": ...}` or `{"path": [...], "delete": true}`.
fn apply_edit(doc: &mut Value, edit: &Value, ctx: &[(&str, String)]) -> Result<(), String> {
    let path = edit["path"]
        .as_array()
        .filter(|p| !p.is_empty())
        .ok_or("an edit needs a non-empty path")?;
    let mut cur = doc;
    for k in &path[..path.len() - 1] {
        cur = child_of(cur, k).ok_or(format!("edit path {path:?}: {k} does not exist"))?;
    }
    let last = &path[path.len() - 1];
    if edit.get("delete").and_then(Value::as_bool) == Some(true) {
        let gone = match (cur, last) {
            (Value::Array(a), Value::Number(n)) => match n.as_u64() {
                Some(i) if (i as usize) < a.len() => {
                    a.remove(i as usize);
                    true
                }
                _ => false,
            },
            (Value::Object(o), Value::String(s)) => o.remove(s).is_some(),
            _ => false,
        };
        return if gone {
            Ok(())
        } else {
            Err(format!("edit path {path:?}: nothing to delete"))
        };
    }
    let value = subst_value(edit.get("value").ok_or("an edit needs a value")?, ctx);
    match (cur, last) {
        (Value::Array(a), Value::Number(n)) => match n.as_u64().map(|i| i as usize) {
            Some(i) if i == a.len() => a.push(value),
            Some(i) if i < a.len() => a[i] = value,
            _ => return Err(format!("edit path {path:?}: bad index")),
        },
        (Value::Object(o), Value::String(s)) => {
            o.insert(s.clone(), value);
        }
        _ => {
            return Err(format!(
                "edit path {path:?}: the parent is not an object or array of that key"
            ));
        }
    }
    Ok(())
}

fn absolute_spec(rel: &str, base_dir: &Path) -> String {
    if Path::new(rel).is_absolute() {
        return rel.to_string();
    }
    // Like Python's os.path.normpath: drop `.` and resolve `..` lexically.
    let mut parts: Vec<String> = Vec::new();
    for c in base_dir.join(rel).components() {
        match c {
            std::path::Component::ParentDir => {
                parts.pop();
            }
            std::path::Component::CurDir => {}
            std::path::Component::RootDir => parts.clear(),
            other => parts.push(other.as_os_str().to_string_lossy().to_string()),
        }
    }
    format!("/{}", parts.join("/"))
}

/// Makes every `"spec": "REL"` string of a scene's text absolute (against the base's folder).
fn rewrite_spec_strings(text: &str, base_dir: &Path) -> String {
    let key = "\"spec\"";
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find(key) {
        out.push_str(&rest[..i + key.len()]);
        rest = &rest[i + key.len()..];
        let ws1 = rest.len() - rest.trim_start().len();
        let after = &rest[ws1..];
        if !after.starts_with(':') {
            continue;
        }
        let after_colon = &after[1..];
        let ws2 = after_colon.len() - after_colon.trim_start().len();
        let value = &after_colon[ws2..];
        if !value.starts_with('"') {
            continue;
        }
        let body = &value[1..];
        let Some(end) = body.find(['"', '\\']) else {
            continue;
        };
        if body.as_bytes()[end] == b'\\' {
            continue;
        }
        out.push_str(&rest[..ws1 + 1 + ws2]);
        out.push('"');
        out.push_str(&absolute_spec(&body[..end], base_dir));
        out.push('"');
        rest = &body[end + 1..];
    }
    out.push_str(rest);
    out
}

/// The bytes of a spec or scene case's input file.
fn build_input(case: &Value, ctx: &[(&str, String)]) -> Result<Vec<u8>, String> {
    let kind = case["kind"].as_str().unwrap_or("");
    let mut data = if let Some(h) = case.get("raw_hex") {
        hex(h.as_str().ok_or("raw_hex must be a string")?)?
    } else if let Some(r) = case.get("raw") {
        subst(r.as_str().ok_or("raw must be a string")?, ctx).into_bytes()
    } else {
        let base_rel = case["base"]
            .as_str()
            .ok_or("a spec or scene case needs a base")?;
        let base = repo_root().join(base_rel);
        let base_dir = base.parent().unwrap_or(Path::new("/")).to_path_buf();
        let text = std::fs::read_to_string(&base).map_err(|e| format!("{base_rel}: {e}"))?;
        if let Some(edits) = case.get("edits") {
            if TEXT_OPS.iter().any(|k| case.get(*k).is_some()) {
                return Err("edits and text operations cannot be combined".into());
            }
            let edits = edits.as_array().ok_or("edits must be a list")?;
            let mut doc: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
            for e in edits {
                apply_edit(&mut doc, e, ctx)?;
            }
            if kind == "scene" {
                let edited: BTreeSet<u64> = edits
                    .iter()
                    .filter_map(|e| {
                        let p = e["path"].as_array()?;
                        (p.len() == 3 && p[0] == "vessels" && p[2] == "spec")
                            .then(|| p[1].as_u64())
                            .flatten()
                    })
                    .collect();
                if let Some(vs) = doc.get_mut("vessels").and_then(Value::as_array_mut) {
                    for (i, v) in vs.iter_mut().enumerate() {
                        if edited.contains(&(i as u64)) {
                            continue;
                        }
                        if let Some(Value::String(s)) = v.get_mut("spec") {
                            *s = absolute_spec(s, &base_dir);
                        }
                    }
                }
            }
            serde_json::to_string_pretty(&doc)
                .map_err(|e| e.to_string())?
                .into_bytes()
        } else {
            let mut text = text;
            if let Some(n) = case.get("truncate") {
                let n = n.as_u64().ok_or("truncate must be a count of characters")? as usize;
                text = text.chars().take(n).collect();
            }
            if let Some(reps) = case.get("replace") {
                for r in reps.as_array().ok_or("replace must be a list")? {
                    let (old, new) = (
                        r[0].as_str().ok_or("replace: [old, new]")?,
                        r[1].as_str().ok_or("replace: [old, new]")?,
                    );
                    let n = text.matches(old).count();
                    if n != 1 {
                        return Err(format!("replace: {old:?} occurs {n} times in the base"));
                    }
                    text = text.replacen(old, &subst(new, ctx), 1);
                }
            }
            if kind == "scene" {
                text = rewrite_spec_strings(&text, &base_dir);
            }
            if let Some(s) = case.get("suffix") {
                text.push_str(s.as_str().ok_or("suffix must be a string")?);
            }
            let mut data = text.into_bytes();
            if let Some(ins) = case.get("insert_hex") {
                for r in ins.as_array().ok_or("insert_hex must be a list")? {
                    let after = r[0].as_str().ok_or("insert_hex: [after, hex]")?.as_bytes();
                    let bytes = hex(r[1].as_str().ok_or("insert_hex: [after, hex]")?)?;
                    if after.is_empty() {
                        return Err("insert_hex: empty anchor".into());
                    }
                    let hits: Vec<usize> = data
                        .windows(after.len())
                        .enumerate()
                        .filter(|(_, w)| *w == after)
                        .map(|(i, _)| i)
                        .collect();
                    if hits.len() != 1 {
                        return Err(format!("insert_hex: {after:?} occurs {} times", hits.len()));
                    }
                    let at = hits[0] + after.len();
                    data.splice(at..at, bytes);
                }
            }
            data
        }
    };
    if let Some(p) = case.get("prefix_hex") {
        let mut d = hex(p.as_str().ok_or("prefix_hex must be a string")?)?;
        d.append(&mut data);
        data = d;
    }
    Ok(data)
}

/// Names and ids of a scene that keel might turn into file names.
fn names_of(data: &[u8]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let Some(doc) = std::str::from_utf8(data)
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(t).ok())
    else {
        return out;
    };
    let mut vals = vec![doc.get("name")];
    for v in doc
        .get("vessels")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        vals.push(v.get("id"));
    }
    for q in doc
        .get("equipment")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
    {
        vals.push(q.get("load").and_then(|l| l.get("id")));
    }
    for v in vals.into_iter().flatten().filter_map(Value::as_str) {
        let b = v.trim_end_matches('/').rsplit('/').next().unwrap_or("");
        if !matches!(b, "" | "." | "..") {
            out.insert(b.to_string());
        }
    }
    out
}

fn listing(d: &Path) -> BTreeSet<String> {
    std::fs::read_dir(d)
        .map(|it| {
            it.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// Runs one case and returns what went wrong (nothing when it behaves as the case says).
fn run_case(case: &Value) -> Result<Vec<String>, String> {
    let tmp_dir = tempfile::Builder::new()
        .prefix("keel-corpus-")
        .tempdir()
        .map_err(|e| e.to_string())?;
    let logs = tempfile::tempdir().map_err(|e| e.to_string())?;
    let tmp = tmp_dir.path().to_path_buf();
    let (out, cwd) = (tmp.join("out"), tmp.join("cwd"));
    std::fs::create_dir(&out).map_err(|e| e.to_string())?;
    std::fs::create_dir(&cwd).map_err(|e| e.to_string())?;
    let fname = case
        .get("file")
        .and_then(Value::as_str)
        .unwrap_or("input.json");
    let fpath = tmp.join(fname);
    let s = |p: &Path| p.display().to_string();
    let ctx = [
        ("repo", s(&repo_root())),
        ("tmp", s(&tmp)),
        ("out", s(&out)),
        ("file", s(&fpath)),
    ];
    let mut expected: BTreeSet<String> = ["out", "cwd"].iter().map(|x| x.to_string()).collect();
    if let Some(files) = case.get("files").and_then(Value::as_object) {
        for (name, content) in files {
            std::fs::write(tmp.join(name), content.as_str().unwrap_or(""))
                .map_err(|e| e.to_string())?;
            expected.insert(name.clone());
        }
    }
    let kind = case["kind"].as_str().unwrap_or("");
    let mut names = BTreeSet::new();
    match kind {
        "spec" | "scene" => {
            let data = build_input(case, &ctx)?;
            std::fs::write(&fpath, &data).map_err(|e| e.to_string())?;
            expected.insert(fname.to_string());
            names = names_of(&data);
        }
        "cli" => {}
        other => return Err(format!("unknown kind {other:?}")),
    }
    let args: Vec<String> = case["args"]
        .as_array()
        .ok_or("args must be a list")?
        .iter()
        .map(|a| {
            a.as_str()
                .map(|a| subst(a, &ctx))
                .ok_or("args must be strings")
        })
        .collect::<Result<_, _>>()?;
    let want_exit = case["exit"].as_i64().ok_or("exit must be an integer")?;
    let parent = tmp.parent().unwrap_or(Path::new("/")).to_path_buf();
    let before = listing(&parent);
    let (so_path, se_path) = (logs.path().join("stdout"), logs.path().join("stderr"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_keel"))
        .args(&args)
        .current_dir(&cwd)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&so_path).map_err(|e| e.to_string())?)
        .stderr(std::fs::File::create(&se_path).map_err(|e| e.to_string())?)
        .spawn()
        .map_err(|e| format!("cannot start keel: {e}"))?;
    let start = Instant::now();
    let status = loop {
        match child.try_wait().map_err(|e| e.to_string())? {
            Some(st) => break st,
            None if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                return Ok(vec![format!(
                    "hung: no exit after {} s (killed)",
                    TIMEOUT.as_secs()
                )]);
            }
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    };
    let so = String::from_utf8_lossy(&std::fs::read(&so_path).unwrap_or_default()).to_string();
    let se = String::from_utf8_lossy(&std::fs::read(&se_path).unwrap_or_default()).to_string();
    let text = format!("{se}{so}");
    let mut problems = Vec::new();
    if status.code().map(i64::from) != Some(want_exit) {
        let got = status
            .code()
            .map_or_else(|| status.to_string(), |c| c.to_string());
        problems.push(format!("exit {got}, expected {want_exit}"));
    }
    for want in case["contains"]
        .as_array()
        .ok_or("contains must be a list")?
    {
        let want = want.as_str().ok_or("contains must be strings")?;
        if !text.contains(want) {
            problems.push(format!("message lacks {want:?}"));
        }
    }
    if se.contains("panicked") {
        problems.push("panicked".into());
    }
    let stray: Vec<String> = listing(&tmp).difference(&expected).cloned().collect();
    if !stray.is_empty() {
        problems.push(format!("created outside --out: {stray:?}"));
    }
    let in_cwd = listing(&cwd);
    if !in_cwd.is_empty() {
        problems.push(format!("created in the working directory: {in_cwd:?}"));
    }
    let in_out = listing(&out);
    if want_exit == 2 && !in_out.is_empty() {
        problems.push(format!(
            "wrote into --out although the input is bad: {:?}",
            in_out.iter().take(5).collect::<Vec<_>>()
        ));
    }
    let leaked: Vec<String> = listing(&parent)
        .difference(&before)
        .filter(|n| names.contains(*n))
        .cloned()
        .collect();
    if !leaked.is_empty() {
        problems.push(format!("created next to the temp dir: {leaked:?}"));
    }
    if !problems.is_empty() {
        let first = text
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("(no output)");
        problems.push(format!(
            "keel said: {}",
            first.chars().take(300).collect::<String>()
        ));
    }
    Ok(problems)
}

#[test]
fn bad_input_corpus_exits_as_expected() {
    let path = repo_root().join("tests/corpus/cases.json");
    let cases: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("cases.json is readable"))
            .expect("cases.json is a JSON list");
    assert!(cases.len() >= 110, "only {} cases", cases.len());
    let mut seen = BTreeSet::new();
    let mut mismatches = Vec::new();
    for case in &cases {
        let name = case["name"].as_str().unwrap_or("(unnamed)").to_string();
        assert!(seen.insert(name.clone()), "duplicate case name {name}");
        match run_case(case) {
            Ok(p) if p.is_empty() => {}
            Ok(p) => mismatches.push(format!("{name}:\n    {}", p.join("\n    "))),
            Err(e) => mismatches.push(format!("{name}:\n    broken case: {e}")),
        }
    }
    assert!(
        mismatches.is_empty(),
        "{} of {} corpus cases do not behave as expected:\n{}",
        mismatches.len(),
        cases.len(),
        mismatches.join("\n")
    );
}
