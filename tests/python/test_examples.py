"""examples/python/ run with fast settings and say what they should."""

import subprocess
import sys


def run_example(source_dir, name, *arguments, cwd):
    done = subprocess.run([sys.executable, str(source_dir / "examples" / "python" / name),
                           *map(str, arguments)], capture_output=True, text=True, cwd=cwd,
                          check=False)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_walk_and_push_plots_both_walks(source_dir, tmp_path):
    out = run_example(source_dir, "walk_and_push.py", "--duration", 6, "--out", "push.png",
                      cwd=tmp_path)
    lines = out.splitlines()
    assert lines[0].startswith("reactive stepping: no fall")
    assert lines[1].startswith("no reactive stepping: fell at")
    assert (tmp_path / "push.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_envelope_prints_a_row_per_direction(source_dir, tmp_path):
    out = run_example(source_dir, "envelope.py", "--directions", 2, "--phases", 1,
                      "--resolution", 0.5, cwd=tmp_path)
    lines = out.splitlines()
    assert "reactive" in lines[1] and "no_reactive" in lines[1]
    rows = [line.split() for line in lines[2:]]
    assert [float(r[0]) for r in rows] == [0.0, 180.0]
    assert all(0 <= float(v) <= 4.0 for r in rows for v in r[1:])
