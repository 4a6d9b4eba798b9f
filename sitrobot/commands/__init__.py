"""One module per command-line verb (see sitrobot.cli for the protocol)."""
