"""Look at the project's MLflow runs table as a user would, and save a screenshot of it.

Copies the store (`.mlflow/`, or the folder given) to a temporary folder, starts `mlflow ui` on
the copy, opens the `auvid` experiment in headless Chromium (Debian's `chromium` package:
`apt-get install chromium`), expands the search's parent run to show its trials, and writes a
PNG (default docs/mlflow_runs.png).

    python tools/mlflow_screenshot.py [--store .mlflow] [--out docs/mlflow_runs.png]

Chromium is driven over its DevTools protocol with a minimal WebSocket client from the standard
library, so nothing beyond the project's own packages is needed.
"""

import argparse
import base64
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

MODEL_TRAINING = "workflowType=machine_learning"  # MLflow 3's UI, on the runs and not GenAI
EXPAND_PARENTS = """
document.querySelectorAll('button[data-component-id*="runnamecellrenderer"]')
  .forEach(b => b.click());
document.querySelectorAll('button[aria-label*="lose"]').forEach(b => b.click());  // the assistant
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(url: str, seconds: float) -> None:
    deadline = time.time() + seconds
    while time.time() < deadline:
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except OSError:
            time.sleep(0.5)
    raise SystemExit(f"error: {url} did not answer within {seconds:.0f} s")


class DevTools:
    """Just enough of a WebSocket client (RFC 6455, text frames) to send DevTools commands."""

    def __init__(self, ws_url: str):
        host, path = ws_url.removeprefix("ws://").split("/", 1)
        hostname, port = host.split(":")
        self.sock = socket.create_connection((hostname, int(port)))
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall(
            f"GET /{path} HTTP/1.1\r\nHost: {host}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n".encode()
        )
        while not self.sock.recv(4096).endswith(b"\r\n\r\n"):
            pass
        self.next_id = 0

    def _send(self, text: str) -> None:
        data, mask = text.encode(), os.urandom(4)
        n = len(data)
        head = struct.pack("!BB", 0x81, 0x80 | n) if n < 126 else struct.pack("!BBH", 0x81, 0xFE, n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
        self.sock.sendall(head + mask + masked)

    def _exact(self, n: int) -> bytes:
        out = b""
        while len(out) < n:
            out += self.sock.recv(n - len(out))
        return out

    def _receive(self) -> str:
        _, size = self._exact(2)
        size &= 0x7F
        if size == 126:
            (size,) = struct.unpack("!H", self._exact(2))
        elif size == 127:
            (size,) = struct.unpack("!Q", self._exact(8))
        return self._exact(size).decode()

    def call(self, method: str, **params) -> dict:
        self.next_id += 1
        self._send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self._receive())
            if message.get("id") == self.next_id:
                return message.get("result", {})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--store", default=".mlflow", help="the MLflow store folder")
    parser.add_argument("--out", default="docs/mlflow_runs.png")
    args = parser.parse_args()
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("error: chromium not found; install it: apt-get install chromium")
    with tempfile.TemporaryDirectory() as tmp:
        store = Path(tmp) / "store"
        shutil.copytree(args.store, store)
        ui_port, cdp_port = free_port(), free_port()
        env = os.environ | {"MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false"}
        ui = subprocess.Popen(
            [sys.executable, "-m", "mlflow", "ui", "--host", "127.0.0.1", "--port", str(ui_port),
             "--backend-store-uri", f"sqlite:///{store}/mlflow.db",
             "--default-artifact-root", (store / "artifacts").as_uri()],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )  # fmt: skip
        browser = subprocess.Popen(
            [chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             f"--remote-debugging-port={cdp_port}", "--window-size=1600,1100", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )  # fmt: skip
        try:
            wait_for(f"http://127.0.0.1:{ui_port}/health", 120)
            wait_for(f"http://127.0.0.1:{cdp_port}/json/version", 30)
            experiments = json.load(
                urllib.request.urlopen(
                    f"http://127.0.0.1:{ui_port}/api/2.0/mlflow/experiments/get-by-name"
                    "?experiment_name=auvid"
                )
            )
            experiment = experiments["experiment"]["experiment_id"]
            pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{cdp_port}/json"))
            page = DevTools(next(p for p in pages if p["type"] == "page")["webSocketDebuggerUrl"])
            page.call(
                "Page.navigate",
                url=f"http://127.0.0.1:{ui_port}/#/experiments/{experiment}?{MODEL_TRAINING}",
            )
            time.sleep(15)  # the single-page app loads its runs
            page.call("Runtime.evaluate", expression=EXPAND_PARENTS)
            time.sleep(5)
            shot = page.call("Page.captureScreenshot", format="png")
            Path(args.out).parent.mkdir(parents=True, exist_ok=True)
            Path(args.out).write_bytes(base64.b64decode(shot["data"]))
            print(f"screenshot of experiment {experiment}'s runs -> {args.out}")
        finally:
            browser.terminate()
            ui.terminate()


if __name__ == "__main__":
    main()
