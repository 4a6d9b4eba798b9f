"""Cameras and quality presets: the overhead view sees the cart move, the follow view keeps it centred."""

from __future__ import annotations

import json

import numpy as np
import pytest
from render_scene import XML, make_physics, red_centroid_x

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.render.cameras import QUALITIES, CameraView


def drive(physics, seconds: float) -> None:
    while physics.data.time < seconds - 1e-9:
        physics.step()


def test_overhead_sees_the_cart_move_right_while_follow_keeps_it_centred():
    physics = make_physics(speed=1.0)
    overhead = CameraView(physics, "overhead", 160, 120)
    follow = CameraView(physics, "follow:cart", 160, 120)
    before = red_centroid_x(overhead.render()), red_centroid_x(follow.render())
    drive(physics, 1.0)
    after = red_centroid_x(overhead.render()), red_centroid_x(follow.render())
    assert after[0] - before[0] > 20  # ~1 m at ~29 px/m
    assert abs(before[1] - 80) < 8 and abs(after[1] - 80) < 8  # the frame's centre column


def test_follow_picks_the_body_with_the_largest_subtree():
    physics = make_physics()
    view = CameraView(physics, "follow", 64, 48)
    assert physics.model.id2name(view._track, "body") == "block"  # the only free body here
    assert physics.model.id2name(CameraView(physics, "follow:cart", 64, 48)._track, "body") == "cart"


def test_a_model_without_an_overhead_camera_gets_one_looking_down():
    from dm_control.mujoco import Physics

    physics = Physics.from_xml_string(XML.replace('<camera name="overhead"', '<camera name="top"'))
    frame = CameraView(physics, "overhead", 160, 120).render()
    assert red_centroid_x(frame) is not None and frame.std() > 10


def test_named_cameras_and_unknown_names():
    physics = make_physics()
    assert CameraView(physics, "side", 64, 48).render().shape == (48, 64, 3)
    with pytest.raises(UsageError) as error:
        CameraView(physics, "nosuch", 64, 48)
    # each name once, though the model has a camera of its own called "overhead"
    assert str(error.value) == "unknown camera 'nosuch'; known: overhead, follow, follow:BODY, side"
    with pytest.raises(UsageError, match="camera follow: no body named 'ghost'; bodies: cart, mast, block"):
        CameraView(physics, "follow:ghost", 64, 48)


def test_quality_presets_change_the_picture_but_not_the_model():
    physics = make_physics(speed=0.0)
    quality = physics.model.vis.quality
    before = (quality.offsamples, quality.numslices, quality.shadowsize)
    fast = CameraView(physics, "overhead", 160, 120, "fast").render().copy()
    pretty = CameraView(physics, "overhead", 160, 120, "pretty").render().copy()
    assert QUALITIES["pretty"].shadows and not QUALITIES["fast"].shadows
    # The boxes' shadows on the floor only appear in the pretty preset.
    assert np.abs(pretty.astype(int) - fast).mean() > 5.0
    # The presets apply to the views' own contexts: the model's settings are as they were.
    assert (quality.offsamples, quality.numslices, quality.shadowsize) == before


def test_views_leave_the_physics_own_rendering_intact():
    # A task's camera observables render through physics.render; a video must not change what they see,
    # and making and closing views (as every recorder does) must not break dm_control's EGL contexts.
    physics = make_physics(speed=0.0)
    seen = physics.render(48, 64, camera_id="overhead").copy()
    for _ in range(3):
        view = CameraView(physics, "overhead", 160, 120, "fast")
        assert view.render().std() > 10
        view.close()
    assert np.array_equal(physics.render(48, 64, camera_id="overhead"), seen)


def test_frames_larger_than_the_models_buffer_are_allowed():
    physics = make_physics()
    assert physics.model.vis.global_.offwidth == 320
    assert CameraView(physics, "overhead", 400, 300).render().shape == (300, 400, 3)


def test_bench_render_reports_both_figures(capsys, tmp_path):
    keep = tmp_path / "bench.mp4"
    assert main(["bench", "render", "--width", "96", "--height", "72", "--frames", "10", "--json",
                 "--keep", str(keep)]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["fps_render"] > 0 and figures["fps_with_encoding"] > 0
    assert figures["cpu_ms_per_frame_render"] > 0 and figures["cpu_ms_per_frame_with_encoding"] > 0
    assert (figures["width"], figures["height"], figures["quality"]) == (96, 72, "fast")
    assert keep.stat().st_size == figures["mp4_bytes"] > 0
