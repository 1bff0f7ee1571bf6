#!/usr/bin/env python3
"""Show that golden JSON re-blessed for key renames moved no number.

    scripts/check-golden-key-renames.py BASE_COMMIT

For every file under crates/gwsus-cli/tests/golden-json that differs from
BASE_COMMIT: each changed line must differ from the old one only in its key
(same indentation, same value text) or in the motion name `stretch` ->
`axial`. filter-foton.json, whose `response` went from rows to columns,
must equal the old document with the rows turned into columns and `mag`,
`mag_db` renamed `magnitude`, `magnitude_db` (issue 11 item 6)."""
import json
import re
import subprocess
import sys

DIR = "crates/gwsus-cli/tests/golden-json"
KEY = re.compile(r'^(\s*)"([^"]+)":(.*)$')


def old_text(base, path):
    return subprocess.check_output(["git", "show", f"{base}:{path}"]).decode()


def check_filter(base, path):
    old = json.loads(old_text(base, path))
    new = json.load(open(path))
    rows = old["response"]
    names = {"mag": "magnitude", "mag_db": "magnitude_db"}
    old["response"] = {names.get(k, k): [r[k] for r in rows] for k in rows[0]}
    ok = old == new
    print(f"{path.split('/')[-1]:34} rows -> columns: {'equal to the old values' if ok else 'DIFFERS'}")
    return ok


def main():
    base = sys.argv[1]
    files = subprocess.check_output(
        ["git", "diff", "--name-only", base, "--", DIR]).decode().split()
    ok = True
    for path in files:
        if path.endswith("filter-foton.json"):
            ok &= check_filter(base, path)
            continue
        old = old_text(base, path).splitlines()
        new = open(path).read().splitlines()
        if len(old) != len(new):
            print(f"{path}: {len(old)} lines, now {len(new)}")
            ok = False
            continue
        changed = 0
        for a, b in zip(old, new):
            if a == b:
                continue
            ka, kb = KEY.match(a), KEY.match(b)
            key_only = ka and kb and ka.group(1) == kb.group(1) and ka.group(3) == kb.group(3)
            if key_only or a.replace('"stretch"', '"axial"') == b:
                changed += 1
                continue
            print(f"{path}: {a!r} -> {b!r}")
            ok = False
        print(f"{path.split('/')[-1]:34} {changed:4} lines changed, each only its key or stretch -> axial")
    sys.exit(0 if ok else 1)


main()
