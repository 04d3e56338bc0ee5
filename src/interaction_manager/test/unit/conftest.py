"""Fixtures of the core tests."""

from __future__ import annotations

import pytest
from interaction_manager.petri import load_library
from interaction_manager.testing import PLANS_DIR, StubPort


@pytest.fixture
def library():
    return load_library(PLANS_DIR)


@pytest.fixture
def port() -> StubPort:
    return StubPort()
