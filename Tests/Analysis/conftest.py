"""Makes the analysis tools (Tools/janssen_*.py) and this folder's helpers importable in the tests."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(os.path.dirname(os.path.dirname(HERE)), "Tools")
for path in (TOOLS, HERE):
    if path not in sys.path:
        sys.path.insert(0, path)
