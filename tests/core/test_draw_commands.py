"""`clogsim movie` and `clogsim snapshot` on tiny Box2D runs (CTest draw_commands, label unit).

usage: python3 test_draw_commands.py PATH/TO/clogsim

Checks: a movie of a run with 5 frames has 5 video frames of the size it reports, even, and a
side-by-side movie is twice as wide; --from/--to select frames; the bad arguments are refused
with exit status 2 and a message; the Python trajectory reader keeps every complete frame of a
cut file; snapshots at a time and at an arch are written. Exits 77 (CTest: skipped) when ffmpeg,
ffprobe or matplotlib are missing.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PY = os.path.join(HERE, "..", "..", "tools", "py")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def have_matplotlib():
    for py in (sys.executable, "/usr/bin/python3"):
        if os.path.exists(py) and subprocess.run(
                [py, "-c", "import matplotlib, numpy"], capture_output=True).returncode == 0:
            return True
    return False


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: test_draw_commands.py CLOGSIM_BINARY")
    clogsim = sys.argv[1]
    if not (shutil.which("ffmpeg") and shutil.which("ffprobe")) or not have_matplotlib():
        print("SKIP: ffmpeg/ffprobe or matplotlib missing (bash tools/install-deps.sh)")
        return 77
    tmp = tempfile.mkdtemp(prefix="clogsim_draw_")
    try:
        def run(name, *extra):
            out = os.path.join(tmp, name)
            r = subprocess.run([clogsim, "run", "--engine", "box2d", "--chi", "0.4", "--r", "0.4",
                                "--duration", "0.4", "--set", "experiment.settle_time=0.2", "-q",
                                "--out", out, *extra], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            return out

        def cmd(*args):
            return subprocess.run([clogsim, *args], capture_output=True, text=True)

        def probe(path):
            r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                                "-show_entries", "stream=width,height,nb_read_frames,pix_fmt",
                                "-of", "json", path], capture_output=True, text=True)
            return json.loads(r.stdout)["streams"][0]

        a = run("a", "--frames", "0.1")  # frames at 0, 0.1, 0.2, 0.3, 0.4
        b = run("b", "--frames", "0.2")
        c = run("c")  # no frames

        # One run.
        m = os.path.join(tmp, "a.mp4")
        r = cmd("movie", a, "--out", m, "--fps", "10", "--height", "400")
        check(r.returncode == 0, f"movie of one run (exit {r.returncode}: {r.stderr.strip()})")
        s = probe(m)
        check(int(s["nb_read_frames"]) == 5, f"5 video frames (got {s['nb_read_frames']})")
        check(s["height"] == 400 and s["width"] % 2 == 0, f"even size, height 400 ({s})")
        check(f"{s['width']}x{s['height']}" in r.stdout, f"size reported ({r.stdout.strip()})")
        check(s["pix_fmt"] == "yuv420p", "yuv420p")
        check("frame 5/5" in r.stderr, "progress on stderr")
        w1 = s["width"]

        # Side by side, and a range.
        m2 = os.path.join(tmp, "aa.mp4")
        r = cmd("movie", a, a, "--out", m2, "--fps", "10", "--height", "400", "--from", "0.1",
                "--to", "0.3")
        check(r.returncode == 0, f"side-by-side movie (exit {r.returncode}: {r.stderr.strip()})")
        s = probe(m2)
        check(int(s["nb_read_frames"]) == 3, f"--from 0.1 --to 0.3: 3 frames (got "
              f"{s['nb_read_frames']})")
        check(abs(s["width"] - 2 * w1) <= 2, f"two panels twice as wide ({s['width']} vs {w1})")

        # Refusals.
        for args, words in [
            (["movie", os.path.join(tmp, "nope"), "--out", m], "no such run folder"),
            (["movie", c, "--out", m], "no trajectory.xyz"),
            (["movie", a, "--out", m, "--from", "0.3", "--to", "0.1"], "is after"),
            (["movie", a, "--out", m, "--from", "0", "--to", "5"], "outside the frames"),
            (["movie", a, "--out", m, "--from", "-1"], "outside the frames"),
            (["movie", a, b, "--out", m], "different frame intervals"),
            (["snapshot", a, "--arch", "1"], "no arch"),
            (["snapshot", a, "--time", "7"], "frames from 0 to 0.4"),
            (["snapshot", c, "--time", "0"], "no trajectory.xyz"),
            # An output below a file ended in a Python traceback (exit 1).
            (["snapshot", a, "--time", "0.2", "--out", os.path.join(m, "x.png")],
             "is not a folder"),
            (["snapshot", a, "--time", "0.2", "--out", os.path.join(tmp, "no", "x.png")],
             "does not exist"),
            (["movie", a, "--out", os.path.join(m, "x.mp4")], "is not a folder"),
            (["movie", a, "--out", tmp], "is a folder; give a file name"),
        ]:
            r = cmd(*args)
            check(r.returncode == 2 and words in r.stderr,
                  f"refused: {' '.join(args[:1] + args[2:])} -> {r.returncode} {r.stderr.strip()}")

        # The Python reader keeps every complete frame of a cut file.
        sys.path.insert(0, PY)
        import trajectory

        text = open(os.path.join(a, "trajectory.xyz")).read()
        frames = trajectory.parse_trajectory(text)
        check(len(frames) == 5 and len(frames[0].ids) == 250, "python reader: 5 frames of 250")
        ends, pos = [], 0  # byte offset of the end of each frame (252 lines each)
        for _ in range(5):
            for _ in range(252):
                pos = text.index("\n", pos) + 1
            ends.append(pos)
        for cut, expect in [((ends[1] + ends[2]) // 2, 2), (ends[2] + 3, 3), (ends[3], 4),
                            (len(text) - 1, 4), (len(text), 5)]:
            got = len(trajectory.parse_trajectory(text[:cut]))
            check(got == expect, f"cut at byte {cut}: {expect} frames (got {got})")

        # Snapshots: at a time, and at an arch (a made-up record: three disks of frame 2, without
        # "all", so the trajectory frame is used and said so).
        png = os.path.join(tmp, "t.png")
        r = cmd("snapshot", a, "--time", "0.2", "--out", png)
        check(r.returncode == 0 and os.path.getsize(png) > 1000, f"snapshot --time ({r.stderr})")
        f = frames[2]
        low = sorted(range(250), key=lambda i: f.y[i])[:3]
        low.sort(key=lambda i: f.x[i])
        rec = {"index": 0, "time": f.time, "found": True, "n_added": 0,
               "disks": [{"id": i, "species": f.species[i], "x": f.x[i], "y": f.y[i],
                          "radius": f.radius[i]} for i in low]}
        with open(os.path.join(a, "arches.jsonl"), "w") as out:
            out.write(json.dumps(rec) + "\n")
        svg = os.path.join(tmp, "arch.svg")
        r = cmd("snapshot", a, "--arch", "1", "--out", svg)
        check(r.returncode == 0 and os.path.getsize(svg) > 1000, f"snapshot --arch ({r.stderr})")
        check("trajectory frame at t = 0.200" in r.stderr, "says which frame it used")
        r = cmd("snapshot", a, "--arch", "2")
        check(r.returncode == 2 and "lines 1 .. 1" in r.stderr, "--arch 2 of 1 refused")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{0 if failures else 1} failed" if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
