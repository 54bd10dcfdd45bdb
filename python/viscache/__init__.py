"""viscache: progressive visibility caching for fast indirect illumination.

Scenes, visibility caches and images with numpy arrays; see docs/api.md. The functions and
classes come from the C++ extension `_viscache`.
"""

try:
    import numpy as _numpy  # noqa: F401  (the extension's arrays are numpy arrays)
except ImportError:
    # Debian installs numpy (python3-numpy) for its own interpreter. An interpreter of the same
    # version installed beside it (pyenv, say) does not look there; let it, as a last resort.
    import os as _os
    import sys as _sys

    _debian = "/usr/lib/python3/dist-packages"
    if _sys.version_info[:2] == (3, 11) and _os.path.isdir(_os.path.join(_debian, "numpy")):
        _sys.path.append(_debian)
    try:
        import numpy as _numpy  # noqa: F401
    except ImportError as error:
        raise ImportError("viscache needs numpy (Debian: apt install python3-numpy)") from error

from ._viscache import *  # noqa: E402,F401,F403
from ._viscache import __version__  # noqa: E402,F401
