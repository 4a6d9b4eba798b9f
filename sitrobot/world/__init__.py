"""The world as dm_control composer entities: the robot, the props (victims, hazards), the arena with
its zones, the spawner and the scene that attaches them. A new robot is an entity here plus its MJCF
in models/."""
