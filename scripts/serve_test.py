#!/usr/bin/env python3
"""Abuses scripts/serve.py on a loopback port and checks each answer (standard library only).

Serves a temporary folder (--www) holding a page, a folder without an index, a symlink that
stays inside and one that leads out; then: NUL bytes and relative paths are 400, the outward
symlink and traversal are 404, folders are never listed, oversized request lines and heads
and request bodies are refused, idle connections are closed after the idle timeout, text and wasm go gzipped to a
client that accepts gzip, and the
server still answers afterwards. Exits non-zero on the first failed check.
"""

import gzip
import os
import socket
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
IDLE = 1.0


def request(port, raw, timeout=5.0):
    """Sends raw bytes and returns the status code (0 if the server closed without answering)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as s:
        s.sendall(raw)
        reply = b""
        while True:
            try:
                chunk = s.recv(65536)
            except ConnectionResetError:
                break
            if not chunk:
                break
            reply += chunk
    if not reply.startswith(b"HTTP/"):
        return 0, reply
    return int(reply.split(b" ", 2)[1]), reply


def get(port, path):
    return request(port, f"GET {path} HTTP/1.0\r\nHost: x\r\n\r\n".encode("latin-1"))


def main():
    failures = []

    def check(what, got, want):
        ok = got == want
        print(f"{'ok  ' if ok else 'FAIL'} {what}: {got} (want {want})")
        if not ok:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        www = os.path.join(tmp, "www")
        os.makedirs(os.path.join(www, "models", "ours"))
        with open(os.path.join(www, "index.html"), "w") as f:
            f.write("<!doctype html><title>t</title>")
        with open(os.path.join(www, "models", "ours", "m.safetensors"), "wb") as f:
            f.write(b"\0" * 16)
        secret = os.path.join(tmp, "secret.txt")
        with open(secret, "w") as f:
            f.write("outside www")
        os.symlink(secret, os.path.join(www, "out-link.txt"))
        os.symlink(tmp, os.path.join(www, "out-dir"))
        os.symlink(os.path.join(www, "index.html"), os.path.join(www, "in-link.html"))

        server = subprocess.Popen(
            [sys.executable, os.path.join(HERE, "serve.py"), "--port", "0", "--www", www,
             "--idle-timeout", str(IDLE)],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = server.stdout.readline()
            port = int(line.strip().rsplit(":", 1)[1].rstrip("/"))
            check("page", get(port, "/")[0], 200)
            status, reply = request(port, b"GET /index.html HTTP/1.0\r\nAccept-Encoding: br, gzip\r\n\r\n")
            head, _, body = reply.partition(b"\r\n\r\n")
            check("gzip when accepted", (status, b"Content-Encoding: gzip" in head), (200, True))
            check("gzip body is the file", gzip.decompress(body), b"<!doctype html><title>t</title>")
            _, reply = get(port, "/index.html")
            check("plain when gzip is not accepted", b"Content-Encoding" in reply.partition(b"\r\n\r\n")[0], False)
            _, reply = request(port, b"GET /models/ours/m.safetensors HTTP/1.0\r\nAccept-Encoding: gzip\r\n\r\n")
            check("weights stay plain", b"Content-Encoding" in reply.partition(b"\r\n\r\n")[0], False)
            check("file in a folder", get(port, "/models/ours/m.safetensors")[0], 200)
            check("symlink inside www", get(port, "/in-link.html")[0], 200)
            check("NUL byte in the path", get(port, "/index.html%00")[0], 400)
            check("NUL byte alone", get(port, "/%00")[0], 400)
            check("relative path", get(port, "index.html")[0], 400)
            check("absolute URI", get(port, "http://evil.example/")[0], 400)
            check("symlink out of www", get(port, "/out-link.txt")[0], 404)
            check("through a symlinked folder", get(port, "/out-dir/secret.txt")[0], 404)
            check("traversal", get(port, "/../secret.txt")[0], 404)
            check("encoded traversal", get(port, "/%2e%2e/secret.txt")[0], 404)
            check("folder listing /models/", get(port, "/models/")[0], 404)
            check("folder listing /models/ours/", get(port, "/models/ours/")[0], 404)
            check("request line of 5 KiB", get(port, "/" + "a" * 5000)[0], 414)
            head = b"GET / HTTP/1.0\r\n" + b"".join(b"X-%d: %s\r\n" % (i, b"b" * 1000) for i in range(20))
            check("request head of 20 KiB", request(port, head + b"\r\n")[0], 431)
            body = b"POST / HTTP/1.0\r\nContent-Length: 5\r\n\r\nhello"
            check("POST with a body", request(port, body)[0], 413)
            body = b"GET / HTTP/1.0\r\nContent-Length: 5\r\n\r\nhello"
            check("GET with a body", request(port, body)[0], 413)

            # Idle connections: 50 sockets that send nothing are all closed by the server.
            idle = [socket.create_connection(("127.0.0.1", port)) for _ in range(50)]
            time.sleep(IDLE + 1.5)
            closed = 0
            for s in idle:
                s.settimeout(2.0)
                try:
                    if s.recv(1) == b"":
                        closed += 1
                except (ConnectionResetError, socket.timeout):
                    pass
                s.close()
            check("idle connections closed", closed, 50)
            # A trickling client (a byte at a time, slower than the timeout) is cut off too.
            with socket.create_connection(("127.0.0.1", port)) as s:
                s.sendall(b"GET / HT")
                time.sleep(IDLE + 1.0)
                s.settimeout(2.0)
                try:
                    data = s.recv(100)
                except ConnectionResetError:
                    data = b""
                check("trickling connection closed", data, b"")
            check("still serving", get(port, "/")[0], 200)
            check("server alive", server.poll(), None)
        finally:
            server.terminate()
            server.wait(timeout=10)
    if failures:
        print(f"{len(failures)} check(s) failed: {', '.join(failures)}", file=sys.stderr)
        return 1
    print("serve.py: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
