"""A video that cannot be written fails in one line naming the file and the cause, keeps ffmpeg's log off
the terminal and never leaves a file under the video's name unless it is whole. Every fault is real: a
full tmpfs, a read-only folder, a folder where the file should be, a killed or missing ffmpeg."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from render_scene import decoded_frames, make_physics
from video_faults import encoders_of, kill_encoders, leftovers, read_only_folder

from sitrobot.render.encoder import VideoError, log_path
from sitrobot.render.video import VideoRecorder, finish_video


def episode(recorder: VideoRecorder, seconds: float = 0.5, physics=None) -> int:
    """Capture `seconds` of the cart scene every 10 ms; how many captures rendered a frame."""
    physics = physics or make_physics()
    rendered = recorder.capture(physics) > 0
    while physics.data.time < seconds - 1e-9:
        for _ in range(5):
            physics.step()
        rendered += recorder.capture(physics) > 0
    return rendered


def fails(recorder: VideoRecorder, seconds: float = 0.5) -> VideoError:
    """Run an episode into `recorder` and return the VideoError its close raises."""
    episode(recorder, seconds)
    with pytest.raises(VideoError) as caught:
        recorder.close()
    return caught.value


def test_a_full_disk_names_the_file_and_the_cause_and_leaves_no_file(tmpfs, capfd):
    folder = tmpfs.mount("full", size="4k")  # one page; this 320x240 video of 2 s needs 7 kB
    path = folder / "x.mp4"
    error = fails(VideoRecorder(path, fps=30, width=320, height=240), seconds=2.0)
    assert str(error) == f"cannot write {path}: No space left on device"
    # no video, no temporary file: the space is back for the run's results; ffmpeg's log, whose words
    # are the cause, would only take it again, and it never reaches the terminal
    assert leftovers(folder) == [] and capfd.readouterr().err == ""


def test_a_read_only_folder_is_found_at_the_first_frame_and_stops_the_rendering(tmp_path, tmpfs, capfd):
    folder = read_only_folder(tmp_path, tmpfs)
    path = folder / "x.mp4"
    recorder = VideoRecorder(path, fps=50, width=160, height=120)
    assert episode(recorder) == 0  # the first frame found the fault; nothing more was rendered
    with pytest.raises(VideoError) as caught:
        recorder.close()
    assert caught.value.cause in ("Read-only file system", "Permission denied")
    assert str(caught.value) == f"cannot write {path}: {caught.value.cause}"
    assert leftovers(folder) == [] and capfd.readouterr().err == ""


def test_a_path_that_is_a_folder_is_left_as_it_was(tmp_path):
    path = tmp_path / "x.mp4"
    path.mkdir()
    error = fails(VideoRecorder(path, fps=50, width=160, height=120))
    assert str(error) == f"cannot write {path}: Is a directory"
    assert path.is_dir() and leftovers(tmp_path, "x.mp4") == [] and list(path.iterdir()) == []


def test_a_path_inside_a_file_is_not_a_directory(tmp_path):
    (tmp_path / "notes").write_text("a file")
    error = fails(VideoRecorder(tmp_path / "notes" / "x.mp4", fps=50, width=160, height=120))
    assert str(error) == f"cannot write {tmp_path / 'notes' / 'x.mp4'}: Not a directory"


def test_a_killed_encoder_leaves_no_file_and_says_it_was_killed(tmp_path, capfd):
    path = tmp_path / "dies.mp4"
    physics = make_physics()
    recorder = VideoRecorder(path, fps=50, width=160, height=120)
    recorder.capture(physics)  # starts ffmpeg
    assert kill_encoders(tmp_path) == 1  # the real ffmpeg this recorder started, mid-encode
    error = fails(recorder, seconds=1.0)
    assert str(error) == f"cannot write {path}: the video encoder (ffmpeg) was killed by SIGKILL"
    assert leftovers(tmp_path) == [] and capfd.readouterr().err == ""
    assert encoders_of(tmp_path) == []  # reaped, not left a zombie


def test_a_missing_encoder_is_refused_before_any_episode(tmp_path, monkeypatch):
    missing = tmp_path / "no-such-ffmpeg"
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(missing))
    with pytest.raises(VideoError) as caught:
        VideoRecorder(tmp_path / "x.mp4")
    assert str(caught.value) == (f"cannot write {tmp_path / 'x.mp4'}: the video encoder (ffmpeg) is missing: "
                                 f"{missing}: No such file or directory")


def test_an_encoder_that_vanished_after_the_check_fails_at_the_first_frame(tmp_path):
    recorder = VideoRecorder(tmp_path / "x.mp4", fps=50, width=160, height=120)
    recorder._executable = str(tmp_path / "removed-ffmpeg")  # as if uninstalled while the episode ran
    error = fails(recorder)
    gone = tmp_path / "removed-ffmpeg"
    assert str(error) == (f"cannot write {tmp_path / 'x.mp4'}: the video encoder {gone} cannot start: "
                          "No such file or directory")
    assert leftovers(tmp_path) == []


def test_finish_video_keeps_the_result_and_records_the_failure(tmp_path):
    path = tmp_path / "x.mp4"
    path.mkdir()
    recorder = VideoRecorder(path, fps=50, width=160, height=120)
    episode(recorder)
    result = {"victims": 1}
    error = finish_video(recorder, result)
    assert result == {"victims": 1, "video_error": f"cannot write {path}: Is a directory"} == {
        "victims": 1, "video_error": str(error)}
    written = VideoRecorder(tmp_path / "y.mp4", fps=50, width=160, height=120)
    episode(written)
    result = {}
    assert finish_video(written, result) is None and result["video"]["frames"] == 26


def test_the_file_appears_only_when_whole_and_an_interrupt_leaves_none(tmp_path):
    path = tmp_path / "x.mp4"
    physics = make_physics()
    with pytest.raises(KeyboardInterrupt):
        with VideoRecorder(path, fps=50, width=160, height=120) as recorder:
            episode(recorder, physics=physics)
            assert not path.exists() and len(leftovers(tmp_path)) == 1  # only the hidden temporary file
            raise KeyboardInterrupt
    assert leftovers(tmp_path) == [] and encoders_of(tmp_path) == []
    with VideoRecorder(path, fps=50, width=160, height=120) as recorder:
        episode(recorder)
    # the whole file under its name, no temporary file, and no log when all went well
    assert leftovers(tmp_path) == ["x.mp4"] and len(decoded_frames(path)[1]) == 26


def test_a_stale_log_of_a_failed_attempt_goes_when_the_video_is_written(tmp_path):
    path = tmp_path / "x.mp4"
    log_path(path).write_text("an earlier failure\n")
    with VideoRecorder(path, fps=50, width=160, height=120) as recorder:
        episode(recorder)
    assert os.listdir(tmp_path) == ["x.mp4"]
    assert Path(path).stat().st_size > 1000


def test_what_ffmpeg_says_goes_to_a_log_beside_the_video_and_its_last_line_to_the_error(
        tmp_path, monkeypatch, capfd):
    # an ffmpeg built without x264, as some systems' are: a real process that reads a little and fails
    ffmpeg = tmp_path / "bin" / "ffmpeg"
    ffmpeg.parent.mkdir()
    ffmpeg.write_text("#!/bin/sh\nhead -c 1000 >/dev/null\necho 'Unknown encoder libx264' >&2\nexit 1\n")
    ffmpeg.chmod(0o755)
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(ffmpeg))
    path = tmp_path / "out" / "x.mp4"
    error = fails(VideoRecorder(path, fps=50, width=160, height=120))
    assert str(error) == (f"cannot write {path}: the video encoder (ffmpeg) failed: Unknown encoder libx264 "
                          f"(ffmpeg's log: {log_path(path)})")
    assert log_path(path).read_text() == "Unknown encoder libx264\n"
    assert leftovers(path.parent) == ["x.ffmpeg.log"] and capfd.readouterr().err == ""
