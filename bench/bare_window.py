"""The startup peer: a bare PySide6 + pyqtgraph window, shown and painted once, then quit.

It quits the way ``app.py`` does under TRANSFORMLAB_EXIT_AFTER_PAINT=1 (a zero timer that
repaints the window and quits), so both sides of the startup figure end at the same point.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pyqtgraph as pg  # noqa: E402
from PySide6.QtCore import QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication, QMainWindow  # noqa: E402


def main() -> int:
    app = QApplication(sys.argv[:1])
    window = QMainWindow()
    window.setWindowTitle("bare")
    window.setCentralWidget(pg.PlotWidget())
    window.resize(1400, 900)
    window.show()
    QTimer.singleShot(0, lambda: (window.repaint(), QApplication.quit()))
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())
