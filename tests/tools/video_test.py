"""`quadarm run SCENARIO --video FILE.mp4`: an H.264 MP4 with 30 frames per simulated second,
whose frames (decoded by ffmpeg) show a picture, not a blank; bad paths fail before the run."""
import json
import os
import unittest

import numpy as np

from tool_support import CLI, MIN_FRAME_STD, STAND, run, temp_dir, temp_dir_for_class

DURATION_S = 1.0
FPS = 30


def probe(path):
    r = run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
             "stream=codec_name,width,height,nb_read_frames,duration", "-of", "json", path])
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)["streams"][0]


def frame(path, index, width, height):
    """Frame `index` decoded by ffmpeg as RGB, shape (height, width, 3)."""
    r = run(["ffmpeg", "-v", "error", "-i", path, "-vf", f"select=eq(n\\,{index})", "-vframes",
             "1", "-f", "rawvideo", "-pix_fmt", "rgb24", "-"], timeout=60, binary=True)
    assert r.returncode == 0, r.stderr
    return np.frombuffer(r.stdout, dtype=np.uint8).reshape(height, width, 3)


class VideoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.path = os.path.join(temp_dir_for_class(cls), "stand.mp4")
        cls.result = run([CLI, "run", STAND, "--headless", "--duration", str(DURATION_S),
                          "--video", cls.path])

    def test_run_completes_and_reports_the_video(self):
        # --duration 1 cuts stand short of its own sim_time_s expectation: exit 1 (expectation
        # failed) is a completed run; 2 (bad input) or a crash is not.
        self.assertIn(self.result.returncode, (0, 1), self.result.stderr)
        self.assertIn(f"video: {self.path} ({int(DURATION_S * FPS)} frames)", self.result.stdout)

    def test_mp4_has_thirty_frames_per_simulated_second(self):
        stream = probe(self.path)
        self.assertEqual(stream["codec_name"], "h264")
        self.assertEqual(int(stream["nb_read_frames"]), int(DURATION_S * FPS))
        self.assertAlmostEqual(float(stream["duration"]), DURATION_S, places=2)
        self.assertEqual((stream["width"], stream["height"]), (1280, 720))

    def test_sampled_frames_are_not_blank(self):
        stream = probe(self.path)
        n = int(stream["nb_read_frames"])
        for index in (0, n // 2, n - 1):
            rgb = frame(self.path, index, stream["width"], stream["height"])
            grey = rgb.mean(axis=2)
            self.assertGreater(grey.std(), MIN_FRAME_STD, f"frame {index}")
            self.assertGreater(len(np.unique(rgb.reshape(-1, 3), axis=0)), 1000, f"frame {index}")

    def test_no_partial_file_is_left(self):
        self.assertEqual(os.listdir(os.path.dirname(self.path)), ["stand.mp4"])


class BadVideoPathTest(unittest.TestCase):
    def test_missing_directory_exits_2_before_the_run(self):
        d = temp_dir(self)
        metrics = os.path.join(d, "m.json")
        r = run([CLI, "run", STAND, "--headless", "--duration", "1", "--metrics", metrics,
                 "--video", "/nonexistent/dir/out.mp4"])
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip().splitlines()[-1],
                         "quadarm: --video '/nonexistent/dir/out.mp4': expected an existing "
                         "directory '/nonexistent/dir', found none")
        self.assertEqual(os.listdir(d), [])  # no metrics: the run never started

    def test_other_extension_exits_2(self):
        d = temp_dir(self)
        r = run([CLI, "run", STAND, "--headless", "--duration", "1", "--video",
                 os.path.join(d, "out.avi")])
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected a file name ending in .mp4, found '.avi'", r.stderr)
        self.assertEqual(os.listdir(d), [])


if __name__ == "__main__":
    unittest.main()
