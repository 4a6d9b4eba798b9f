"""dm_control composer tasks. `cleanup_rescue/` is the paper's section 4.1 interaction (its domain
facts, task, choice, perception and trial runner); `environment` is the composer Environment the
trials run in. A new task is a sub-package here."""
