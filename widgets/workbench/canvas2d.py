"""The 2D canvas: the shape before and after the stack, the moved frame, points and vectors.

Drawing is batched so that an edit repaints in about the time a hand-written QPainter
widget needs (see ``bench/run.py``): every kind of thing (the intermediate shapes, the
frames, the labels ...) is one scene item that paints all its pieces in one ``paint()``
call, the grid and axes are cached as pixmaps, and the view range is changed only on an
explicit reset, a new shape, or when an edit makes the content leave the view or shrink to
a sixth of it (not during a drag: a slider held down only grows the view, and the check that
could zoom back in waits until the drag ends). Arrowheads, dots and labels are drawn in
device pixels, so they keep their size when the student zooms.

Vertex drag: a press near a vertex of the ghost (the original shape) moves that original
vertex; a press near a vertex of the transformed shape moves the transformed vertex, and
the original follows through M⁻¹ (only when M is invertible: a singular M has no way back,
so those vertices are then not draggable). The ghost wins when both are under the cursor.
Drags snap to a grid step of a few pixels, so integer coordinates are easy to hit. One
drag is one undo step.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QEvent, QPointF, QRectF, Qt, QTimer
from PySide6.QtGui import (
    QBrush,
    QColor,
    QKeySequence,
    QPalette,
    QPen,
    QShortcut,
)
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QGraphicsItem,
    QGraphicsScene,
    QGraphicsView,
    QHBoxLayout,
    QLabel,
    QSizePolicy,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from state import i18n
from state.i18n import N_, tr
from state.workbench.shapes import SHAPES, vertex_name
from transforms import homogeneous
from transforms.analysis import inverse
from transforms.errors import SingularMatrixError
from widgets import style
from widgets.common.binding import subscribe, updating
from widgets.workbench.canvas_layers import (
    FIT_MARGIN,
    HIT_RADIUS_PX,
    MERGE_POLL_MS,
    REFIT_SMALL,
    Z_FRAME,
    Z_GHOST,
    Z_HOVER,
    Z_INTERMEDIATE,
    Z_LABELS,
    Z_POINTS,
    Z_SHAPE,
    ArrowLayer,
    CanvasViewBox,
    DotLayer,
    LabelLayer,
    PolygonLayer,
    clamped,
    css_color,
    faded,
    label_number,
    merge_open,
    pixel_pen,
    quiet,
    rect_of,
)


class QtCanvas2D(QWidget):
    """The workbench's 2D view. Reads the document, writes back only through its intents."""

    def __init__(self, workbench, parent=None) -> None:
        super().__init__(parent)
        self.workbench = workbench
        self.setObjectName("canvas2d")
        self.setAccessibleName(tr("2D canvas"))
        self._drag = None  # (kind, index, offset_x, offset_y, inverse or None, merge_key)
        self._drag_ids = itertools.count(1)
        self._hover_key = None
        self._all_steps_rect: QRectF | None = None
        self._intermediates: list[np.ndarray] | None = None
        self._inverse_cache = None  # (bytes of the shown matrix, inverse or reason)
        self._hidden_intermediate = None
        self._style_cache = None  # (n, pens, brushes, tag colours) of the intermediate shapes
        self._merge_timer = QTimer(self)
        self._merge_timer.setSingleShot(True)
        self._merge_timer.setInterval(MERGE_POLL_MS)
        self._merge_timer.timeout.connect(self._on_merge_poll)

        self._build_toolbar()
        self._build_plot()
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        layout.addLayout(self._toolbar)
        layout.addWidget(self.plot, 1)

        subscribe(
            self,
            [
                (workbench.stack_changed, self._on_stack_change),
                (workbench.step_changed, self._on_step_change),
                (workbench.shape_changed, self._on_shape_change),
                (workbench.points_changed, self._on_points_change),
                (workbench.settings_changed, self._on_settings_change),
            ],
        )

        self._apply_palette()
        self._sync_toolbar()
        self.fit_view()

    # -- construction --

    def _build_toolbar(self) -> None:
        bar = QHBoxLayout()
        bar.setContentsMargins(4, 2, 4, 0)
        label = QLabel(tr("Shape:"))
        self.shape_chooser = QComboBox()
        self.shape_chooser.setObjectName("shapeChooser")
        self.shape_chooser.setAccessibleName(tr("Shape"))
        lang = i18n.language()
        for name, shape in SHAPES.items():
            self.shape_chooser.addItem(shape.title(lang), name)
        self.shape_chooser.addItem(tr("Edited shape"), None)
        label.setBuddy(self.shape_chooser)
        self.shape_chooser.currentIndexChanged.connect(self._on_shape_chosen)
        bar.addWidget(label)
        bar.addWidget(self.shape_chooser)
        bar.addSpacing(8)

        self._toggles: dict[str, QCheckBox] = {}
        for setting, text, tip, name in (
            ("show_ghost", N_("Ghost"), N_("Show the original as a ghost"), "showGhostButton"),
            (
                "show_intermediates",
                N_("Steps"),
                N_("Show intermediate shapes"),
                "showIntermediatesButton",
            ),
            ("show_frame", N_("Frame"), N_("Show the moved coordinate frame"), "showFrameButton"),
        ):
            # Check boxes, not tool buttons: their state reads at a glance in every style.
            button = QCheckBox(tr(text))
            button.setToolTip(tr(tip))
            button.setAccessibleName(tr(tip))
            button.setObjectName(name)
            button.toggled.connect(lambda on, s=setting: self._on_toggle(s, on))
            bar.addWidget(button)
            self._toggles[setting] = button
        bar.addStretch(1)
        self.reset_button = QToolButton()
        self.reset_button.setObjectName("resetViewButton")
        self.reset_button.setText(tr("Reset view"))
        tip = tr("Fit the view to the shapes (Home, or double-click the canvas)")
        self.reset_button.setToolTip(tip)
        self.reset_button.setAccessibleName(tr("Reset view"))
        self.reset_button.clicked.connect(self.fit_view)
        bar.addWidget(self.reset_button)
        self._toolbar = bar

    def _build_plot(self) -> None:
        self.view_box = CanvasViewBox()
        self.plot = pg.PlotWidget(viewBox=self.view_box)
        self.plot.setObjectName("canvasPlot")
        self.plot.setAccessibleName(tr("Canvas"))
        self.plot.setToolTip(
            tr(
                "Drag a vertex to move it; drag elsewhere to pan, wheel to zoom, "
                "double-click or Home to fit"
            )
        )
        self.plot.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.plot.setMinimumSize(240, 200)
        self.plot.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        # Items antialias themselves where it is cheap (a few polygons); the grid does not need it.
        self.plot.setAntialiasing(False)
        self.plot_item = self.plot.getPlotItem()
        self.plot_item.hideButtons()
        self.plot_item.setMenuEnabled(False)
        self.plot_item.setLabel("bottom", "x")
        self.plot_item.setLabel("left", "y")
        self.plot_item.showGrid(x=True, y=True, alpha=0.22)
        vb = self.view_box
        vb.setAspectLocked(True, 1.0)
        vb.disableAutoRange()
        vb.setMenuEnabled(False)
        vb.drag_handler = self._handle_drag
        # Double-click is caught at the Qt level: pyqtgraph's own double-click detection
        # depends on the order of press events, which differs between platforms.
        self.plot.viewport().installEventFilter(self)
        for name in ("left", "bottom"):
            # Grid and tick labels change only with the range; as pixmaps, an edit of the
            # shapes repaints them by a blit instead of replaying every grid line and label.
            self.plot_item.getAxis(name).setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

        self._axis_x = pg.InfiniteLine(pos=0, angle=0, movable=False)
        self._axis_y = pg.InfiniteLine(pos=0, angle=90, movable=False)
        for line in (self._axis_x, self._axis_y):
            line.setZValue(1)
            vb.addItem(line, ignoreBounds=True)

        self.intermediate_layer = PolygonLayer(Z_INTERMEDIATE)
        # Smooth 1 px outlines over plain fills: as good to the eye, and measured at a
        # quarter of the cost of antialiased translucent fills for ten or a hundred shapes.
        self.intermediate_layer.fill_antialias = False
        self.intermediate_layer.pad_px = 32.0  # room for the step numbers' text
        self.ghost_layer = PolygonLayer(Z_GHOST)
        self.shape_layer = PolygonLayer(Z_SHAPE)
        self.frame_layer = ArrowLayer(Z_FRAME)
        self.vector_layer = ArrowLayer(Z_POINTS)
        self.dot_layer = DotLayer(Z_POINTS + 1)
        self.label_layer = LabelLayer(Z_LABELS)
        self.hover_layer = LabelLayer(Z_HOVER, boxed=True)
        self.hover_layer.pad_px = 180.0  # "A' = (2.333, -1.667)" and its box
        for item in (
            self.intermediate_layer,
            self.ghost_layer,
            self.shape_layer,
            self.frame_layer,
            self.vector_layer,
            self.dot_layer,
            self.label_layer,
            self.hover_layer,
        ):
            vb.addItem(item, ignoreBounds=True)

        # One rectangle around all changed items repaints faster than Qt's minimal region
        # (measured 1.5 ms against 2.1 ms per edit), and a handful of items needs no index.
        self.plot.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.BoundingRectViewportUpdate)
        self.plot.scene().setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.plot.scene().sigMouseMoved.connect(self._on_mouse_moved)
        shortcut = QShortcut(QKeySequence(Qt.Key.Key_Home), self.plot)
        shortcut.setContext(Qt.ShortcutContext.WidgetShortcut)
        shortcut.activated.connect(self.fit_view)

    def eventFilter(self, obj, event) -> bool:
        if (
            event.type() == QEvent.Type.MouseButtonDblClick
            and event.button() == Qt.MouseButton.LeftButton
        ):
            self.fit_view()
            return True
        return super().eventFilter(obj, event)

    # -- colours --

    def changeEvent(self, event) -> None:
        if event.type() in (QEvent.Type.PaletteChange, QEvent.Type.StyleChange):
            self._apply_palette()
        super().changeEvent(event)

    def _apply_palette(self) -> None:
        if not hasattr(self, "hover_layer"):
            return  # a palette change while the constructor is still building the plot
        pal = self.palette()
        self._fg = QColor(style.fg(pal))
        self._bg = QColor(style.bg(pal))
        self._dark = style.is_dark(pal)
        self.plot.setBackground(self._bg)
        for name in ("left", "bottom"):
            axis = self.plot_item.getAxis(name)
            axis.setPen(pg.mkPen(self._fg))
            axis.setTextPen(pg.mkPen(self._fg))
        axis_pen = pg.mkPen(faded(self._fg, 150), width=1)
        self._axis_x.setPen(axis_pen)
        self._axis_y.setPen(axis_pen)
        self.hover_layer.box_brush = QBrush(pal.color(QPalette.ColorRole.ToolTipBase))
        self.hover_layer.box_pen = QPen(faded(pal.color(QPalette.ColorRole.ToolTipText), 110))
        self._hover_text_color = pal.color(QPalette.ColorRole.ToolTipText)
        self._redraw_all()

    def shape_fill_color(self) -> QColor:
        return css_color(style.COLORS["shape_fill"])

    # -- handlers: one per kind of change --

    @quiet
    def _on_stack_change(self, old, new) -> None:
        self._intermediates = None
        self._all_steps_rect = None
        self._inverse_cache = None
        self._update_intermediates()
        self._update_shown()
        if self._drag is None:
            self._keep_in_view()

    @quiet
    def _on_step_change(self) -> None:
        self._update_shown()
        if (
            self.workbench.settings.show_intermediates
            and self._coinciding_intermediate() != self._hidden_intermediate
        ):
            self._update_intermediates()
        if self._drag is None:
            # During Play a rotation sweeps outside the rectangle of the whole steps; grow
            # the view rather than refit, so the picture does not jump back and forth.
            self._keep_in_view(grow_only=True)

    @quiet
    def _on_shape_change(self) -> None:
        self._intermediates = None
        self._all_steps_rect = None
        self._update_ghost()
        self._update_intermediates()
        self._update_shown()
        if self._drag is None:
            self.fit_view()

    @quiet
    def _on_points_change(self) -> None:
        self._all_steps_rect = None
        self._update_shown()
        self._keep_in_view()

    @quiet
    def _on_settings_change(self, old, new) -> None:
        self._sync_toolbar()
        if old.show_ghost != new.show_ghost:
            self._update_ghost()
        if old.show_intermediates != new.show_intermediates or old.reading != new.reading:
            self._update_intermediates()
        if (
            old.reading != new.reading
            or old.show_frame != new.show_frame
            or old.show_ghost != new.show_ghost
            or old.decimals != new.decimals
            or old.exact != new.exact
        ):
            self._inverse_cache = None
            self._update_shown()
        self._hover_key = None
        self.hover_layer.set_labels([])

    def _sync_toolbar(self) -> None:
        s = self.workbench.settings
        for setting, button in self._toggles.items():
            on = bool(getattr(s, setting))
            if button.isChecked() != on:
                with updating(button):
                    button.setChecked(on)
        name = self.workbench.shape.name
        index = self.shape_chooser.findData(name) if name else self.shape_chooser.count() - 1
        self.shape_chooser.setCurrentIndex(index)

    # Undo labels stay English in the document; the Edit menu translates them when shown.
    def _on_toggle(self, setting: str, on: bool) -> None:
        if getattr(self.workbench.settings, setting) != on:
            self.workbench.update_settings(**{setting: on})

    def _on_shape_chosen(self, index: int) -> None:
        name = self.shape_chooser.itemData(index)
        if name is None:
            if self.workbench.shape.name is not None:
                self._sync_toolbar()  # "Edited shape" is a state, not a choice
            return
        if name != self.workbench.shape.name:
            self.workbench.set_shape_name(name)

    # -- drawing --

    @quiet
    def _redraw_all(self) -> None:
        self._update_ghost()
        self._update_intermediates()
        self._update_shown()

    def _ghost_pen(self) -> QPen:
        return pixel_pen(QColor(style.COLORS["ghost"]), 1.5, dash=True)

    def _update_ghost(self) -> None:
        wb = self.workbench
        if self.shape_chooser.currentData() != wb.shape.name:
            self._sync_toolbar()
        if not wb.settings.show_ghost:
            self.ghost_layer.set_polygons([], [], [])
            return
        verts = wb.shape.array()
        self.ghost_layer.set_polygons([verts], [self._ghost_pen()], [QBrush(Qt.BrushStyle.NoBrush)])

    def intermediates(self) -> list[np.ndarray]:
        if self._intermediates is None:
            self._intermediates = self.workbench.intermediate_vertices()
        return self._intermediates

    def _update_intermediates(self) -> None:
        if not self.workbench.settings.show_intermediates:
            self.intermediate_layer.set_polygons([], [], [])
            self.intermediate_layer.set_tags([])
            return
        shapes = self.intermediates()
        n = len(shapes)
        self._hidden_intermediate = hidden = self._coinciding_intermediate()
        pens, brushes = self._intermediate_style(n)
        keep = [i for i in range(n) if i != hidden]
        polygons = [shapes[i] for i in keep]
        pens = [pens[i] for i in keep]
        brushes = [brushes[i] for i in keep]
        self.intermediate_layer.set_polygons(polygons, pens, brushes)
        # "1", "2", ... at each shape: after block 1, after blocks 1–2, ...
        # All centres in one numpy call and the colours from the cache: a 100-block stack
        # would otherwise spend half a millisecond of every edit on the tags alone.
        centres = np.asarray(shapes, dtype=float).mean(axis=1).tolist() if n else []
        colors = self._style_cache[3]
        self.intermediate_layer.set_tags((*centres[i], str(i + 1), colors[i]) for i in keep)

    def _intermediate_style(self, n: int):
        """Pens and brushes of n fading shapes; they depend only on n, so edits reuse them."""
        if self._style_cache is None or self._style_cache[0] != n:
            pens, brushes = [], []
            for i in range(n):
                color = style.intermediate_color(i, n)
                pens.append(pixel_pen(color, 1.0))
                brushes.append(QBrush(faded(color, color.alpha() // 6)))
            self._style_cache = (n, pens, brushes, [faded(p.color(), 255) for p in pens])
        return self._style_cache[1], self._style_cache[2]

    def _coinciding_intermediate(self) -> int | None:
        """The intermediate shape that is the shown shape itself, so it is not drawn twice
        (under the translucent fill it would tint the result with its own colour)."""
        wb = self.workbench
        n = len(wb.stack.blocks)
        if wb.step is None:
            return n - 1 if n else None
        if wb.settings.reading == "fixed" and wb.step == int(wb.step) and wb.step >= 1:
            return int(wb.step) - 1
        return None

    def _frames(self) -> list[tuple[np.ndarray, bool]]:
        """(origin, x tip, y tip) per drawn frame; True for the current one."""
        wb = self.workbench
        if not wb.settings.show_frame:
            return []
        unit = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
        current = wb.shown_matrix()
        frames = []
        if wb.settings.reading == "moving":
            n = len(wb.stack.blocks)
            k = n if wb.step is None else int(math.floor(wb.step))
            for m in wb.moving_frames()[: k + 1]:
                if not np.array_equal(m, current):
                    frames.append((homogeneous.transform_points(m, unit), False))
        frames.append((homogeneous.transform_points(current, unit), True))
        return frames

    def _update_shown(self) -> None:
        wb = self.workbench
        verts = wb.transformed_vertices()
        # Kept for the range check, hover and picking, which run far more often than edits.
        self._shown_vertices = verts
        self._moved_points = wb.transformed_points()
        self._frame_points = self._frames()
        self.shape_layer.set_polygons(
            [verts],
            [pixel_pen(QColor(style.COLORS["shape"]), 2.0)],
            [QBrush(self.shape_fill_color())],
        )

        arrows, dots, labels = [], [], []
        frames = self._frame_points
        n_old = sum(1 for _, cur in frames if not cur)
        fx, fy = QColor(style.COLORS["frame_x"]), QColor(style.COLORS["frame_y"])
        old_index = 0
        for pts, is_current in frames:
            (ox, oy), (xx, xy), (yx, yy) = pts
            if is_current:
                alpha, width = 255, 2.5
            else:
                # Older frames of the moving reading fade towards the first one.
                alpha, width = int(70 + 110 * (old_index + 1) / max(n_old, 1)), 1.5
                old_index += 1
            arrows.append((ox, oy, xx, xy, faded(fx, alpha), width, False))
            arrows.append((ox, oy, yx, yy, faded(fy, alpha), width, False))
            dots.append((ox, oy, faded(self._fg, alpha), 2.5, True))
            if is_current:
                labels.append((xx, xy, "x'", fx, xx - ox, xy - oy))
                labels.append((yx, yy, "y'", fy, yx - ox, yy - oy))
        self.frame_layer.set_arrows(arrows)

        shape_color = QColor(style.COLORS["shape"])
        centre = verts.mean(axis=0) if len(verts) else np.zeros(2)
        first_shape_label = len(labels)
        for i, (x, y) in enumerate(verts):
            dots.append((x, y, shape_color, 3.0, True))
            labels.append((x, y, vertex_name(i) + "'", self._fg, x - centre[0], y - centre[1]))
        pairs = []
        if wb.settings.show_ghost:
            ghost = wb.shape.array()
            gc = QColor(style.COLORS["ghost"])
            gcentre = ghost.mean(axis=0)
            for i, (x, y) in enumerate(ghost):
                dots.append((x, y, gc, 2.5, False))
                # Where A' lands on A (the identity, a fixed point) one label says both.
                name = vertex_name(i)
                pairs.append((first_shape_label + i, len(labels), f"{name} = {name}'"))
                labels.append((x, y, name, gc, x - gcentre[0], y - gcentre[1]))

        vectors = []
        point_color, vector_color = QColor(style.COLORS["point"]), QColor(style.COLORS["vector"])
        ghost_color = QColor(style.COLORS["ghost"])
        for index, (p, moved) in enumerate(zip(wb.points, self._moved_points)):
            mx, my = float(moved[0]), float(moved[1])
            name = self._point_name(index)
            if p.is_vector:
                if wb.settings.show_ghost:
                    vectors.append((0.0, 0.0, p.x, p.y, ghost_color, 1.5, True))
                vectors.append((0.0, 0.0, mx, my, vector_color, 2.5, False))
                # Beyond the tip and a little to the side, off the axis the arrow may lie on.
                labels.append((mx, my, name + "'", vector_color, mx + 0.3 * my, my - 0.3 * mx))
            else:
                if wb.settings.show_ghost:
                    dots.append((p.x, p.y, ghost_color, 3.5, False))
                dots.append((mx, my, point_color, 4.0, True))
                labels.append((mx, my, name + "'", point_color, 0.7, 0.7))
        self.vector_layer.set_arrows(vectors)
        self.dot_layer.set_dots(dots)
        self.label_layer.set_labels(labels, pairs)
        if self._hover_key is not None:
            self._refresh_hover()

    def _point_name(self, index: int) -> str:
        return self.workbench.point_name(index)

    # -- the view range --

    def content_rect(self, all_steps: bool = True) -> QRectF:
        """Everything the view should show; with ``all_steps`` also every integer step."""
        wb = self.workbench
        parts = [np.zeros((1, 2)), self._shown_vertices]
        if wb.settings.show_ghost:
            parts.append(wb.shape.array())
            parts.extend(np.array([[p.x, p.y]]) for p in wb.points)
        for pts, _ in self._frame_points:
            parts.append(pts)
        parts.extend(np.asarray(m).reshape(1, 2) for m in self._moved_points)
        if all_steps:
            if self._all_steps_rect is None:
                rect = rect_of(np.vstack([wb.shape.array(), *self.intermediates()]))
                self._all_steps_rect = rect
            rect = rect_of(np.vstack(parts)).united(self._all_steps_rect)
        else:
            rect = rect_of(np.vstack(parts))
        return rect

    def figure_widget(self) -> QWidget:
        """The drawing without the toolbar (hand-outs print it)."""
        return self.plot

    @quiet
    def fit_view(self) -> None:
        self._merge_timer.stop()
        self._set_range(self.content_rect())

    @staticmethod
    def _fitted(rect: QRectF) -> QRectF:
        """The view range that shows ``rect`` (cut to ±MAX_COORD) with a margin."""
        rect = clamped(rect)
        w, h = max(rect.width(), 1.0), max(rect.height(), 1.0)
        c = rect.center()
        w, h = w * (1 + 2 * FIT_MARGIN), h * (1 + 2 * FIT_MARGIN)
        return QRectF(c.x() - w / 2, c.y() - h / 2, w, h)

    def _set_range(self, rect: QRectF) -> None:
        self.view_box.setRange(self._fitted(rect), padding=0.0, update=True)

    @quiet
    def _keep_in_view(self, grow_only: bool = False) -> None:
        """Refit after an edit when the content left the view or became small in it.

        ``grow_only`` (Play, scrubbing) and a drag that is still going on (its undo step is
        open) only widen the view to what left it; the check that may zoom back in runs when
        the drag ends, so a slider held down never makes the picture jump.
        """
        content = clamped(self.content_rect(all_steps=not grow_only))
        view = self.view_box.viewRect()
        dragging = not grow_only and merge_open(self.workbench.undo_stack)
        if dragging:
            self._merge_timer.start()  # look again once the drag is over
        if not view.contains(content):
            self._set_range(content.united(view) if grow_only or dragging else content)
        elif not (grow_only or dragging) and self._too_small(content, view):
            self._set_range(content)

    def _too_small(self, content: QRectF, view: QRectF) -> bool:
        """Whether fitting ``content`` would zoom in more than six times."""
        fitted = self._fitted(content)
        return (
            fitted.width() < REFIT_SMALL * view.width()
            and fitted.height() < REFIT_SMALL * view.height()
        )

    def _on_merge_poll(self) -> None:
        if self._drag is not None:
            return  # the canvas's own vertex drag checks the view on release
        if merge_open(self.workbench.undo_stack):
            if self.isVisible():
                self._merge_timer.start()
            return
        self._keep_in_view()

    def data_to_pixel(self, x: float, y: float) -> QPointF:
        """Where the data point (x, y) is in ``self.plot.grab()``, in (fractional) pixels."""
        scene = self.view_box.mapViewToScene(QPointF(x, y))
        local = self.plot.viewportTransform().map(scene)
        return local + QPointF(self.plot.viewport().pos())

    # -- hover and vertex drag --

    def _handles(self):
        """(kind, index, x, y) of every vertex under the mouse's reach, ghost first."""
        wb = self.workbench
        out = []
        if wb.settings.show_ghost:
            out.extend(("ghost", i, x, y) for i, (x, y) in enumerate(wb.shape.array()))
        out.extend(("shape", i, x, y) for i, (x, y) in enumerate(self._shown_vertices))
        for i, moved in enumerate(self._moved_points):
            out.append(("point", i, float(moved[0]), float(moved[1])))
        return out

    def _pick(self, scene_pos: QPointF):
        handles = self._handles()
        if not handles:
            return None
        t = self.view_box.childGroup.sceneTransform()
        xy = np.array([(h[2], h[3]) for h in handles], dtype=float)
        sx = t.m11() * xy[:, 0] + t.m21() * xy[:, 1] + t.m31()
        sy = t.m12() * xy[:, 0] + t.m22() * xy[:, 1] + t.m32()
        d = np.hypot(sx - scene_pos.x(), sy - scene_pos.y())
        best = int(np.argmin(d))  # argmin returns the first: the ghost wins ties
        return handles[best] if d[best] <= HIT_RADIUS_PX else None

    def _shown_inverse(self):
        """M⁻¹ of the shown matrix, or the reason it has none (cached per shown matrix)."""
        m = self.workbench.shown_matrix()
        key = m.tobytes()
        if self._inverse_cache is None or self._inverse_cache[0] != key:
            try:
                value = inverse(m)
            except SingularMatrixError as exc:
                value = i18n.localize(exc.reason or str(exc))
            self._inverse_cache = (key, value)
        return self._inverse_cache[1]

    def _fmt(self, x: float) -> str:
        s = self.workbench.settings
        return label_number(x, s.decimals, s.exact)

    def _on_mouse_moved(self, scene_pos) -> None:
        if self._drag is not None:
            return
        hit = self._pick(scene_pos)
        key = None if hit is None else (hit[0], hit[1])
        draggable = hit is not None and (
            hit[0] == "ghost" or (hit[0] == "shape" and not isinstance(self._shown_inverse(), str))
        )
        cursor = Qt.CursorShape.OpenHandCursor if draggable else Qt.CursorShape.ArrowCursor
        if self.plot.viewport().cursor().shape() != cursor:
            self.plot.viewport().setCursor(cursor)
        if key == self._hover_key:
            return
        self._hover_key = key
        self._refresh_hover()

    def hover_text(self, kind: str, index: int) -> str:
        """'A' = (3, 1)' for the transformed vertex A, 'A = (2, 2)' for the original."""
        wb = self.workbench
        if kind == "ghost":
            x, y = wb.shape.array()[index]
            name = vertex_name(index)
        elif kind == "shape":
            x, y = self._shown_vertices[index]
            name = vertex_name(index) + "'"
        else:
            x, y = self._moved_points[index]
            name = self._point_name(index) + "'"
        text = f"{name} = ({self._fmt(x)}, {self._fmt(y)})"
        if kind == "shape":
            inv = self._shown_inverse()
            if isinstance(inv, str):
                text += "\n" + tr("the transformed vertex cannot be dragged: {reason}", reason=inv)
        return text

    def _refresh_hover(self) -> None:
        key = self._hover_key
        handles = {(h[0], h[1]): h for h in self._handles()}
        if key is None or key not in handles:
            self._hover_key = None
            self.hover_layer.set_labels([])
            self.plot.viewport().setToolTip("")
            return
        kind, index, x, y = handles[key]
        text = self.hover_text(kind, index).split("\n")[0]
        self.hover_layer.set_labels([(x, y, text, self._hover_text_color, 1.0, 1.0)])
        self.plot.viewport().setToolTip(self.hover_text(kind, index))

    def begin_vertex_drag(self, kind: str, index: int, grab_x=None, grab_y=None) -> bool:
        """Start dragging vertex ``index`` of the ghost or of the transformed shape.

        ``grab_x, grab_y`` is where the mouse took hold (data units); the vertex keeps its
        offset from the mouse, so a drag does not start with a jump.
        """
        wb = self.workbench
        if kind == "ghost":
            x, y = wb.shape.array()[index]
            inv = None
        elif kind == "shape":
            inv = self._shown_inverse()
            if isinstance(inv, str):
                return False
            x, y = self._shown_vertices[index]
        else:
            return False
        gx = x if grab_x is None else grab_x
        gy = y if grab_y is None else grab_y
        key = ("canvas-vertex-drag", id(self), next(self._drag_ids))
        self._drag = (kind, index, x - gx, y - gy, inv, key)
        self._hover_key = None
        self.hover_layer.set_labels([])
        return True

    def drag_vertex_to(self, x: float, y: float, snap: float | None = None) -> None:
        """Move the dragged vertex so that it (ghost) or its image (shape) is at (x, y)."""
        if self._drag is None:
            return
        kind, index, ox, oy, inv, key = self._drag
        tx, ty = x + ox, y + oy
        if snap:
            tx, ty = round(tx / snap) * snap, round(ty / snap) * snap
        if kind == "shape":
            tx, ty = homogeneous.transform_points(inv, np.array([[tx, ty]]))[0]
        self.workbench.move_vertex(index, float(tx), float(ty), merge_key=key)

    def end_vertex_drag(self) -> None:
        if self._drag is None:
            return
        self._drag = None
        self.workbench.undo_stack.end_merge()
        self._keep_in_view()

    def _snap_step(self) -> float:
        """A round step of 2–20 pixels, so a drag lands on values like 2.5 or 3."""
        pw = abs(self.view_box.viewPixelSize()[0]) or 0.01
        return 10 ** math.ceil(math.log10(pw * 2.0))

    def _handle_drag(self, ev) -> bool:
        if ev.button() != Qt.MouseButton.LeftButton:
            return False
        if ev.isStart():
            hit = self._pick(ev.buttonDownScenePos())
            if hit is None or hit[0] == "point":
                return False
            down = self.view_box.mapSceneToView(ev.buttonDownScenePos())
            if not self.begin_vertex_drag(hit[0], hit[1], down.x(), down.y()):
                return False
            self.plot.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
        elif self._drag is None:
            return False
        ev.accept()
        pos = self.view_box.mapSceneToView(ev.scenePos())
        self.drag_vertex_to(pos.x(), pos.y(), snap=self._snap_step())
        if ev.isFinish():
            self.end_vertex_drag()
            self.plot.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
        return True
