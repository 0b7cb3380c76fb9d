"""Open the built site in headless Chromium and check that it renders: ``python docs/check_site.py [BUILD]``.

Checks the home page and the API page of ``BUILD`` (default ``docs/_build/html``): the title is there,
the browser console logged no error, and the offline search finds ``load``. Needs Debian's chromium and
chromium-driver (``.ci/run`` installs them) and selenium (the test extras). Saves screenshots next to the
build (``_screenshots/``). Exit status 0 when every check passes.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1280,900", "--allow-file-access-from-files"]


def main(argv: list[str]) -> int:
    build = Path(argv[1] if len(argv) > 1 else "docs/_build/html").resolve()
    shots = build / "_screenshots"
    shots.mkdir(exist_ok=True)
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    failures = []
    try:
        for page, title in (("index.html", "kinematics"), ("api.html", "API reference")):
            driver.get((build / page).as_uri())
            time.sleep(1.0)
            if title not in driver.title:
                failures.append(f"{page}: title {driver.title!r} lacks {title!r}")
            errors = [e["message"] for e in driver.get_log("browser") if e["level"] == "SEVERE"]
            if errors:
                failures.append(f"{page}: console errors {errors}")
            driver.save_screenshot(str(shots / page.replace(".html", ".png")))
        driver.get((build / "search.html").as_uri() + "?q=load")
        deadline = time.monotonic() + 20
        found = []
        while time.monotonic() < deadline and not found:
            time.sleep(0.5)
            found = driver.find_elements(By.CSS_SELECTOR, "#search-results li, ul.search li")
        if not found:
            failures.append("search.html?q=load: no result")
        driver.save_screenshot(str(shots / "search.png"))
    finally:
        driver.quit()
    for failure in failures:
        print("FAIL", failure)
    print("site check:", "ok" if not failures else f"{len(failures)} failure(s)", f"(screenshots in {shots})")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
