"""Test setup shared by every package's tests.

Runs before any QApplication exists: pyqtgraph caches compiled shaders for the
whole process, so GL views must share one context (docs/headless.md). The app's
settings, autosave and progress go to a temporary folder so tests never touch
a real user's files.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

_tmp = tempfile.mkdtemp(prefix="transformlab-tests-")
os.environ.setdefault("TRANSFORMLAB_CONFIG_DIR", os.path.join(_tmp, "config"))
os.environ.setdefault("TRANSFORMLAB_DATA_DIR", os.path.join(_tmp, "data"))
os.environ.setdefault("TRANSFORMLAB_NO_PROMPTS", "1")
os.environ.setdefault("TRANSFORMLAB_RESTORE", "no")

try:
    from PySide6.QtCore import QCoreApplication, Qt

    QCoreApplication.setAttribute(Qt.ApplicationAttribute.AA_ShareOpenGLContexts)
except ImportError:  # the layer test runs without Qt on purpose
    pass

# The interface language is English in tests unless a test asks for Czech.
from state import i18n  # noqa: E402

i18n.set_language("en")

import pytest  # noqa: E402


@pytest.fixture(autouse=True)
def _english_ui():
    i18n.set_language("en")
    yield
    i18n.set_language("en")
    # A Czech window installs Qt's own Czech (qtbase_cs); the next test starts in English.
    application = sys.modules.get("widgets.application")
    if application is not None:
        application.install_qt_translation("en")


@pytest.fixture(autouse=True)
def _own_user_files(tmp_path_factory, monkeypatch):
    # Each test gets its own settings, autosave and progress, so that what one test
    # leaves (a lesson's progress, a theme) cannot change what the next one sees.
    base = tmp_path_factory.mktemp("user")
    monkeypatch.setenv("TRANSFORMLAB_CONFIG_DIR", str(base / "config"))
    monkeypatch.setenv("TRANSFORMLAB_DATA_DIR", str(base / "data"))
    try:
        from PySide6.QtCore import QSettings
    except ImportError:
        return
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(base / "config"))
