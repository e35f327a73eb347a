"""python -m railsym.cli"""

import os
import sys

from . import main

code = main()
if code == 130:
    # Interrupted, said and cleaned up: exit now with 130. CPython (3.11) can end a
    # `python -m` run by SIGINT (status -2) after an interrupt that was handled, when the
    # interrupt landed in code it ran through PyRun_* (its _Py_UnhandledKeyboardInterrupt
    # flag stays set); seen in about one run in ten of an interrupted report.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(130)
sys.exit(code)
