"""The heads-up overlay's text is really in the frames, readable after H.264 encoding."""

from __future__ import annotations

import numpy as np
from render_scene import decoded_frames, make_physics

from sitrobot.render.cameras import CameraView
from sitrobot.render.overlay import PANEL_SHADE, Overlay, font_path, format_lines
from sitrobot.render.video import VideoRecorder

HUD = {"condition": "dependent", "V, H": "4, 2", "transformation": "max_joint"}


def coverage(frame: np.ndarray, base: np.ndarray, overlay: Overlay, row: int, width: int) -> np.ndarray:
    """Recover the glyph coverage of text line `row` from a frame with the HUD and one without it.

    The panel is base * PANEL_SHADE blended towards white by coverage a: pixel = d + (255 - d) * a.
    """
    y, x = overlay.line_origin(row)
    h = overlay.layout.line_height
    drawn = frame[y:y + h, x:x + width].astype(float).mean(axis=2)
    dark = PANEL_SHADE * base[y:y + h, x:x + width].astype(float).mean(axis=2)
    return np.clip((drawn - dark) / (255.0 - dark), 0, 1)


def similarity(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a - a.mean(), b - b.mean()
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


def test_the_bundled_font_is_used():
    path = font_path()
    assert path is not None and path.name == "DejaVuSansMono.ttf" and path.is_file()


def test_format_lines_keeps_order_and_flattens_newlines():
    assert format_lines({"b": 1, "a": "x\ny", "_note": "plain"}) == ["b: 1", "a: x y", "plain"]


def test_overlay_changes_only_its_panel_and_draws_the_given_glyphs():
    physics = make_physics()
    view = CameraView(physics, "overhead", 320, 240)
    base = view.render().copy()
    frame = base.copy()
    overlay = Overlay(240)
    overlay.draw(frame, HUD)
    lines = format_lines(HUD)
    top, left, bottom, right = overlay.panel_box(frame.shape, lines)
    outside = np.ones(frame.shape[:2], bool)
    outside[top:bottom, left:right] = False
    assert np.array_equal(frame[outside], base[outside])
    assert (frame[top:bottom, left:right].astype(int) - base[top:bottom, left:right]).any()
    for row, line in enumerate(lines):
        mask = overlay.mask(line)
        seen = coverage(frame, base, overlay, row, mask.shape[1])
        assert np.abs(seen - mask).max() < 0.02  # exactly the glyphs, up to uint8 rounding


def test_hud_text_survives_encoding_and_the_simulated_time_is_added(tmp_path):
    path = tmp_path / "hud.mp4"
    physics = make_physics(speed=0.0)  # a still scene: the frames without HUD stay comparable
    base = CameraView(physics, "overhead", 320, 240).render().copy()
    with VideoRecorder(path, fps=10, width=320, height=240) as recorder:
        recorder.capture(physics, HUD)
    _, frames = decoded_frames(path)
    overlay = Overlay(240)
    lines = [*format_lines(HUD), "simulated time: 0.00 s"]
    wrong = ["condition: independent", "V, H: 9, 7", "transformation: min_risk", "simulated time: 88.88 s"]
    for row, (line, other) in enumerate(zip(lines, wrong, strict=True)):
        mask = overlay.mask(line)
        width = max(mask.shape[1], overlay.mask(other).shape[1])
        seen = coverage(frames[0], base, overlay, row, width)

        def padded(m, width=width):
            return np.pad(m, ((0, 0), (0, width - m.shape[1])))

        right, decoy = similarity(seen, padded(mask)), similarity(seen, padded(overlay.mask(other)))
        assert right > 0.95 and right > decoy + 0.1, (line, right, decoy)


def test_long_lines_and_many_lines_are_clipped_to_the_frame():
    frame = np.full((48, 64, 3), 128, np.uint8)
    Overlay(48).draw(frame, {f"key {k}": "x" * 200 for k in range(20)})
    assert frame.shape == (48, 64, 3) and frame.max() > 200 and frame.min() < 60
