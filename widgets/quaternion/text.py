"""Numbers, quaternions and matrices as rich text for the quaternion lab's panels.

Formatting only: the values come from ``state.quaternion``; the forms (exact ½ and √2/2, a
fixed number of decimals) from ``state.formatting``.
"""

from __future__ import annotations

import html
import math

import numpy as np

from state.formatting import format_number, format_quaternion


class Fmt:
    """Formats with the lab's decimals and exact-forms setting."""

    def __init__(self, decimals: int = 3, exact: bool = True) -> None:
        self.decimals = decimals
        self.exact = exact

    def num(self, x: float) -> str:
        return format_number(float(x), self.decimals, self.exact).replace("-", "−")

    def vec(self, v) -> str:
        return "(" + ", ".join(self.num(c) for c in np.ravel(v)) + ")"

    def quat(self, q) -> str:
        """w + xi + yj + zk."""
        return format_quaternion(q, self.decimals, self.exact).replace("-", "−")

    def angle(self, radians: float) -> str:
        """Both units, as everywhere an angle is read: 120° (2.094 rad)."""
        deg = math.degrees(radians)
        return f"{format_number(deg, min(self.decimals, 2), False).replace('-', '−')}° " + (
            f"({format_number(radians, self.decimals, False).replace('-', '−')} rad)"
        )

    def matrix(self, m, highlight=None) -> str:
        """A matrix as an HTML table between bars; ``highlight`` cells (row, col) in bold."""
        rows = []
        cells_hl = set(highlight or ())
        for i, row in enumerate(np.asarray(m)):
            tds = []
            for j, x in enumerate(row):
                text = html.escape(self.num(x))
                if (i, j) in cells_hl:
                    text = f"<b>{text}</b>"
                tds.append(f"<td align='right'>&nbsp;{text}&nbsp;</td>")
            rows.append("<tr>" + "".join(tds) + "</tr>")
        return (
            "<table cellspacing='0' cellpadding='1' style='border-left: 1px solid gray; "
            "border-right: 1px solid gray'>" + "".join(rows) + "</table>"
        )


def esc(text: str) -> str:
    return html.escape(text)
