"""The messages a browser may send to the console, and their validation.

Every message is a JSON object with a "type" and exactly the fields its type lists below; anything else
(not JSON, not an object, an unknown type, a missing, extra or out-of-range field, a binary frame, more
than MAX_MESSAGE_BYTES) is refused by `parse_message` with a reason, which the server logs before it
ignores the message: a bad message never ends a trial.

    {"type": "camera", "camera": "overhead" | "follow"}
    {"type": "decide", "action": "cleanup" | "rescue"}
    {"type": "drive", "linear": L, "angular": A}     L, A in [-1, 1]: fractions of the top speeds,
                                                      forward and counter-clockwise positive
    {"type": "grasp"} | {"type": "place"} | {"type": "finish"} | {"type": "next"}
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

from sitrobot.tasks.cleanup_rescue.domain import ACTIONS

MAX_MESSAGE_BYTES = 1024  # the largest valid message is ~60 bytes
CAMERAS = ("overhead", "follow")
# type -> {field: validator}; a validator returns the cleaned value or raises ValueError
_STRING_CHOICES = {"camera": CAMERAS, "action": ACTIONS}


def _choice(field_name: str):
    choices = _STRING_CHOICES[field_name]

    def check(value: Any) -> str:
        if not isinstance(value, str) or value not in choices:
            raise ValueError(f"{field_name} must be one of {', '.join(choices)}, got {value!r}")
        return value

    return check


def _fraction(field_name: str):
    def check(value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) \
                or not -1.0 <= value <= 1.0:
            raise ValueError(f"{field_name} must be a number in [-1, 1], got {value!r}")
        return float(value)

    return check


FIELDS: dict[str, dict[str, Any]] = {
    "camera": {"camera": _choice("camera")},
    "decide": {"action": _choice("action")},
    "drive": {"linear": _fraction("linear"), "angular": _fraction("angular")},
    "grasp": {},
    "place": {},
    "finish": {},
    "next": {},
}


class InvalidMessage(ValueError):
    """A message the console ignores; the text says why (it goes to the log)."""


@dataclass(frozen=True)
class Message:
    """A valid message: its type and its cleaned fields."""

    type: str
    fields: dict[str, Any]

    def get(self, name: str) -> Any:
        return self.fields[name]

    def to_dict(self) -> dict[str, Any]:
        return {"type": self.type, **self.fields}


def parse_message(data: str | bytes) -> Message:
    """The `Message` in a WebSocket text frame; InvalidMessage naming what is wrong otherwise."""
    if isinstance(data, bytes | bytearray):
        raise InvalidMessage("binary messages are not accepted")
    if len(data.encode("utf-8", "replace")) > MAX_MESSAGE_BYTES:
        raise InvalidMessage(f"message longer than {MAX_MESSAGE_BYTES} bytes")
    try:
        value = json.loads(data)
    except (json.JSONDecodeError, RecursionError):
        raise InvalidMessage("not JSON") from None
    if not isinstance(value, dict):
        raise InvalidMessage("not a JSON object")
    kind = value.get("type")
    if not isinstance(kind, str) or kind not in FIELDS:
        raise InvalidMessage(f"unknown type {kind!r}; known: {', '.join(FIELDS)}")
    spec = FIELDS[kind]
    extra = sorted(set(value) - set(spec) - {"type"})
    if extra:
        raise InvalidMessage(f"{kind}: unknown fields {', '.join(map(repr, extra))}")
    fields = {}
    for name, check in spec.items():
        if name not in value:
            raise InvalidMessage(f"{kind}: missing field {name!r}")
        try:
            fields[name] = check(value[name])
        except ValueError as error:
            raise InvalidMessage(f"{kind}: {error}") from None
    return Message(kind, fields)
