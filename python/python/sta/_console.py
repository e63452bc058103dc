"""The ``sta`` console script of the wheel: the command line itself, linked into the extension
(``sta_cli::main_from``), so ``pip install ./python`` installs the ``sta`` command with the
package from one build."""

import sys

from . import _sta


def main() -> None:
    """Runs ``sta`` on this process's arguments and exits with its code (0, 2, 3 or 4)."""
    sys.stdout.flush()
    sys.exit(_sta._cli_main(["sta", *sys.argv[1:]]))


if __name__ == "__main__":
    main()
