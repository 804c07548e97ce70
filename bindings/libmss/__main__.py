# SPDX-License-Identifier: MIT
"""python -m libmss: run the default scene headless and print a short report."""
from ._cli import main

raise SystemExit(main())
