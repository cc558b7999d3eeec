"""What the student is working on, without Qt.

The stack notation (``notation``), number and matrix formatting (``formatting``), the
workbench document, undoable commands, lessons, shapes and files live here; widgets bind to
these objects and never hold state of their own. Nothing in this package may import Qt,
pyqtgraph or OpenGL (tests/test_layers.py checks it).
"""
