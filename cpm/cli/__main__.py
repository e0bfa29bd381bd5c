"""``python -m cpm.cli``: the ``cpm`` command."""
import sys

from cpm.cli import main

sys.exit(main())
