"""Entry point of ``python -m compare`` and of the ``compare`` console script."""
import os
import sys

from .cli import main as _cli_main


def main() -> int:
    """Run the command line; a closed output pipe (``python -m compare list | head``) ends it quietly."""
    try:
        status = _cli_main()
        sys.stdout.flush()
        return status
    except BrokenPipeError:
        # the reader has gone: send what is still buffered nowhere, as Python's documentation advises
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
