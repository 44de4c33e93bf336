#!/usr/bin/env python3
"""Static file server for the e2e tests: `python3 -m http.server --bind 127.0.0.1`, on a free port.

    python3 tests/e2e/serve.py DIR PORT_FILE

Binds 127.0.0.1 on a port the OS picks (no race with other servers), writes the port number to
PORT_FILE once it is listening, and serves DIR until killed. `.wasm` is served as application/wasm
(needed for streaming compilation) and nothing is cached, so a rebuilt dist/ is always fresh.
"""

import functools
import http.server
import os
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".json": "application/json",
        ".webmanifest": "application/manifest+json",
    }

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format, *args):  # noqa: A002 - the base class's signature
        if os.environ.get("SERVE_QUIET") != "1":
            super().log_message(format, *args)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: serve.py DIR PORT_FILE")
    directory, port_file = sys.argv[1], sys.argv[2]
    if not os.path.isfile(os.path.join(directory, "index.html")):
        sys.exit(f"serve.py: {directory}/index.html does not exist (run `trunk build --release`)")
    handler = functools.partial(Handler, directory=directory)
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    port = server.server_address[1]
    tmp = port_file + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"{port}\n")
    os.replace(tmp, port_file)
    print(f"serving {directory} on http://127.0.0.1:{port}/", file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


if __name__ == "__main__":
    main()
