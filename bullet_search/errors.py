"""Errors that the CLI reports as one line with exit status 2."""


def _one_line(text: str) -> str:
    """Control characters (newlines from a user's value) shown escaped, so one line stays one."""
    return "".join(ch if ch.isprintable() or ch == " " else repr(ch)[1:-1] for ch in text)


class InputError(ValueError):
    """Bad user input: a world file, a config value or an output path.

    The message is one line that names the problem; the CLI prints it and exits 2. Newlines
    and other control characters in it (e.g. from a user's key) are escaped.
    """

    def __init__(self, message: object = "", *args: object) -> None:
        super().__init__(_one_line(str(message)), *args)


class Terminated(BaseException):
    """Raised in the main thread by the CLI's SIGTERM handler, so cleanup code runs (exit 143).

    A BaseException like KeyboardInterrupt: ``except Exception`` does not swallow it.
    """
