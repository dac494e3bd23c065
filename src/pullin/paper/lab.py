"""``make lab``: JupyterLab on the notebooks with the project's kernel, as any user, root too.

    python -m pullin.paper.lab settings   # the project's lab settings (make env runs it)
    python -m pullin.paper.lab start      # start JupyterLab, print the URL and the kernel

The settings switch off JupyterLab's news and update notifications (their pop-up covers the
explorers' status line) as application-level overrides in the environment, so they hold for
every user of it. ``start`` picks a free port and a token, prints the URL to open, and adds
``--allow-root`` when run as root (JupyterLab refuses root without it)."""

from __future__ import annotations

import json
import os
import secrets
import socket
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
KERNEL_NAME = "Python (pullin)"
OVERRIDES = {
    "@jupyterlab/apputils-extension:notification": {"fetchNews": "false", "checkForUpdates": False}
}


def overrides_path() -> Path:
    """The application settings overrides of this environment's JupyterLab."""
    return Path(sys.prefix) / "share" / "jupyter" / "lab" / "settings" / "overrides.json"


def write_settings() -> Path:
    """Write (merge) the project's overrides into this environment's JupyterLab."""
    path = overrides_path()
    current = json.loads(path.read_text()) if path.is_file() else {}
    for plugin, values in OVERRIDES.items():
        current[plugin] = {**current.get(plugin, {}), **values}
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(current, indent=1) + "\n")
    return path


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def command(port: int, token: str, notebook_dir: Path = ROOT / "notebooks") -> list[str]:
    """The JupyterLab command line ``make lab`` runs."""
    argv = [
        sys.executable,
        "-m",
        "jupyter",
        "lab",
        f"--notebook-dir={notebook_dir}",
        f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        "--ServerApp.ip=127.0.0.1",
    ]
    if os.geteuid() == 0:
        argv.append("--allow-root")
    return argv


def start() -> int:
    port, token = free_port(), secrets.token_hex(16)
    argv = command(port, token)
    print(
        f"JupyterLab: open http://127.0.0.1:{port}/lab?token={token}\n"
        f"  pick the kernel '{KERNEL_NAME}'; the first explorer of a session loads numba's "
        "cache (about 3.5 s), and paper-scale views come from build/cache after `make figures`",
        flush=True,
    )
    os.execv(argv[0], argv)
    return 0  # pragma: no cover


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv == ["settings"]:
        print(f"JupyterLab settings: {write_settings()}")
        return 0
    if argv == ["start"]:
        return start()
    print("usage: python -m pullin.paper.lab settings|start", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
