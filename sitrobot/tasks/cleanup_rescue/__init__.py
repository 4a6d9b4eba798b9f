"""The cleanup-and-rescue interaction of the paper's section 4.1 (no MuJoCo import here: the trial
configuration is imported by runners that pickle it)."""
