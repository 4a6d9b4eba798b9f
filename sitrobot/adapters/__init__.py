"""A built scene's robots and props as flat indices into MuJoCo's arrays (read and written every
control step through views of MjData taken once)."""
