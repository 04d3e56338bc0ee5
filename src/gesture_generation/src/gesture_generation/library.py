"""Where the package's gesture library lives (``config/motions.yaml``)."""

from __future__ import annotations

from pathlib import Path

# src/gesture_generation/src/gesture_generation/library.py -> src/gesture_generation/config/
LIBRARY_PATH = Path(__file__).resolve().parents[2] / "config" / "motions.yaml"
