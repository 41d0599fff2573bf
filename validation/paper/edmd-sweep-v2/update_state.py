#!/usr/bin/env python3
"""Rewrites the "## State" section of this folder's README.md from `clogsim sweep --status`.

Usage (from this folder, when a session stops its sweeps):
    python3 update_state.py "the session of 2026-12-21" [--clogsim ../../../build/clogsim]

For each sweep folder of SWEEPS (below) that exists it runs
`clogsim sweep --status DIR`, drops the rows of realizations not started, and puts the tables
between "## State" and "## Which session ran what". Nothing else in the README changes.
"""
import argparse
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
SWEEPS = ["pure", "mixed", "small-r", "pure-wedge", "pure-tc1e-6", "pure-tc1e-5", "pure-tc1e-8",
          "mixed-tc1e-6", "pure-sleep1e-2", "pure-sleep3e-3",
          "pure-sleep3e-4"]
START, END = "## State\n", "## Which session ran what\n"


def status(clogsim, folder):
    out = subprocess.run([clogsim, "sweep", "--status", folder], cwd=HERE, check=True,
                         capture_output=True, text=True).stdout
    return "\n".join(line for line in out.splitlines() if "| not started |" not in line).strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("session", help='who left them, e.g. "the session of 2026-12-21"')
    ap.add_argument("--clogsim", default=str(HERE.parents[2] / "build" / "clogsim"))
    args = ap.parse_args()
    readme = HERE / "README.md"
    text = readme.read_text()
    if START not in text or END not in text:
        sys.exit(f"{readme}: no '{START.strip()}' or '{END.strip()}' section")
    head, rest = text.split(START, 1)
    _, tail = rest.split(END, 1)
    parts = [
        f"As {args.session} left them, from `clogsim sweep --status DIR` in this folder (wall "
        "seconds over\nevery process that ran a realization, on two cores shared with other jobs; "
        '"reached": the\nsimulated time of its summary, the checkpoint is at the whole second '
        "below; realizations not\nstarted are left out):\n"
    ]
    for name in SWEEPS:
        if (HERE / name / "sweep.ini").exists():
            parts.append(f"`{name}`:\n\n{status(args.clogsim, name)}\n")
    readme.write_text(head + START + "\n" + "\n".join(parts) + "\n" + END + tail)
    print(f"{readme}: state of {', '.join(n for n in SWEEPS if (HERE / n).exists())} rewritten")


if __name__ == "__main__":
    main()
