"""granpack: equilibrium states of frictional sphere packings (docs/python.md)."""
from ._granpack import *  # noqa: F401,F403
from ._granpack import __doc__  # noqa: F401
