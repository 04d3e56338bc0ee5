"""The monitor's HTTP server: the page, JSON endpoints, server-sent events, token-checked overrides.

Python's own ``http.server`` (one thread per connection) is enough for a handful of viewers and
needs no dependency; the live channel is server-sent events (the browser's ``EventSource``
reconnects by itself, every ``retry`` ms, after the stack restarts).

Endpoints:
    GET  /                       the page (web/index.html); /static/<file> its script and style
    GET  /api/state              {"version", "server_id", "sections": {map, scene, planner,
                                 conversation, overrides}}
    GET  /api/<section>          one section
    GET  /api/health             {"ok": true, "server_id", "version"}
    GET  /api/events             text/event-stream: "snapshot" (the whole state) at connection,
                                 then "update" {"version", "server_id", "sections": changed only}
    POST /api/override/<name>    JSON body; header "X-Monitor-Token: TOKEN" (or "Authorization:
                                 Bearer TOKEN"); answers the outcome {"ok", "message", ...}
                                 with 200, or 400/404/409 (refused, nothing changed), 401 (no or
                                 wrong token), 502 (the manager failed), 503 (no manager)

Every answer carries a Content-Security-Policy that allows scripts from this server only, so a
string from a message can never run as code even if it reached the page as markup.
"""

from __future__ import annotations

import hmac
import json
import mimetypes
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.overrides import Overrides
from interaction_manager.monitor.state import SECTIONS, MonitorState

_MAX_BODY = 64 * 1024
_SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; object-src 'none'; "
    "base-uri 'none'; frame-ancestors 'none'",
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-store",
    "Referrer-Policy": "no-referrer",
}


def token_ok(expected: str, headers: Any) -> bool:
    """True when the request carries ``expected`` (constant-time comparison)."""
    given = headers.get("X-Monitor-Token", "")
    auth = headers.get("Authorization", "")
    if not given and auth.startswith("Bearer "):
        given = auth[len("Bearer ") :]
    return bool(expected) and hmac.compare_digest(given.strip().encode(), expected.encode())


class MonitorServer:
    """Serves ``state`` and ``overrides`` on ``config.host:config.port`` from a thread.

    Args:
        config: host, port, token (must be set: the caller makes a random one if empty).
        state: the model the page shows.
        overrides: validated override requests.
        web_root: folder with index.html, monitor.js, monitor.css.
        log: a callable(str) for one line per notable event (default: nothing).
    """

    def __init__(
        self,
        config: MonitorConfig,
        state: MonitorState,
        overrides: Overrides,
        web_root: str | Path,
        log: Callable[[str], None] | None = None,
    ) -> None:
        if not config.token:
            raise ValueError("MonitorServer: config.token is empty (make one first)")
        self.config = config
        self.state = state
        self.overrides = overrides
        self.web_root = Path(web_root).resolve()
        if not (self.web_root / "index.html").is_file():
            raise ValueError(f"MonitorServer: no index.html in {self.web_root}")
        self.log = log or (lambda _line: None)
        self._stopping = threading.Event()
        self._httpd = ThreadingHTTPServer((config.host, config.port), self._handler_class())
        self._httpd.daemon_threads = True
        self._thread: threading.Thread | None = None

    @property
    def port(self) -> int:
        return self._httpd.server_address[1]

    @property
    def url(self) -> str:
        host = self.config.host if self.config.host not in ("0.0.0.0", "::") else "127.0.0.1"
        return f"http://{host}:{self.port}/"

    def start(self) -> MonitorServer:
        self._thread = threading.Thread(
            target=self._httpd.serve_forever,
            name="monitor-http",
            kwargs={"poll_interval": 0.2},
            daemon=True,
        )
        self._thread.start()
        return self

    def stop(self) -> None:
        """Ends the event streams and the server; returns when the port is closed."""
        self._stopping.set()
        self.state.close()
        self._httpd.shutdown()
        self._httpd.server_close()
        if self._thread:
            self._thread.join(timeout=5.0)

    # ---------------------------------------------------------------------------------------
    def _handler_class(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"
            server_version = "spring-monitor"

            def log_message(self, fmt: str, *args: Any) -> None:  # quiet: no line per request
                pass

            def do_GET(self) -> None:  # noqa: N802 - http.server's naming
                server._get(self)

            def do_POST(self) -> None:  # noqa: N802
                server._post(self)

        return Handler

    def _send(self, h: BaseHTTPRequestHandler, status: int, body: bytes, ctype: str) -> None:
        h.send_response(status)
        h.send_header("Content-Type", ctype)
        h.send_header("Content-Length", str(len(body)))
        for k, v in _SECURITY_HEADERS.items():
            h.send_header(k, v)
        h.end_headers()
        h.wfile.write(body)

    def _json(self, h: BaseHTTPRequestHandler, status: int, value: Any) -> None:
        self._send(h, status, json.dumps(value).encode(), "application/json; charset=utf-8")

    def _error(self, h: BaseHTTPRequestHandler, status: int, message: str) -> None:
        self._json(h, status, {"ok": False, "status": status, "message": message})

    def _get(self, h: BaseHTTPRequestHandler) -> None:
        path = h.path.split("?", 1)[0].split("#", 1)[0]
        if path in ("/", "/index.html"):
            return self._static(h, "index.html")
        if path.startswith("/static/"):
            return self._static(h, path[len("/static/") :])
        if path == "/api/events":
            return self._events(h)
        if path == "/api/state":
            return self._json(h, 200, self.state.snapshot())
        if path == "/api/health":
            return self._json(
                h,
                200,
                {"ok": True, "server_id": self.state.server_id, "version": self.state.version},
            )
        if path.startswith("/api/") and path[5:] in SECTIONS:
            return self._json(h, 200, self.state.get(path[5:]))
        self._error(h, 404, f"no such page or endpoint: {path}")

    def _static(self, h: BaseHTTPRequestHandler, name: str) -> None:
        target = (self.web_root / name).resolve()
        if target.parent != self.web_root or name.startswith(".") or not target.is_file():
            return self._error(h, 404, f"no such file: {name}")
        ctype = mimetypes.guess_type(target.name)[0] or "application/octet-stream"
        if ctype.startswith("text/") or ctype.endswith("javascript"):
            ctype += "; charset=utf-8"
        self._send(h, 200, target.read_bytes(), ctype)

    def _post(self, h: BaseHTTPRequestHandler) -> None:
        path = h.path.split("?", 1)[0]
        if not path.startswith("/api/override/"):
            return self._error(h, 404, f"no such endpoint: POST {path}")
        try:
            length = int(h.headers.get("Content-Length", "0"))
        except ValueError:
            length = -1
        if not 0 <= length <= _MAX_BODY:
            h.close_connection = True
            return self._error(h, 413 if length > _MAX_BODY else 400, "bad Content-Length")
        body = h.rfile.read(length)
        if not token_ok(self.config.token, h.headers):
            return self._error(
                h,
                401,
                "overrides need the token (printed by the monitor at "
                "start, or set by its ~token parameter)",
            )
        try:
            args = json.loads(body.decode("utf-8")) if body.strip() else {}
        except (UnicodeDecodeError, json.JSONDecodeError) as err:
            return self._error(h, 400, f"the body is not JSON: {err}")
        name = path[len("/api/override/") :]
        outcome = self.overrides.execute(name, args)
        self.log(
            f"monitor: override {name} {outcome['args']}: "
            f"{'ok' if outcome['ok'] else 'refused'}: {outcome['message']}"
        )
        self._json(h, outcome["status"], outcome)

    def _events(self, h: BaseHTTPRequestHandler) -> None:
        """Server-sent events until the client leaves or the server stops."""
        h.send_response(200)
        h.send_header("Content-Type", "text/event-stream; charset=utf-8")
        for k, v in _SECURITY_HEADERS.items():
            h.send_header(k, v)
        h.send_header("Connection", "close")
        h.end_headers()
        h.close_connection = True
        period = self.config.push_period_s

        def send(event: str, data: Any) -> None:
            h.wfile.write(f"event: {event}\ndata: {json.dumps(data)}\n\n".encode())
            h.wfile.flush()

        try:
            h.wfile.write(b"retry: 1000\n\n")
            snap = self.state.snapshot()
            send("snapshot", snap)
            sent = snap["version"]
            while not self._stopping.is_set():
                version, changed = self.state.wait_changes(sent, self.config.keepalive_s)
                if self._stopping.is_set():
                    break
                if changed:
                    send(
                        "update",
                        {
                            "version": version,
                            "server_id": self.state.server_id,
                            "sections": changed,
                        },
                    )
                    sent = version
                    time.sleep(period)  # throttle: later changes are sent together
                else:
                    h.wfile.write(b": keepalive\n\n")
                    h.wfile.flush()
        except (BrokenPipeError, ConnectionResetError, OSError):
            return
