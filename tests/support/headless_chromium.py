"""Debian's Chromium, headless, driven by chromium-driver and python3-selenium, for the tests of
the project's pages. The flags keep it off the network: it resolves no host but 127.0.0.1
(--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1) and starts no background service.

    sys.path.insert(0, os.path.join(SOURCE_DIR, "tests", "support"))
    from headless_chromium import start_driver

start_driver(width=1280, height=800) -> selenium WebDriver
    Starts chromedriver and the browser; driver.quit() stops both (by their PIDs).
"""
from selenium import webdriver
from selenium.webdriver.chrome.service import Service

CHROMIUM = "/usr/lib/chromium/chromium"
CHROMEDRIVER = "/usr/lib/chromium/chromedriver"
FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
    "--no-default-browser-check", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--disable-default-apps", "--disable-extensions", "--disable-quic",
    "--metrics-recording-only", "--password-store=basic", "--use-mock-keychain",
    "--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1",
]


def start_driver(width=1280, height=800):
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS + [f"--window-size={width},{height}"]:
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(20)
    return driver
