# SPDX-License-Identifier: MIT
"""python -m libmss: run the default scene headless and print a short report;
python -m libmss dataset ...: write a dataset of rollouts (libmss.dataset)."""
import sys

if sys.argv[1:2] == ["dataset"]:
    from ._dataset_cli import main

    raise SystemExit(main(sys.argv[2:]))
from ._cli import main

raise SystemExit(main())
