"""Start-up of the command line: ``python app.py quat "..."`` from process start until the answer
is printed, against ``python -c "import numpy"`` (the one library the calculator needs),
interleaved in the same run, median of N; goal: at most 1.5 times the peer.

    python bench/cli_startup.py [-n 21]      # alone, no Qt needed
    python bench/run.py --only startup      # with the other start-up figures

With PYTHONDONTWRITEBYTECODE set (as on these machines) the app compiles its own sources on
every start while numpy comes with its bytecode; that is how the command really starts here,
so it is the judged figure. Two informational rows follow: both sides with bytecode cached in
a scratch PYTHONPYCACHEPREFIX (nothing is written into the working tree), and where the
command's import time goes (``python -X importtime``, by top-level package).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
EXPRESSION = "rotate(R(120, 1, 1, 1), V(1, 2, 3))"
ANSWER = "(3, 1, 2)"
GOAL = 1.5


class Row(NamedTuple):
    """One line of the report, in the columns of bench/run.py's ``line()``."""

    name: str
    text: str
    ratio: float | None
    goal: str
    ok: bool | None


def _quat() -> list[str]:
    return [sys.executable, str(ROOT / "app.py"), "quat", EXPRESSION]


def _peer() -> list[str]:
    return [sys.executable, "-c", "import numpy"]


def _time(cmd: list[str], env: dict[str, str], expect: str | None = None) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=60)
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0 or (expect is not None and expect not in proc.stdout):
        tail = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise RuntimeError(f"{' '.join(cmd[1:])} failed (rc {proc.returncode}): {tail}")
    return elapsed


def _medians(runs: int, env: dict[str, str]) -> tuple[float, float]:
    quat, peer = [], []
    for _ in range(runs):
        quat.append(_time(_quat(), env, ANSWER))
        peer.append(_time(_peer(), env))
    return statistics.median(quat) * 1000.0, statistics.median(peer) * 1000.0


def import_profile(env: dict[str, str] | None = None) -> dict[str, float]:
    """Milliseconds spent importing what the command imports, by top-level package: the sum of
    the modules' own times from ``python -X importtime -c "import cli.quat"``.

    (app.py imports the sub-command with importlib.import_module, which -X importtime does not
    log, so the module is imported directly here.)
    """
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import cli.quat"],
        cwd=ROOT,
        env=env or dict(os.environ),
        capture_output=True,
        text=True,
        timeout=60,
    )
    totals: dict[str, float] = {}
    for raw in proc.stderr.splitlines():
        if not raw.startswith("import time:") or "cumulative" in raw:
            continue
        own, _, name = raw.removeprefix("import time:").split("|")
        root = name.strip().split(".")[0]
        group = root if root in ("numpy", "state", "transforms", "cli") else "stdlib"
        totals[group] = totals.get(group, 0.0) + int(own) / 1000.0
    return totals


def figure(runs: int = 21) -> list[Row]:
    """The judged row and two informational ones (see the module's docstring)."""
    runs = max(runs, 20)
    env = dict(os.environ)
    try:
        _time(_quat(), env, ANSWER)  # one warm-up each, so the disk cache is warm for both
        _time(_peer(), env)
        q, p = _medians(runs, env)
    except (RuntimeError, subprocess.TimeoutExpired) as e:
        return [Row("cli_startup", f"FAILED: {e}", None, "", False)]
    rows = [
        Row("cli_startup", f"{q:.0f} ms vs {p:.0f} ms", q / p, f"<= {GOAL}x", q / p <= GOAL),
    ]
    with tempfile.TemporaryDirectory(prefix="transformlab-pycache-") as cache:
        cached = dict(env, PYTHONPYCACHEPREFIX=cache)
        cached.pop("PYTHONDONTWRITEBYTECODE", None)
        try:
            _time(_quat(), cached, ANSWER)  # writes the bytecode into the scratch prefix
            _time(_peer(), cached)
            cq, cp = _medians(runs, cached)
            rows.append(
                Row("  bytecode cached", f"{cq:.0f} ms vs {cp:.0f} ms", cq / cp, "(info)", None)
            )
        except (RuntimeError, subprocess.TimeoutExpired) as e:
            rows.append(Row("  bytecode cached", f"FAILED: {e}", None, "(info)", None))
    shares = import_profile(env)
    text = ", ".join(f"{k} {v:.0f}" for k, v in sorted(shares.items(), key=lambda kv: -kv[1]))
    rows.append(Row("  imports (ms)", text, None, "(info)", None))
    return rows


def _line(row: Row) -> str:
    verdict = "" if row.ok is None else ("OK" if row.ok else "MISSED")
    ratio = f"ratio {row.ratio:.2f}x" if row.ratio is not None else ""
    return f"{row.name:<24}{row.text:<28}{ratio:<14}goal {row.goal:<10}{verdict}"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-n", type=int, default=21, help="runs of each side (at least 20)")
    args = parser.parse_args(argv)
    for row in figure(args.n):
        print(_line(row), flush=True)
    print(f'    (python app.py quat "{EXPRESSION}" vs python -c "import numpy", median)')
    return 0


if __name__ == "__main__":
    sys.exit(main())
