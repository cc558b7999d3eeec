"""The installed `transformlab` console script works outside the source folder.

`python app.py` finds every package because the source folder is on sys.path; the
console script only finds what the distribution really installs.
"""

import os
import subprocess
import sys
from pathlib import Path


def test_console_script_composes_from_another_folder(tmp_path):
    script = Path(sys.executable).parent / "transformlab"
    assert script.exists(), "install the project (pip install -e .) so the console script exists"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run(
        [str(script), "compose", "Sh(1.5,0)", "--points", "(0,0) (2,0) (0,2)"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert "C' = (3, 2)" in out.stdout
    assert "Traceback" not in out.stderr
