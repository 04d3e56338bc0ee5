"""The monitor's HTTP server: the page, token-checked JSON endpoints, server-sent events and
overrides.

Python's own ``http.server`` (one thread per connection) is enough for a handful of viewers and
needs no dependency; the live channel is server-sent events (the browser's ``EventSource``
reconnects by itself, every ``retry`` ms, after the stack restarts).

Endpoints (every one but the page, its files and /api/health needs the token):
    GET  /                       the page (web/index.html); /static/<file> its script and style
    GET  /api/state              {"version", "server_id", "sections": {map, scene, planner,
                                 conversation, overrides, ownership, autonomy, gaze_plan,
                                 perception}}
    GET  /api/<section>          one section
    GET  /api/health             {"ok": true, "server_id", "version"} (no token: a liveness probe)
    GET  /api/events             text/event-stream: "snapshot" (the whole state) at connection,
                                 then "update" {"version", "server_id", "sections": changed only};
                                 at most ``max_event_streams`` at once (503 beyond)
    POST /api/override/<name>    JSON body; answers the outcome {"ok", "message", ...}
                                 with 200, or 400/404/409 (refused, nothing changed), 502 (the
                                 manager failed), 503 (no manager)

The token: header ``X-Monitor-Token: TOKEN`` (or ``Authorization: Bearer TOKEN``) on every
request; ``GET /api/events?token=TOKEN`` as well, because a browser's EventSource cannot send
headers (the query string is never logged here, and ``Referrer-Policy: no-referrer`` keeps it
from other sites). A missing or wrong token is answered 401 and nothing is read or changed.

Every request's ``Host`` header must name this server, ``127.0.0.1:PORT``, ``localhost:PORT``,
the bound ``host:PORT`` or one of ``allowed_hosts``; any other is answered 403 (a page of
another site that rebinds its DNS name to 127.0.0.1 cannot read or drive the monitor).

Every answer carries a Content-Security-Policy that allows scripts from this server only, so a
string from a message can never run as code even if it reached the page as markup.
"""

from __future__ import annotations

import errno
import hmac
import json
import mimetypes
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import parse_qs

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


def token_ok(expected: str, headers: Any, query_token: str = "") -> bool:
    """True when the request carries ``expected`` (constant-time comparison): header
    ``X-Monitor-Token``, ``Authorization: Bearer``, or else ``query_token`` (``?token=``)."""
    given = headers.get("X-Monitor-Token", "")
    auth = headers.get("Authorization", "")
    if not given and auth.startswith("Bearer "):
        given = auth[len("Bearer ") :]
    if not given:
        given = query_token
    return bool(expected) and hmac.compare_digest(given.strip().encode(), expected.encode())


def allowed_hosts(host: str, port: int, extra: tuple[str, ...] = ()) -> frozenset[str]:
    """The ``Host`` header values this server answers (lower case): loopback names and the
    bound address with the port, and ``extra`` as given (``name`` or ``name:port``)."""
    names = {"127.0.0.1", "localhost", host}
    if ":" in host:  # an IPv6 address is written in brackets in a Host header
        names.add(f"[{host}]")
    out = {f"{n}:{port}" for n in names if n not in ("0.0.0.0", "::")}
    for e in extra:
        out.add(e.lower() if ":" in e else f"{e.lower()}:{port}")
    return frozenset(out)


def bind_http(
    host: str, port: int, handler: type[BaseHTTPRequestHandler], fallback: bool
) -> tuple[ThreadingHTTPServer, bool]:
    """An HTTP server bound to ``host:port``; when that port is taken and ``fallback`` is set,
    bound to a free port instead. Returns (server, True if it fell back).

    Raises OSError when binding fails otherwise (or the port is taken and ``fallback`` is off).

    Example:
        >>> httpd, moved = bind_http("127.0.0.1", 0, BaseHTTPRequestHandler, fallback=True)
        >>> httpd.server_address[1] > 0, moved
        (True, False)
        >>> httpd.server_close()
    """
    try:
        return ThreadingHTTPServer((host, port), handler), False
    except OSError as err:
        if not (fallback and port != 0 and err.errno == errno.EADDRINUSE):
            raise
    return ThreadingHTTPServer((host, 0), handler), True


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
        self._httpd, self.port_was_taken = bind_http(
            config.host, config.port, self._handler_class(), config.port_fallback
        )
        self._httpd.daemon_threads = True
        self._thread: threading.Thread | None = None
        self._hosts = allowed_hosts(config.host, self.port, config.allowed_hosts)
        self._streams = 0
        self._streams_lock = threading.Lock()

    @property
    def port(self) -> int:
        """The bound port: ``config.port``, or a free one (port 0, or ``port_was_taken``)."""
        return self._httpd.server_address[1]

    @property
    def url(self) -> str:
        """The page's address, without the token."""
        host = self.config.host if self.config.host not in ("0.0.0.0", "::") else "127.0.0.1"
        if ":" in host:
            host = f"[{host}]"
        return f"http://{host}:{self.port}/"

    @property
    def login_url(self) -> str:
        """The page's address with the token in its fragment (the page reads it, stores it for
        the tab and removes it from the address bar; a fragment is never sent to a server).
        For the terminal only: never log it where other nodes read (/rosout)."""
        return f"{self.url}#token={self.config.token}"

    @property
    def event_streams(self) -> int:
        """How many event streams are open now."""
        with self._streams_lock:
            return self._streams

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
                if server._host_ok(self):
                    server._get(self)

            def do_POST(self) -> None:  # noqa: N802
                if server._host_ok(self):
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

    def _host_ok(self, h: BaseHTTPRequestHandler) -> bool:
        """Answers 403 (and False) unless the Host header names this server."""
        host = (h.headers.get("Host") or "").strip().lower()
        if host in self._hosts:
            return True
        h.close_connection = True
        self._error(
            h,
            403,
            f"Host {host!r} is not this monitor's address; open "
            f"http://127.0.0.1:{self.port}/ (or add the name to the allowed_hosts parameter)",
        )
        return False

    def _authorised(self, h: BaseHTTPRequestHandler, query: str = "") -> bool:
        """Answers 401 (and False) unless the request carries the token."""
        from_query = parse_qs(query).get("token", [""])[0] if query else ""
        if token_ok(self.config.token, h.headers, from_query):
            return True
        self._error(
            h,
            401,
            "the monitor needs its token (printed on the terminal of the monitor's launch, "
            "or set by SPRING_MONITOR_TOKEN / monitor.launch token:=...)",
        )
        return False

    def _get(self, h: BaseHTTPRequestHandler) -> None:
        path, _, query = h.path.split("#", 1)[0].partition("?")
        if path in ("/", "/index.html"):
            return self._static(h, "index.html")
        if path.startswith("/static/"):
            return self._static(h, path[len("/static/") :])
        if path == "/api/health":
            return self._json(
                h,
                200,
                {"ok": True, "server_id": self.state.server_id, "version": self.state.version},
            )
        # the query's token is for EventSource only: JSON reads send the header
        if path.startswith("/api/") and not self._authorised(
            h, query if path == "/api/events" else ""
        ):
            return None
        if path == "/api/events":
            return self._events(h)
        if path == "/api/state":
            return self._json(h, 200, self.state.snapshot())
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
        if not self._authorised(h):
            return None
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
        """Server-sent events until the client leaves or the server stops; 503 when
        ``max_event_streams`` are open already."""
        with self._streams_lock:
            full = self._streams >= self.config.max_event_streams
            if not full:
                self._streams += 1
        if full:
            h.close_connection = True
            return self._error(
                h,
                503,
                f"{self.config.max_event_streams} event streams are open already "
                "(max_event_streams); close a monitor tab",
            )
        try:
            self._stream(h)
        finally:
            with self._streams_lock:
                self._streams -= 1

    def _stream(self, h: BaseHTTPRequestHandler) -> None:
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
