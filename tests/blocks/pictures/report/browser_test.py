#!/usr/bin/env python3
"""The report page in a real browser: Debian's chromium, headless.

    browser_test.py BLOCKRUN SOURCE_DIR WORK_DIR scara   # the SCARA Part 1 report, measured
    browser_test.py BLOCKRUN SOURCE_DIR WORK_DIR all     # --report on every shipped diagram

A copy of each page gets tests/blocks/pictures/report/selftest.js as its first script; chromium --dump-dom runs
it and the figures it writes into the page are checked here. 'scara' also takes two screenshots
at two times and counts the pixels that differ (ImageMagick's compare)."""
import json
import os
import re
import shutil
import subprocess
import sys

blockrun, source, work, mode = sys.argv[1:5]
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    print("FAIL  chromium is not installed: run tools/install-deps.sh (Debian's package chromium)")
    sys.exit(1)


BROWSER = chromium()


def browser(args, profile):
    command = [BROWSER, "--headless", "--no-sandbox", "--no-first-run", "--disable-extensions",
               "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
               "--user-data-dir=" + profile, "--window-size=1400,1900"] + args
    return subprocess.run(command, capture_output=True, text=True, timeout=180)


def report(diagram, out, extra=()):
    run = subprocess.run([blockrun, diagram, "--out", out, "--report", "--quiet", *extra], capture_output=True, text=True)
    check(run.returncode == 0, "blockrun --report " + os.path.relpath(diagram, source) + " exits 0" +
          ("" if run.returncode == 0 else ": " + run.stderr.strip()))
    return os.path.join(out, "index.html")


def prepare(page, block=None):
    """A copy of the page, selftest.html beside it, with selftest.js as its first script."""
    with open(page, encoding="utf-8") as f:
        html = f.read()
    with open(os.path.join(source, "tests", "blocks", "pictures", "report", "selftest.js"), encoding="utf-8") as f:
        script = f.read()
    setup = "<script>window.selftestBlock = %s;</script>" % json.dumps(block) if block else ""
    html = html.replace("<head>", "<head>\n" + setup + "<script>\n" + script + "\n</script>", 1)
    copy = os.path.join(os.path.dirname(page), "selftest.html")
    with open(copy, "w", encoding="utf-8") as f:
        f.write(html)
    return copy


def unescape(text):
    return text.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", '"').replace("&amp;", "&")


def check_tick_labels(plots):
    """Every linear y axis: neighbouring labels differ, none reads "-0", each is its tick to a
    hundredth of a step; and both kinds of signal are among them, one of size 1e-7
    (log_error, the tracking error) and one of size 1 (log_q)."""
    sizes = []
    for s in plots:
        if s["log"]:
            continue
        ticks, labels = s["ticks"], s["labels"]
        pairs = [(t, l) for t, l in zip(ticks, labels) if l != ""]
        step = min((abs(b - a) for a, b in zip(ticks, ticks[1:]) if b != a), default=0)
        shown = [l for _, l in pairs]
        check(len(pairs) >= 2 and all(a != b for a, b in zip(shown, shown[1:])) and not any(re.fullmatch(r"-0(\.0*)?(e.*)?", l) for l in shown)
              and all(abs(float(l) - t) <= step / 100 for t, l in pairs),
              "%s: the y axis's labels differ, none is -0, each is its tick: %s at %s" % (s["name"], shown, ["%.3g" % t for t in ticks]))
        sizes.append(max(abs(t) for t in ticks) if ticks else 0)
    check(any(0 < x < 1e-5 for x in sizes) and any(x >= 0.1 for x in sizes),
          "a y axis of size 1e-7 and one of size 1 among the plots: largest ticks %s" % ["%.3g" % x for x in sizes])


def selftest(page, block=None):
    copy = prepare(page, block)
    result = browser(["--virtual-time-budget=5000", "--dump-dom", "file://" + os.path.abspath(copy)],
                     os.path.join(os.path.dirname(page), "profile"))
    m = (re.findall(r'<pre id="selftest-result">(\{.*?)</pre>', result.stdout, re.S) or [None])[-1]
    if not m:
        check(False, page + ": the self-test wrote no result (chromium exit %d): %s" % (result.returncode, result.stderr[-2000:]))
        return None
    return json.loads(unescape(m))


def selftest_all(pages):
    """Every page in one browser: a page of iframes that collects each one's self-test result
    (file:// documents may read each other only with --allow-file-access-from-files)."""
    os.makedirs(os.path.join(work, "all"), exist_ok=True)
    copies = [prepare(p) for p in pages]
    harness = os.path.join(work, "all", "all.html")
    frames = "\n".join('<iframe src="file://%s" width="1300" height="900"></iframe>' % os.path.abspath(c) for c in copies)
    with open(harness, "w", encoding="utf-8") as f:
        f.write("""<!DOCTYPE html><html><body>%s<script>
const frames = [...document.querySelectorAll('iframe')];
function poll() {
  const res = frames.map((f) => { try { const p = f.contentDocument && f.contentDocument.getElementById('selftest-result');
    return p ? JSON.parse(p.textContent) : null; } catch (e) { return { errors: ['harness: ' + e] }; } });
  if (res.every((r) => r !== null)) { const pre = document.createElement('pre'); pre.id = 'all-result';
    pre.textContent = JSON.stringify(res); document.body.append(pre); } else setTimeout(poll, 100);
}
poll();
</script></body></html>""" % frames)
    result = browser(["--allow-file-access-from-files", "--virtual-time-budget=20000", "--dump-dom", "file://" + harness],
                     os.path.join(work, "all", "profile"))
    m = re.search(r'<pre id="all-result">(.*?)</pre>', result.stdout, re.S)
    if not m:
        check(False, "the pages' self-tests wrote no result (chromium exit %d): %s" % (result.returncode, result.stderr[-2000:]))
        return [None] * len(pages)
    return json.loads(unescape(m.group(1)))


if mode == "scara":
    out = os.path.join(work, "scara")
    page = report(os.path.join(source, "diagrams", "scara", "jacobian_inverse.json"), out)
    r = selftest(page, block="Ke")
    if r:
        check(r["ready"], "the page is built")
        check(not r["errors"], "no console error, uncaught exception or failed load: %s" % r["errors"])
        check(r["nodes"] >= 10, "the diagram has its %d blocks as SVG nodes" % r["nodes"])
        check(len(r["plots"]) >= 2, "%d plot canvases" % len(r["plots"]))
        for i, s in enumerate(r["plots"]):
            check(s["variance"] > 20 and s["colours"] >= 3, "plot canvas %d drawn: grey variance %.0f, %d colours" % (i, s["variance"], s["colours"]))
        check_tick_labels(r["plots"])
        check(len(r["arms"]) == 1, "one 3-D canvas")
        for s in r["arms"]:
            check(s["variance"] > 20 and s["colours"] >= 3, "3-D canvas drawn (WebGL): grey variance %.0f, %d colours" % (s["variance"], s["colours"]))
        info = r.get("info") or ""
        check(r.get("clicked") and "Gain" in info and "Parameters" in info and "1000" in info,
              "clicking block Ke shows its type and parameters (gain = 1000, as resolved from $K): %r" % info[:300])
        check(abs(r["t0"]) < 1e-9 and abs(r["t1"] - 2.5) < 0.01, "the slider sets t = %g, then t = %g" % (r["t0"], r["t1"]))
        check(r["frame1"] > r["frame0"], "the arm shows frame %d, then %d" % (r["frame0"], r["frame1"]))
        check(r["arm_pixels_changed"] > 500, "moving the slider moves the arm: %d pixels of the 3-D canvas changed" % r["arm_pixels_changed"])
        check(r["plot_pixels_changed"] > 50, "and the time cursor in the plots: %d pixels of the first plot changed" % r["plot_pixels_changed"])
    # Two screenshots of the page, at t = 0 and t = 2.5 s, must differ.
    shots = []
    for t in ("0", "2.5"):
        png = os.path.join(out, "screenshot_t%s.png" % t)
        browser(["--virtual-time-budget=10000", "--screenshot=" + png, "file://" + os.path.abspath(page) + "#t=" + t],
                os.path.join(out, "profile"))
        check(os.path.exists(png) and os.path.getsize(png) > 20000, "screenshot at t = %s s written" % t)
        shots.append(png)
    if all(os.path.exists(s) for s in shots):
        cmp = subprocess.run(["compare", "-metric", "AE", shots[0], shots[1], "null:"], capture_output=True, text=True)
        differ = float((cmp.stderr.split() or ["0"])[0])
        check(differ > 1000, "the two screenshots differ in %d pixels" % differ)
elif mode == "all":
    diagrams = []
    for folder, _, files in os.walk(os.path.join(source, "diagrams")):
        for name in sorted(files):
            path = os.path.join(folder, name)
            if not name.endswith(".json") or "/robots" in folder:
                continue
            with open(path, encoding="utf-8") as f:
                try:
                    doc = json.load(f)
                except ValueError:
                    continue
            if isinstance(doc, dict) and "blocks" in doc and "simulation" in doc:
                diagrams.append(path)
    check(len(diagrams) >= 10, "%d shipped diagrams found" % len(diagrams))
    pages = []
    for path in sorted(diagrams):
        rel = os.path.relpath(path, source)
        out = os.path.join(work, "all", rel.replace("/", "_")[:-5])
        page = report(path, out)
        if os.path.exists(page):
            pages.append((rel, page))
    for (rel, page), r in zip(pages, selftest_all([p for _, p in pages])):
        check(bool(r) and r.get("ready") and not r["errors"], "%s: page built, no console error (%d plots, %d arms, %.0f kB)%s" % (
            rel, len((r or {}).get("plots", [])), len((r or {}).get("arms", [])), os.path.getsize(page) / 1000,
            "" if r and not r["errors"] else ": %s" % (r or {}).get("errors")))
        for i, s in enumerate((r or {}).get("arms", [])):
            check(s["variance"] > 20 and s["colours"] >= 3, "%s: 3-D canvas %d drawn (grey variance %.0f)" % (rel, i, s["variance"]))
else:
    sys.exit("mode: scara or all")

sys.exit(1 if failures else 0)
