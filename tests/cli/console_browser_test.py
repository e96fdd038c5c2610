#!/usr/bin/env python3
"""The console end to end in a real browser: headless Chromium through WebDriver against
`rgbt-rig run --console` on the simulated rig in real time. Exit 77 when Chromium, its driver or
Selenium is absent. Usage: console_browser_test.py RGBT_RIG SCREENSHOT.png"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

# browser_support beside this file, without leaving its bytecode in the source tree.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_support import (fail, headless_chromium, served_line, tear_down,  # noqa: E402
                             wait_for)
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

rig, screenshot = sys.argv[1], sys.argv[2]


def api(url, path, token, body=None):
    """The console's answer to one call, as (status, JSON)."""
    request = urllib.request.Request(url + path.lstrip("/"), method="GET" if body is None else "POST",
                                     data=None if body is None else json.dumps(body).encode())
    if token:
        request.add_header("Authorization", "Bearer " + token)
    try:
        with urllib.request.urlopen(request, timeout=5) as answer:
            return answer.status, json.load(answer)
    except urllib.error.HTTPError as error:
        return error.code, json.load(error)


work = tempfile.mkdtemp()
token_file = os.path.join(work, "console.token")
config = os.path.join(work, "rig.yaml")
with open(config, "w") as f:
    f.write("sim: {width: 320, height: 240}\nconsole: {token_file: %s, record_root: %s}\n"
            % (token_file, os.path.join(work, "sessions")))
out = open(os.path.join(work, "out.txt"), "w+")
run = subprocess.Popen([rig, "run", "--config", config, "--seconds", "120", "--console",
                        "127.0.0.1:0"], stdout=out, stderr=subprocess.DEVNULL)
browser = None
try:
    url = re.match(r"console: (\S+) ", served_line(out, "console: ")).group(1)
    token = open(token_file).read().strip()

    browser = headless_chromium("1400,900")
    browser.get(url + "#token=" + token)
    wait_for("the status panel", lambda: "Hz" in browser.find_element(By.ID, "status").text)

    # Both streams show pictures that change from one read to the next.
    for band in ("visible", "infrared"):
        image = browser.find_element(By.ID, band)
        wait_for(band + " picture", lambda: image.size["width"] > 100)
        first = image.screenshot_as_png
        time.sleep(1.0)
        if image.screenshot_as_png == first:
            fail(band + ": the stream's picture did not change in 1 s")

    # Take the target from the tracker, then give it back by dragging the simulator's true box
    # on the CCD band. The drag waits until the walker has come to the end of its path (the
    # scene's 21 s; the loop starts once the table has homed), so that the box it gives lands
    # on the walker whatever the machine's load makes of the gesture's latency, and what follows
    # is the console's doing, not the tracker's passage through the scene's thermal crossover
    # (10 to 11.5 s), which the simulated runs of the test suite score. The console reports the
    # box the tracker started on: it must be the dragged one, to a pixel, and cover the walker
    # on that very frame. A console that mapped the page's pixels wrongly fails here.
    def tracker():
        return api(url, "/api/status", token)[1]["tracker"]

    def last_start():
        return tracker().get("started", {"cycle": -1})

    wait_for("the walker to stop", lambda: api(url, "/api/status", token)[1]["cycle"] >= 21 * 30,
             seconds=60)
    browser.find_element(By.ID, "track-stop").click()
    wait_for("tracking to stop", lambda: tracker()["state"] == "idle")
    status = api(url, "/api/status", token)[1]
    box, before = status["tracker"]["truth_box"], last_start()["cycle"]
    image = browser.find_element(By.ID, "visible")
    scale = image.size["width"] / status["frame"]["width"]
    centre = (image.size["width"] / 2, image.size["height"] / 2)
    start = ((box[0] - 1) * scale - centre[0], (box[1] - 1) * scale - centre[1])
    ActionChains(browser, duration=0) \
        .move_to_element_with_offset(image, int(start[0]), int(start[1])).click_and_hold() \
        .move_by_offset(int(box[2] * scale / 2), int(box[3] * scale / 2)) \
        .move_by_offset(int(box[2] * scale / 2), int(box[3] * scale / 2)).release().perform()
    wait_for("tracking on the dragged box", lambda: last_start()["cycle"] > before)
    started = last_start()
    worst = max(abs(a - b) for a, b in zip(started["box"], box))
    print("dragged %s; the tracker started on %s (%.1f px apart), overlap with the walker %.2f"
          % ([round(b, 1) for b in box], started["box"], worst, started["overlap_with_truth"]))
    if worst > 1.5 / scale + 1:
        fail("the tracker started %.1f px from the dragged box" % worst)
    if started["overlap_with_truth"] < 0.8:
        fail("the dragged box covers the walker by %.2f" % started["overlap_with_truth"])
    overlaps = []
    for _ in range(40):  # 4 s
        now = tracker()
        if "overlap_with_truth" in now:
            overlaps.append(now["overlap_with_truth"])
        time.sleep(0.1)
    success = sum(o > 0.5 for o in overlaps) / max(len(overlaps), 1)
    print("tracking success after the drag: %.1f%% of %d samples" % (100 * success, len(overlaps)))
    if len(overlaps) < 20 or success < 0.95:
        fail("tracking success %.1f%% of %d samples, below 95%%" % (100 * success, len(overlaps)))

    # A recording started and stopped from the page leaves a valid session: every frame's line
    # in each text file, and its two images.
    browser.find_element(By.ID, "session").clear()
    browser.find_element(By.ID, "session").send_keys("walk-01")
    browser.find_element(By.ID, "record-start").click()
    wait_for("the recording to start",
             lambda: api(url, "/api/status", token)[1]["recording"].get("written", 0) >= 30)
    browser.find_element(By.ID, "record-stop").click()
    wait_for("the recording to stop",
             lambda: not api(url, "/api/status", token)[1]["recording"]["active"])
    session = os.path.join(work, "sessions", "walk-01")
    frames = len(open(os.path.join(session, "visible.txt")).read().splitlines())
    for text in ("infrared.txt", "turntable.txt", "tracker.txt", "visible/timestamps.txt",
                 "infrared/timestamps.txt"):
        if len(open(os.path.join(session, text)).read().splitlines()) != frames:
            fail("%s: not one line per frame of visible.txt's %d" % (text, frames))
    for k in range(1, frames + 1):
        for image in ("visible/%05dv.png" % k, "infrared/%05di.png" % k):
            if not os.path.isfile(os.path.join(session, image)):
                fail("the session lacks " + image)
    if "segments" not in open(os.path.join(session, "session.yaml")).read():
        fail("session.yaml has no segments")
    print("recorded %d frames into %s" % (frames, session))

    # A control call without the token is refused and changes nothing.
    code, answer = api(url, "/api/estop", None, {})
    if code != 401:
        fail("an e-stop without the token got %d %s" % (code, answer))
    if api(url, "/api/status", token)[1]["table"]["state"] == "e-stop":
        fail("an e-stop without the token latched")

    # The e-stop button stops the table and the page says so.
    browser.find_element(By.ID, "estop").click()
    wait_for("the page to read e-stop and its reason",
             lambda: "e-stop command" in browser.find_element(By.ID, "status").text)
    table = api(url, "/api/status", token)[1]["table"]
    if table["state"] != "e-stop" or table["rate_deg_s"] != 0:
        fail("after the e-stop the table reads %s" % table)
    browser.save_screenshot(screenshot)
    print("console screenshot: " + screenshot)
finally:
    tear_down(browser, run, work)
