"""The command line: files, terminals, signals, worker processes and exit codes.

The command's process uses one BLAS thread (unless ``OPENBLAS_NUM_THREADS`` says otherwise):
a conversion has no use for more, and the idle threads OpenBLAS starts with numpy spin for
about a tenth of a second, which a busy machine pays for in wall time.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
