"""The ``bullet-search`` commands: parse arguments, check them, one line on bad input (exit 2)."""
