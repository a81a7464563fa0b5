"""`python -m transpiler` is the `transpiler` command."""
import sys

from .console import main

sys.exit(main())
