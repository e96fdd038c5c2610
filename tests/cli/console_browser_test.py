#!/usr/bin/env python3
"""The console end to end in a real browser: headless Chromium through WebDriver against
`rgbt-rig run --console` on the simulated rig in real time. Exit 77 when Chromium, its driver or
Selenium is absent. Usage: console_browser_test.py RGBT_RIG SCREENSHOT.png"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

# browser_support beside this file, without leaving its bytecode in the source tree.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_support import fail, headless_chromium, served_line, wait_for  # noqa: E402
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
    # on the CCD band. With the table held, the walker crosses the frame at about 50 px/s, and
    # the box lands some 0.25 s after the truth is read (the gesture, the call, the next cycle):
    # as an operator leads a moving target, the drag leads it by its velocity over that time.
    # How far the box landed from the walker is measured; when the machine's load made the
    # drag miss (overlap under 0.7), it is stopped and aimed again with the latency measured,
    # three times at most. A console that put the box elsewhere misses every time.
    def truth():
        return api(url, "/api/status", token)[1]["tracker"]["truth_box"]

    def overlap(a, b):
        w = min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0])
        h = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
        both = max(0.0, w) * max(0.0, h)
        return both / (a[2] * a[3] + b[2] * b[3] - both)

    def drag_onto_walker(lead_s):
        browser.find_element(By.ID, "track-stop").click()
        wait_for("tracking to stop",
                 lambda: api(url, "/api/status", token)[1]["tracker"]["state"] == "idle")
        image = browser.find_element(By.ID, "visible")
        first, first_time = truth(), time.monotonic()
        time.sleep(0.2)
        status = api(url, "/api/status", token)[1]
        read_time = time.monotonic()
        box = list(status["tracker"]["truth_box"])
        for k in (0, 1):
            box[k] += (box[k] - first[k]) / (read_time - first_time) * lead_s
        scale = image.size["width"] / status["frame"]["width"]
        centre = (image.size["width"] / 2, image.size["height"] / 2)
        start = ((box[0] - 1) * scale - centre[0], (box[1] - 1) * scale - centre[1])
        ActionChains(browser, duration=0) \
            .move_to_element_with_offset(image, int(start[0]), int(start[1])).click_and_hold() \
            .move_by_offset(int(box[2] * scale / 2), int(box[3] * scale / 2)) \
            .move_by_offset(int(box[2] * scale / 2), int(box[3] * scale / 2)).release().perform()
        wait_for("tracking on the dragged box",
                 lambda: api(url, "/api/status", token)[1]["tracker"]["state"] == "tracking")
        return overlap(box, truth()), time.monotonic() - read_time

    lead = 0.25
    for attempt in range(3):
        aim, latency = drag_onto_walker(lead)
        print("drag %d: led %.2f s, landed %.2f s after the truth was read, overlap %.2f"
              % (attempt + 1, lead, latency, aim))
        if aim >= 0.7:
            break
        lead = latency
    else:
        fail("three drags missed the walker")
    overlaps = []
    for _ in range(40):  # 4 s
        tracker = api(url, "/api/status", token)[1]["tracker"]
        if "overlap_with_truth" in tracker:
            overlaps.append(tracker["overlap_with_truth"])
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
    for text in ("infrared.txt", "turntable.txt", "visible/timestamps.txt", "infrared/timestamps.txt"):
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
    if browser is not None:
        browser.quit()
    run.terminate()
    run.wait(timeout=20)
    shutil.rmtree(work, ignore_errors=True)
