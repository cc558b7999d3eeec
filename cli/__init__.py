"""The command line of TransformLab: sub-commands of ``app.py`` (``compose`` ...).

Modules here import no Qt at import time, so ``app.py compose`` works on a machine without a
display; only the screenshot exporter needs Qt, and it imports it when it runs.
"""
