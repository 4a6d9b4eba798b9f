"""Benchmark harnesses behind `sitrobot bench`: lift capacity, drive accuracy, grasp-and-carry trials
and the task's overhead over raw MuJoCo stepping."""
