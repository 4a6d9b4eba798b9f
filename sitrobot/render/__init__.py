"""Off-screen rendering and MP4 video of episodes.

    gl.py          EGL set-up checks; OpenGL failures -> one-line RenderingUnavailableError
    cameras.py     overhead / follow / named cameras; the fast and pretty quality presets
    overlay.py     heads-up text drawn into frames (bundled DejaVu Sans Mono via Pillow)
    video.py       VideoRecorder: frames streamed to ffmpeg (H.264, yuv420p), one per 1/fps simulated
    cli_options.py the shared --video/--camera/--width/--height/--fps/--quality options

Every frame is rendered through dm_control's rendering contexts; see gl.py for why there is one path.
Importing this package loads neither MuJoCo nor dm_control.
"""
