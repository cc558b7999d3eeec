"""TransformLab's benchmark: one line per figure, each a ratio against a peer measured in the
same run (these machines are noisy, so absolute times from another day mean little).

    python bench/run.py            # offscreen, 800×600 drawing area, median of N=100

(a) canvas_vs_qpainter: the canvas update after a parameter edit (10-block stack, every
    intermediate shape shown) against the same polygons painted by a plain QPainter widget.
(b) canvas_vs_matplotlib: the same update against matplotlib embedded in Qt (set_xy + draw).
    For (a) and (b) each side has its own identical Workbench; the edit is applied with the
    document's signal held back, and the clock runs from the announcement of the change until
    the side's paint event has run: the view's own work plus its paint, nothing else.
(c) edit_to_painted_N: the whole edit in the real main window, from
    ``workbench.set_block_param(...)`` until the stack editor, the matrix panel, the analysis
    panel and the canvas have all run a paint event, for 10 and 100 blocks; goal: one 60 Hz
    frame.
(d) startup: ``python app.py`` until its window is painted (TRANSFORMLAB_EXIT_AFTER_PAINT=1)
    against ``bench/bare_window.py``, a bare PySide6 + pyqtgraph window that quits the same way;
    then cli_startup: ``python app.py quat "..."`` until it answers, against
    ``python -c "import numpy"`` (bench/cli_startup.py, which also runs alone).
(e) notation_*: a 100-block stack parsed and its matrix built, against numpy multiplying 100
    4×4 matrices (``bench/notation.py``, which also runs alone).
(f) gl_*, gimbal_*, arcball_*, slerp_*: the 3D view (``bench/gl.py``), the gimbal lab
    (``bench/gimbal.py``), the quaternion lab's arcball drag and interpolation frame
    (``bench/quaternion.py``), each against a bare GLViewWidget and on its own Xvfb;
    wb3d_*: the 3D workbench's view after an edit and an arcball drag against a bare
    GLViewWidget and mplot3d, and its startup (``bench/workbench3d.py``, which also
    runs alone).

"Painted" means a QEvent.Paint delivered to the widget (or, for (c), to any widget inside each
panel), waited for with QApplication.processEvents(); nobody calls repaint() for a side.
"""

from __future__ import annotations

import argparse
import gc
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
_TMP = tempfile.mkdtemp(prefix="transformlab-bench-")
# Settings and autosave go to a scratch place: a recovery prompt would stall the window.
os.environ.setdefault("TRANSFORMLAB_CONFIG_DIR", os.path.join(_TMP, "config"))
os.environ.setdefault("TRANSFORMLAB_DATA_DIR", os.path.join(_TMP, "data"))
sys.path.insert(0, str(ROOT))

from PySide6.QtCore import QCoreApplication, QEvent, QObject, Qt  # noqa: E402
from PySide6.QtWidgets import QApplication, QWidget  # noqa: E402

from bench import cli_startup  # noqa: E402
from bench.notation import figure_notation  # noqa: E402

FRAME_MS = 1000.0 / 60.0
BLOCKS10 = (
    "R(5deg) T(0.4, -0.2) S(0.95, 1.05) Sh(0.1, 0) R(-12deg) "
    "T(-0.3, 0.5) S(1.05) R(20deg) T(0.5, 0.1) R(10deg)"
)


def blocks(n: int) -> str:
    return " ".join([BLOCKS10] * (n // 10))


class PaintCounter(QObject):
    """Counts paint events per target; a paint of any widget inside a target counts for it."""

    def __init__(self, targets: dict[str, QWidget], app_wide: bool = False) -> None:
        super().__init__()
        self.targets = targets
        self.counts = {name: 0 for name in targets}
        self._by_widget = {id(w): name for name, w in targets.items()}
        if app_wide:
            QApplication.instance().installEventFilter(self)
        else:
            for w in targets.values():
                w.installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:
        if event.type() == QEvent.Type.Paint:
            w = obj
            while w is not None:
                name = self._by_widget.get(id(w))
                if name is not None:
                    self.counts[name] += 1
                    break
                w = w.parent() if isinstance(w, QObject) else None
        return False

    def snapshot(self) -> dict[str, int]:
        return dict(self.counts)

    def wait(self, before: dict[str, int], names=None, timeout: float = 2.0) -> list[str]:
        """Process events until every named target painted again; the names that did not."""
        names = list(names or self.targets)
        end = time.perf_counter() + timeout
        app = QApplication.instance()
        while True:
            missing = [n for n in names if self.counts[n] <= before[n]]
            if not missing:
                return []
            if time.perf_counter() > end:
                return missing
            app.processEvents()


class _EventCount(QObject):
    """Counts the events of one type delivered to one object."""

    def __init__(self, target: QObject, kind: QEvent.Type) -> None:
        super().__init__()
        self.target, self.kind, self.count = target, kind, 0
        target.installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:
        if event.type() == self.kind:
            self.count += 1
        return False

    def stop(self) -> None:
        self.target.removeEventFilter(self)


def settle(app, seconds: float = 0.05) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        app.processEvents()


def median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1000.0


def line(name: str, text: str, ratio: float | None, goal: str, ok: bool | None) -> str:
    verdict = "" if ok is None else ("OK" if ok else "MISSED")
    ratio_text = f"ratio {ratio:.2f}x" if ratio is not None else ""
    return f"{name:<24}{text:<28}{ratio_text:<14}goal {goal:<10}{verdict}"


# ---- (a) and (b): the canvas against its peers ---------------------------------------------


def _workbench():
    from state.workbench import Workbench

    wb = Workbench()
    wb.set_stack_text(BLOCKS10)
    wb.update_settings(show_intermediates=True)
    return wb


def figure_canvas(app, n: int) -> list[str]:
    from bench.peers import QPainterPeer, make_matplotlib_peer
    from widgets.workbench.canvas2d import QtCanvas2D

    canvas_wb = _workbench()
    canvas = QtCanvas2D(canvas_wb)
    canvas.resize(800, 600)
    canvas.show()
    settle(app)
    # Grow the widget until the drawing area itself is 800×600, like the peers.
    extra = canvas.size() - canvas.plot.size()
    canvas.resize(800 + extra.width(), 600 + extra.height())
    settle(app)
    canvas.fit_view()
    settle(app)
    rect = canvas.view_box.viewRect()

    floor_wb = _workbench()
    floor = QPainterPeer(floor_wb, rect)
    floor.resize(800, 600)
    floor.show()
    mpl_wb = _workbench()
    mpl = make_matplotlib_peer(mpl_wb, rect)
    mpl.resize(800, 600)
    mpl.show()
    settle(app, 0.2)
    sizes = {
        "canvas": canvas.plot.viewport().size(),
        "qpainter": floor.size(),
        "matplotlib": mpl.size(),
    }

    sides = {
        "canvas": (canvas_wb, canvas.plot.viewport()),
        "qpainter": (floor_wb, floor),
        "matplotlib": (mpl_wb, mpl),
    }
    counter = PaintCounter({name: w for name, (wb, w) in sides.items()})
    samples = {name: [] for name in sides}
    failures = {name: 0 for name in sides}
    texts = ("5deg", "6deg")
    for i in range(n + 5):
        text = texts[i % 2]
        for name, (wb, _) in sides.items():
            old = wb.stack
            with wb.stack_changed.blocked():
                wb.set_block_param(9, 0, text, merge_key="bench")
            new = wb.stack
            before = counter.snapshot()
            t0 = time.perf_counter()
            wb.stack_changed.emit(old, new)
            missing = counter.wait(before, [name])
            t1 = time.perf_counter()
            if missing:
                failures[name] += 1
            elif i >= 5:  # the first few warm caches and fonts up
                samples[name].append(t1 - t0)
    canvas_ms = median_ms(samples["canvas"])
    floor_ms = median_ms(samples["qpainter"])
    mpl_ms = median_ms(samples["matplotlib"])
    out = []
    r = canvas_ms / floor_ms
    out.append(
        line(
            "canvas_vs_qpainter",
            f"{canvas_ms:.2f} ms vs {floor_ms:.2f} ms",
            r,
            "<= 3x",
            r <= 3.0,
        )
    )
    r = canvas_ms / mpl_ms
    out.append(
        line(
            "canvas_vs_matplotlib",
            f"{canvas_ms:.2f} ms vs {mpl_ms:.2f} ms",
            r,
            "<= 0.25x",
            r <= 0.25,
        )
    )
    notes = ", ".join(f"{k} {s.width()}×{s.height()}" for k, s in sizes.items())
    out.append(
        f"    (drawing areas: {notes}; {len(canvas_wb.intermediate_vertices())} "
        f"intermediate shapes + ghost + shape; median of {n})"
    )
    if any(failures.values()):
        out.append(f"    WARNING: no paint within 2 s: {failures}")
    for w in (canvas, floor, mpl):
        w.close()
        w.deleteLater()
    settle(app)
    return out


# ---- (c): the whole edit in the real window ------------------------------------------------


def _find_targets(window) -> tuple[object, dict[str, QWidget], str]:
    lab = window.lab("workbench2d") if hasattr(window, "lab") else None
    wb = lab.workbench
    names = {
        "stack editor": ("stack_editor", "stack"),
        "matrix panel": ("matrix_panel", "matrixPanel"),
        "analysis panel": ("analysis_panel", "analysisPanel"),
        "canvas": ("canvas", "canvas2d"),
    }
    targets, absent = {}, []
    for label, (attr, object_name) in names.items():
        w = getattr(lab, attr, None) or window.findChild(QWidget, object_name)
        if w is None:
            absent.append(label)
        else:
            targets[label] = w
    return wb, targets, ", ".join(absent)


def _breakdown(app, wb, counter, n: int = 20) -> str:
    """Each view's handler of the edit, then the paint of the whole window (medians)."""
    handlers = list(wb.stack_changed._handlers)
    times: dict[str, list[float]] = {"state": [], "paint": []}
    texts = ("5deg", "6deg")
    for i in range(n):
        old = wb.stack
        t0 = time.perf_counter()
        with wb.stack_changed.blocked():
            wb.set_block_param(0, 0, texts[i % 2], merge_key="bench")
        times["state"].append(time.perf_counter() - t0)
        before = counter.snapshot()
        for handler in handlers:
            t0 = time.perf_counter()
            handler(old, wb.stack)
            name = getattr(handler, "__qualname__", repr(handler)).split(".")[0]
            times.setdefault(name, []).append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        counter.wait(before, timeout=1.0)
        times["paint"].append(time.perf_counter() - t0)
    parts = sorted(((median_ms(v), k) for k, v in times.items()), reverse=True)
    return ", ".join(f"{k} {ms:.1f}" for ms, k in parts if ms >= 0.05) + " ms"


def figure_window(app, n: int) -> list[str]:
    try:
        import app as app_module

        window = app_module.build_main_window([])
    except Exception as exc:  # the other widgets are written by others; say what is missing
        return [f"edit_to_painted          SKIPPED: app.build_main_window failed: {exc!r}"]
    window.resize(1400, 900)
    window.show()
    settle(app, 0.3)
    wb, targets, absent = _find_targets(window)
    out = []
    if absent:
        out.append(f"    (not found in the window: {absent}; timed without them)")
    counter = PaintCounter(targets, app_wide=True)
    for count in (10, 100):
        wb.set_stack_text(blocks(count))
        wb.update_settings(show_intermediates=True)
        settle(app, 0.3)
        samples, missing_total = [], {}
        texts = ("5deg", "6deg")
        relayouts = _EventCount(window, QEvent.Type.LayoutRequest)
        for i in range(n + 3):
            before = counter.snapshot()
            t0 = time.perf_counter()
            wb.set_block_param(0, 0, texts[i % 2], merge_key="bench")
            missing = counter.wait(before, timeout=1.0)
            t1 = time.perf_counter()
            for m in missing:
                missing_total[m] = missing_total.get(m, 0) + 1
            if i >= 3:
                samples.append(t1 - t0)
        ms = median_ms(samples)
        out.append(
            line(
                f"edit_to_painted_{count}",
                f"{ms:.2f} ms vs {FRAME_MS:.1f} ms frame",
                ms / FRAME_MS,
                "< 1x",
                ms < FRAME_MS and not missing_total,
            )
        )
        relayouts.stop()
        if missing_total:
            out.append(f"    WARNING: did not repaint within 1 s after some edits: {missing_total}")
        out.append("      where it goes: " + _breakdown(app, wb, counter))
        # A layout request that reaches the main window makes its tab widget repaint it all.
        out.append(f"      main window relaid out {relayouts.count / (n + 3):.2f} times per edit")
    out.append(f"    (main window 1400×900, every intermediate shape shown, median of {n})")
    # hide(), not close(): close() asks whether to save the benchmark's edits.
    window.hide()
    window.deleteLater()
    settle(app)
    return out


# ---- (d): startup --------------------------------------------------------------------------


def _spawn(args: list[str]) -> tuple[float, int, str]:
    env = dict(os.environ)
    # A fresh user each time: a leftover autosave would open a recovery prompt and wait.
    home = tempfile.mkdtemp(dir=_TMP)
    env["TRANSFORMLAB_CONFIG_DIR"] = os.path.join(home, "config")
    env["TRANSFORMLAB_DATA_DIR"] = os.path.join(home, "data")
    env["QT_QPA_PLATFORM"] = "offscreen"
    env["TRANSFORMLAB_EXIT_AFTER_PAINT"] = "1"
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            [sys.executable, *args],
            cwd=ROOT,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            timeout=15,
        )
    except subprocess.TimeoutExpired:
        return float("inf"), -1, "timed out after 15 s"
    elapsed = time.perf_counter() - t0
    errors = [ln for ln in proc.stderr.decode(errors="replace").splitlines() if ln.strip()]
    return elapsed, proc.returncode, errors[-1] if errors else ""


def _compiled_copy() -> Path | None:
    """The app copied to a scratch folder with its bytecode compiled, as an installed app has
    it. Only for the informational line: nothing is written into the working tree."""
    import compileall
    import shutil

    dst = Path(_TMP) / "compiled-app"
    shutil.rmtree(dst, ignore_errors=True)
    dst.mkdir()
    shutil.copy2(ROOT / "app.py", dst / "app.py")
    for name in ("widgets", "state", "transforms", "cli", "lessons"):
        if (ROOT / name).is_dir():
            skip = shutil.ignore_patterns("__pycache__")
            shutil.copytree(ROOT / name, dst / name, ignore=skip)
    return dst if compileall.compile_dir(str(dst), quiet=1) else None


def figure_startup(runs: int) -> list[str]:
    # With PYTHONDONTWRITEBYTECODE set (as on these machines) Python compiles the app's own
    # sources on every start, while the peer's libraries come with their bytecode. The
    # figure is judged as app.py is really started here; a compiled copy is timed beside it
    # to say how much of the difference is that compilation.
    no_cache = bool(sys.flags.dont_write_bytecode or os.environ.get("PYTHONDONTWRITEBYTECODE"))
    compiled = _compiled_copy() if no_cache else None
    app_times, bare_times, compiled_times, failed, why = [], [], [], 0, ""
    for _ in range(runs):
        t, rc, err = _spawn([str(ROOT / "app.py")])
        if rc == 0:
            app_times.append(t)
        else:
            failed += 1
            why = why or f"rc {rc}: {err}"
        t, rc, err = _spawn([str(ROOT / "bench" / "bare_window.py")])
        if rc == 0:
            bare_times.append(t)
        if compiled is not None:
            t, rc, err = _spawn([str(compiled / "app.py")])
            if rc == 0:
                compiled_times.append(t)
    if compiled is not None:
        import shutil

        shutil.rmtree(compiled, ignore_errors=True)
    if not app_times or not bare_times:
        return [f"startup                  FAILED: app.py failed in {failed} runs ({why})"]
    a, b = median_ms(app_times), median_ms(bare_times)
    out = [line("startup", f"{a:.0f} ms vs {b:.0f} ms", a / b, "<= 1.3x", a / b <= 1.3)]
    out.append(f"    (process start until the first paint and exit, offscreen, median of {runs})")
    if compiled_times:
        c = median_ms(compiled_times)
        out.append(line("  bytecode compiled", f"{c:.0f} ms vs {b:.0f} ms", c / b, "(info)", None))
        out.append(
            "    (PYTHONDONTWRITEBYTECODE is set: app.py compiles its own sources on every start;"
            " the line above is a copy with compiled bytecode, as an installed app has it)"
        )
    if failed:
        out.append(f"    WARNING: app.py failed {failed} of {runs} runs ({why})")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-n", type=int, default=100, help="samples per figure (default 100)")
    parser.add_argument("--startup-runs", type=int, default=9)
    parser.add_argument(
        "--only",
        choices=("canvas", "window", "startup", "notation", "gl", "gimbal", "wb3d", "quaternion"),
    )
    args = parser.parse_args(argv)

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
    app = QApplication.instance() or QApplication(sys.argv[:1])
    import numpy
    import pyqtgraph
    import PySide6

    started = time.perf_counter()
    print(
        f"TransformLab bench: Qt platform {app.platformName()}, PySide6 {PySide6.__version__}, "
        f"pyqtgraph {pyqtgraph.__version__}, numpy {numpy.__version__}, {os.cpu_count()} cores"
    )
    gc.collect()
    if args.only in (None, "canvas"):
        for text in figure_canvas(app, args.n):
            print(text, flush=True)
    if args.only in (None, "window"):
        for text in figure_window(app, args.n):
            print(text, flush=True)
    if args.only in (None, "startup"):
        for text in figure_startup(args.startup_runs):
            print(text, flush=True)
        print(*(line(*row) for row in cli_startup.figure(args.startup_runs)), sep="\n")
    if args.only in (None, "notation"):
        print(*figure_notation(args.n), sep="\n", flush=True)
    if args.only in (None, "gl"):  # in a child process on its own Xvfb: see bench/gl.py
        from bench import gl

        for row in gl.figures(args.n):
            ok = "ratio" in row
            print(line(row["name"], row["text"], row["ratio"], row["goal"], row["ok"]) if ok
                  else f"{row['name']:<24}{row['text']}" if row["name"] else row["text"],
                  flush=True)  # fmt: skip
    if args.only in (None, "gimbal"):  # the gimbal lab, on its own Xvfb: bench/gimbal.py
        __import__("bench.gimbal", fromlist=["_print"])._print(
            __import__("bench.gimbal", fromlist=["figures"]).figures(args.n)
        )
    if args.only in (None, "wb3d"):  # the 3D workbench, on its own Xvfb: bench/workbench3d.py
        __import__("bench.workbench3d").workbench3d.main(["-n", str(args.n)])
    if args.only in (None, "quaternion"):  # its own Xvfb, as gl: see bench/quaternion.py
        from bench import quaternion

        print(*quaternion.report(args.n), sep="\n", flush=True)
    print(f"    (total {time.perf_counter() - started:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
