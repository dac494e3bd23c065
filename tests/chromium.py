"""Debian's headless Chromium for the browser tests (test_browser, test_report), driven by
playwright, which downloads no browser. ``make browser`` installs it; ``PULLIN_CHROMIUM`` names
another binary."""

import os
from pathlib import Path

import pytest

PATH = os.environ.get("PULLIN_CHROMIUM", "/usr/bin/chromium")
# without the background-networking flags Chromium calls out to Google's hosts, refused here
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def require() -> None:
    """Fail (not skip) when the binary is missing: the browser tests are part of ``make test``."""
    if not (Path(PATH).is_file() and os.access(PATH, os.X_OK)):
        pytest.fail(
            f"PULLIN_CHROMIUM = {PATH} is not an executable: run `make browser` (apt-get "
            "install chromium) or point PULLIN_CHROMIUM at a Chromium binary"
        )


def launch(playwright):
    """A headless Chromium browser from ``sync_playwright()``'s ``playwright``."""
    require()
    return playwright.chromium.launch(executable_path=PATH, args=FLAGS)
