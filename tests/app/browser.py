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
