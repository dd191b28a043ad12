"""`granshear movie RUN_DIR`: an H.264 MP4 (or GIF) with one frame per snapshot, checked with
ffprobe; bad input exits 2 with a message; the movie embedded by the report plays in a real
browser (headless Chromium)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from conftest import SOURCE, run_cli

SETS = ["system.n_particles=300", "system.channel_width=40", "run.t_end=2", "run.threads=1",
        "output.snapshot_interval=0.1", "fields.enabled=false"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("movie") / "run"
    run_cli("dem", SOURCE / "configs" / "paper.toml", *[a for s in SETS for a in ("--set", s)],
            "--out", d, "-q")
    return d


def ffprobe(path):
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                        "-show_entries", "stream=codec_name,width,height,nb_read_frames,pix_fmt",
                        "-of", "json", str(path)], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["streams"][0]


def test_movie_has_a_frame_per_snapshot(run_dir):
    r = run_cli("movie", run_dir)
    assert "21 frames" in r.stdout
    info = json.loads((run_dir / "movie" / "summary.json").read_text())
    assert info["frames"] == 21 and info["times"][0] == 0 and info["times"][-1] == 2
    assert info["duration_s"] == pytest.approx(2.1)
    s = ffprobe(run_dir / "movie" / "movie.mp4")
    assert s["codec_name"] == "h264" and s["pix_fmt"] == "yuv420p"
    assert int(s["nb_read_frames"]) == 21
    assert (int(s["width"]), int(s["height"])) == (info["width"], info["height"])
    assert info["bytes"] == (run_dir / "movie" / "movie.mp4").stat().st_size
    assert not list((run_dir / "movie").glob("*.tmp*"))
    assert (run_dir / "summary.json").exists()  # the run's own summary is untouched
    assert json.loads((run_dir / "summary.json").read_text())["command"] == "dem"


def test_gif_coloured_by_spin(run_dir, tmp_path):
    run_cli("movie", run_dir, "--out", tmp_path, "--format", "gif", "--color", "spin",
            "--size", "200", "--t-max", "1", "-q")
    assert (tmp_path / "movie.gif").read_bytes()[:6] == b"GIF89a"
    info = json.loads((tmp_path / "summary.json").read_text())
    assert info["frames"] == 11 and info["color"] == "spin"
    lo, hi = info["color_range"]
    assert lo == -hi < 0


def test_bad_input_exits_2(run_dir, tmp_path):
    empty = tmp_path / "empty"
    run_cli("dem", SOURCE / "configs" / "paper.toml",
            *[a for s in ["system.n_particles=100", "system.channel_width=20", "run.t_end=0.1",
                          "output.snapshot_times=[]", "fields.enabled=false"]
              for a in ("--set", s)], "--out", empty, "-q")
    for args, needle in [((empty,), "no snapshots"), ((tmp_path / "nothing",), "not a directory"),
                         ((run_dir, "--color", "hue"), "--color"),
                         ((run_dir, "--fps", "0"), "--fps"),
                         ((run_dir, "--format", "avi"), "--format")]:
        r = run_cli("movie", *args, check=False)
        assert r.returncode == 2, (args, r.stderr)
        assert needle in r.stderr
    h = run_cli("movie", "--help")
    assert "snapshot_interval" in h.stdout


def test_report_movie_plays_in_a_real_browser(run_dir, tmp_path):
    """The report's movie figure (reproduce_report.movie_html) in headless Chromium: the video
    element plays (its clock advances, frames are decoded) and a screenshot shows it."""
    if os.environ.get("GRANSHEAR_NO_BROWSER"):
        pytest.skip("GRANSHEAR_NO_BROWSER is set")
    run_cli("movie", run_dir, "-q")
    sys.path.insert(0, str(SOURCE / "analysis"))
    import reproduce_report
    figure, caption = reproduce_report.movie_html(run_dir / "movie")
    assert "21 snapshots" in caption
    page = tmp_path / "report.html"
    page.write_text(f"<!DOCTYPE html><html><body><h1>movie</h1>{figure}</body></html>")
    shot = tmp_path / "shot.png"
    r = subprocess.run([sys.executable, str(SOURCE / "tests" / "python" / "browser_check.py"),
                        str(page), "--screenshot", str(shot)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    state = json.loads(r.stdout)
    assert state["tag"] == "VIDEO" and state["maxTime"] > 0.5 and not state["paused"]
    assert state["distinct_frames"] >= 3  # the decoded picture changes: it plays
    # the screenshot shows the movie (a blank page is all white)
    import numpy as np
    from PIL import Image
    pixels = np.asarray(Image.open(shot).convert("L"))
    assert pixels.shape == (1000, 1280)
    assert np.mean(pixels < 200) > 0.02, "the screenshot is (nearly) blank"
