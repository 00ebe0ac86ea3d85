#!/usr/bin/env python3
"""A tiny static server for www/ on 127.0.0.1, or on the network with --host (standard library only).

Serves www/ with the right MIME types (.wasm, .mjs, .safetensors), no caching, and the two
headers that make the page cross-origin isolated (so performance.now() has microsecond
resolution for the solve-time readout). For local development it also serves the paper's own
checkpoints, read in place from ../shared/reference/paper-checkpoints/ if that folder exists,
under /models/paper-checkpoints/ (they are never copied into the repository).

Hardened for a shared machine: a malformed path (a NUL byte, not absolute) is answered 400;
nothing outside www/ (or the --models folder, or the checkpoints) is served, symlinks that
lead out included; directories are never listed (404 unless they hold an index.html); a
request head is at most 16 KiB (431), its line at most 4 KiB (414), any body is refused (413);
a connection idle for 10 s is closed.

Usage: python3 scripts/serve.py [--host 127.0.0.1] [--port 8000] [--models DIR] [--idle-timeout S] [--www DIR]
  --host 0.0.0.0 serves every network interface (a classroom: the students open
  http://<this machine's address>:PORT/); the default serves this machine only.
  --port 0 picks a free port; --models serves /models/ from DIR instead of www/models/
  (e.g. a training run's output folder with ours/ and paper-recipe/ inside).
Prints "serving http://HOST:PORT/" (127.0.0.1 for 0.0.0.0) once it accepts connections, and for
--host 0.0.0.0 also the addresses others can open.
"""

import argparse
import functools
import gzip
import http.server
import io
import os
import socket
import sys
import urllib.parse

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WWW = os.path.join(ROOT, "www")
CHECKPOINTS = os.path.normpath(os.path.join(ROOT, "..", "shared", "reference", "paper-checkpoints"))
CHECKPOINT_PREFIX = "/models/paper-checkpoints/"
MAX_REQUEST_LINE = 4096
MAX_REQUEST_HEAD = 16384
IDLE_TIMEOUT_S = 10


class HeadTooLarge(Exception):
    """The request line and headers together passed MAX_REQUEST_HEAD bytes."""


# Served gzipped when the client accepts it; compressed once per file version.
COMPRESSED = {".html", ".js", ".mjs", ".css", ".json", ".svg", ".wasm"}
GZIP_CACHE = {}


class LimitedReader:
    """The connection's reader, allowing at most `remaining` bytes per request head."""

    def __init__(self, raw):
        self.raw = raw
        self.remaining = MAX_REQUEST_HEAD

    def readline(self, size=-1):
        if self.remaining <= 0:
            raise HeadTooLarge()
        limit = self.remaining + 1 if size is None or size < 0 else min(size, self.remaining + 1)
        line = self.raw.readline(limit)
        self.remaining -= len(line)
        if self.remaining < 0:
            raise HeadTooLarge()
        return line

    def __getattr__(self, name):
        return getattr(self.raw, name)


class Handler(http.server.SimpleHTTPRequestHandler):
    models_dir = None
    timeout = IDLE_TIMEOUT_S  # socket timeout: an idle (or trickling) connection is closed
    www = WWW

    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".safetensors": "application/octet-stream",
        ".json": "application/json",
        ".svg": "image/svg+xml",
    }

    def setup(self):
        super().setup()
        self.rfile = LimitedReader(self.rfile)

    def handle_one_request(self):
        self.rfile.remaining = MAX_REQUEST_HEAD
        try:
            super().handle_one_request()
        except HeadTooLarge:
            self.requestline, self.request_version, self.command = "", "HTTP/1.0", ""
            self.send_error(431, "Request header fields too large")
            self.close_connection = True
        except TimeoutError:
            self.close_connection = True

    def parse_request(self):
        if len(self.raw_requestline) > MAX_REQUEST_LINE:
            self.requestline, self.request_version, self.command = "", "HTTP/1.0", ""
            self.send_error(414, "Request-URI too long")
            return False
        if not super().parse_request():
            return False
        path = urllib.parse.unquote(self.path.split("?", 1)[0].split("#", 1)[0])
        if not self.path.startswith("/") or "\x00" in path or "\\" in path:
            self.send_error(400, "Malformed path")
            return False
        length = self.headers.get("Content-Length", "0").strip() or "0"
        if length != "0" or "Transfer-Encoding" in self.headers:
            self.send_error(413, "This server takes no request bodies")
            return False
        return True

    def send_head(self):
        path = self.translate_path(self.path)
        if not self.allowed(path):
            self.send_error(404, "File not found")
            return None
        if self.wants_gzip(path):
            return self.send_gzipped(path)
        return super().send_head()

    def wants_gzip(self, path):
        """Text and wasm files go gzipped to a client that accepts it (weights barely shrink)."""
        accepted = self.headers.get("Accept-Encoding", "")
        gz = any(part.split(";")[0].strip() == "gzip" for part in accepted.split(","))
        return gz and os.path.isfile(path) and os.path.splitext(path)[1] in COMPRESSED

    def send_gzipped(self, path):
        st = os.stat(path)
        key = (path, st.st_mtime_ns, st.st_size)
        body = GZIP_CACHE.get(key)
        if body is None:
            with open(path, "rb") as f:
                body = gzip.compress(f.read(), compresslevel=9, mtime=0)
            GZIP_CACHE[key] = body
        self.send_response(200)
        self.send_header("Content-Type", self.guess_type(path))
        self.send_header("Content-Encoding", "gzip")
        self.send_header("Vary", "Accept-Encoding")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Last-Modified", self.date_time_string(int(st.st_mtime)))
        self.end_headers()
        return io.BytesIO(body)

    def list_directory(self, path):
        self.send_error(404, "File not found")
        return None

    def allowed(self, path):
        """Whether `path`, with every symlink resolved, lies inside a folder this server serves."""
        real = os.path.realpath(path)
        roots = [os.path.realpath(self.www), os.path.realpath(CHECKPOINTS)]
        if self.models_dir:
            roots.append(os.path.realpath(self.models_dir))
        return any(real == r or real.startswith(r + os.sep) for r in roots)

    def translate_path(self, path):
        clean = path.split("?", 1)[0].split("#", 1)[0]
        if clean.startswith(CHECKPOINT_PREFIX):
            name = os.path.basename(clean[len(CHECKPOINT_PREFIX):])
            return os.path.join(CHECKPOINTS, name)
        if self.models_dir and clean.startswith("/models/"):
            parts = [p for p in clean[len("/models/"):].split("/") if p not in ("", ".", "..")]
            return os.path.join(self.models_dir, *parts)
        return super().translate_path(path)

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        self.send_header("Cross-Origin-Opener-Policy", "same-origin")
        self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
        self.send_header("Cross-Origin-Resource-Policy", "same-origin")
        super().end_headers()

    def log_message(self, fmt, *args):
        if os.environ.get("SERVE_LOG"):
            super().log_message(fmt, *args)


def network_address():
    """This machine's address on its default route (no packet is sent), or its host name."""
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.connect(("192.0.2.1", 9))  # TEST-NET-1: connect() on UDP only picks the route
            return s.getsockname()[0]
    except OSError:
        return socket.gethostname()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--host", default="127.0.0.1",
                        help="the address to serve on (0.0.0.0: every interface, for a classroom)")
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--models", help="serve /models/ from this folder instead of www/models/")
    parser.add_argument("--www", default=WWW, help="serve this folder instead of www/ (tests)")
    parser.add_argument("--idle-timeout", type=float, default=IDLE_TIMEOUT_S,
                        help="close a connection idle for this many seconds")
    args = parser.parse_args()
    Handler.timeout = args.idle_timeout
    Handler.www = os.path.abspath(args.www)
    if args.models:
        Handler.models_dir = os.path.abspath(args.models)
    handler = functools.partial(Handler, directory=Handler.www)
    server = http.server.ThreadingHTTPServer((args.host, args.port), handler)
    port = server.server_address[1]
    local = "127.0.0.1" if args.host in ("0.0.0.0", "") else args.host
    print(f"serving http://{local}:{port}/", flush=True)
    if args.host in ("0.0.0.0", ""):
        print(f"note: on the network too: http://{network_address()}:{port}/ (every interface; "
              "anyone who can reach this machine can open it)", flush=True)
    if not os.path.isdir(CHECKPOINTS):
        print("note: ../shared/reference/paper-checkpoints is absent; the page offers only the committed models",
              file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
