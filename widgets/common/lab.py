"""The contract between a lab's tab and the rest of the app.

The main window, the lesson player, File → Export, ``screenshot`` and the hand-outs know a lab
only through :class:`QtLab`: its registry entry and document, its menus and View actions
(shown only while its tab is current), what Edit → Copy offers, what is exported and printed,
which panels a lesson step may hide, and its view settings. A lab subclasses it and overrides
what it has; the defaults are what a lab without that feature needs.
"""

from __future__ import annotations

import html
import weakref
from typing import TYPE_CHECKING

import shiboken6
from PySide6.QtCore import QSettings, Qt, Signal
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QMenu, QSplitter, QStackedWidget, QTabWidget, QWidget

from state.i18n import tr, tr_lang
from state.labs import LabInfo

if TYPE_CHECKING:  # the matrix panel is loaded with the labs that print matrices
    from widgets.common.matrix_panel import SheetMatrices


class QtLab(QWidget):
    """Base of every lab's tab. ``document`` is the lab's state document (``state.labs``)."""

    status_message = Signal(str, int)  # text for the status bar, and how long (ms)

    def __init__(self, info: LabInfo, parent=None, document=None) -> None:
        super().__init__(parent)
        self.info = info
        self.document = document if document is not None else info.new_document()
        self.setObjectName(info.lab_id)
        self.setAccessibleName(info.title_text())
        # While a lesson step's view settings are in force: the user's own, and the step's.
        self._user_view: dict | None = None
        self._lesson_view: dict | None = None

    # ---- identity and the document ----

    @property
    def lab_id(self) -> str:
        return self.info.lab_id

    @property
    def undo_stack(self):
        return self.document.undo_stack

    @property
    def lesson_kind(self):
        return self.info.lesson_kind

    def view_settings(self):
        """The view settings a lesson check may word its feedback by (or None)."""
        return None

    def check_signals(self) -> list:
        """The state signals after which an open exercise is checked again."""
        return [self.document.changed]

    # ---- menus and actions (shown while the tab is current) ----

    def menus(self) -> list[QMenu]:
        """The lab's own menus, put in the menu bar before Help."""
        return []

    def view_actions(self) -> list[QAction]:
        """Actions added to the View menu (separators are QActions with setSeparator)."""
        return []

    def shortcut_rows(self) -> list[tuple[str, str]]:
        """(action, keys) rows for Help → Keyboard shortcuts, beyond the menus' own."""
        return []

    # ---- copy, export, hand-outs ----

    def copy_menu_title(self) -> str:
        """Edit → Copy …'s title: what is copied ("Copy matrix as" in the workbench)."""
        return tr("Copy as")

    def copy_formats(self) -> dict[str, str]:
        """Format id → menu text ("text": "Text", "latex": "LaTeX" ...) for Edit → Copy."""
        return {}

    def copy(self, fmt: str) -> str | None:
        """Copy in ``fmt`` to the clipboard; the text copied, or None."""
        return None

    def export_widget(self) -> QWidget:
        """What File → Export screenshot writes."""
        return self

    def goal_html(self, step, lang: str) -> str:
        """The exercise's goal as rich text for the player (the kind's plain goal text,
        escaped, its "Goal:" in bold as the workbench writes it, unless the lab words it
        itself)."""
        text = self.lesson_kind.goal_text(step, lang)
        label = tr_lang(lang, "Goal:")
        if text.startswith(label):
            return f"<b>{html.escape(label)}</b>{html.escape(text[len(label) :])}"
        return html.escape(text)

    # A hand-out page (``screenshot --sheet``) is built from the four methods below and
    # nothing else of the lab: its figure, the goal line, the known matrices, and the view
    # settings it is drawn with (``reset_view_settings``). The page resizes the figure (the
    # lab around it is hidden meanwhile) and then calls ``fit_figure``.

    def figure_widget(self) -> QWidget:
        """The clean figure of a hand-out page: what the student looks at, without a control
        (a canvas without its toolbar and step-through buttons, a 3D view). A figure that is
        or holds an OpenGL view is printed as a raster of its framebuffer at the printer's
        resolution (OpenGL has no vector form); the rest is printed as vectors."""
        return self.export_widget()

    def fit_figure(self) -> None:
        """Frame the figure's content for the size the page gave it (the shape and the
        target in view); a lab whose picture keeps its framing on resize does nothing."""

    def sheet_goal_html(self, step, lang: str) -> str:
        """The exercise's goal as printed under the task (rich text; "" for none). Not a
        matrix the exercise asks for: on paper, with no lab to build it in, it would often be
        the answer itself ("build (M⁻¹)ᵀ")."""
        if step.exercise is None or step.exercise.typed:
            return ""
        return self.goal_html(step, lang)

    def sheet_matrices(self, step, solved: bool, lang: str) -> list[SheetMatrices]:
        """The matrices a student knows from ``step`` (the starting stack's factors and
        product, a starting pose's factors), typeset row by row; with ``solved`` also the
        solution's (``SheetMatrices.solution``). Only what the step's own panels show: a
        matrix a step hides on purpose is not printed either."""
        return []

    # ---- lessons ----

    def apply_step(self, step, *, label: str | None = None) -> None:
        """Put a lesson step's state into the lab: its undo stack is cleared, or, with a
        ``label`` (Reset step), the change is one undo step."""
        self._enter_lesson_view()
        self.lesson_kind.apply_state(self.document, step.state, label=label)
        self.set_visible_panels(step.state.panels)
        self._lesson_view = self.view_state()

    # A lesson step sets view settings (the convention, "Steps" ...); they are the step's, not
    # the user's: a document of the user's own (New, Open) goes back to the user's, and the
    # user's are what is remembered. What the user changes meanwhile is the user's.

    def view_state(self) -> dict:
        """The view settings a lesson step may set, by name (none by default)."""
        return {}

    def set_view_state(self, values: dict) -> None:
        """Set some of the settings ``view_state`` names."""

    def _enter_lesson_view(self) -> None:
        now = self.view_state()
        if self._user_view is None:
            self._user_view = dict(now)
        else:  # what the user changed since the last step is the user's own
            for name, value in now.items():
                if value != (self._lesson_view or {}).get(name, value):
                    self._user_view[name] = value

    def user_view_state(self) -> dict:
        """The view settings as the user chose them: those still as a lesson step set them
        are the user's from before the lesson."""
        now = self.view_state()
        if self._user_view is None or self._lesson_view is None:
            return now
        return {
            name: self._user_view.get(name, value)
            if value == self._lesson_view.get(name, object())
            else value
            for name, value in now.items()
        }

    def take_view_from(self, old: QtLab) -> None:
        """Built again (another language) over ``old``'s document: its view settings, and
        which of them a lesson step set."""
        self._user_view, self._lesson_view = old._user_view, old._lesson_view
        now = old.view_state()
        if now and now != self.view_state():
            self.set_view_state(now)

    def leave_lesson_view(self) -> None:
        """A document of the user's own replaces the lesson's: the user's view settings."""
        if self._user_view is None:
            return
        back = self.user_view_state()
        self._user_view = self._lesson_view = None
        changed = {k: v for k, v in back.items() if self.view_state().get(k) != v}
        if changed:
            self.set_view_state(changed)

    def show_target(self, target) -> None:
        """Draw an exercise's target (what its lesson kind's ``target(step)`` gives), or
        stop drawing one (None). A lab without a picture of targets ignores it."""

    def apply_cli(self, args) -> None:
        """The command line's state (--stack, --euler, --quat); ValueError when it is bad."""
        if self.info.apply_cli is not None:
            self.info.apply_cli(self.document, args)

    def panel_widgets(self) -> dict[str, tuple[QWidget, ...]]:
        """Panel name (as lesson steps name them) → the widgets that make it up."""
        return {}

    def set_visible_panels(self, panels) -> None:
        """Show the panels named in ``panels`` and hide the others.

        Only one lab of a window shows a lesson step's choice of panels: the one the lesson
        set them in last. When a step (or the player) hides panels here, every other lab of
        the window that still hides some gets all of them back, so a lesson that moved on
        to another lab leaves none behind with tabs missing."""
        panels = set(panels)
        if panels >= set(self.info.panels):
            _partial_labs.pop(id(self), None)
        else:
            _release_other_labs(self)
            _partial_labs[id(self)] = weakref.ref(self)
        for name, widgets in self.panel_widgets().items():
            for widget in widgets:
                _set_panel_visible(self, widget, name in panels)

    def visible_panels(self) -> tuple[str, ...]:
        """The panels a student would see now (tests, the screenshot check)."""
        out = []
        for name, widgets in self.panel_widgets().items():
            for widget in widgets:
                tabs = _tab_widget_of(widget, self)
                if tabs is not None:
                    shown = tabs.isTabVisible(tabs.indexOf(widget)) and tabs.isVisibleTo(self)
                else:
                    shown = widget.isVisibleTo(self)
                if shown:
                    out.append(name)
                    break
        return tuple(out)

    # ---- view settings, kept in QSettings ----

    def save_settings(self, settings: QSettings) -> None:
        pass

    def reset_view_settings(self) -> None:
        """The default view settings (screenshots and hand-outs look the same every time)."""

    def restore_settings(self, settings: QSettings) -> None:
        pass

    def read_settings(self, settings: QSettings, defaults, names) -> dict:
        """The values of ``names`` kept under this lab's id, each of its default's type (INI
        files give strings: "true", "1.5"); an unreadable value falls back to its default, so
        a hand-edited settings file never keeps the app from starting."""
        values = {}
        for name in names:
            default = getattr(defaults, name)
            raw = settings.value(f"{self.lab_id}/{name}", default)
            try:
                if isinstance(default, bool):
                    value = raw if isinstance(raw, bool) else str(raw).lower() in ("true", "1")
                else:
                    value = type(default)(raw)
            except (TypeError, ValueError):
                value = default
            values[name] = value
        return values

    def reset_document(self) -> None:
        """File → New for this lab: a fresh document, as one undo step, with every panel
        shown (the new document is no lesson step's)."""
        self.document.reset()
        self.set_visible_panels(self.info.panels)


# ---- panel visibility inside splitters and tab widgets ----------------------------------------

# The labs that hide some of their panels now (a lesson step's choice), by id.
_partial_labs: dict[int, weakref.ref] = {}


def _release_other_labs(lab: QtLab) -> None:
    """Every other lab of ``lab``'s window shows all its panels again."""
    for key, ref in list(_partial_labs.items()):
        other = ref()
        if other is None or not shiboken6.isValid(other):
            _partial_labs.pop(key, None)
        elif other is not lab and other.window() is lab.window():
            other.set_visible_panels(other.info.panels)


def _set_panel_visible(lab: QWidget, widget: QWidget, visible: bool) -> None:
    tabs = _tab_widget_of(widget, lab)
    if tabs is not None:
        tabs.setTabVisible(tabs.indexOf(widget), visible)
        tabs.setVisible(any(tabs.isTabVisible(i) for i in range(tabs.count())))
        _sync_containers(tabs, lab)
        return
    widget.setVisible(visible)
    _sync_containers(widget, lab)


def _tab_widget_of(widget: QWidget, lab: QWidget) -> QTabWidget | None:
    # A page of a QTabWidget sits in the tab widget's internal QStackedWidget.
    stacked = widget.parentWidget()
    tabs = stacked.parentWidget() if stacked is not None else None
    if isinstance(tabs, QTabWidget) and tabs is not lab and tabs.indexOf(widget) >= 0:
        return tabs
    return None


def _is_page(widget: QWidget) -> bool:
    """A page of a tab widget (or any stacked widget): its visibility is the stack's."""
    return isinstance(widget.parentWidget(), QStackedWidget)


def _sync_containers(widget: QWidget, lab: QWidget) -> None:
    """Hide a splitter or plain box whose children are all hidden, so it leaves no blank
    space; show it again as soon as one child is back. A tab page is never shown or hidden
    here: the tab widget shows the current page only, and a page shown behind its back
    would show through the other tabs."""
    parent = widget.parentWidget()
    while parent is not None and parent is not lab and not _is_page(parent):
        if isinstance(parent, QSplitter):
            children = [parent.widget(i) for i in range(parent.count())]
        elif type(parent) is QWidget:
            children = parent.findChildren(
                QWidget, options=Qt.FindChildOption.FindDirectChildrenOnly
            )
        else:
            return
        if children:
            parent.setVisible(any(c.isVisibleTo(parent) for c in children))
        parent = parent.parentWidget()
