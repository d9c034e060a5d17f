"""The worked example runs (coarse grids) and writes its two plots outside the repository."""
import os
import subprocess
import sys
import unittest

from support import SOURCE_DIR, temp_dir

SCRIPT = os.path.join(SOURCE_DIR, "examples", "python", "campbell_and_stability_map.py")


class ExampleTest(unittest.TestCase):
    def test_campbell_and_stability_map(self):
        out = temp_dir(self)
        r = subprocess.run([sys.executable, SCRIPT, "--out", out, "--quick"], check=True,
                           capture_output=True, text=True)
        for name in ("campbell.png", "stability_map.png"):
            path = os.path.join(out, name)
            self.assertTrue(os.path.getsize(path) > 10000, name)
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertIn("S = ", r.stdout)


if __name__ == "__main__":
    unittest.main()
