"""The command line of TransformLab: sub-commands of ``app.py`` (``compose`` ...).

Modules here import no Qt at import time, so ``app.py compose`` works on a machine without a
display; only the screenshot exporter needs Qt, and it imports it when it runs.
"""

# One line per sub-command, for ``transformlab --help`` (which lists them without importing
# them) and for each command's own parser.
SUMMARIES = {
    "compose": "print the matrix of a stack, its steps, its analysis",
    "quat": "compute with quaternions: products, rotations, slerp",
    "check-lessons": "validate lesson files and their exercises",
    "lesson": "open the GUI at a step of a lesson file",
    "screenshot": "render exercises as images or PDF hand-outs",
    "grade": "grade students' files or typed answers for an exercise",
}
