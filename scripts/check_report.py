#!/usr/bin/env python3
"""Checks a `study report` page as a user would meet it, with tools slabtrack did not write.

1. Python's HTML parser (html.parser): the sections, the number of case rows, every figure
   inline as SVG, nothing loaded from elsewhere (no src/href to another address, no script).
2. Headless Chromium (Debian's package; installed with apt-get when missing and possible,
   otherwise this step is skipped with a message): the page is opened from the file, a
   screenshot taken, and the screenshot checked not to be blank with Pillow (enough non-white
   pixels and colours).

usage: check_report.py REPORT.html --cases N [--screenshot OUT.png]
"""
import argparse
import html.parser
import os
import shutil
import subprocess
import sys
import tempfile


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.sections, self.figures, self.svgs, self.external = [], 0, 0, []
        self.case_rows, self._section, self._in_body = 0, None, False
        self.scripts = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self._section = a.get("id")
            self.sections.append(self._section)
        elif tag == "figure":
            self.figures += 1
        elif tag == "svg":
            self.svgs += 1
        elif tag == "script":
            self.scripts += 1
        elif tag == "tbody" and self._section == "cases":
            self._in_body = True
        elif tag == "tr" and self._in_body:
            self.case_rows += 1
        for key in ("src", "href"):
            v = a.get(key)
            if v and not (v.startswith("#") or v.startswith("data:") or v.startswith("http://www.w3.org")):
                self.external.append(f"{tag} {key}={v}")

    def handle_endtag(self, tag):
        if tag == "tbody":
            self._in_body = False


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    if shutil.which("apt-get") and os.geteuid() == 0:
        print("check_report: installing Debian's chromium (apt-get)", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-qq"], env=env, check=False, stdout=subprocess.DEVNULL)
        r = subprocess.run(["apt-get", "install", "-y", "-qq", "chromium"], env=env, check=False,
                           stdout=subprocess.DEVNULL)
        if r.returncode == 0:
            return shutil.which("chromium")
    return None


def screenshot(chromium, page, out):
    url = "file://" + os.path.abspath(page)
    with tempfile.TemporaryDirectory() as profile:
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--user-data-dir={profile}", "--window-size=1200,1800", f"--screenshot={out}", url]
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or not os.path.exists(out):
        sys.exit(f"check_report: chromium failed ({r.returncode}): {r.stderr[-2000:]}")


def not_blank(png):
    from PIL import Image
    img = Image.open(png).convert("RGB")
    w, h = img.size
    small = img.resize((w // 4, h // 4))
    pixels = list(small.get_flattened_data() if hasattr(small, "get_flattened_data") else small.getdata())
    ink = sum(1 for p in pixels if sum(p) < 3 * 235) / len(pixels)
    colours = len(set(pixels))
    return w, h, ink, colours


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("--cases", type=int, required=True)
    ap.add_argument("--screenshot")
    ap.add_argument("--calibration", action="store_true", help="the report of a calibration study")
    args = ap.parse_args()
    page = Page()
    with open(args.report, encoding="utf-8") as f:
        page.feed(f.read())
    failures = []
    want = ["provenance", "study-file", "cases", "failed", "figures"]
    if args.calibration:
        want.insert(2, "calibration")
    if [s for s in page.sections if s != "comparison"] != want:
        failures.append(f"sections {page.sections}, expected {want}")
    if page.case_rows != args.cases:
        failures.append(f"{page.case_rows} case rows, expected {args.cases}")
    if page.figures == 0 or page.svgs != page.figures:
        failures.append(f"{page.figures} figures but {page.svgs} inline svg")
    if page.external or page.scripts:
        failures.append(f"external resources {page.external}, scripts {page.scripts}")
    print(f"check_report: html.parser: sections {page.sections}, {page.case_rows} case rows, "
          f"{page.figures} figures, all inline: {'ok' if not failures else 'FAILED'}")
    chromium = find_chromium()
    if chromium is None:
        print("check_report: SKIPPED the browser check: no chromium on this machine and it cannot be "
              "installed here (needs root and apt-get)")
    else:
        out = args.screenshot or os.path.join(tempfile.mkdtemp(), "report.png")
        screenshot(chromium, args.report, out)
        w, h, ink, colours = not_blank(out)
        ok = ink > 0.02 and colours > 50
        print(f"check_report: {os.path.basename(chromium)} screenshot {w}x{h}: {100 * ink:.1f} % ink, "
              f"{colours} colours: {'ok' if ok else 'BLANK'}")
        if not ok:
            failures.append("the screenshot is blank")
    if failures:
        sys.exit("check_report: " + "; ".join(failures))


if __name__ == "__main__":
    main()
