import sys

from tgpso.cli import main

sys.exit(main())
