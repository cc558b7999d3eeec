"""Run a benchmark's measuring half in a child process on its own Xvfb.

OpenGL needs the xcb platform, and a benchmark must not disturb (or be disturbed by) the
caller's display, so each GL benchmark re-runs its own file with ``--child`` under a private
Xvfb and reads back one JSON row per figure, each on a line that starts with its mark.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_child(
    script: str | Path,
    name: str,
    mark: str,
    args: list[str],
    *,
    timeout: float,
    size: tuple[int, int] = (1920, 1080),
    private_settings: bool = False,
) -> list[dict]:
    """The rows ``script --child ARGS`` printed after ``mark``; a SKIPPED row where there is
    no Xvfb, a FAILED row (the child's last error line) where it failed or timed out.
    ``private_settings`` gives the child its own settings and data folders, so that a
    benchmark that starts the app neither reads nor writes the user's."""
    from pyvirtualdisplay import Display

    # manage_global_env=False: this process keeps its own DISPLAY; only the child uses Xvfb.
    display = Display(visible=False, size=size, color_depth=24, manage_global_env=False)
    try:
        display.start()
    except Exception as exc:  # noqa: BLE001 - no Xvfb here: say so and go on
        return [{"name": name, "text": f"SKIPPED: no Xvfb to run OpenGL on ({exc})"}]
    env = dict(os.environ, QT_QPA_PLATFORM="xcb", DISPLAY=display.new_display_var)
    if private_settings:
        tmp = tempfile.mkdtemp(prefix=f"transformlab-bench-{name}-")
        env["TRANSFORMLAB_CONFIG_DIR"] = os.path.join(tmp, "config")
        env["TRANSFORMLAB_DATA_DIR"] = os.path.join(tmp, "data")
    try:
        proc = subprocess.run(
            [sys.executable, str(Path(script).resolve()), "--child", *args],
            cwd=ROOT,
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return [{"name": name, "text": f"FAILED: the benchmark took over {timeout:.0f} s"}]
    finally:
        display.stop()
    rows = [json.loads(ln[len(mark) :]) for ln in proc.stdout.splitlines() if ln.startswith(mark)]
    if proc.returncode != 0 or not rows:
        err = [ln for ln in proc.stderr.splitlines() if ln.strip()]
        last = err[-1] if err else f"exit code {proc.returncode}"
        rows.append({"name": name, "text": f"FAILED: {last}"})
    return rows
