"""What every benchmark does first: one CPU core, and the packages' Python sources importable.

Import it before anything heavy (jax reads its thread flags at import: set them before this).
A sourced workspace is not needed.
"""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

try:  # one CPU core
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[-1]})
except (AttributeError, OSError):
    pass

for _src in sorted((ROOT / "src").glob("*/src")):
    if str(_src) not in sys.path:
        sys.path.append(str(_src))
