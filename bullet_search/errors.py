"""Errors that the CLI reports as one line with exit status 2."""


class InputError(ValueError):
    """Bad user input: a world file, a config value or an output path.

    The message is one line that names the problem; the CLI prints it and exits 2.
    """
