"""Runs test_client.py against the fake server of fake_server.py (no
shuttled needed): checks the Python client, its error decoding and plots.

    python3 tests/client/python/run_with_fake_server.py [-v]
"""

import os
import pathlib
import sys
import unittest

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import fake_server  # noqa: E402


def main():
    server, target = fake_server.start()
    os.environ["SHUTTLE_TARGET"] = target
    os.environ["SHUTTLE_FAKE_SERVER"] = "1"  # tests of the real server's physics skip
    try:
        import test_client  # noqa: E402  (reads SHUTTLE_TARGET at import)
        suite = unittest.defaultTestLoader.loadTestsFromModule(test_client)
        verbosity = 2 if "-v" in sys.argv else 1
        result = unittest.TextTestRunner(verbosity=verbosity).run(suite)
    finally:
        server.stop(0)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
