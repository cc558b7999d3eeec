"""The startup peer: a bare PySide6 + pyqtgraph window, shown and painted once, then quit.

It quits the way ``app.py`` does under TRANSFORMLAB_EXIT_AFTER_PAINT=1 (once the window is
exposed and its widgets painted, from a zero timer after the expose event), so both sides of
the startup figure end at the same point.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pyqtgraph as pg  # noqa: E402
from PySide6.QtCore import QEvent, QObject, QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication, QMainWindow  # noqa: E402


class _QuitWhenExposed(QObject):
    def eventFilter(self, obj, event) -> bool:  # noqa: N802 - Qt override
        if event.type() == QEvent.Type.Expose and obj.isExposed():
            obj.removeEventFilter(self)
            # The widgets are painted while the expose event is handled; quit after it.
            QTimer.singleShot(0, QApplication.quit)
        return False


def main() -> int:
    app = QApplication(sys.argv[:1])
    window = QMainWindow()
    window.setWindowTitle("bare")
    window.setCentralWidget(pg.PlotWidget())
    window.resize(1400, 900)
    window.show()
    hook = _QuitWhenExposed(window)
    if window.windowHandle().isExposed():
        QTimer.singleShot(0, QApplication.quit)
    else:
        window.windowHandle().installEventFilter(hook)
    QTimer.singleShot(15000, QApplication.quit)  # a platform that never exposes it
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())
