"""The examples run (the training loop in its short CI mode)."""

import pathlib
import re
import subprocess
import sys

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def test_cem_training_loop_short_mode_reports_capture_time_minus_value():
    r = subprocess.run([sys.executable, str(EXAMPLES / "cem_evader.py"), "--short"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    m = re.search(r"trained evader: mean\(capture - Value\) = ([-+0-9.]+) s over (\d+) captured", r.stdout)
    assert m, r.stdout
    # The pseudo law is not optimal for the pursuer, but no evader policy can be captured
    # later than the Value against an optimal pursuer: against pseudo the excess is finite
    # and small compared with the episodes' length.
    assert abs(float(m.group(1))) < 10.0 and int(m.group(2)) > 0


def test_plot_example_writes_both_figures(tmp_path):
    r = subprocess.run([sys.executable, str(EXAMPLES / "plot_paths.py"), "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for name in ("run3_path.png", "capture_region.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
