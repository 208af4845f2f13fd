"""Entry point of ``python -m compare`` and of the ``compare`` console script."""
from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
