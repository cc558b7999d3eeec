"""The Czech catalogue against the code: every translatable text has exactly one Czech entry.

tools/translations.py extracts the texts with ``ast`` (literal first arguments of tr, tr_n,
tr_ctx, tr_lang, N_, NC_, of the notation's message constructors and of transforms' Reason)
and compares them with state/locale/cs/LC_MESSAGES/transformlab.po; these tests run it, check
that it finds what it should, and that the app shows the catalogue's Czech (menus, Qt's own
buttons, plurals, contexts).
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from state import i18n
from tools import translations

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def extraction():
    return translations.extract()


# ---- the catalogue against the code ----------------------------------------------------------


def test_every_text_has_exactly_one_czech_entry(extraction):
    # No text without Czech, no entry twice, no entry the code does not use, no f-string
    # given to tr(), the same {fields} in the Czech as in the English, three plural forms.
    assert translations.problems(extraction) == []


def test_the_compiled_catalogue_is_the_po(extraction):
    # The app reads transformlab.mo (fast); it must say what the .po says.
    assert translations.mo_is_current(), "python tools/translations.py compile"


def test_no_module_registers_czech_in_the_code(extraction):
    """state.i18n.register (and a KindSpec's title_cs, noun_cs, messages) still work, but
    are deprecated: the Czech belongs in the catalogue. Listed here until moved."""
    offenders = [r for r in extraction.registers if translations.converted(r)]
    assert offenders == []


def test_no_czech_is_left_in_the_code(extraction):
    # Only the language's own name (the language menu) is written in Czech in the code.
    assert [c for c in extraction.czech if translations.converted(c)] == []


def test_the_modules_not_yet_converted_are_real_and_still_waiting(extraction):
    # An entry of the list that names no file, or a module that has no Czech of its own any
    # more, is removed from the list, so it cannot hide a new one.
    waiting = {r.split(":")[0] for r in extraction.registers + extraction.czech}
    assert translations.NOT_YET_CONVERTED <= waiting


def test_the_extraction_reaches_every_kind_of_text(extraction):
    keys = extraction.messages
    assert len(keys) > 450
    for key in [
        (None, "&File"),  # tr() in widgets/
        (None, "unknown block '{kind}'"),  # _t() in the notation
        (None, "expected ')' after {n} arguments of {kind}"),  # a local template variable
        (None, "{name} of {kind} is too large to draw; use a value up to 1e12"),  # build()
        (None, "det = 0: {cause}, so {collapse}"),  # transforms.errors.Reason
        (None, "Rotate about point"),  # N_() in the palette and the kinds
        (None, "Solved!"),  # translated(): both languages of a check result
        (None, "type your answer first"),  # AnswerError
        ("undo", "Edit vertices"),  # NC_() and tr_ctx()
        ("copy format", "Text"),
        ("in", "the answer"),
    ]:
        assert key in keys, key
    # tr(ABOUT_EN): a module-level constant counts as the literal it is.
    assert any(m.startswith("<h3>TransformLab {version}</h3>") for _, m in keys)
    assert keys[(None, "{n} block")].plural == "{n} blocks"  # tr_n_lang()
    plural = keys[(None, "{kind} takes {counts} number ({dim}D only), got {count}")]
    assert plural.plural == "{kind} takes {counts} numbers ({dim}D only), got {count}"  # _tn()


def _write(tmp_path, source: str) -> Path:
    (tmp_path / "state").mkdir(exist_ok=True)
    path = tmp_path / "state" / "example.py"
    path.write_text(textwrap.dedent(source), encoding="utf-8")
    return path


def test_the_extractor_reports_mistakes(tmp_path):
    path = _write(
        tmp_path,
        """
        from state import i18n
        from state.i18n import N_, register, tr, tr_ctx, tr_n

        i18n.register({"Open": "Otevrit"})
        register({"Close": "Zavrit"})
        WORDS = {"a": N_("Alpha")}

        def f(n, name, two):
            tr(f"Hello {name}")
            tr("Save" if two else "Keep")
            template = "One {x}" if two else "Two {x}"
            tr(template, x=1)
            tr(WORDS["a"])
            tr_n("{n} file", "{n} files", n)
            tr_n("{n} file", "{n} folders", n)
            tr_ctx("menu", "Open")
            return "Ahoj, světe"
        """,
    )
    found = translations.extract(tmp_path, [path])
    assert any("f-string" in e and "example.py:10" in e for e in found.errors)
    assert any("plural" in e for e in found.errors)
    assert set(found.messages) == {
        (None, "Alpha"),
        (None, "Save"),
        (None, "Keep"),
        (None, "One {x}"),
        (None, "Two {x}"),
        (None, "{n} file"),
        ("menu", "Open"),
    }
    assert [r.split(":")[1] for r in found.registers] == ["5", "6"]
    assert found.czech == ["state/example.py:18: 'Ahoj, světe'"]


def test_the_check_reports_a_bad_catalogue(tmp_path):
    path = _write(
        tmp_path,
        """
        from state.i18n import tr, tr_n

        def f(n):
            tr("Missing")
            tr("Empty")
            tr("Fields {a}", a=1)
            tr_n("{n} file", "{n} files", n)
            tr("Twice")
        """,
    )
    po = tmp_path / "cs.po"
    po.write_text(
        textwrap.dedent(
            f"""\
            msgid ""
            msgstr ""
            "Content-Type: text/plain; charset=UTF-8\\n"
            "Plural-Forms: {translations.PLURAL_FORMS}\\n"

            msgid "Empty"
            msgstr ""

            msgid "Fields {{a}}"
            msgstr "Pole {{b}}"

            msgid "{{n}} file"
            msgid_plural "{{n}} files"
            msgstr[0] "{{n}} soubor"
            msgstr[1] "{{n}} soubory"
            msgstr[2] ""

            msgid "Twice"
            msgstr "Dvakrát"

            msgid "Twice"
            msgstr "Podruhé"

            msgid "Unused"
            msgstr "Nepoužité"
            """
        ),
        encoding="utf-8",
    )
    problems = translations.problems(translations.extract(tmp_path, [path]), po)
    text = "\n".join(problems)
    assert "no Czech for 'Missing'" in text
    assert "the Czech for 'Empty' is empty" in text
    assert "'Fields {a}': the Czech 'Pole {b}' has the fields ['b']" in text
    assert "'{n} file' needs all 3 Czech forms" in text
    assert "'Twice' (context None) again" in text
    assert "'Unused' (context None) is used nowhere" in text
    assert len(problems) == 6


# ---- what the app shows -------------------------------------------------------------------


def test_czech_plural_forms():
    def blocks(n, lang="cs"):
        return i18n.tr_n_lang(lang, "{n} block", "{n} blocks", n)

    assert [blocks(n) for n in (0, 1, 2, 4, 5, 11, 22)] == [
        "0 bloků", "1 blok", "2 bloky", "4 bloky", "5 bloků", "11 bloků", "22 bloků",
    ]  # fmt: skip
    assert [blocks(n, "en") for n in (0, 1, 2)] == ["0 blocks", "1 block", "2 blocks"]
    i18n.set_language("cs")
    assert i18n.tr_n("{n} block", "{n} blocks", 3) == "3 bloky"


def test_contexts_give_one_english_text_two_czech_ones():
    # The Reset step button says what it does; the undo label names what was done.
    assert i18n.tr_lang("cs", "Reset step") == "Obnovit krok"
    assert i18n.tr_ctx_lang("cs", "undo", "Reset step") == "Obnovení kroku"
    assert i18n.tr_ctx_lang("en", "undo", "Reset step") == "Reset step"


def test_the_undo_label_does_not_depend_on_what_was_imported():
    # Once, "Edit vertices" was "Upravit vrcholy" until the canvas was imported and
    # "Úprava vrcholů" after: the last module to register it won.
    code = (
        "from state import i18n\n"
        "from state.workbench import Workbench\n"
        "i18n.set_language('cs')\n"
        "wb = Workbench()\n"
        "wb.set_vertices([(0, 0), (1, 0), (0, 1)])\n"
        "print(wb.undo_stack.undo_label)\n"
        "import widgets.workbench.canvas2d\n"
        "wb.set_vertices([(0, 0), (2, 0), (0, 1)])\n"
        "print(wb.undo_stack.undo_label)\n"
    )
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, env=env
    )
    assert out.stdout.splitlines() == ["Úprava vrcholů", "Úprava vrcholů"], out.stderr


def test_both_languages_at_once_whatever_the_interface_says():
    from state.lessons.model import translated

    i18n.set_language("en")
    text = translated("Solved!")
    assert (text("cs"), text("en")) == ("Vyřešeno!", "Solved!")
    assert i18n.tr_lang("cs", "Use at most {n}.", n="2 bloky") == "Použijte nejvýše 2 bloky."


def test_the_deprecated_register_still_works_but_the_catalogue_wins():
    with pytest.warns(DeprecationWarning, match="catalogue"):
        i18n.register({"A text only a branch has": "Text jen jedné větve", "Undo": "Vrátit"})
    assert i18n.tr_lang("cs", "A text only a branch has") == "Text jen jedné větve"
    assert i18n.tr_lang("cs", "Undo") == "Zpět"
    assert i18n.tr_lang("en", "A text only a branch has") == "A text only a branch has"


def test_a_text_missing_from_the_catalogue_falls_back_to_english():
    assert i18n.tr_lang("cs", "Nobody wrote this {x}", x=1) == "Nobody wrote this 1"
    assert (None, "Nobody wrote this {x}") in i18n.missing()
    assert i18n.tr_n_lang("cs", "{n} widget", "{n} widgets", 2) == "2 widgets"


def test_english_needs_no_catalogue_and_czech_needs_no_babel():
    # The app reads the compiled .mo with the standard library (Babel's import alone takes
    # longer than the whole catalogue takes to load), and an English session reads nothing.
    code = (
        "import sys\n"
        "from state import i18n\n"
        "i18n.tr('&File')\n"
        "print(bool(i18n._catalogues))\n"
        "i18n.set_language('cs')\n"
        "print(i18n.tr('&File'))\n"
        "print(sorted(m for m in sys.modules if m.startswith('babel')))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.splitlines() == ["False", "&Soubor", "[]"]


def _menu_texts(window) -> list[tuple[str, str]]:
    """(path, text) of every action in the menu bar, submenus included."""
    out = []

    def walk(actions, path):
        for act in actions:
            if act.isSeparator():
                continue
            out.append((path + "/" + (act.objectName() or str(len(out))), act.text()))
            if act.menu() is not None:
                walk(act.menu().actions(), path + "/" + act.text())

    walk(window.menuBar().actions(), "")
    return out


# Texts that are the same in both languages: names, numbers, the languages' own names.
SAME_IN_BOTH = {"LaTeX", "NumPy", "GLM (C++)", "Text", "Čeština", "English"}


def test_a_czech_window_has_no_english_in_its_menus(qtbot):
    import app
    from state.labs import lab_ids

    windows = {}
    for lang in ("en", "cs"):
        win = app.build_main_window(["--lang", lang])
        qtbot.addWidget(win)
        windows[lang] = []
        for lab_id in lab_ids():  # each lab's own menus and View actions
            win.show_lab(lab_id)
            windows[lang] += _menu_texts(win)
    english, czech = windows["en"], windows["cs"]
    assert len(english) == len(czech) > 40
    same = [
        (e, c)
        for (_, e), (_, c) in zip(english, czech)
        if e == c and c.replace("&", "") not in SAME_IN_BOTH and not c.isdigit()
    ]
    assert same == []
    texts = {c for _, c in czech}
    assert {"&Soubor", "Úp&ravy", "Stupně", "Sloupcové vektory (P' = M·P)"} <= texts


def test_qt_standard_buttons_are_czech_in_the_czech_ui(qapp):
    from PySide6.QtWidgets import QMessageBox

    from widgets.application import install_qt_translation, qt_translation

    buttons = (
        QMessageBox.StandardButton.Save
        | QMessageBox.StandardButton.Discard
        | QMessageBox.StandardButton.Cancel
        | QMessageBox.StandardButton.Yes
        | QMessageBox.StandardButton.No
    )

    def texts():
        box = QMessageBox(QMessageBox.Icon.Question, "", "", buttons)
        return {box.standardButton(b): b.text().replace("&", "") for b in box.buttons()}

    assert install_qt_translation("cs") and qt_translation() is not None
    shown = texts()
    assert shown[QMessageBox.StandardButton.Save] == "Uložit"
    assert shown[QMessageBox.StandardButton.Discard] == "Zahodit"
    assert shown[QMessageBox.StandardButton.Cancel] == "Zrušit"
    assert shown[QMessageBox.StandardButton.Yes] == "Ano"
    assert shown[QMessageBox.StandardButton.No] == "Ne"
    # The language can change while the app runs: back to English, Qt says English again.
    assert install_qt_translation("en") and qt_translation() is None
    assert texts()[QMessageBox.StandardButton.Save] == "Save"
    assert install_qt_translation("cs")
    assert install_qt_translation("cs")  # twice: still one translator installed
    assert texts()[QMessageBox.StandardButton.Cancel] == "Zrušit"


def test_the_czech_window_installs_qt_czech_and_a_switch_to_english_removes_it(qtbot):
    import app
    from widgets.application import qt_translation

    win = app.build_main_window(["--lang", "cs"])
    qtbot.addWidget(win)
    assert qt_translation() is not None
    win.set_language("en")
    assert qt_translation() is None
    win.set_language("cs")
    assert qt_translation() is not None
