"""The application's name and version, read from the installed package's metadata (so the
version is written once, in pyproject.toml)."""

from __future__ import annotations

APP_NAME = "TransformLab"
DISTRIBUTION = "transformlab"


def version() -> str:
    # Imported when asked: importlib.metadata (email, zipfile, csv) and the search through the
    # installed distributions take about 40 ms, a sixth of `app.py quat`'s whole start.
    from importlib import metadata

    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        # Run from a source checkout that was never installed: read pyproject.toml itself.
        import tomllib
        from pathlib import Path

        pyproject = Path(__file__).resolve().parent / "pyproject.toml"
        try:
            return tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]["version"]
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "unknown"
