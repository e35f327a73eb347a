"""The model generator: derives each model's equations with SymPy and emits generated/."""

import os

# SymPy memoises its constructors and functions in a cache of 1000 entries by default; a
# derivation builds the same subexpressions far more often than that, and an unbounded
# cache (about 150 MB for all models) makes `python -m generator` about a third faster.
# It is read when sympy is first imported, so set it before any generator module does.
os.environ.setdefault("SYMPY_CACHE_SIZE", "none")
