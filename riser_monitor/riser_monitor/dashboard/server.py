"""The page's HTTP server (stdlib ``http.server``, one thread per connection), ROS-free.

Routes:

===========================  ==================================================================
``GET /``                    the page (``page.html``: one self-contained file, plain SVG/JS;
                             a Content-Security-Policy forbids any request to another origin)
``GET /api/risers``          ``{"risers": [...], "token_required": bool}``
``GET /api/chart?riser=NS``  the riser's Floquet chart and random-heave map (``chart.py``)
``GET /api/state?riser=NS``  one snapshot (``model.RiserView.snapshot``)
``GET /events?riser=NS``     server-sent events: a snapshot on every change, at most one per
                             ``push_period_s``, a comment line every 15 s to keep it open
``POST /api/acknowledge``    JSON ``{"riser", "action": acknowledge|shelve|unshelve,
                             "duration_s", "operator"}`` -> the alarm node's service answer
===========================  ==================================================================

Access: bound to 127.0.0.1 (the default), localhost or ::1 the server answers requests whose
``Host`` is a loopback name (no DNS rebinding) and takes POSTs only as ``application/json``
from its own origin (no cross-site form posts).  Bound to anything else, every request needs the
token (``X-Riser-Token`` header or ``token`` query parameter, compared in constant time);
without it: 403.
"""
from __future__ import annotations

import hmac
import ipaddress
import json
import socket
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

from .model import Dashboard, clean

PAGE = Path(__file__).with_name("page.html")
HEARTBEAT_S = 15.0
ACTIONS = ("acknowledge", "shelve", "unshelve")
_LOOPBACK_NAMES = ("localhost", "127.0.0.1", "::1", "[::1]")


def is_loopback(host: str) -> bool:
    """True for the host's own loopback names: localhost, 127.0.0.1, ::1.  Any other address,
    127.0.0.2 included, counts as "beyond localhost" (the token is required)."""
    try:
        return host == "localhost" or ipaddress.ip_address(host.strip("[]")) in (
            ipaddress.ip_address("127.0.0.1"), ipaddress.ip_address("::1"))
    except ValueError:
        return False


def _host_name(header: str) -> str:
    header = (header or "").strip()
    if header.startswith("["):
        return header[: header.find("]") + 1] if "]" in header else header
    return header.rsplit(":", 1)[0] if header.count(":") == 1 else header


class _IPv6Server(ThreadingHTTPServer):
    """``ThreadingHTTPServer`` on an IPv6 address (the standard one binds IPv4 only)."""

    address_family = socket.AF_INET6


class DashboardServer:
    """Serves ``dashboard`` on (host, port) in a background thread.

    ``act(riser, action, duration_s, operator) -> dict`` carries out an operator action (the
    node calls the alarm node's service); ``chart(riser) -> dict`` gives the riser's charts.
    """

    def __init__(self, dashboard: Dashboard, host: str, port: int, *, token: str, act, chart,
                 push_period_s: float = 0.25):
        self.dashboard = dashboard
        self.token = token
        self.token_required = not is_loopback(host)
        if self.token_required and not token:
            raise ValueError("a token is required when the dashboard is bound beyond localhost")
        self.act = act
        self.chart = chart
        self.push_period_s = float(push_period_s)
        self.page = PAGE.read_bytes()
        self.stopping = threading.Event()
        server_class = _IPv6Server if ":" in host else ThreadingHTTPServer   # "::1": IPv6 loopback
        self.httpd = server_class((host.strip("[]"), int(port)), self._handler_class())
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(target=self.httpd.serve_forever, name="dashboard-http",
                                       daemon=True)

    @property
    def host(self) -> str:
        return self.httpd.server_address[0]

    @property
    def port(self) -> int:
        return int(self.httpd.server_address[1])

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/"

    def start(self) -> DashboardServer:
        self.thread.start()
        return self

    def stop(self) -> None:
        self.stopping.set()
        with self.dashboard.changed:
            self.dashboard.changed.notify_all()
        self.httpd.shutdown()
        self.httpd.server_close()
        self.thread.join(timeout=5.0)

    # ---- request handling -----------------------------------------------------------------
    def _handler_class(self):
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"
            server_version = "riser-dashboard"

            def log_message(self, fmt, *args):        # quiet: the node logs what matters
                pass

            # -- helpers
            def _send(self, status, body: bytes, ctype: str, extra=()):
                self.send_response(status)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.send_header("X-Content-Type-Options", "nosniff")
                for k, v in extra:
                    self.send_header(k, v)
                self.end_headers()
                self.wfile.write(body)

            def _json(self, obj, status=HTTPStatus.OK):
                self._send(status, json.dumps(clean(obj), allow_nan=False).encode(),
                           "application/json")

            def _error(self, status, text):
                self._json({"error": text}, status)

            def _allowed(self, query) -> bool:
                if server.token_required:
                    given = self.headers.get("X-Riser-Token") or query.get("token", [""])[0]
                    if not hmac.compare_digest(given.encode(), server.token.encode()):
                        self._error(HTTPStatus.FORBIDDEN, "token required (X-Riser-Token header "
                                    "or ?token=): this dashboard is bound beyond localhost")
                        return False
                    return True
                if _host_name(self.headers.get("Host", "")) not in _LOOPBACK_NAMES:
                    self._error(HTTPStatus.FORBIDDEN, "this dashboard answers localhost only")
                    return False
                return True

            def _riser(self, query):
                names = server.dashboard.names
                name = query.get("riser", [names[0]])[0]
                if name not in names:
                    self._error(HTTPStatus.NOT_FOUND, f"no riser {name!r}; shown: {names}")
                    return None
                return name

            # -- verbs
            def do_GET(self):
                url = urlsplit(self.path)
                query = parse_qs(url.query)
                if not self._allowed(query):
                    return
                if url.path in ("/", "/index.html"):
                    self._send(HTTPStatus.OK, server.page, "text/html; charset=utf-8", extra=[(
                        "Content-Security-Policy", "default-src 'none'; script-src 'unsafe-inline'; "
                        "style-src 'unsafe-inline'; connect-src 'self'; img-src 'self' data:")])
                elif url.path == "/api/risers":
                    self._json({"risers": server.dashboard.names,
                                "token_required": server.token_required})
                elif url.path in ("/api/chart", "/api/state", "/events"):
                    name = self._riser(query)
                    if name is None:
                        return
                    if url.path == "/api/chart":
                        self._json(server.chart(name))
                    elif url.path == "/api/state":
                        self._json(server.dashboard.snapshot(name))
                    else:
                        self._events(name)
                else:
                    self._error(HTTPStatus.NOT_FOUND, f"no such page {url.path!r}")

            def do_POST(self):
                url = urlsplit(self.path)
                query = parse_qs(url.query)
                if not self._allowed(query):
                    return
                if url.path != "/api/acknowledge":
                    self._error(HTTPStatus.NOT_FOUND, f"no such action {url.path!r}")
                    return
                if self.headers.get("Content-Type", "").split(";")[0].strip() != "application/json":
                    self._error(HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "send application/json")
                    return
                origin = self.headers.get("Origin")
                if origin is not None and urlsplit(origin).netloc != self.headers.get("Host", ""):
                    self._error(HTTPStatus.FORBIDDEN, f"cross-origin request from {origin!r}")
                    return
                try:
                    n = int(self.headers.get("Content-Length", "0"))
                    if n < 0:                  # read(-1) would wait for the client to close
                        raise ValueError(f"Content-Length {n} < 0")
                    body = json.loads(self.rfile.read(min(n, 65536)) or b"{}")
                    action = str(body.get("action", ""))
                    duration_s = float(body.get("duration_s", 0.0) or 0.0)
                    operator = str(body.get("operator", ""))[:64]
                except (ValueError, TypeError, AttributeError) as exc:
                    self._error(HTTPStatus.BAD_REQUEST, f"bad request body: {exc}")
                    return
                if action not in ACTIONS:
                    self._error(HTTPStatus.BAD_REQUEST, f"action must be one of {ACTIONS}")
                    return
                name = self._riser({"riser": [str(body.get("riser", server.dashboard.names[0]))]})
                if name is None:
                    return
                self._json(server.act(name, action, duration_s, operator))

            def _events(self, name):
                self.send_response(HTTPStatus.OK)
                self.send_header("Content-Type", "text/event-stream")
                self.send_header("Cache-Control", "no-store")
                self.send_header("Connection", "close")
                self.end_headers()
                self.close_connection = True
                dash = server.dashboard
                version = -1
                try:
                    while not server.stopping.is_set():
                        new = dash.wait_change(version, HEARTBEAT_S, server.stopping)
                        if server.stopping.is_set():
                            break
                        if new == version:
                            self.wfile.write(b": keep-alive\n\n")
                        else:
                            version = new
                            data = json.dumps(dash.snapshot(name), allow_nan=False)
                            self.wfile.write(b"data: " + data.encode() + b"\n\n")
                        self.wfile.flush()
                        if server.stopping.wait(server.push_period_s):
                            break
                except (BrokenPipeError, ConnectionResetError, TimeoutError):
                    pass

        return Handler
