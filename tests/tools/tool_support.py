"""Helpers shared by the end-to-end tests of tests/tools/: where the binaries are, running them,
and reading images with independent decoders (ffmpeg for video frames, matplotlib for PNGs)."""
import os
import subprocess
import tempfile

CLI = os.environ["QUADARM_CLI"]
VIEWER = os.environ.get("QUADARM_VIEWER", "")
SOURCE_DIR = os.environ["QUADARM_SOURCE_DIR"]
STAND = os.path.join(SOURCE_DIR, "scenarios", "stand.yaml")
TROT_FLAT = os.path.join(SOURCE_DIR, "scenarios", "trot_flat.yaml")
PLOT_RUN = os.path.join(SOURCE_DIR, "tools", "plot_run")

# A rendered frame of the robot on the checkered floor has a grey-level standard deviation of
# about 40; a blank (uniform) frame has 0, one of noise-free gradient sky alone about 10.
MIN_FRAME_STD = 20.0


def run(args, env=None, timeout=240, binary=False):
    """Runs a command to completion; stdout and stderr captured (as text unless binary)."""
    return subprocess.run(args, capture_output=True, text=not binary, env=env, timeout=timeout)


def temp_dir(test):
    """A fresh directory removed after the test."""
    d = tempfile.TemporaryDirectory(prefix="quadarm_tools_")
    test.addCleanup(d.cleanup)
    return d.name


def temp_dir_for_class(cls):
    """A fresh directory removed after the test class."""
    d = tempfile.TemporaryDirectory(prefix="quadarm_tools_")
    cls.addClassCleanup(d.cleanup)
    return d.name


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


def read_png(path):
    """The image as a float array (rows, cols, channels) in [0, 1], via matplotlib's reader."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image

    return matplotlib.image.imread(path)
