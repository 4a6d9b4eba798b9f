"""The robots' behaviours of section 4.1: locate, pick up, transport, drop off, return (and joint carry).

Modules: `state_machine` (states, timeouts, transition log), `navigation` (differential-drive control),
`ik` (mink IK on a robot-only model), and the behaviours built on them. Behaviours never know which
strategy chose them: they are given an action ("cleanup" / "rescue") and a robot.
"""
