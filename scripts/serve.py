#!/usr/bin/env python3
"""A tiny static server for www/ on 127.0.0.1 (standard library only).

Serves www/ with the right MIME types (.wasm, .mjs, .safetensors), no caching, and the two
headers that make the page cross-origin isolated (so performance.now() has microsecond
resolution for the solve-time readout). For local development it also serves the paper's own
checkpoints, read in place from ../shared/reference/paper-checkpoints/ if that folder exists,
under /models/paper-checkpoints/ (they are never copied into the repository).

Usage: python3 scripts/serve.py [--port 8000] [--models DIR]
  --port 0 picks a free port; --models serves /models/ from DIR instead of www/models/
  (e.g. a training run's output folder with ours/ and paper-recipe/ inside).
Prints "serving http://127.0.0.1:PORT/" once it accepts connections.
"""

import argparse
import functools
import http.server
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WWW = os.path.join(ROOT, "www")
CHECKPOINTS = os.path.normpath(os.path.join(ROOT, "..", "shared", "reference", "paper-checkpoints"))
CHECKPOINT_PREFIX = "/models/paper-checkpoints/"


class Handler(http.server.SimpleHTTPRequestHandler):
    models_dir = None

    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
        ".safetensors": "application/octet-stream",
        ".json": "application/json",
        ".svg": "image/svg+xml",
    }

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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=8000)
    parser.add_argument("--models", help="serve /models/ from this folder instead of www/models/")
    args = parser.parse_args()
    if args.models:
        Handler.models_dir = os.path.abspath(args.models)
    handler = functools.partial(Handler, directory=WWW)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", args.port), handler)
    port = server.server_address[1]
    print(f"serving http://127.0.0.1:{port}/", flush=True)
    if not os.path.isdir(CHECKPOINTS):
        print("note: ../shared/reference/paper-checkpoints is absent; the page offers only the committed models",
              file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
