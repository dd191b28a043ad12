"""Does a report's movie play in a real browser?  Opens a copy of REPORT.html with a probe script
appended (it scrolls the movie into view and writes the video element's state into the page) in
headless Chromium (Debian's /usr/bin/chromium), reads the state back with --dump-dom after some
seconds of (virtual) time, and takes a screenshot of the movie playing.

Usage: browser_check.py REPORT.html [--screenshot PNG] [--seconds S]
Prints the video's state as JSON; exit 0 when it plays (currentTime > 0.5 s, not paused, frames
decoded, no media error), 1 when it does not, 3 when no browser is installed.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

PROBE = """<script>(function(){
  var v = document.getElementById('movie-video');
  if (v) v.scrollIntoView();
  var out = document.createElement('pre'); out.id = 'granshear-probe'; out.style.display = 'none';
  document.body.appendChild(out);
  setInterval(function(){
    out.textContent = 'PROBE' + JSON.stringify(v ? {found: true, tag: v.tagName,
      currentTime: v.currentTime, paused: v.paused, readyState: v.readyState,
      videoWidth: v.videoWidth, videoHeight: v.videoHeight, duration: v.duration,
      error: v.error ? v.error.code : null} : {found: false}) + 'PROBE';
  }, 100);
})();</script>"""


def chromium():
    for c in (os.environ.get("GRANSHEAR_CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium")):
        if c and Path(c).exists():
            return c
    return None


def run_browser(exe, page, profile, extra, seconds):
    cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--no-first-run",
           "--autoplay-policy=no-user-gesture-required", f"--user-data-dir={profile}",
           f"--virtual-time-budget={int(seconds * 1000)}", *extra, page.as_uri()]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report", type=Path)
    ap.add_argument("--screenshot", type=Path)
    ap.add_argument("--seconds", type=float, default=3.0)
    a = ap.parse_args()
    exe = chromium()
    if not exe:
        print("browser_check: no chromium (apt-get install chromium)", file=sys.stderr)
        return 3
    with tempfile.TemporaryDirectory(prefix="granshear-browser-") as tmp:
        tmp = Path(tmp)
        page = tmp / "report.html"
        text = a.report.read_text()
        page.write_text(text.replace("</body>", PROBE + "</body>") if "</body>" in text
                        else text + PROBE)
        r = run_browser(exe, page, tmp / "profile1", ["--dump-dom"], a.seconds)
        m = re.search(r"PROBE(\{.*?\})PROBE", r.stdout)
        if not m:
            print(f"browser_check: no probe output (exit {r.returncode}): {r.stderr[-2000:]}",
                  file=sys.stderr)
            return 1
        state = json.loads(m.group(1))
        state["browser"] = subprocess.run([exe, "--version"], capture_output=True,
                                          text=True).stdout.strip()
        if a.screenshot:
            a.screenshot.parent.mkdir(parents=True, exist_ok=True)
            run_browser(exe, page, tmp / "profile2",
                        [f"--screenshot={a.screenshot.resolve()}", "--window-size=1280,1000",
                         "--hide-scrollbars"], a.seconds)
            state["screenshot"] = str(a.screenshot)
            state["screenshot_bytes"] = a.screenshot.stat().st_size if a.screenshot.exists() else 0
    print(json.dumps(state))
    plays = (state.get("found") and state.get("error") is None and not state.get("paused")
             and state.get("currentTime", 0) > 0.5 and state.get("readyState", 0) >= 2
             and state.get("videoWidth", 0) > 0)
    return 0 if plays else 1


if __name__ == "__main__":
    sys.exit(main())
