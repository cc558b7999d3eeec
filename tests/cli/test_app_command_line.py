"""`transformlab` itself: --help lists the commands, and the GUI says clearly when it has no
display instead of letting Qt abort with a misleading message."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import app
from cli import SUMMARIES

ROOT = Path(__file__).resolve().parents[2]


def test_help_lists_every_command_with_one_line(capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    with pytest.raises(SystemExit) as exit_info:
        app.main(["--help"])
    assert exit_info.value.code == 0
    lines = capsys.readouterr().out.splitlines()
    assert set(SUMMARIES) == set(app.SUBCOMMANDS)
    for name, summary in SUMMARIES.items():
        (line,) = [x for x in lines if x.strip().startswith(name + " ")]
        assert line.split(None, 1)[1].strip() == summary, (name, line)
        assert len(line) <= 80
    assert "needs a display" in " ".join(lines)


def test_each_command_has_the_same_line_in_its_own_parser():
    parser = app.build_parser()
    actions = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    choices = {c.dest: c.help for c in actions[0]._choices_actions}
    assert choices == SUMMARIES


@pytest.mark.parametrize(
    "environ, platform, needs",
    [
        ({}, "linux", True),
        ({"DISPLAY": ":0"}, "linux", False),
        ({"DISPLAY": ":13"}, "linux", True),  # set, but no X server answers there
        ({"DISPLAY": ":13", "QT_QPA_PLATFORM": "xcb"}, "linux", True),
        ({"WAYLAND_DISPLAY": "wayland-0"}, "linux", False),
        ({"QT_QPA_PLATFORM": "offscreen"}, "linux", False),
        ({"DISPLAY": ":13", "QT_QPA_PLATFORM": "offscreen"}, "linux", False),
        ({"DISPLAY": ""}, "freebsd14", True),
        ({}, "win32", False),
        ({}, "darwin", False),
    ],
)
def test_no_display_is_detected_before_qt_starts(environ, platform, needs):
    from widgets.application import no_display_message

    asked = []

    def probe(display):  # ":0" answers, ":13" does not
        asked.append(display)
        return display == ":0"

    message = no_display_message("transformlab", environ=environ, platform=platform, probe=probe)
    assert bool(message) == needs
    if needs:
        assert "xvfb-run -a python app.py" in message and "DISPLAY" in message
    if environ.get("DISPLAY") == ":13" and needs:
        assert asked == [":13"] and "cannot open the display :13" in message


def _dead_display() -> str:
    from widgets.application import x_display_answers

    for number in range(97, 200):
        if not Path(f"/tmp/.X11-unix/X{number}").exists() and not x_display_answers(f":{number}"):
            return f":{number}"
    pytest.fail("every display number from :97 to :199 has an X server")


def test_a_display_that_does_not_answer_is_found_by_the_probe(qapp):
    from widgets.application import _x_socket_answers, x_display_answers

    live = os.environ["DISPLAY"]  # the tests' own Xvfb
    assert x_display_answers(live) and _x_socket_answers(live, 2.0)
    dead = _dead_display()
    assert not x_display_answers(dead) and not _x_socket_answers(dead, 2.0)


@pytest.mark.parametrize("dead", [False, True], ids=["unset", "no-server"])
@pytest.mark.parametrize("argv", [[], ["lesson", "lessons/rotation.toml"]])
def test_the_gui_without_a_display_says_so_and_exits_2(argv, dead):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.pop("QT_QPA_PLATFORM", None)
    if dead:  # DISPLAY names a server that is not there: Qt aborted with status 134
        env["DISPLAY"] = _dead_display()
    out = subprocess.run(
        [sys.executable, "app.py", *argv],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2, out.stderr
    expected = f"cannot open the display {env['DISPLAY']}" if dead else "no display"
    assert expected in out.stderr and "xvfb-run -a python app.py" in out.stderr
    assert "xcb" not in out.stderr and "Traceback" not in out.stderr
    assert not out.stdout
