"""quadarm-viewer under Xvfb: it opens a window on a virtual display, renders the scenario and
writes the last frame as a PNG (read back by matplotlib) that shows a picture; without a display
it fails with a message that says how to run it."""
import os
import unittest

from tool_support import MIN_FRAME_STD, SOURCE_DIR, STAND, VIEWER, read_png, run, temp_dir

FRAMES = 30
XVFB = ["xvfb-run", "--auto-servernum", "--server-args=-screen 0 1280x720x24"]
TROT = os.path.join(SOURCE_DIR, "scenarios", "trot_flat.yaml")


class ViewerTest(unittest.TestCase):
    def check_renders(self, scenario):
        shot = os.path.join(temp_dir(self), "viewer.png")
        r = run(XVFB + [VIEWER, scenario, "--frames", str(FRAMES), "--screenshot", shot])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn(f"quadarm-viewer: {FRAMES} frames", r.stdout)
        image = read_png(shot)
        self.assertEqual(image.shape[:2], (720, 1280))
        self.assertGreater((image[..., :3].mean(axis=2) * 255.0).std(), MIN_FRAME_STD)

    def test_renders_frames_under_xvfb(self):
        self.check_renders(STAND)

    def test_renders_a_trot_with_its_markers_under_xvfb(self):
        # The trotting controller's diagnostics through the viewer's markers and status panel.
        self.check_renders(TROT)

    def test_without_a_display_says_how_to_run_it(self):
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
        r = run([VIEWER, STAND, "--frames", "1"], env=env)
        self.assertEqual(r.returncode, 2)
        self.assertIn("xvfb-run", r.stderr)

    def test_screenshot_needs_frames_and_a_png_name(self):
        d = temp_dir(self)
        r = run([VIEWER, STAND, "--screenshot", os.path.join(d, "a.png")])
        self.assertEqual(r.returncode, 2)
        self.assertIn("--screenshot: expected --frames N as well", r.stderr)
        r = run([VIEWER, STAND, "--frames", "1", "--screenshot", os.path.join(d, "a.jpg")])
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected a file name ending in .png, found '.jpg'", r.stderr)
        self.assertEqual(os.listdir(d), [])


if __name__ == "__main__":
    unittest.main()
