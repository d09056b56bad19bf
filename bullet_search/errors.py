"""Errors that the CLI reports as one line with exit status 2."""


class InputError(ValueError):
    """Bad user input: a world file, a config value or an output path.

    The message is one line that names the problem; the CLI prints it and exits 2.
    """


class Terminated(BaseException):
    """Raised in the main thread by the CLI's SIGTERM handler, so cleanup code runs (exit 143).

    A BaseException like KeyboardInterrupt: ``except Exception`` does not swallow it.
    """
