"""What a browser may send the console: valid messages parse, everything else is refused with a reason."""

from __future__ import annotations

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sitrobot.console.messages import FIELDS, MAX_MESSAGE_BYTES, InvalidMessage, parse_message


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ('{"type": "decide", "action": "rescue"}', {"type": "decide", "action": "rescue"}),
        ('{"type": "camera", "camera": "follow"}', {"type": "camera", "camera": "follow"}),
        ('{"type": "drive", "linear": 1, "angular": -0.5}',
         {"type": "drive", "linear": 1.0, "angular": -0.5}),
        ('{"type": "grasp"}', {"type": "grasp"}),
        ('{"type": "next"}', {"type": "next"}),
    ],
)
def test_valid_messages_parse(text, expected):
    assert parse_message(text).to_dict() == expected


@pytest.mark.parametrize(
    ("data", "reason"),
    [
        ("not json", "not JSON"),
        ("[1, 2]", "not a JSON object"),
        ('{"type": "launch"}', "unknown type 'launch'"),
        ('{"action": "rescue"}', "unknown type None"),
        ('{"type": "decide"}', "missing field 'action'"),
        ('{"type": "decide", "action": "flee"}', "action must be one of cleanup, rescue"),
        ('{"type": "decide", "action": "rescue", "why": 1}', "unknown fields 'why'"),
        ('{"type": "drive", "linear": 2, "angular": 0}', "linear must be a number in [-1, 1]"),
        ('{"type": "drive", "linear": true, "angular": 0}', "linear must be a number in [-1, 1]"),
        ('{"type": "drive", "linear": NaN, "angular": 0}', "linear must be a number in [-1, 1]"),
        ('{"type": "camera", "camera": ["overhead"]}', "camera must be one of overhead, follow"),
        (b"\x00\x01", "binary messages are not accepted"),
        ('{"type": "next", "pad": "' + "x" * MAX_MESSAGE_BYTES + '"}', "longer than"),
    ],
)
def test_malformed_messages_are_refused_with_a_reason(data, reason):
    with pytest.raises(InvalidMessage) as caught:
        parse_message(data)
    assert reason in str(caught.value)


@given(st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.text(max_size=8),
                    lambda children: st.lists(children, max_size=3)
                    | st.dictionaries(st.sampled_from(["type", "action", "camera", "linear", "angular", "x"])
                                      | st.text(max_size=4), children, max_size=4),
                    max_leaves=8))
def test_any_json_value_either_parses_to_a_known_type_or_is_refused(value):
    text = json.dumps(value)
    try:
        message = parse_message(text)
    except InvalidMessage:
        return
    assert message.type in FIELDS and set(message.fields) == set(FIELDS[message.type])
