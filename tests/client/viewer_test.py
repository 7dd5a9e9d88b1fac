#!/usr/bin/python3
"""`aquavis plan --html`: the 3D viewer is one self-contained file that loads in headless Chromium
without errors and whose screenshot shows the trajectory in its visibility colours.

A real server on 127.0.0.1:0 plans the built-in Pillars scene with --compare; Chromium (Debian's
`chromium`) dumps the DOM after the script ran (the viewer marks <body data-viewer="ready">, counts
uncaught errors in data-errors) and takes a screenshot, decoded here (zlib, no imaging library).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zlib

SEEING, BLIND = (0x2C, 0xA0, 0x2C), (0xD6, 0x27, 0x28)
PANEL = 310  # CSS pixels of the side panel on the right


def decode_png(data):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA, non-interlaced PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height = int.from_bytes(body[0:4], "big"), int.from_bytes(body[4:8], "big")
            depth, colour, interlace = body[8], body[9], body[12]
            assert depth == 8 and colour in (2, 6) and interlace == 0, (depth, colour, interlace)
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def near(p, q, tol=40):
    return sum(abs(a - b) for a, b in zip(p, q)) <= tol


def chromium(args, work):
    return subprocess.run(["chromium", "--headless", "--no-sandbox", "--disable-gpu",
                           "--no-first-run", "--user-data-dir=" + os.path.join(work, "profile"),
                           "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                           "--window-size=1400,800"] + args,
                          capture_output=True, text=True, timeout=120, cwd=work)


def body_attrs(dom):
    """The data-* attributes of the page's <body> in a --dump-dom output."""
    body = re.search(r"<body([^>]*)>", dom)
    assert body, dom[:500]
    return dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(1)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", required=True)
    ap.add_argument("--cli", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    if shutil.which("chromium") is None:
        print("viewer: skipped, chromium is not installed (deploy/install-deps.sh)")
        return 77
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    port_file, log = os.path.join(a.work, "ports"), os.path.join(a.work, "server.log")
    server = subprocess.Popen([a.server, "--listen", "127.0.0.1:0", "--metrics-address", "off",
                               "--workers", "1", "--port-file", port_file], stderr=open(log, "w"))
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not (
                os.path.exists(log) and "serving:" in open(log).read()):
            time.sleep(0.05)
        port = open(port_file).read().split()[1]
        request = os.path.join(a.work, "pillars.json")
        subprocess.run([a.scene, "pillars", "--out", request], check=True)
        html = os.path.join(a.work, "plan.html")
        out = subprocess.run([a.cli, "plan", "--server", "127.0.0.1:" + port, "--deadline", "120",
                              "--request", request, "--out", os.path.join(a.work, "plan.json"),
                              "--html", html, "--compare"], capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
    finally:
        server.terminate()
        server.wait()

    text = open(html, encoding="utf-8").read()
    # Self-contained: nothing fetched at view time.
    assert not re.search(r"https?://", text), "a URL in the viewer"
    assert not re.search(r"<(script|img|link|iframe)[^>]*\s(src|href)=", text), "an external resource"
    assert "<title>AquaVis: pillars</title>" in text
    for caption in ("<caption>AquaVis</caption>", "<caption>AquaNav (dashed)</caption>"):
        assert caption in text, caption

    dom = chromium(["--dump-dom", "file://" + html], a.work)
    assert dom.returncode == 0, dom.stderr[-2000:]
    attrs = body_attrs(dom.stdout)
    assert attrs.get("viewer") == "ready", attrs
    assert attrs.get("errors") == "0", (attrs, dom.stdout[-1000:])
    assert attrs.get("states") == "30", attrs
    console = [l for l in dom.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
    assert not console, console
    # One state's frusta by default (the first state seeing the most objectives), every state's
    # on demand; the address picks the state, and a state that is not one is said so.
    plan = json.load(open(os.path.join(a.work, "plan.json")))
    visible = [len(s.get("visibleObjectives", [])) for s in plan["metrics"]["states"]]
    assert attrs.get("frusta") == "1", attrs
    assert attrs.get("state") == str(visible.index(max(visible))), (attrs, visible)
    for address, state, frusta in (("#frusta=all", attrs["state"], "30"), ("#state=5", "5", "1"),
                                   ("#state=5&frusta=all", "5", "30")):
        page = body_attrs(chromium(["--dump-dom", "file://" + html + address], a.work).stdout)
        assert (page.get("state"), page.get("frusta"), page.get("errors")) == (state, frusta, "0"), \
            (address, page)
    bad = chromium(["--dump-dom", "file://" + html + "#state=99"], a.work).stdout
    assert body_attrs(bad).get("state") == attrs["state"], body_attrs(bad)
    assert "address: #state=99 is not a state (0 to 29)" in bad, bad[-800:]

    shot = chromium(["--screenshot=" + os.path.join(a.work, "viewer.png"), "file://" + html], a.work)
    assert shot.returncode == 0, shot.stderr[-2000:]
    width, height, rows = decode_png(open(os.path.join(a.work, "viewer.png"), "rb").read())
    view = [p for row in rows for p in row[:width - PANEL]]
    seeing = sum(near(p, SEEING) for p in view)
    blind = sum(near(p, BLIND) for p in view)
    # The AquaVis trajectory (27 of 30 states see), its bodies and one state's frusta in green; its 3 blind
    # states and the whole AquaNav plan (M 0) in red.
    assert seeing > 2000, ("trajectory green pixels", seeing, width, height)
    assert blind > 300, ("red pixels", blind)
    print("viewer: %dx%d screenshot, %d green and %d red pixels in the view" %
          (width, height, seeing, blind))
    print("viewer: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
