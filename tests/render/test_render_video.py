"""VideoRecorder writes real, decodable H.264 MP4s: one frame per 1/fps of simulated time, streamed.
(Its faults: test_render_video_faults.py.)"""

from __future__ import annotations

import math
import re
import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from render_scene import decoded_frames, ffmpeg_report, make_physics, red_centroid_x

from sitrobot.errors import UsageError
from sitrobot.render.video import FrameClock, VideoRecorder, episode_video_path, trial_video_name


def record(path, seconds: float, control_dt: float, fps: float, size=(160, 120), overlay=None, speed=1.0):
    """Run the test scene for `seconds` of simulated time, capturing once per control step."""
    physics = make_physics(speed)
    steps = round(control_dt / physics.model.opt.timestep)
    with VideoRecorder(path, fps=fps, width=size[0], height=size[1]) as recorder:
        recorder.capture(physics, overlay)
        while physics.data.time < seconds - 1e-9:
            for _ in range(steps):
                physics.step()
            recorder.capture(physics, overlay)
    return recorder, float(physics.data.time)


def test_video_decodes_with_the_implied_frame_count_no_blank_frames_and_visible_motion(tmp_path):
    path = tmp_path / "episode.mp4"
    recorder, end = record(path, seconds=1.5, control_dt=0.02, fps=20)
    expected = math.floor(end * 20 + 1e-9) + 1  # frames at t = 0, 0.05, ..., 1.5
    assert expected == 31 and recorder.frames == expected

    report = ffmpeg_report(path)
    assert re.search(r"Video: h264 .*yuv420p.*160x120", report), report
    assert re.search(r"\b20 fps\b", report), report
    assert int(re.findall(r"frame=\s*(\d+)", report)[-1]) == expected

    meta, frames = decoded_frames(path)
    assert len(frames) == expected and meta["size"] == (160, 120)
    for frame in frames:  # a blank (uniform) frame would have almost no spread
        assert frame.std() > 15 and 20 < frame.mean() < 235
    xs = [red_centroid_x(frame) for frame in frames]
    assert all(x is not None for x in xs)
    steps = np.diff(xs)
    assert np.all(steps > -1.0), "the cart only moves to +x, to the right in the overhead image"
    # 1 m/s for 1.5 s at ~29 px/m (fovy 45 from 5 m onto 120 rows): ~43 px to the right.
    assert 30 < xs[-1] - xs[0] < 55
    moving = [np.abs(a.astype(int) - b).mean() for a, b in zip(frames, frames[1:], strict=False)]
    assert sum(d > 0.05 for d in moving) >= 0.8 * len(moving)


def test_control_steps_longer_than_a_frame_repeat_the_frame(tmp_path):
    path = tmp_path / "coarse.mp4"
    recorder, end = record(path, seconds=1.0, control_dt=0.1, fps=25)
    assert recorder.frames == math.floor(end * 25 + 1e-9) + 1 == 26
    _, frames = decoded_frames(path)
    assert len(frames) == 26
    # Frames 1..25 come in runs: each 0.1 s capture covers 2.5 frame periods (runs of 2 or 3).
    # The cart moves ~2.9 px per 0.1 s capture; repeated frames keep it in place.
    shifts = np.abs(np.diff([red_centroid_x(frame) for frame in frames]))
    assert np.sum(shifts > 1.0) == 10 and np.all((shifts < 0.5) | (shifts > 1.0))


def test_frames_stream_to_the_encoder_instead_of_piling_up_in_memory(tmp_path):
    path = tmp_path / "stream.mp4"
    physics = make_physics()
    recorder = VideoRecorder(path, fps=50, width=256, height=192)
    recorder.capture(physics, {"condition": "dependent"})  # makes the camera, buffers and font
    frame_bytes = 256 * 192 * 3
    tracemalloc.start()
    try:
        for _ in range(120):
            for _ in range(10):
                physics.step()
            recorder.capture(physics, {"condition": "dependent"})
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # 120 frames held in memory would be 17.7 MB; streaming holds the frame being drawn and the feeder's
    # FEED_DEPTH (3) buffers, made with the first frame, plus the HUD panel.
    assert peak < 6 * frame_bytes, peak
    recorder.close()
    assert recorder.frames == 121 and len(decoded_frames(path)[1]) == 121


def test_a_reset_starts_a_new_segment_that_continues_the_file(tmp_path):
    path = tmp_path / "two.mp4"
    physics = make_physics()
    with VideoRecorder(path, fps=10, width=160, height=120) as recorder:
        for _episode in range(2):
            physics.reset()
            physics.data.ctrl[0] = 1.0
            recorder.capture(physics)
            while physics.data.time < 0.5 - 1e-9:
                physics.step()
                recorder.capture(physics)
    assert recorder.frames == 2 * 6 == len(decoded_frames(path)[1])


def test_a_recorder_that_captured_nothing_writes_no_file(tmp_path):
    with VideoRecorder(tmp_path / "none.mp4", width=160, height=120) as recorder:
        pass
    assert recorder.frames == 0 and not (tmp_path / "none.mp4").exists()


@settings(max_examples=200, deadline=None)
@given(
    fps=st.floats(1, 240),
    t0=st.floats(0, 100),
    increments=st.lists(st.floats(0, 0.5), min_size=1, max_size=60),
)
def test_frame_clock_emits_one_frame_per_period_of_simulated_time(fps, t0, increments):
    clock = FrameClock(fps)
    times = list(t0 + np.cumsum([0.0, *increments]))
    emitted = [clock.advance(t) for t in times]
    assert emitted[0] == 1 and sum(emitted) == clock.frames
    assert clock.frames == math.floor((times[-1] - t0) * fps + 1e-9) + 1
    # Frame k is emitted at the first time >= t0 + k/fps: count the frames due by each time.
    for i, t in enumerate(times):
        assert sum(emitted[: i + 1]) == math.floor((t - t0) * fps + 1e-9) + 1


def test_frame_clock_restarts_its_segment_when_time_runs_backwards():
    clock = FrameClock(10)
    assert [clock.advance(t) for t in (5.0, 5.05, 5.1, 5.35)] == [1, 0, 1, 2]
    assert [clock.advance(t) for t in (0.0, 0.1)] == [1, 1]
    assert clock.frames == 6


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"width": 161}, "video width must be even (H.264 with yuv420p), got 161"),
        ({"height": 8}, "video height must be an integer between 16 and 4096 pixels, got 8"),
        ({"fps": 0}, "video fps must be a number between 1 and 240, got 0"),
        ({"quality": "ugly"}, "unknown quality 'ugly'; known: fast, pretty"),
    ],
)
def test_bad_settings_are_refused_with_a_message_naming_them(tmp_path, kwargs, message):
    with pytest.raises(UsageError) as error:
        VideoRecorder(tmp_path / "x.mp4", **kwargs)
    assert str(error.value) == message


def test_the_path_must_be_an_mp4(tmp_path):
    with pytest.raises(UsageError, match=r"video path must end in \.mp4, got '.*x\.avi'"):
        VideoRecorder(tmp_path / "x.avi")


def test_file_names():
    assert trial_video_name("dependent", "situation", 0) == "dependent-situation-trial-0.mp4"
    assert episode_video_path("runs", "cleanup", 3).as_posix() == "runs/cleanup-episode-3.mp4"
