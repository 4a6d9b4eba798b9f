"""Control skills the behaviours are built from: grid planning, differential-drive navigation and
its legs, mink arm IK and arm motion, friction-grasp geometry and slip, and state machines."""
