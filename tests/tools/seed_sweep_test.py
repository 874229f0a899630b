"""tools/seed_sweep over a short random-operator scenario: every seed runs with its own --seed
(the metrics each run writes record it, and the random operator's motion differs between them),
the summary counts the seeds that met their expectations and names what the others missed, gives
how far trotting runs got beside the count, and a bad input stops the sweep with an error that
names it."""
import importlib.machinery
import importlib.util
import json
import os
import statistics
import unittest

from tool_support import CLI, SOURCE_DIR, run, temp_dir

SEED_SWEEP = os.path.join(SOURCE_DIR, "tools", "seed_sweep")

# 1 s of random hand commands in manipulation mode: a second of simulation per seed.
SCENARIO = """format_version: 1
name: sweep_probe
description: a short random operator for the seed_sweep test
scene: flat
duration_s: 1.0
initial: {mode: manipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.2
    for_s: 0.8
    random_teleop: {seed: 1, max_linear_m_s: 0.15, max_angular_rad_s: 0.5, hold_s: [0.1, 0.3]}
expect:
  fell: %s
"""


# A sideways shove of 1500 N for 0.3 s: the robot falls within a second, whatever the seed. In
# loco-manipulation mode, so that the run's metrics have progress_x_m.
FALLING = """format_version: 1
name: fall_probe
description: a push that topples the robot, for the seed_sweep test
scene: flat
duration_s: 2.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - {at_s: 0.2, for_s: 0.3, push: {body: trunk, force_N: [0, 1500, 0]}}
expect:
  fell: false
"""


# 2 s of a random operator's base speeds, trotting: runs whose metrics have progress_x_m.
TROTTING = """format_version: 1
name: trot_probe
description: a short random trotting operator for the seed_sweep test
scene: flat
duration_s: 2.0
initial: {mode: locomanipulation}
controller: {type: wbc}
timeline:
  - at_s: 0.2
    for_s: 1.8
    random_teleop: {seed: 1, max_linear_m_s: 0.0, max_angular_rad_s: 0.0, hold_s: [0.3, 0.6],
                    base_vx_m_s: [0.0, 0.3]}
expect:
  fell: false
"""


def load_tool():
    loader = importlib.machinery.SourceFileLoader("seed_sweep_tool", SEED_SWEEP)
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def write_scenario(directory, fell="false", name="probe.yaml"):
    path = os.path.join(directory, name)
    with open(path, "w") as f:
        f.write(SCENARIO % fell)
    return path


def sweep(scenario, out, *extra):
    return run([SEED_SWEEP, scenario, "--quadarm", CLI, "--out", out, "--jobs", "2", *extra])


class SeedSweepTest(unittest.TestCase):
    def test_every_seed_runs_with_its_own_seed(self):
        d = temp_dir(self)
        out = os.path.join(d, "out")
        proc = sweep(write_scenario(d), out, "--seeds", "3-5")
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["seeds"], [3, 4, 5])
        self.assertEqual(summary["met"], [3, 4, 5])
        self.assertEqual(summary["failed"], {})
        self.assertEqual(summary["met_fraction"], 1.0)
        # All met: the Wilson interval's lower end is n / (n + z^2), its upper end 1.
        low, high = summary["met_fraction_95"]
        self.assertAlmostEqual(low, 3.0 / (3.0 + 1.96**2), places=12)
        self.assertEqual(high, 1.0)
        self.assertEqual(summary["falls"], {})
        self.assertNotIn("progress_x_m", summary)  # manipulation runs have no progress metric
        self.assertNotIn("progress along x", proc.stdout)
        self.assertIn("probe: 3 of 3 seeds met every expectation (100 %, 95 % interval 44-100 %)",
                      proc.stdout)
        errors = []
        for seed in (3, 4, 5):
            with open(os.path.join(out, f"seed_{seed}.json")) as f:
                metrics = json.load(f)
            self.assertEqual(metrics["seed"], seed)
            errors.append(metrics["ee_pos_err_rms_m"])
        # The seed reached the random operator: the hand's motion, and its tracking, differ.
        self.assertEqual(len(set(errors)), 3, errors)

    def test_progress_is_summarised_beside_the_count(self):
        # Falls alone reward standing still; the sweep gives how far the runs got, per seed and
        # as quartiles (checked against the standard library's inclusive quantiles).
        d = temp_dir(self)
        path = os.path.join(d, "trot.yaml")
        with open(path, "w") as f:
            f.write(TROTTING)
        out = os.path.join(d, "out")
        proc = sweep(path, out, "--seeds", "0-4")
        self.assertIn(proc.returncode, (0, 1), proc.stdout + proc.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        progress = {}
        for seed in range(5):
            with open(os.path.join(out, f"seed_{seed}.json")) as f:
                progress[str(seed)] = json.load(f)["progress_x_m"]
        self.assertEqual(summary["progress_x_m"], progress)
        self.assertGreater(max(progress.values()), 0.05)  # the operator's speeds moved the base
        expected = statistics.quantiles(progress.values(), n=4, method="inclusive")
        for got, want in zip(summary["progress_x_m_quartiles"], expected):
            self.assertAlmostEqual(got, want, places=12)
        self.assertEqual(len(summary["progress_x_m_quartiles"]), 3)
        self.assertIn(f"progress along x (the base's furthest) over 5 seeds: least "
                      f"{min(progress.values()):.2f} m, quartiles {expected[0]:.2f} / "
                      f"{expected[1]:.2f} / {expected[2]:.2f} m, most "
                      f"{max(progress.values()):.2f} m", proc.stdout)

    def test_missed_expectations_are_named_per_seed(self):
        d = temp_dir(self)
        out = os.path.join(d, "out")
        proc = sweep(write_scenario(d, fell="true"), out, "--seeds", "0-1")
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["met"], [])
        self.assertEqual(summary["failed"], {"0": ["fell"], "1": ["fell"]})
        self.assertEqual(summary["fell"], [])
        self.assertIn("0 of 2 seeds met every expectation (0 %, 95 % interval 0-66 %); fell in 0; "
                      "failing seeds: 0 1",
                      proc.stdout)

    def test_falls_are_listed_with_when_and_why(self):
        d = temp_dir(self)
        out = os.path.join(d, "out")
        path = os.path.join(d, "falling.yaml")
        with open(path, "w") as f:
            f.write(FALLING)
        proc = sweep(path, out, "--seeds", "0-1")
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        self.assertEqual(summary["fell"], [0, 1])
        self.assertEqual(sorted(summary["falls"]), ["0", "1"])
        for seed in ("0", "1"):
            fall = summary["falls"][seed]
            with open(os.path.join(out, f"seed_{seed}.json")) as f:
                metrics = json.load(f)
            # The run stopped at the fall: before its 2 s, after the push began at 0.2 s.
            self.assertEqual(fall["t_s"], metrics["sim_time_s"])
            self.assertGreater(fall["t_s"], 0.2)
            self.assertLess(fall["t_s"], 2.0)
            self.assertEqual(fall["reason"], metrics["fall_reason"])
            self.assertNotEqual(fall["reason"], "")
            self.assertEqual(fall["progress_x_m"], metrics["progress_x_m"])
            self.assertIn(f"seed {seed} fell at {fall['t_s']:.2f} s, after "
                          f"{fall['progress_x_m']:.2f} m of progress along x: {fall['reason']}",
                          proc.stdout)
        self.assertIn("0 of 2 seeds met every expectation (0 %, 95 % interval 0-66 %); fell in 2",
                      proc.stdout)

    def test_interval_inverts_the_score_test(self):
        # The Wilson interval is the set of p0 that a score test at z does not reject:
        # (phat - p0)^2 = z^2 p0 (1 - p0) / n at both ends.
        wilson = load_tool().wilson_interval
        for k, n in ((69, 80), (76, 80), (1, 10), (0, 5), (5, 5), (151, 160)):
            low, high = wilson(k, n)
            phat = k / n
            self.assertLessEqual(low, phat)
            self.assertGreaterEqual(high, phat)
            for p0 in (low, high):
                if p0 in (0.0, 1.0) and p0 == phat:
                    continue  # the end that coincides with an all-or-nothing sample
                self.assertAlmostEqual((phat - p0) ** 2, 1.96**2 * p0 * (1 - p0) / n, places=12,
                                       msg=f"{k}/{n} at {p0}")
        self.assertEqual(wilson(0, 0), (0.0, 1.0))

    def test_bad_input_names_what_is_wrong(self):
        d = temp_dir(self)
        good = write_scenario(d)
        cases = [
            ([good, "--seeds", "5-2"], "--seeds: expected FIRST <= LAST"),
            ([good, "--seeds", "seven"], "--seeds: expected FIRST-LAST"),
            ([os.path.join(d, "missing.yaml"), "--seeds", "0-1"], "missing.yaml"),
        ]
        bad = os.path.join(d, "bad.yaml")
        with open(bad, "w") as f:
            f.write(SCENARIO.replace("duration_s: 1.0", "duration_s: -1.0") % "false")
        cases.append(([bad, "--seeds", "0-1"], "duration_s"))
        for args, message in cases:
            out = os.path.join(d, "out_" + str(len(message)))
            proc = run([SEED_SWEEP, *args, "--quadarm", CLI, "--out", out])
            self.assertEqual(proc.returncode, 2, args)
            self.assertIn(message, proc.stderr, args)
            self.assertFalse(os.path.exists(os.path.join(out, "summary.json")), args)
        proc = run([SEED_SWEEP, good, "--quadarm", os.path.join(d, "no_such_binary")])
        self.assertEqual(proc.returncode, 2)
        self.assertIn("--quadarm: expected the quadarm executable", proc.stderr)


if __name__ == "__main__":
    unittest.main()
