#!/usr/bin/env python3
"""The annotation workbench end to end in a real browser: headless Chromium through WebDriver
against `rgbt-rig annotate SESSION --listen` on a simulated capture. It cuts one sequence, sets
two keyframes by dragging, fills between them, adjusts one frame in stage two, flags an attribute
on one frame, ticks another for the sequence, exports, and checks the dataset's files. Exit 77 when Chromium, its driver or Selenium is absent.
Usage: annotate_browser_test.py RGBT_RIG SCREENSHOT.png"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.request

# browser_support beside this file, without leaving its bytecode in the source tree.
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_support import (fail, headless_chromium, served_line, tear_down,  # noqa: E402
                             wait_for)
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402
from selenium.webdriver.support.ui import Select  # noqa: E402

rig, screenshot = sys.argv[1], sys.argv[2]
started = time.monotonic()


work = tempfile.mkdtemp()
session = os.path.join(work, "s")
subprocess.run([rig, "capture", "--virtual-clock", "--width", "320", "--height", "240", "--out",
                session, "--seconds", "2"], check=True, stdout=subprocess.DEVNULL,
               stderr=subprocess.DEVNULL)
token_file = os.path.join(work, "annotate.token")
out = open(os.path.join(work, "out.txt"), "w+")
bench = subprocess.Popen([rig, "annotate", session, "--listen", "127.0.0.1:0", "--token-file",
                          token_file, "--export-root", work], stdout=out, stderr=subprocess.STDOUT)
browser = None
try:
    url = re.match(r"annotate: (\S+) ", served_line(out, "annotate: ")).group(1)
    token = open(token_file).read().strip()

    def source():
        request = urllib.request.Request(url + "api/source")
        request.add_header("Authorization", "Bearer " + token)
        with urllib.request.urlopen(request, timeout=5) as answer:
            return json.load(answer)

    def the_cut():
        cuts = source()["cuts"]
        return cuts[0] if cuts else None

    browser = headless_chromium("1400,1150")
    browser.get(url + "#token=" + token)
    wait_for("the page", lambda: browser.find_element(By.TAG_NAME, "body").get_attribute(
        "data-ready") == "yes")

    def keys(*sequence):
        chain = ActionChains(browser)
        for key in sequence:
            if key.startswith("shift+"):
                chain.key_down(Keys.SHIFT).send_keys(key[6:]).key_up(Keys.SHIFT)
            else:
                chain.send_keys(key)
        chain.perform()

    def frame_is(n):
        wait_for("frame %d" % n, lambda: browser.find_element(By.ID, "frame-number").text
                 .startswith("frame %d " % n))

    def pictures_loaded():
        return browser.execute_script(
            "return ['visible','infrared'].every(b => { const i = document.getElementById(b);"
            " return i.complete && i.naturalWidth > 0; })")

    # Cut frames 11-30 with the keys: Shift+→ ten on, [ start, on to 30, ] end, C cut.
    keys("shift+" + Keys.ARROW_RIGHT, "[")
    frame_is(11)
    keys("shift+" + Keys.ARROW_RIGHT, "shift+" + Keys.ARROW_RIGHT, Keys.ARROW_LEFT, "]")
    frame_is(30)
    # Stage one in the CCD, chosen rather than suggested from the session's tracker record.
    Select(browser.find_element(By.ID, "reliable")).select_by_value("visible")
    browser.find_element(By.ID, "cut").click()
    wait_for("the cut", lambda: the_cut() is not None)
    cut = the_cut()
    if (cut["name"], cut["first_frame"], cut["last_frame"], cut["reliable"]) != (
            "s-11-30", 11, 30, "visible"):
        fail("the cut is %s %d-%d in %s, not s-11-30 in visible" % (
            cut["name"], cut["first_frame"], cut["last_frame"], cut["reliable"]))
    if len(source()["confidence"]) != source()["frames"]:
        fail("the session's tracker record is not served, a confidence per frame")
    frame_is(11)

    def drag(band, start, moves):
        """Presses at `start` (the frame's 0-based pixels) on `band`'s picture and moves by
        `moves` (frame pixels) before releasing."""
        wait_for("both pictures", pictures_loaded)
        image = browser.find_element(By.ID, band)
        scale = image.size["width"] / 320.0
        chain = ActionChains(browser, duration=0).move_to_element_with_offset(
            image, int(start[0] * scale - image.size["width"] / 2),
            int(start[1] * scale - image.size["height"] / 2)).click_and_hold()
        for dx, dy in moves:
            chain.move_by_offset(int(dx * scale), int(dy * scale))
        chain.release().perform()

    def near(box, wanted):
        return all(abs(a - b) <= 1 for a, b in zip(box, wanted))

    # Two keyframes, each drawn by dragging on the CCD band, clear of the tracker's box.
    drag("visible", (60, 50), [(20, 30), (20, 30)])
    wait_for("the keyframe at 11", lambda: the_cut()["frames"][0]["keyframe"])
    first = the_cut()["frames"][0]["visible"]
    if not near(first, [61, 51, 40, 60]):
        fail("the keyframe dragged at frame 11 is %s, not about [61, 51, 40, 60]" % first)
    keys("shift+" + Keys.ARROW_RIGHT, "shift+" + Keys.ARROW_RIGHT, Keys.ARROW_LEFT)
    frame_is(30)
    drag("visible", (100, 50), [(20, 30), (20, 30)])
    wait_for("the keyframe at 30", lambda: the_cut()["frames"][19]["keyframe"])
    last = the_cut()["frames"][19]["visible"]
    if not near(last, [101, 51, 40, 60]):
        fail("the keyframe dragged at frame 30 is %s, not about [101, 51, 40, 60]" % last)

    # Fill between them by interpolation: exact on the straight line between the keyframes.
    browser.find_element(By.ID, "fill-interpolation").click()
    wait_for("the fill", lambda: the_cut()["frames"][9]["visible"][0] != cut["frames"][9]["visible"][0])

    # Stage two at frame 20: the thermal blend over the CCD, the infrared box resized by its corner.
    keys(Keys.ARROW_LEFT * 10)
    frame_is(20)
    keys("2")
    wait_for("stage two's blend", lambda: "band=blend" in browser.find_element(
        By.ID, "infrared").get_attribute("src"))
    before = the_cut()["frames"][9]["infrared"]
    handle = browser.find_element(By.CSS_SELECTOR, "#view-infrared .handle")
    scale = browser.find_element(By.ID, "infrared").size["width"] / 320.0
    wait_for("both pictures", pictures_loaded)
    ActionChains(browser, duration=0).click_and_hold(handle).move_by_offset(
        int(5 * scale), int(5 * scale)).move_by_offset(int(5 * scale), int(5 * scale)) \
        .release().perform()
    wait_for("the adjustment at 20", lambda: the_cut()["frames"][9]["adjusted"])
    adjusted = the_cut()["frames"][9]
    if not near(adjusted["infrared"], [before[0], before[1], before[2] + 10, before[3] + 10]):
        fail("stage two's box at frame 20 is %s, not %s grown by 10 px" % (adjusted["infrared"],
                                                                           before))

    # Flag partial occlusion on frame 20 alone, under "this frame".
    browser.find_element(By.ID, "frame-attribute-PO").click()
    wait_for("PO on frame 20", lambda: the_cut()["frames"][9]["attributes"] == ["PO"])

    # Tick camera motion, then export in the RGBT234 layout.
    browser.find_element(By.ID, "attribute-CM").click()
    wait_for("CM ticked", lambda: "CM" in the_cut()["attributes"])
    browser.find_element(By.ID, "dataset").clear()
    browser.find_element(By.ID, "dataset").send_keys("walk-set")
    browser.find_element(By.ID, "export").click()
    dataset = os.path.join(work, "walk-set")
    wait_for("the export", lambda: os.path.isdir(dataset))
    wait_for("the page to say so", lambda: "exported 1 sequence" in browser.find_element(
        By.ID, "answer").text)
    browser.save_screenshot(screenshot)

    def lines(path):
        return open(os.path.join(dataset, path)).read().splitlines()

    def boxes(path):
        return [[float(v) for v in l.split(",")] for l in lines(path)]

    visible, infrared = boxes("gt/s-11-30/visible.txt"), boxes("gt/s-11-30/infrared.txt")
    if len(visible) != 20 or len(infrared) != 20:
        fail("visible.txt and infrared.txt hold %d and %d boxes, not 20" % (len(visible),
                                                                            len(infrared)))
    if visible[0] != first or visible[19] != last:
        fail("visible.txt's ends %s %s are not the keyframes %s %s" % (visible[0], visible[19],
                                                                      first, last))
    # The line between the keyframes, each filled box kept to 1/100 px.
    for k in range(20):
        line_box = [a + (b - a) * k / 19 for a, b in zip(first, last)]
        if any(abs(a - b) > 0.005 + 1e-9 or abs(a * 100 - round(a * 100)) > 1e-6
               for a, b in zip(visible[k], line_box)):
            fail("visible.txt frame %d is %s, not the interpolated %s in hundredths" %
                 (k + 1, visible[k], line_box))
    for k in range(20):
        wanted = adjusted["infrared"] if k == 9 else visible[k]
        if any(abs(a - b) > 1e-9 for a, b in zip(infrared[k], wanted)):
            fail("infrared.txt frame %d is %s, not %s" % (k + 1, infrared[k], wanted))
    if lines("attributes/SequencesName.txt") != ["s-11-30"]:
        fail("attributes/SequencesName.txt is %s" % lines("attributes/SequencesName.txt"))
    for attribute in ("NO", "PO", "HO", "LI", "LR", "TC", "DEF", "FM", "SV", "MB", "CM", "BC"):
        if lines("attributes/%s.txt" % attribute) != ["1" if attribute in ("CM", "PO") else "0"]:
            fail("attributes/%s.txt is %s" % (attribute, lines("attributes/%s.txt" % attribute)))
    if lines("gt/s-11-30/frame_attributes/PO.txt") != ["1" if k == 9 else "0" for k in range(20)]:
        fail("frame_attributes/PO.txt does not flag frame 20 alone")
    side = open(os.path.join(dataset, "gt/s-11-30/annotation.yaml")).read()
    for wanted in ("first_frame: 11", "last_frame: 30", "stage: two stages"):
        if wanted not in side:
            fail("annotation.yaml lacks %r" % wanted)
    for k in (1, 20):
        for image in ("visible/%05dv.png" % k, "infrared/%05di.png" % k):
            if not os.path.isfile(os.path.join(dataset, "gt/s-11-30", image)):
                fail("the export lacks " + image)
    print("workbench: cut, two dragged keyframes, fill, stage two, PO on a frame, CM, export "
          "checked in %.1f s"
          % (time.monotonic() - started))
finally:
    tear_down(browser, bench, work)
