"""Hypothesis strategies for ROS 1 messages, from their definitions (genpy classes; no master).

`message_strategy(cls)` draws instances of any generated message class, field by field from
its ``__slots__`` and ``_slot_types``, with the bad input a deployment meets: NaN, infinite and
huge numbers; empty and huge arrays; unknown ids and frames; stale and future stamps; strings
with markup and control characters. Nested messages, fixed and variable arrays and ``uint8[]``
(bytes) are covered. Strings that name ids or frames are drawn from `FuzzValues` too, so that
a few of them are valid and reach the code behind the checks.

Example::

    from hypothesis import given, settings
    from geometry_msgs.msg import PoseStamped

    @settings(max_examples=50, deadline=None, database=None)
    @given(message_strategy(PoseStamped))
    def send(msg):
        publisher.publish(msg)
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import import_module
from typing import Any

import genpy
import hypothesis
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

INT_RANGES = {
    "int8": (-(2**7), 2**7 - 1), "uint8": (0, 2**8 - 1), "byte": (-(2**7), 2**7 - 1),
    "char": (0, 2**8 - 1), "int16": (-(2**15), 2**15 - 1), "uint16": (0, 2**16 - 1),
    "int32": (-(2**31), 2**31 - 1), "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1), "uint64": (0, 2**64 - 1),
}  # fmt: skip
FLOAT_TYPES = ("float32", "float64")
MARKUP = ("<script>alert(1)</script>", "<b>bold</b> &amp; \"quoted\" 'single'", "\x00\x07\x1b[2J",
          "line\nbreak\ttab\r", "{\"type\": \"say\"}", "../../etc/passwd", "%s%n${x}", "😀ü")


@dataclass(frozen=True)
class FuzzValues:
    """What the strings and arrays are drawn from. ``ids``: names a node may know (people,
    groups, gestures, places), ``frames``: frame ids; each list is mixed with unknown ones."""

    ids: Sequence[str] = ()
    frames: Sequence[str] = ("map", "odom", "base_footprint")
    max_array: int = 8  # the usual arrays have up to this many elements ...
    huge_array: int = 2000  # ... and a few this many (numbers), or max_array * 4 (others)
    max_text: int = 40  # the usual strings have up to this many characters; a few have 5000


def _floats(bits: int) -> st.SearchStrategy[float]:
    finite = st.floats(width=bits, allow_nan=False, allow_infinity=False)
    extremes = st.sampled_from([float("nan"), float("inf"), float("-inf"), 0.0, -0.0, 1e30, -1e30])
    return st.one_of(extremes, finite, st.floats(-10.0, 10.0, width=bits))


def _text(values: FuzzValues) -> st.SearchStrategy[str]:
    unicode = st.text(st.characters(blacklist_categories=("Cs",)), max_size=values.max_text)
    return st.one_of(
        st.sampled_from(list(values.ids) + ["", "nobody", "p_unknown"]) if values.ids
        else st.sampled_from(["", "nobody"]),
        st.sampled_from(MARKUP),
        unicode,
        st.just("x" * 5000),
    )


def _stamp() -> st.SearchStrategy[genpy.Time]:
    """Zero, stale (up to a day ago), now-ish and future (up to a day ahead), wall time."""
    def at(offset_s: float) -> genpy.Time:
        return genpy.Time.from_sec(max(0.0, time.time() + offset_s))

    return st.one_of(st.just(genpy.Time()), st.floats(-86400.0, 86400.0).map(at))


def _duration() -> st.SearchStrategy[genpy.Duration]:
    return st.builds(genpy.Duration, st.integers(-(2**31), 2**31 - 1),
                     st.integers(0, 999_999_999))


def _array(element: st.SearchStrategy, size: int | None, values: FuzzValues,
           primitive: bool) -> st.SearchStrategy[list]:
    if size is not None:
        return st.lists(element, min_size=size, max_size=size)
    huge = values.huge_array if primitive else values.max_array * 4
    # a huge array repeats two drawn elements (hypothesis draws a few kB per example, not more)
    repeated = st.tuples(element, element).map(lambda ab: list(ab) * (huge // 2))
    return st.one_of(st.just([]), st.lists(element, min_size=1, max_size=values.max_array),
                     repeated)


def field_strategy(slot_type: str, name: str, values: FuzzValues) -> st.SearchStrategy[Any]:
    """Values of one field of type ``slot_type`` (as in ``_slot_types``) named ``name``."""
    base, size = slot_type, None
    if slot_type.endswith("]"):
        base, count = slot_type[:-1].split("[")
        size = int(count) if count else None
        if base in ("uint8", "char"):
            if size is not None:
                return st.binary(min_size=size, max_size=size)
            return st.one_of(st.binary(max_size=64), st.just(b"\xff" * 100_000))
        element = field_strategy(base, name, values)
        numeric = base in INT_RANGES or base in FLOAT_TYPES or base == "bool"
        return _array(element, size, values, primitive=numeric)
    if base in INT_RANGES:
        lo, hi = INT_RANGES[base]
        return st.one_of(st.sampled_from([lo, hi, 0, 1]), st.integers(lo, hi))
    if base in FLOAT_TYPES:
        return _floats(32 if base == "float32" else 64)
    if base == "bool":
        return st.booleans()
    if base == "string":
        if name == "frame_id" or name.endswith("_frame"):
            return st.one_of(st.sampled_from(list(values.frames) + ["", "odomx", "/map"]),
                             _text(values))
        return _text(values)
    if base == "time":
        return _stamp()
    if base == "duration":
        return _duration()
    return message_strategy(message_class(base), values)


def message_class(type_name: str) -> type:
    """The generated class of ``pkg/Type`` (``Header`` is ``std_msgs/Header``)."""
    if type_name == "Header":
        type_name = "std_msgs/Header"
    package, name = type_name.split("/")
    return getattr(import_module(f"{package}.msg"), name)


def message_strategy(cls: type, values: FuzzValues | None = None) -> st.SearchStrategy:
    """Instances of the genpy message class ``cls``, every field drawn (see the module doc)."""
    values = values or FuzzValues()
    fields = {name: field_strategy(t, name, values)
              for name, t in zip(cls.__slots__, cls._slot_types, strict=True)}  # fmt: skip
    return st.fixed_dictionaries(fields).map(lambda kw: cls(**kw))


def draw(strategy: st.SearchStrategy, n: int, seed: int | None = None) -> list:
    """Up to ``n`` examples of ``strategy`` (fewer when it has fewer distinct ones), drawn by
    hypothesis's own engine (``strategy.example()`` is for interactive use only); ``seed``:
    the same examples at every call (default: new ones each time, as a fuzz pass wants)."""
    drawn: list = []

    @settings(max_examples=n, deadline=None, database=None, phases=[Phase.generate],
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(x: Any) -> None:
        drawn.append(x)

    (collect if seed is None else hypothesis.seed(seed)(collect))()
    return drawn
