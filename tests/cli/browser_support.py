"""What the real-browser tests share: skipping (exit 77) without Chromium, its driver or
Selenium, failing with a reason, waiting for a condition instead of sleeping, reading the line a
served command prints, a headless Chromium, and the tear-down after it."""
import shutil
import sys
import time

try:
    from selenium import webdriver
except ImportError:
    print("SKIPPED: python3-selenium is not installed (scripts/install-deps.sh)")
    sys.exit(77)
if not shutil.which("chromium") or not shutil.which("chromedriver"):
    print("SKIPPED: chromium and chromium-driver are not installed (scripts/install-deps.sh)")
    sys.exit(77)


def fail(why):
    print("FAIL: " + why, file=sys.stderr)
    sys.exit(1)


def wait_for(what, check, seconds=15.0):
    """Polls `check` until it holds: on a loaded machine a step takes what it takes."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if check():
            return
        time.sleep(0.05)
    fail("waited %.0f s for %s" % (seconds, what))


def served_line(out, prefix):
    """The first line of the file `out` (a served command's stdout) that starts with `prefix`,
    once it is there."""
    found = []

    def printed():
        out.seek(0)
        found[:] = [l for l in out.read().splitlines() if l.startswith(prefix)][:1]
        return bool(found)

    wait_for("the line " + prefix.strip(), printed)
    return found[0]


def headless_chromium(window):
    """Chromium without a screen, its window `window` ("1400,900") CSS pixels."""
    options = webdriver.ChromeOptions()
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu",
                     "--window-size=" + window, "--disable-dev-shm-usage"):
        options.add_argument(argument)
    return webdriver.Chrome(options=options)


def tear_down(browser, served, work):
    """Quits the browser (None when it never started), stops the served command and removes the
    test's work folder."""
    if browser is not None:
        browser.quit()
    served.terminate()
    served.wait(timeout=20)
    shutil.rmtree(work, ignore_errors=True)
