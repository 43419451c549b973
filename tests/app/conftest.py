"""The browser the page tests share, one per test module."""

from __future__ import annotations

import pytest

from .browser import CHROMIUM, FLAGS, playwright


@pytest.fixture(scope="module")
def browser():
    with playwright()() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield b
        b.close()
