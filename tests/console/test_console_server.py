"""The console's server without a simulation: assets, the token, one controller, validation, frames."""

from __future__ import annotations

import json
import queue
import urllib.error
import urllib.request

import pytest

from sitrobot.console.client import ConsoleClient
from sitrobot.console.server import ConsoleServer, is_loopback
from sitrobot.errors import UsageError


def fetch(url: str, headers: dict[str, str] | None = None) -> tuple[int, bytes, dict[str, str]]:
    request = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=10) as response:  # noqa: S310 - a local test server
            return response.status, response.read(), dict(response.headers)
    except urllib.error.HTTPError as error:
        return error.code, error.read(), dict(error.headers)


def inputs(server: ConsoleServer) -> list:
    items = []
    while True:
        try:
            items.append(server.inputs.get(timeout=0.3))
        except queue.Empty:
            return items


@pytest.fixture
def server():
    with ConsoleServer(port=0) as running:
        yield running


def test_the_page_and_its_assets_come_from_the_package(server):
    status, body, headers = fetch(server.url)
    assert status == 200 and b"<title>sitrobot operator console</title>" in body
    assert "default-src 'self'" in headers["Content-Security-Policy"]
    assert b'src="static/console.js"' in body and b'href="static/console.css"' in body
    assert b"http" not in body.lower().replace(b"http-equiv", b"")
    for name, kind in (("console.js", "text/javascript"), ("console.css", "text/css")):
        status, asset, headers = fetch(server.url + f"static/{name}")
        assert status == 200 and headers["Content-Type"].startswith(kind) and len(asset) > 1000
        assert b"http://" not in asset and b"https://" not in asset  # nothing from a CDN
    assert fetch(server.url + "static/../server.py")[0] == 404
    assert fetch(server.url + "static/index.html")[0] == 404


def test_without_a_token_only_loopback_host_names_are_served(server):
    assert server.token is None and server.url.startswith("http://127.0.0.1:")
    status, body, _ = fetch(server.url, {"Host": f"attacker.example:{server.port}"})
    assert status == 403 and b"token" in body


def test_another_host_needs_the_printed_token():
    with ConsoleServer(host="0.0.0.0", port=0) as server:
        assert server.token and len(server.token) >= 20 and f"?token={server.token}" in server.url
        local = f"http://127.0.0.1:{server.port}/"
        assert fetch(local)[0] == 403
        assert fetch(local + "?token=wrong")[0] == 403
        assert fetch(local + "static/console.js")[0] == 403
        status, _, headers = fetch(local + f"?token={server.token}")
        assert status == 200 and "HttpOnly" in headers["Set-Cookie"]
        cookie = {"Cookie": f"sitrobot_console={server.token}"}
        assert fetch(local + "static/console.js", cookie)[0] == 200
        refused = ConsoleClient(local).start()
        refused.closed.wait(5)
        assert refused.status == 403
        allowed = ConsoleClient(local + f"?token={server.token}").start()
        assert allowed.wait_for(lambda c: c.role == "control")
        allowed.close()


def test_a_websocket_from_another_origin_is_refused(server):
    client = ConsoleClient(server.url, headers={"Origin": "http://attacker.example"}).start()
    client.closed.wait(5)
    assert client.status == 403


def test_one_browser_controls_the_others_watch_and_take_over_when_it_leaves(server):
    first = ConsoleClient(server.url).start()
    assert first.wait_for(lambda c: c.role == "control")
    second = ConsoleClient(server.url).start()
    assert second.wait_for(lambda c: c.role == "view")
    second.send({"type": "decide", "action": "cleanup"})
    assert second.wait_for(lambda c: c.ignored)
    assert "read-only" in second.ignored[0]
    first.send({"type": "decide", "action": "rescue"})
    got = inputs(server)
    decisions = [i.message.to_dict() for i in got if i.message.type == "decide"]
    assert decisions == [{"type": "decide", "action": "rescue"}]  # only the controller's
    assert [i.message.get("role") for i in got if i.message.type == "connect"] == ["control", "view"]
    first.close()
    assert second.wait_for(lambda c: c.role == "control")
    second.send({"type": "decide", "action": "cleanup"})
    got = inputs(server)
    assert [i.message.type for i in got] == ["disconnect", "decide"]
    second.close()


def test_a_malformed_message_is_ignored_and_the_connection_goes_on(server, caplog):
    client = ConsoleClient(server.url).start()
    assert client.wait_for(lambda c: c.role == "control")
    inputs(server)
    too_fast = {"type": "drive", "linear": 5, "angular": 0}
    for bad in ("{nope", json.dumps({"type": "explode"}), json.dumps(too_fast)):
        client.send(bad)
    client.send({"type": "camera", "camera": "follow"})
    got = inputs(server)
    assert [i.message.to_dict() for i in got] == [{"type": "camera", "camera": "follow"}]
    assert client.wait_for(lambda c: len(c.ignored) == 3)
    assert "not JSON" in client.ignored[0] and "unknown type 'explode'" in client.ignored[1]
    assert len(server.ignored) == 3 and "ignored a message" in caplog.text
    client.close()


def test_frames_and_state_reach_every_browser_newest_first(server):
    clients = [ConsoleClient(server.url).start() for _ in range(2)]
    for client in clients:
        assert client.wait_for(lambda c: c.role is not None)
    server.publish_state({"phase": "decide", "trial": "t"})
    for k in range(5):
        server.publish_frame(bytes([k]) * 100)
    for client in clients:
        assert client.wait_for(lambda c: c.state.get("phase") == "decide")
        assert client.wait_for(lambda c: hash(bytes([4]) * 100) in c.distinct)  # the newest always arrives
        client.close()
    assert server.frames_sent >= 2


def test_bad_addresses_are_refused_in_one_line():
    with pytest.raises(UsageError, match="--port must be a whole number in 0..65535"):
        ConsoleServer(port=70000)
    with ConsoleServer(port=0) as taken:
        with pytest.raises(UsageError, match=f"cannot serve the console on 127.0.0.1:{taken.port}"):
            ConsoleServer(port=taken.port).start()


@pytest.mark.parametrize(("host", "loopback"), [
    ("127.0.0.1", True), ("::1", True), ("localhost", True), ("127.0.0.2", True),
    ("0.0.0.0", False), ("192.168.1.4", False), ("example.org", False),
])
def test_loopback_hosts(host, loopback):
    assert is_loopback(host) is loopback
