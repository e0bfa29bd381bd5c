"""The compiled kernels.  Importing the package installs the cache stamps (cachestamp.py) that make
numba's disk cache notice edits of any project module a jitted function can call."""
from cpm.kernels.cachestamp import install as _install

_install()
