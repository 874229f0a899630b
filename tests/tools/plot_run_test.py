"""tools/plot_run on a logged run: every figure of its list is written as a readable, non-blank
PNG when the log has its columns, and skipped with a note naming them when it does not."""
import csv
import json
import math
import os
import unittest

from tool_support import CLI, PLOT_RUN, STAND, TROT_FLAT, is_png, read_png, run, temp_dir, temp_dir_for_class

FIGURES = ("ee_position.png", "base_position.png", "tracking_errors.png", "contact_forces.png",
           "gait.png", "torques.png", "tick_times.png")
# Figures drawn from columns every log has (base pose, joint q and q_ref, applied torques).
ALWAYS = ("base_position.png", "tracking_errors.png", "torques.png")
# Figures of a trotting controller's columns (CoM and its reference, the schedule, footholds,
# the estimated terrain).
TROT = ("com.png", "footholds.png", "terrain.png")
# The figure of a trot whose arm follows a world or heading target (the paper's Fig. 6).
CHICKEN = ("chicken_head.png",)


def check_png(test, path):
    test.assertTrue(os.path.isfile(path), path)
    test.assertGreater(os.path.getsize(path), 5000, path)
    test.assertTrue(is_png(path), path)
    image = read_png(path)
    test.assertGreater(image.shape[0], 200, path)
    test.assertGreater(image.shape[1], 400, path)
    test.assertGreater(image[..., :3].std(), 0.02, f"{path} looks blank")


def plot(log, out, *extra):
    return run([PLOT_RUN, log, "--out", out, "--quadarm", CLI, *extra])


def write_chicken_head_log(path, arm_target_after_1s=1):
    """A synthetic 3 s trot log with the arm-target columns of app/csv_log.cpp: the base walks
    0.3 m forward and back around a hand target held at a world point; the arm is on its joints
    (arm_target 0) for the first second, then follows the target (arm_target_after_1s), the
    simulated hand within a few mm of it."""
    target = (0.65, 0.05, 0.55)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "base_x_m", "base_y_m", "base_z_m", "gait_mode", "ee_ref_x_m",
                    "ee_ref_y_m", "ee_ref_z_m", "ee_x_m", "ee_y_m", "ee_z_m", "arm_target",
                    "ee_sim_x_m", "ee_sim_y_m", "ee_sim_z_m", "ee_dev_m"])
        for k in range(1500):
            t = k * 0.002
            base = (0.3 * math.sin(2 * math.pi * t / 3.0), 0.01 * math.sin(2 * math.pi * t / 0.6),
                    0.42 + 0.005 * math.sin(4 * math.pi * t / 0.6))
            hand = [p + 0.004 * math.sin(7 * t + i) for i, p in enumerate(target)]
            dev = math.dist(hand, target)
            w.writerow([t, *base, 1, *target, *hand, 0 if t < 1.0 else arm_target_after_1s, *hand,
                        dev])


def add_tracking_columns(src, dst):
    """The log with the columns a tracking controller adds (names of app/csv_log.cpp), filled with
    a smooth synthetic motion, where the log lacks them."""
    with open(src, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    t_col = header.index("t_s")
    extra = {}
    for frame in ("ee_ref", "ee", "base_ref", "base"):
        lag = 0.02 if frame in ("ee", "base") else 0.0
        for i, a in enumerate("xyz"):
            extra[f"{frame}_{a}_m"] = lambda t, i=i, lag=lag: 0.5 + 0.1 * math.sin(t - lag + i)
        for i, a in enumerate(("rx", "ry", "rz")):
            extra[f"{frame}_{a}_rad"] = lambda t, i=i, lag=lag: 0.1 * math.sin(2 * t - lag + i)
    for k, foot in enumerate(("FL", "FR", "HL", "HR")):
        # A trot: diagonal pairs alternate every 0.25 s.
        stance = lambda t, k=k: (int(t / 0.25) + (k in (1, 2))) % 2 == 0
        extra[f"foot_{foot}_fx_N"] = lambda t, s=stance: 5.0 if s(t) else 0.0
        extra[f"foot_{foot}_fy_N"] = lambda t, s=stance: -3.0 if s(t) else 0.0
        extra[f"foot_{foot}_fz_N"] = lambda t, s=stance: 150.0 if s(t) else 0.0
    extra["tick_us"] = lambda t: 40.0 + 10.0 * math.sin(50 * t)
    extra = {name: f for name, f in extra.items() if name not in header}
    with open(dst, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header + list(extra))
        for row in data:
            t = float(row[t_col])
            w.writerow(row + [f(t) for f in extra.values()])


class PlotRunTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = temp_dir_for_class(cls)
        cls.log = os.path.join(cls.dir, "stand.csv")
        r = run([CLI, "run", STAND, "--headless", "--duration", "1", "--log", cls.log])
        # --duration 1 cuts stand short of its sim_time_s expectation: exit 1 is a complete run.
        assert r.returncode in (0, 1), r.stderr
        cls.full_log = os.path.join(cls.dir, "stand_full.csv")
        add_tracking_columns(cls.log, cls.full_log)

    def test_logged_run_gives_every_figure_or_a_note_naming_its_columns(self):
        out = os.path.join(temp_dir(self), "plots")
        r = plot(self.log, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        for name in FIGURES + TROT + CHICKEN:
            path = os.path.join(out, name)
            if f"wrote {path}" in lines:
                check_png(self, path)
            else:
                skip = [l for l in lines if l.startswith(f"skipped {name}: the log has no column")]
                self.assertEqual(len(skip), 1, f"{name}: neither written nor skipped:\n{r.stdout}")
                self.assertFalse(os.path.exists(path))
        for name in ALWAYS:
            self.assertIn(f"wrote {os.path.join(out, name)}", lines)

    def test_log_with_tracking_columns_gives_every_figure(self):
        out = os.path.join(temp_dir(self), "plots")
        r = plot(self.full_log, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in FIGURES:
            self.assertNotIn(f"skipped {name}", r.stdout)
            self.assertIn(f"wrote {os.path.join(out, name)}", r.stdout.splitlines())
            check_png(self, os.path.join(out, name))
        self.assertEqual(sorted(os.listdir(out)), sorted(FIGURES))  # a stand has no trot figures

    def test_trot_log_gives_the_gait_diagram_the_com_and_the_footholds(self):
        d = temp_dir(self)
        log = os.path.join(d, "trot.csv")
        r = run([CLI, "run", TROT_FLAT, "--headless", "--duration", "3", "--log", log])
        self.assertIn(r.returncode, (0, 1), r.stderr)  # cut short: its expectations may fail
        out = os.path.join(d, "plots")
        r = plot(log, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in TROT + ("gait.png",):
            self.assertIn(f"wrote {os.path.join(out, name)}", r.stdout.splitlines())
            check_png(self, os.path.join(out, name))
        # trot_flat holds the arm at its joints: no hand target, no Fig. 6.
        self.assertIn("skipped chicken_head.png: no tick with a world or heading arm target "
                      "(arm_target 1 or 2)", r.stdout.splitlines())
        self.assertFalse(os.path.exists(os.path.join(out, "chicken_head.png")))

    def test_a_world_or_heading_arm_target_gives_the_chicken_head_figure(self):
        d = temp_dir(self)
        for code in (1, 2):
            log = os.path.join(d, f"chicken_{code}.csv")
            write_chicken_head_log(log, arm_target_after_1s=code)
            out = os.path.join(d, f"plots_{code}")
            r = plot(log, out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(f"wrote {os.path.join(out, 'chicken_head.png')}", r.stdout.splitlines())
            self.assertNotIn("chicken_head.png: no ", r.stdout)  # every part of it drawn
            check_png(self, os.path.join(out, "chicken_head.png"))
        # The same log with the arm on its joints throughout: skipped, saying why.
        log = os.path.join(d, "joints.csv")
        write_chicken_head_log(log, arm_target_after_1s=0)
        out = os.path.join(d, "plots_joints")
        r = plot(log, out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("skipped chicken_head.png: no tick with a world or heading arm target "
                      "(arm_target 1 or 2)", r.stdout.splitlines())
        self.assertFalse(os.path.exists(os.path.join(out, "chicken_head.png")))

    def test_limits_file_from_quadarm_info(self):
        d = temp_dir(self)
        limits = os.path.join(d, "info.json")
        info = run([CLI, "info", "--json"])
        self.assertEqual(info.returncode, 0, info.stderr)
        with open(limits, "w") as f:
            f.write(info.stdout)
        r = run([PLOT_RUN, self.log, "--out", os.path.join(d, "plots"), "--limits", limits])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("no limits", r.stdout)
        check_png(self, os.path.join(d, "plots", "torques.png"))

    def test_a_repeated_column_plots_the_last_and_says_so(self):
        d = temp_dir(self)
        log = os.path.join(d, "repeated.csv")
        with open(log, "w") as f:
            f.write("t_s,base_x_m,base_y_m,base_z_m,base_x_m\n")
            for k in range(100):
                f.write(f"{k * 0.002},0.0,0.0,0.42,{k * 0.001}\n")
        r = plot(log, os.path.join(d, "plots"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("note: column base_x_m appears more than once: the last is plotted",
                      r.stdout.splitlines())
        check_png(self, os.path.join(d, "plots", "base_position.png"))

    def test_bad_inputs_exit_2_naming_the_file(self):
        d = temp_dir(self)
        r = run([PLOT_RUN, os.path.join(d, "missing.csv")])
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.strip(), f"plot_run: {os.path.join(d, 'missing.csv')}: file not found")
        bad = os.path.join(d, "bad.csv")
        with open(bad, "w") as f:
            f.write("t_s,base_x_m\n0.0,0.1\n0.002,abc\n")
        r = run([PLOT_RUN, bad, "--out", os.path.join(d, "plots")])
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"{bad}:3: expected numbers", r.stderr)
        limits = os.path.join(d, "limits.json")
        with open(limits, "w") as f:
            json.dump({"joints": [{"name": "FL_hip_joint"}]}, f)
        r = run([PLOT_RUN, self.log, "--out", os.path.join(d, "plots"), "--limits", limits])
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"plot_run: {limits}: expected `quadarm info --json` output", r.stderr)


if __name__ == "__main__":
    unittest.main()
