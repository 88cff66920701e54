#!/usr/bin/env python3
"""Runs the bad-input corpus (tests/corpus/cases.json) against a keel binary.

    python3 tests/corpus/try_cases.py [--keel target/debug/keel] [--timeout 20] [--only SUBSTR]...
                                      [--verbose] [--json]

The same logic as tests/it/corpus.rs (keep the two in step); the format is in
tests/corpus/README.md. Exit status 0 when every case behaves as expected, 1 otherwise.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TEXT_OPS = ("replace", "truncate", "suffix", "insert_hex")


class CaseError(Exception):
    """The case itself is broken (a path that does not exist, a replace that does not match)."""


def subst(s, ctx):
    for k, v in ctx.items():
        s = s.replace("{" + k + "}", v)
    return s


def subst_value(v, ctx):
    if isinstance(v, str):
        return subst(v, ctx)
    if isinstance(v, list):
        return [subst_value(x, ctx) for x in v]
    if isinstance(v, dict):
        return {k: subst_value(x, ctx) for k, x in v.items()}
    return v


def apply_edit(doc, edit, ctx):
    path = edit["path"]
    if not path:
        raise CaseError("empty edit path")
    cur = doc
    for k in path[:-1]:
        try:
            cur = cur[k]
        except (KeyError, IndexError, TypeError):
            raise CaseError(f"edit path {path}: {k!r} does not exist")
    last = path[-1]
    if edit.get("delete"):
        try:
            del cur[last]
        except (KeyError, IndexError, TypeError):
            raise CaseError(f"edit path {path}: nothing to delete")
        return
    value = subst_value(edit["value"], ctx)
    if isinstance(cur, list):
        if not isinstance(last, int) or last > len(cur):
            raise CaseError(f"edit path {path}: bad index")
        if last == len(cur):
            cur.append(value)
        else:
            cur[last] = value
    elif isinstance(cur, dict):
        if not isinstance(last, str):
            raise CaseError(f"edit path {path}: an object needs a string key")
        cur[last] = value
    else:
        raise CaseError(f"edit path {path}: the parent is not an object or array")


def absolute_spec(rel, base_dir):
    return rel if os.path.isabs(rel) else os.path.normpath(os.path.join(base_dir, rel))


SPEC_KEY = re.compile(r'"spec"(\s*:\s*)"([^"\\]*)"')


def build_input(case, ctx):
    """The bytes of the case's input file (spec and scene kinds)."""
    kind = case["kind"]
    if "raw_hex" in case:
        data = bytes.fromhex(case["raw_hex"])
    elif "raw" in case:
        data = subst(case["raw"], ctx).encode("utf-8")
    else:
        base = os.path.join(REPO, case["base"])
        base_dir = os.path.dirname(base)
        with open(base, "rb") as f:
            text = f.read().decode("utf-8")
        if "edits" in case:
            if any(op in case for op in TEXT_OPS):
                raise CaseError("edits and text operations cannot be combined")
            doc = json.loads(text)
            for e in case["edits"]:
                apply_edit(doc, e, ctx)
            if kind == "scene" and isinstance(doc, dict) and isinstance(doc.get("vessels"), list):
                edited = {
                    e["path"][1]
                    for e in case["edits"]
                    if len(e["path"]) == 3 and e["path"][0] == "vessels" and e["path"][2] == "spec"
                }
                for i, v in enumerate(doc["vessels"]):
                    if i not in edited and isinstance(v, dict) and isinstance(v.get("spec"), str):
                        v["spec"] = absolute_spec(v["spec"], base_dir)
            text = json.dumps(doc, indent=1, sort_keys=True, ensure_ascii=False, allow_nan=False)
            data = text.encode("utf-8")
        else:
            if "truncate" in case:
                text = text[: case["truncate"]]
            for old, new in case.get("replace", []):
                if text.count(old) != 1:
                    raise CaseError(f"replace: {old!r} occurs {text.count(old)} times in the base")
                text = text.replace(old, subst(new, ctx))
            if kind == "scene":
                text = SPEC_KEY.sub(
                    lambda m: '"spec"' + m.group(1) + '"' + absolute_spec(m.group(2), base_dir) + '"',
                    text,
                )
            text += case.get("suffix", "")
            data = text.encode("utf-8")
            for after, hexbytes in case.get("insert_hex", []):
                a = after.encode("utf-8")
                if data.count(a) != 1:
                    raise CaseError(f"insert_hex: {after!r} occurs {data.count(a)} times")
                i = data.index(a) + len(a)
                data = data[:i] + bytes.fromhex(hexbytes) + data[i:]
    if "prefix_hex" in case:
        data = bytes.fromhex(case["prefix_hex"]) + data
    return data


def names_of(case, data):
    """Ids and names that keel might turn into file names (for the stray-file check)."""
    out = set()
    try:
        doc = json.loads(data.decode("utf-8"))
    except Exception:
        return out
    if not isinstance(doc, dict):
        return out
    vals = [doc.get("name")]
    for v in doc.get("vessels") or []:
        if isinstance(v, dict):
            vals.append(v.get("id"))
    for q in doc.get("equipment") or []:
        if isinstance(q, dict) and isinstance(q.get("load"), dict):
            vals.append(q["load"].get("id"))
    for v in vals:
        if isinstance(v, str):
            b = os.path.basename(v.rstrip("/"))
            if b not in ("", ".", ".."):
                out.add(b)
    return out


def listing(d):
    try:
        return set(os.listdir(d))
    except OSError:
        return set()


def run_case(case, keel, timeout):
    """Returns (problems, exit code or None, output)."""
    tmp = tempfile.mkdtemp(prefix="keel-corpus-")
    try:
        out = os.path.join(tmp, "out")
        cwd = os.path.join(tmp, "cwd")
        os.mkdir(out)
        os.mkdir(cwd)
        fname = case.get("file", "input.json")
        fpath = os.path.join(tmp, fname)
        ctx = {"repo": REPO, "tmp": tmp, "out": out, "file": fpath}
        expected = {"out", "cwd"}
        for name, content in case.get("files", {}).items():
            with open(os.path.join(tmp, name), "w", encoding="utf-8") as f:
                f.write(content)
            expected.add(name)
        names = set()
        if case["kind"] in ("spec", "scene"):
            data = build_input(case, ctx)
            with open(fpath, "wb") as f:
                f.write(data)
            expected.add(fname)
            names = names_of(case, data)
        elif case["kind"] != "cli":
            raise CaseError(f"unknown kind {case['kind']!r}")
        args = [subst(a, ctx) for a in case["args"]]
        parent = os.path.dirname(tmp)
        before = listing(parent)
        t0 = time.monotonic()
        p = subprocess.Popen([keel] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             stdin=subprocess.DEVNULL)
        try:
            so, se = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            return [f"hung: no exit after {timeout} s (killed)"], None, ""
        code = p.returncode
        so = so.decode("utf-8", "replace")
        se = se.decode("utf-8", "replace")
        text = se + so
        problems = []
        if code != case["exit"]:
            problems.append(f"exit {code}, expected {case['exit']}")
        for want in case["contains"]:
            if want not in text:
                problems.append(f"message lacks {want!r}")
        if "panicked" in se:
            problems.append("panicked")
        stray = sorted(listing(tmp) - expected)
        if stray:
            problems.append(f"created outside --out: {stray}")
        if listing(cwd):
            problems.append(f"created in the working directory: {sorted(listing(cwd))}")
        if case["exit"] == 2 and listing(out):
            problems.append(f"wrote into --out although the input is bad: {sorted(listing(out))[:5]}")
        leaked = sorted((listing(parent) - before) & names)
        if leaked:
            problems.append(f"created next to the temp dir: {leaked}")
        return problems, code, text
    except CaseError as e:
        return [f"broken case: {e}"], None, ""
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def first_line(text):
    for line in text.splitlines():
        if line.strip():
            return line.strip()
    return "(no output)"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--keel", default=os.path.join(REPO, "target", "debug", "keel"))
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.json"))
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--only", action="append", default=[], help="run cases whose name contains this")
    ap.add_argument("--verbose", action="store_true", help="print every case")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    a = ap.parse_args()
    with open(a.cases, encoding="utf-8") as f:
        cases = json.load(f)
    names = [c["name"] for c in cases]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        sys.exit(f"duplicate case names: {dup}")
    if a.only:
        cases = [c for c in cases if any(s in c["name"] for s in a.only)]
    results = []
    for c in cases:
        t0 = time.monotonic()
        problems, code, text = run_case(c, a.keel, a.timeout)
        dt = time.monotonic() - t0
        results.append({"name": c["name"], "ok": not problems, "problems": problems, "exit": code,
                        "first_line": first_line(text) if code is not None else "(killed)",
                        "seconds": round(dt, 2)})
        if a.verbose:
            mark = "ok  " if not problems else "FAIL"
            print(f"{mark} {c['name']} ({dt:.1f} s): exit {code}: {results[-1]['first_line'][:200]}",
                  flush=True)
            for p in problems:
                print(f"       {p}", flush=True)
    failed = [r for r in results if not r["ok"]]
    if a.json:
        print(json.dumps(results, indent=1, ensure_ascii=False))
    else:
        if not a.verbose:
            for r in failed:
                print(f"FAIL {r['name']}: exit {r['exit']}: {r['first_line'][:200]}")
                for p in r["problems"]:
                    print(f"       {p}")
        print(f"{len(results) - len(failed)} of {len(results)} cases pass")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
