"""MuJoCo / dm_control simulation: robot, props, arena, spawner, scene (entities), behaviours, task."""
