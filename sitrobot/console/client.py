"""`ConsoleClient`: a program at the console's WebSocket, in a thread of its own (aiohttp's client).

What a browser does, minus the page: it counts the frames it receives (and when), keeps the newest
state, and sends messages; `answer` makes it reply to the questions the console asks (the decision, the
page between trials) by itself. `sitrobot bench console` measures the stream with it, and the tests
use it where no browser is needed.
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
from typing import Any


class ConsoleClient:
    """Connects to `url` (the console's page address, token included) and listens until `close()`.

    answer: {"decide": "rescue", "next": True}: what to send, unasked, when the state's phase asks for
    it ("decide": the action; "next": start each next trial). headers: extra request headers.
    """

    def __init__(self, url: str, answer: dict[str, Any] | None = None, headers: dict[str, str] | None = None):
        base, _, query = url.partition("?")
        self.ws_url = base.replace("http://", "ws://", 1).rstrip("/") + "/ws" + (f"?{query}" if query else "")
        self.answer = dict(answer or {})
        self.headers = dict(headers or {})
        self.frames = 0
        self.frame_times: list[float] = []  # time.monotonic() of each frame's arrival [s]
        self.frame_bytes = 0
        self.distinct: set[int] = set()
        self.state: dict[str, Any] = {}
        self.role: str | None = None
        self.ignored: list[str] = []
        self.titles: list[str] = []  # the page's overlay titles, in the order shown
        self.status: int | None = None  # the HTTP status if the handshake was refused
        self.closed = threading.Event()
        self._ready = threading.Event()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._ws: Any = None
        self._answered: set[tuple[str, str]] = set()
        self._thread = threading.Thread(target=self._run, name="sitrobot-console-client", daemon=True)

    def start(self, timeout_s: float = 10.0) -> ConsoleClient:
        self._thread.start()
        self._ready.wait(timeout_s)
        return self

    def _run(self) -> None:
        loop = asyncio.new_event_loop()
        self._loop = loop
        try:
            loop.run_until_complete(self._main())
        finally:
            loop.close()
            self._ready.set()
            self.closed.set()

    async def _main(self) -> None:
        import aiohttp

        async with aiohttp.ClientSession(headers=self.headers) as session:
            try:
                async with session.ws_connect(self.ws_url, max_msg_size=0) as ws:
                    self._ws = ws
                    self._ready.set()
                    async for message in ws:
                        if message.type == aiohttp.WSMsgType.BINARY:
                            self.frames += 1
                            self.frame_times.append(time.monotonic())
                            self.frame_bytes += len(message.data)
                            self.distinct.add(hash(message.data))
                        elif message.type == aiohttp.WSMsgType.TEXT:
                            await self._on_text(ws, json.loads(message.data))
            except aiohttp.WSServerHandshakeError as error:
                self.status = error.status
            except (aiohttp.ClientError, OSError):
                pass

    async def _on_text(self, ws: Any, message: dict[str, Any]) -> None:
        kind = message.get("type")
        if kind == "hello":
            self.role = message.get("role")
        elif kind == "ignored":
            self.ignored.append(message.get("reason", ""))
        elif kind == "state":
            self.state = message
            phase = message.get("phase", "")
            trial = str(message.get("trial", ""))
            if phase == "decide" and "decide" in self.answer and (trial, phase) not in self._answered:
                self._answered.add((trial, phase))
                await ws.send_str(json.dumps({"type": "decide", "action": self.answer["decide"]}))
            overlay = message.get("overlay") or {}
            if overlay.get("title") and (not self.titles or self.titles[-1] != overlay["title"]):
                self.titles.append(overlay["title"])
            if phase == "between" and self.answer.get("next") and overlay.get("button") \
                    and (trial, phase) not in self._answered:
                self._answered.add((trial, phase))
                await ws.send_str(json.dumps({"type": "next"}))

    def send(self, message: dict[str, Any] | str) -> None:
        """Send a message (a dict as JSON, a str as it is) from any thread."""
        text = message if isinstance(message, str) else json.dumps(message)
        if self._loop is None or self._ws is None:
            raise RuntimeError("the client is not connected")
        asyncio.run_coroutine_threadsafe(self._ws.send_str(text), self._loop).result(5.0)

    def close(self) -> None:
        if self._loop is not None and self._ws is not None and not self.closed.is_set():
            closing = self._ws.close()
            try:
                asyncio.run_coroutine_threadsafe(closing, self._loop).result(5.0)
            except Exception:  # noqa: BLE001 - already gone
                if not self._loop.is_running():
                    closing.close()  # the loop ended before it ran: nothing will await it
        self._thread.join(5.0)

    def wait_for(self, predicate, timeout_s: float = 10.0) -> bool:
        """Poll `predicate(self)` until it holds (True) or `timeout_s` passes (False)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if predicate(self):
                return True
            time.sleep(0.02)
        return bool(predicate(self))

    def rate(self, start_s: float | None = None, end_s: float | None = None) -> float:
        """Frames per second received between `start_s` and `end_s` (monotonic; default all)."""
        low = -float("inf") if start_s is None else start_s
        high = float("inf") if end_s is None else end_s
        times = [t for t in self.frame_times if low <= t <= high]
        if len(times) < 2:
            return 0.0
        return (len(times) - 1) / (times[-1] - times[0])
