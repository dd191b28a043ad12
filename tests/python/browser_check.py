"""Does a report's movie play in a real browser?  Opens a copy of REPORT.html with a probe script
appended (it scrolls the movie into view and writes the video element's state into the page) in
headless Chromium (Debian's /usr/bin/chromium), reads the state back with --dump-dom after some
seconds of (virtual) time, and takes a screenshot of the movie playing.

Usage: browser_check.py REPORT.html [--screenshot PNG] [--seconds S]
Prints the video's state as JSON; exit 0 when it plays (its clock passed 0.5 s, not paused, at
least three distinct frames decoded, no media error; a short movie may be back at 0 in its loop), 1 when it does not, 3 when no browser is
installed.  The screenshot shows the probe's panel (the state, and the video's current frame
copied into a canvas) over the report scrolled to the movie.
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
  // Brings the movie into view once the page is laid out (by shifting the page up: a scrolled
  // page comes out blank in headless screenshots), copies the
  // video's current frame into a canvas every 100 ms, counts the distinct frames decoded, and
  // shows and records the video element's state (a panel in the screenshot; JSON for --dump-dom).
  var v = document.getElementById('movie-video');
  var panel = document.createElement('div');
  panel.style.cssText = 'position:fixed;right:8px;top:8px;background:#ffe;border:2px solid #c00;' +
    'padding:6px;font:13px monospace;z-index:99';
  var canvas = document.createElement('canvas'); canvas.width = 290; canvas.height = 263;
  var text = document.createElement('div');
  var out = document.createElement('pre'); out.id = 'granshear-probe'; out.style.display = 'none';
  panel.appendChild(text); panel.appendChild(canvas);
  document.documentElement.appendChild(panel); // (outside the shifted body)
  document.body.appendChild(out);
  var seen = {}, distinct = 0, maxTime = 0;
  function show() {
    if (!v) return;
    document.body.style.transform = '';
    var top = v.getBoundingClientRect().top - 60;
    document.body.style.transform = 'translateY(' + (-top) + 'px)';
  }
  window.addEventListener('load', function(){ show(); setTimeout(show, 500); });
  setInterval(function(){
    if (v && v.readyState >= 2 && v.tagName == 'VIDEO') {
      var ctx = canvas.getContext('2d');
      ctx.drawImage(v, 0, 0, canvas.width, canvas.height);
      var d = ctx.getImageData(0, 0, canvas.width, canvas.height).data, h = 0;
      for (var i = 0; i < d.length; i += 7) h = (h * 31 + d[i]) % 1000000007;
      if (!seen[h]) { seen[h] = 1; distinct++; }
    }
    if (v && v.currentTime > maxTime) maxTime = v.currentTime;
    var st = v ? {found: true, tag: v.tagName, currentTime: v.currentTime, maxTime: maxTime,
      paused: v.paused,
      readyState: v.readyState, videoWidth: v.videoWidth, videoHeight: v.videoHeight,
      duration: v.duration, error: v.error ? v.error.code : null, distinct_frames: distinct}
      : {found: false};
    text.textContent = 'probe: video ' + (v ? (v.paused ? 'paused' : 'playing') + ' at t = ' +
      v.currentTime.toFixed(2) + ' s of ' + v.duration.toFixed(1) + ' s, ' + distinct +
      ' distinct frames decoded; its current frame:' : 'not found');
    out.textContent = 'PROBE' + JSON.stringify(st) + 'PROBE';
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
             and state.get("maxTime", 0) > 0.5 and state.get("videoWidth", 0) > 0
             and state.get("distinct_frames", 0) >= 3)
    return 0 if plays else 1


if __name__ == "__main__":
    sys.exit(main())
