"""Chromium for the page tests: Debian's (``/usr/bin/chromium``, or ``GARSA_CHROMIUM``) driven
by Playwright's Python package, offline; screenshots go to ``artifacts/`` at the repository's
top (or ``GARSA_ARTIFACTS``). A test skips, saying why, where either is missing."""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("GARSA_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
ARTIFACTS = Path(os.environ.get("GARSA_ARTIFACTS", ROOT / "artifacts"))
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def playwright() -> Any:
    """Playwright's ``sync_playwright``, or a skip saying what is missing."""
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM} (Debian: apt-get install chromium)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("Playwright's Python package is not installed (pip install playwright)")
    return sync_playwright


def open_page(browser: Any, index: Path, ready: str, width: int = 1280, height: int = 800
              ) -> tuple[Any, list[str], list[str]]:
    """``index`` opened in a new page of ``width`` x ``height`` px, waited on until the
    script expression ``ready`` holds: the page, its console and page errors, and every URL
    it requested."""
    page = browser.new_page(viewport={"width": width, "height": height})
    errors: list[str] = []
    requests: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(index.as_uri())
    page.wait_for_function(ready)
    return page, errors, requests
