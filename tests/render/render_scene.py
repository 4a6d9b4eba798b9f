"""A small scene for the rendering tests: a checkered floor seen by an overhead camera, a red box
driven along +x by a velocity servo, and a second (blue) free box standing still."""

from __future__ import annotations

import imageio_ffmpeg  # noqa: E402
import numpy as np  # noqa: E402

XML = """
<mujoco model="render test">
  <option timestep="0.002"/>
  <visual><global offwidth="320" offheight="240"/></visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".3 .3 .3" rgb2=".45 .45 .45"
             width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="2 1 5" dir="-.5 -.3 -1" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="3 3 .1" material="grid"/>
    <camera name="overhead" pos="0 0 5" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="side" pos="0 -5 1" xyaxes="1 0 0 0 0 1"/>
    <body name="cart" pos="-1 0 .15">
      <joint name="slide" type="slide" axis="1 0 0" damping="0"/>
      <geom name="cart" type="box" size=".2 .2 .15" rgba=".9 .1 .1 1" contype="0" conaffinity="0"/>
      <body name="mast" pos="0 0 .3"><geom type="sphere" size=".05" rgba=".9 .1 .1 1" contype="0"
        conaffinity="0"/></body>
    </body>
    <body name="block" pos="1 1 .2"><freejoint/><geom type="box" size=".2 .2 .2" rgba=".1 .2 .9 1"/></body>
  </worldbody>
  <actuator><velocity name="drive" joint="slide" kv="5000"/></actuator>
</mujoco>
"""


def make_physics(speed: float = 1.0):
    """The scene with the cart commanded to `speed` [m/s] along +x."""
    from dm_control.mujoco import Physics

    physics = Physics.from_xml_string(XML)
    physics.data.ctrl[0] = speed
    return physics


def red_centroid_x(frame: np.ndarray) -> float | None:
    """Mean column of the strongly red pixels (the cart), or None if none are visible."""
    r, g, b = (frame[..., i].astype(int) for i in range(3))
    mask = (r > 150) & (r - g > 80) & (r - b > 80)
    if mask.sum() < 5:
        return None
    return float(np.nonzero(mask)[1].mean())


def ffmpeg_report(path) -> str:
    """What ffmpeg's decoder says when it decodes the whole file (`ffmpeg -i f.mp4 -f null -`)."""
    import subprocess

    result = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path), "-f", "null", "-"],
        capture_output=True, text=True, check=True,
    )
    return result.stderr


def decoded_frames(path) -> tuple[dict, list[np.ndarray]]:
    """(metadata, frames) decoded by ffmpeg through imageio-ffmpeg."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    frames = [np.frombuffer(raw, np.uint8).reshape(height, width, 3) for raw in reader]
    return meta, frames
