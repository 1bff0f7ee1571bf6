#!/usr/bin/env python3
"""Compare golden JSON before and after a key rename: map the renamed keys
(and values) of the old files to the new names, then require the two
documents to be equal exactly, every number bit for bit.

    scripts/compare-golden-renames.py OLD_DIR NEW_DIR

Used for issue 11 item 6 (CHANGELOG.md): no number moved."""
import json
import sys
from pathlib import Path

KEYS = {
    "total": "total_m_per_rthz",
    "asd": "asd_m_per_rthz",
    "modal": "modal_m_per_rthz",
    "total_beam_tilt_1mrad": "total_beam_tilt_1mrad_m_per_rthz",
    "eq_2_18": "eq_2_18_m_per_rthz",
    "eq_2_18_both_ends": "eq_2_18_both_ends_m_per_rthz",
    "eq_2_18_with_wire_mass": "eq_2_18_with_wire_mass_m_per_rthz",
    "centred_asd": "centred_asd_m_per_rthz",
}
# keys renamed only where they hold an ASD (noise spectra, report noise
# rows, spot study); elsewhere (a loss breakdown's `total`) they stay
ASD_PARENTS = {"", "noise", "spot_study", "by_element", "by_mechanism",
               "by_motion", "vertical", "horizontal"}


def rename(v, parent, case):
    if isinstance(v, dict):
        out = {}
        for k, x in v.items():
            nk = KEYS.get(k, k) if parent in ASD_PARENTS and is_assembly(case) else k
            out[nk] = rename(x, k if not isinstance(x, list) else k, case)
        if out.get("name") == "stretch" and parent == "by_motion":
            out["name"] = "axial"
        return out
    if isinstance(v, list):
        return [rename(x, parent, case) for x in v]
    return v


def is_assembly(case):
    # noise and the assembly reports; not report-ch2, loss, modes, ...
    return case.startswith("noise-") or (case.startswith("report-") and case != "report-ch2-aigo")


def numbers(v, path, out):
    if isinstance(v, dict):
        for k, x in v.items():
            numbers(x, f"{path}.{k}", out)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            numbers(x, f"{path}[{i}]", out)
    elif isinstance(v, (int, float)) and not isinstance(v, bool):
        out.append((path, v))


def main():
    old_dir, new_dir = Path(sys.argv[1]), Path(sys.argv[2])
    bad = 0
    for new in sorted(new_dir.glob("*.json")):
        case = new.stem
        old = json.loads((old_dir / new.name).read_text())
        cur = json.loads(new.read_text())
        mapped = rename(old, "", case)
        a, b = [], []
        numbers(mapped, "", a)
        numbers(cur, "", b)
        same_numbers = a == b and all(
            (x == y and type(x) == type(y)) for (_, x), (_, y) in zip(a, b))
        equal = mapped == cur
        changed = old != cur
        print(f"{case:32} {'renamed' if changed else 'unchanged':9} "
              f"{len(b):7} numbers {'identical' if same_numbers else 'DIFFER'}; "
              f"document {'equal after mapping' if equal else 'DIFFERS'}")
        bad += (not same_numbers) or (not equal)
    sys.exit(1 if bad else 0)


main()
