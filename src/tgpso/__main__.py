"""`python -m tgpso ...`: the same as the `tgpso` command."""

import sys

from tgpso.cli import main

sys.exit(main())
