"""`ConsoleServer`: the page, its assets and a WebSocket, served by aiohttp from a thread of its own.

The simulation runs in the caller's thread and talks to the server through three thread-safe doors:
`publish_state(dict)` (the page's state: phase, HUD, matrix...), `publish_frame(jpeg bytes)` and the
`inputs` queue (what the controlling browser sent, validated, with its arrival time). Each browser gets
the newest state and the newest frame whenever it is ready for them: a slow browser skips frames, it
never slows the simulation or the other browsers.

Safety: bound to 127.0.0.1 by default. On any other host a random token (printed in the URL at start) is
required on every request: by ``?token=`` or the cookie the page sets; without it the answer is 403.
Without a token, requests must name a loopback host (no DNS-rebinding page can reach the console), and a
WebSocket opened from a page of another origin is refused. The first browser to connect controls the
trial; others get a read-only view (what they send is logged and ignored) and the oldest of them takes
over when the controller leaves. A browser leaving never stops the trial.
"""

from __future__ import annotations

import asyncio
import hmac
import ipaddress
import json
import logging
import queue
import secrets
import threading
import time
from dataclasses import dataclass, field
from importlib import resources
from typing import Any
from urllib.parse import urlsplit

from sitrobot.console.messages import InvalidMessage, Message, parse_message
from sitrobot.errors import UsageError

LOG = logging.getLogger("sitrobot.console")
DEFAULT_HOST, DEFAULT_PORT = "127.0.0.1", 8765
ASSET_TYPES = {"console.js": "text/javascript", "console.css": "text/css"}  # served under /static/
TOKEN_COOKIE = "sitrobot_console"
_WS_MAX_BYTES = 64 * 1024  # longer frames close the socket; shorter bad ones are ignored (messages.py)
_START_TIMEOUT_S = 10.0
_LOOPBACK_NAMES = {"localhost", "localhost.", "ip6-localhost"}


def is_loopback(host: str) -> bool:
    """Whether `host` names this machine only (127.0.0.0/8, ::1, localhost)."""
    name = host.strip("[]").lower()
    if name in _LOOPBACK_NAMES:
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return False


@dataclass(frozen=True)
class Input:
    """A message from a browser: valid, from the controlling one (or a "connect"/"disconnect" event).

    wall_s: `time.monotonic()` when it arrived [s]. client: the browser's number (1, 2, ... per server).
    """

    message: Message
    wall_s: float
    client: int


@dataclass
class _Client:
    number: int
    ws: Any  # aiohttp.web.WebSocketResponse
    wake: asyncio.Event
    outbox: list[str] = field(default_factory=list)
    state_seq: int = -1
    frame_seq: int = -1
    frames_sent: int = 0


class ConsoleServer:
    """The console's web server; start() it, publish to it, read `inputs`, stop() it.

    host, port: where to listen (port 0: a free port, see `port` after start). token: required on every
    request; default a fresh random one unless `host` is a loopback address (then none).
    """

    def __init__(self, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, token: str | None = None):
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise UsageError(f"--port must be a whole number in 0..65535, got {port!r}")
        if not host or any(c.isspace() for c in host):
            raise UsageError(f"--host must name an address to listen on, got {host!r}")
        self.host = host
        self.port = port
        if token is None and not is_loopback(host):
            token = secrets.token_urlsafe(18)
        self.token = token
        self.inputs: queue.Queue[Input] = queue.Queue()
        self.ignored: list[str] = []  # why each ignored message was ignored (also logged)
        self._lock = threading.Lock()
        self._state_text = json.dumps({"type": "state", "phase": "waiting"})
        self._state_seq = 0
        self._frame: bytes | None = None
        self._frame_seq = 0
        self._clients: dict[int, _Client] = {}
        self._controller: int | None = None
        self._numbers = 0
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._runner: Any = None
        self._error: BaseException | None = None
        self._assets: dict[str, bytes] = {}
        self._frames_gone = 0  # frames sent to browsers that have left

    # -- lifecycle -------------------------------------------------------------------------------
    def start(self) -> ConsoleServer:
        """Listen (in a daemon thread); UsageError naming the address if that fails."""
        folder = resources.files("sitrobot.console") / "assets"
        self._assets = {name: (folder / name).read_bytes() for name in ("index.html", *ASSET_TYPES)}
        ready = threading.Event()
        self._thread = threading.Thread(target=self._run, args=(ready,), name="sitrobot-console", daemon=True)
        self._thread.start()
        if not ready.wait(_START_TIMEOUT_S):
            raise UsageError(f"the console server did not start on {self.host}:{self.port} in time")
        if self._error is not None:
            error = self._error
            reason = getattr(error, "strerror", None) or str(error)
            raise UsageError(f"cannot serve the console on {self.host}:{self.port}: {reason}")
        return self

    def _run(self, ready: threading.Event) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        self._loop = loop
        try:
            loop.run_until_complete(self._serve())
        except (OSError, ValueError) as error:  # address in use, unknown host...
            self._error = error
            ready.set()
            loop.close()
            return
        ready.set()
        try:
            loop.run_forever()
        finally:
            loop.close()

    async def _serve(self) -> None:
        from aiohttp import web

        app = web.Application(middlewares=[self._guard])
        app.router.add_get("/", self._index)
        app.router.add_get("/static/{name}", self._asset)
        app.router.add_get("/ws", self._websocket)
        # access_log=None: a request log on stderr would bury the one line that prints the URL
        self._runner = web.AppRunner(app, access_log=None, handle_signals=False)
        await self._runner.setup()
        site = web.TCPSite(self._runner, self.host, self.port, reuse_address=True)
        try:
            await site.start()
        except BaseException:
            await self._runner.cleanup()
            raise
        self.port = int(self._runner.addresses[0][1])

    def stop(self) -> None:
        """Close every browser's connection and stop listening (idempotent)."""
        loop, thread = self._loop, self._thread
        if loop is None or thread is None or not thread.is_alive():
            return
        try:
            asyncio.run_coroutine_threadsafe(self._shutdown(), loop).result(_START_TIMEOUT_S)
        except Exception as error:  # noqa: BLE001 - stopping must not hide the run's own result
            LOG.warning("console: unclean shutdown: %s", error)
        loop.call_soon_threadsafe(loop.stop)
        thread.join(_START_TIMEOUT_S)
        self._thread = None

    async def _shutdown(self) -> None:
        from aiohttp import WSCloseCode

        for client in list(self._clients.values()):
            await client.ws.close(code=WSCloseCode.GOING_AWAY, message=b"the console stopped")
        await self._runner.cleanup()

    def __enter__(self) -> ConsoleServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @property
    def url(self) -> str:
        """The page's address (with the token when one is needed)."""
        host = f"[{self.host}]" if ":" in self.host else self.host
        suffix = f"?token={self.token}" if self.token else ""
        return f"http://{host}:{self.port}/{suffix}"

    # -- publishing (any thread) -----------------------------------------------------------------
    def publish_state(self, state: dict[str, Any]) -> None:
        """Send `state` (JSON-ready; "type": "state" is added) to every browser."""
        text = json.dumps({**state, "type": "state"})
        with self._lock:
            self._state_text = text
            self._state_seq += 1
        self._wake()

    def publish_frame(self, jpeg: bytes) -> None:
        """Send a frame (JPEG bytes) to every browser; one that is still busy gets only the newest."""
        with self._lock:
            self._frame = jpeg
            self._frame_seq += 1
        self._wake()

    def _wake(self) -> None:
        loop = self._loop
        if loop is not None and not loop.is_closed():
            try:
                loop.call_soon_threadsafe(self._wake_all)
            except RuntimeError:  # the loop closed between the check and the call
                pass

    def _wake_all(self) -> None:
        for client in self._clients.values():
            client.wake.set()

    @property
    def clients(self) -> int:
        """Browsers connected now."""
        return len(self._clients)

    @property
    def frames_sent(self) -> int:
        """Frames handed to browsers' sockets so far (all browsers)."""
        return sum(client.frames_sent for client in self._clients.values()) + self._frames_gone

    # -- HTTP ------------------------------------------------------------------------------------
    def _authorised(self, request) -> bool:
        if self.token is None:
            host = urlsplit(f"//{request.host}").hostname or ""
            return is_loopback(host)  # no token: only a page that asked for this machine by name
        given = request.query.get("token") or request.cookies.get(TOKEN_COOKIE) or ""
        return hmac.compare_digest(given.encode(), self.token.encode())

    async def _guard_response(self, request, handler):
        from aiohttp import web

        if not self._authorised(request):
            LOG.warning("console: refused %s %s from %s (no valid token)", request.method, request.path,
                        request.remote)
            return web.Response(status=403, text="403 Forbidden: this console needs the token it printed "
                                "when it started; open the address it printed, with ?token=...\n")
        response = await handler(request)
        response.headers.setdefault("Cache-Control", "no-store")
        response.headers["X-Content-Type-Options"] = "nosniff"
        response.headers["Referrer-Policy"] = "no-referrer"
        response.headers["Content-Security-Policy"] = (
            "default-src 'self'; img-src 'self' blob:; connect-src 'self' "
            f"ws://{request.host}; frame-ancestors 'none'"
        )
        return response

    @property
    def _guard(self):
        from aiohttp import web

        @web.middleware
        async def guard(request, handler):
            return await self._guard_response(request, handler)

        return guard

    async def _index(self, request):
        from aiohttp import web

        response = web.Response(body=self._assets["index.html"], content_type="text/html", charset="utf-8")
        if self.token is not None:
            response.set_cookie(TOKEN_COOKIE, self.token, httponly=True, samesite="Strict", path="/")
        return response

    async def _asset(self, request):
        from aiohttp import web

        name = request.match_info["name"]
        if name not in ASSET_TYPES:
            raise web.HTTPNotFound()
        return web.Response(body=self._assets[name], content_type=ASSET_TYPES[name], charset="utf-8")

    # -- WebSocket -------------------------------------------------------------------------------
    def _same_origin(self, request) -> bool:
        """A browser's WebSocket must come from this console's own page (non-browser clients send no
        Origin and rely on the token)."""
        origin = request.headers.get("Origin")
        return origin is None or urlsplit(origin).netloc == request.host

    async def _websocket(self, request):
        from aiohttp import WSMsgType, web

        if not self._same_origin(request):
            LOG.warning("console: refused a WebSocket from origin %s", request.headers.get("Origin"))
            raise web.HTTPForbidden(text="403 Forbidden: WebSocket from another origin\n")
        ws = web.WebSocketResponse(heartbeat=20.0, max_msg_size=_WS_MAX_BYTES)
        await ws.prepare(request)
        self._numbers += 1
        client = _Client(self._numbers, ws, asyncio.Event())
        self._clients[client.number] = client
        if self._controller is None:
            self._controller = client.number
        self._hello(client)
        self._event("connect", client)
        sender = asyncio.ensure_future(self._send_loop(client))
        try:
            async for message in ws:
                if message.type == WSMsgType.TEXT:
                    self._receive(client, message.data)
                elif message.type == WSMsgType.BINARY:
                    self._ignore(client, "binary messages are not accepted")
                elif message.type == WSMsgType.ERROR:
                    break
        finally:
            sender.cancel()
            self._frames_gone += client.frames_sent
            del self._clients[client.number]
            self._event("disconnect", client)
            if self._controller == client.number:
                self._controller = min(self._clients, default=None)  # the oldest viewer takes over
                if self._controller is not None:
                    self._hello(self._clients[self._controller])
        return ws

    def _role(self, client: _Client) -> str:
        return "control" if self._controller == client.number else "view"

    def _hello(self, client: _Client) -> None:
        hello = {"type": "hello", "role": self._role(client), "client": client.number}
        client.outbox.append(json.dumps(hello))
        client.wake.set()

    def _event(self, kind: str, client: _Client) -> None:
        fields = {"client": client.number, "role": self._role(client), "browsers": len(self._clients)}
        self.inputs.put(Input(Message(kind, fields), time.monotonic(), client.number))

    def _ignore(self, client: _Client, reason: str) -> None:
        LOG.warning("console: ignored a message from browser %d: %s", client.number, reason)
        self.ignored.append(reason)
        client.outbox.append(json.dumps({"type": "ignored", "reason": reason}))
        client.wake.set()

    def _receive(self, client: _Client, data: str) -> None:
        arrived = time.monotonic()
        try:
            message = parse_message(data)
        except InvalidMessage as error:
            self._ignore(client, str(error))
            return
        if self._controller != client.number:
            self._ignore(client, f"{message.type}: this browser has a read-only view (another one controls)")
            return
        self.inputs.put(Input(message, arrived, client.number))

    async def _send_loop(self, client: _Client) -> None:
        ws = client.ws
        try:
            while not ws.closed:
                await client.wake.wait()
                client.wake.clear()
                while client.outbox:
                    await ws.send_str(client.outbox.pop(0))
                with self._lock:
                    state_seq, state = self._state_seq, self._state_text
                    frame_seq, frame = self._frame_seq, self._frame
                if state_seq != client.state_seq:
                    client.state_seq = state_seq
                    await ws.send_str(state)
                if frame is not None and frame_seq != client.frame_seq:
                    client.frame_seq = frame_seq
                    await ws.send_bytes(frame)
                    client.frames_sent += 1
        except (ConnectionError, RuntimeError) as error:  # the browser went away mid-send
            LOG.info("console: browser %d: %s", client.number, error)
