"""The heads-up overlay: lines of text drawn into a rendered frame, readable by a viewer.

Text is rasterised with Pillow (a dependency of matplotlib) in DejaVu Sans Mono, the font matplotlib
ships in its package data, so nothing is fetched from the system; if that file is missing, Pillow's own
bundled default font is used. Each distinct line is rasterised once into an alpha mask and cached, so a
frame whose lines repeat (everything but the clock) costs a few array blends.

The panel sits in the top-left corner: the frame is darkened behind it and the text drawn in white.
"""

from __future__ import annotations

import importlib.util
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

_FONT_FILE = Path("mpl-data", "fonts", "ttf", "DejaVuSansMono.ttf")
PANEL_SHADE = 0.4  # the scene behind the panel keeps this fraction of its brightness
_CACHE_LINES = 64  # distinct lines kept rasterised: the HUD's steady lines stay, the clock's pass through


def font_path() -> Path | None:
    """matplotlib's bundled DejaVu Sans Mono, found without importing matplotlib; None if absent."""
    spec = importlib.util.find_spec("matplotlib")
    for folder in (spec.submodule_search_locations or []) if spec else []:
        path = Path(folder) / _FONT_FILE
        if path.is_file():
            return path
    return None


@lru_cache(maxsize=8)
def _font(size: int):
    from PIL import ImageFont

    path = font_path()
    if path is not None:
        return ImageFont.truetype(str(path), size)
    return ImageFont.load_default(size)


def format_lines(fields: Mapping[str, object]) -> list[str]:
    """'key: value' lines in the mapping's order; a key starting with '_' is shown as its value only."""
    lines = []
    for key, value in fields.items():
        text = " ".join(str(value).split())  # one line each: newlines would break the layout
        lines.append(text if str(key).startswith("_") else f"{key}: {text}")
    return lines


@dataclass(frozen=True)
class Layout:
    """Where the panel's text goes, for a frame height [pixels]."""

    font_size: int
    margin: int
    line_height: int

    @classmethod
    def for_height(cls, height: int) -> Layout:
        size = max(8, round(height / 36))  # 13 px text on a 480-pixel frame
        return cls(font_size=size, margin=max(2, size // 2), line_height=round(size * 1.3))


class Overlay:
    """Draws lines of text into RGB frames of one height (a `VideoRecorder` owns one).

    height: frame height [pixels], which sets the font size. max_width_fraction: the panel's widest
    extent as a fraction of the frame width; longer lines are clipped.
    """

    def __init__(self, height: int, max_width_fraction: float = 0.62) -> None:
        self.layout = Layout.for_height(height)
        self._font = _font(self.layout.font_size)
        self._fraction = max_width_fraction
        self._masks: OrderedDict[str, np.ndarray] = OrderedDict()

    def mask(self, line: str) -> np.ndarray:
        """The line's glyph coverage: (line_height, text width) float32 in [0, 1]."""
        cached = self._masks.get(line)
        if cached is not None:
            self._masks.move_to_end(line)
            return cached
        from PIL import Image, ImageDraw

        width = max(1, int(np.ceil(self._font.getlength(line))) + 1)
        image = Image.new("L", (width, self.layout.line_height), 0)
        ImageDraw.Draw(image).text((0, 0), line, fill=255, font=self._font)
        mask = np.asarray(image, dtype=np.float32) / 255.0
        self._masks[line] = mask
        if len(self._masks) > _CACHE_LINES:
            self._masks.popitem(last=False)
        return mask

    def panel_box(self, frame_shape: tuple[int, ...], lines: list[str]) -> tuple[int, int, int, int]:
        """(top, left, bottom, right) of the darkened panel for these lines, in pixels."""
        height, width = frame_shape[:2]
        m, lh = self.layout.margin, self.layout.line_height
        text_width = max((self.mask(line).shape[1] for line in lines), default=0)
        right = min(width, int(width * self._fraction), 2 * m + text_width)
        bottom = min(height, 2 * m + lh * len(lines))
        return 0, 0, bottom, right

    def draw(self, frame: np.ndarray, fields: Mapping[str, object] | list[str]) -> np.ndarray:
        """Draw `fields` (a mapping, see `format_lines`, or ready lines) into `frame` in place; return it.

        frame: (height, width, 3) uint8, writable.
        """
        lines = list(fields) if isinstance(fields, list) else format_lines(fields)
        if not lines:
            return frame
        top, left, bottom, right = self.panel_box(frame.shape, lines)
        if bottom <= top or right <= left:
            return frame
        panel = frame[top:bottom, left:right].astype(np.float32)
        panel *= PANEL_SHADE  # darken so white text reads on any scene
        m, lh = self.layout.margin, self.layout.line_height
        for row, line in enumerate(lines):
            y = m + row * lh
            if y >= panel.shape[0]:
                break
            glyphs = self.mask(line)
            h = min(glyphs.shape[0], panel.shape[0] - y)
            w = min(glyphs.shape[1], panel.shape[1] - m)
            if h <= 0 or w <= 0:
                continue
            alpha = glyphs[:h, :w, None]
            region = panel[y:y + h, m:m + w]
            region += (255.0 - region) * alpha
        frame[top:bottom, left:right] = panel.astype(np.uint8)
        return frame

    def line_origin(self, row: int) -> tuple[int, int]:
        """(y, x) of the top-left pixel of text line `row` in the frame."""
        return self.layout.margin + row * self.layout.line_height, self.layout.margin
