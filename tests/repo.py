"""The checkout's root, for tests in any folder under tests/ (this file sits at tests/)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
