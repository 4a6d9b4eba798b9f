"""The push benchmark's harness: a real one-robot push, judged by where the prop lies."""

from sitrobot.bench.push import push_benchmark


def test_a_drum_pushed_in_counts_as_delivered():
    result = push_benchmark("hazard_light", [11])
    assert result["trials"] == 1 and result["delivered"] == 1 and result["behaviour_success"] == 1
    assert result["warnings"] == 0 and result["failures"] == []
