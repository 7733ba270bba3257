"""What the demo runs: the programs, the folders, the scan and trial sizes, the simulated users."""

import os
from dataclasses import dataclass, field

# Three simulated users of different skill (section 5 had one experienced user and two who were
# not). Speeds are the slave's (mm/s); tremor and wander are at the master (mm); lag in seconds.
OPERATORS = [
    {"name": "user 1", "skill": "experienced", "speed": 12.0, "lag_s": 0.10, "tremor": 0.10,
     "wander": 3.0, "slowdown": 10.0},
    {"name": "user 2", "skill": "intermediate", "speed": 10.0, "lag_s": 0.15, "tremor": 0.15,
     "wander": 4.0, "slowdown": 10.0},
    {"name": "user 3", "skill": "novice", "speed": 8.0, "lag_s": 0.25, "tremor": 0.30,
     "wander": 6.0, "slowdown": 10.0},
]

# The server's models, one per data set (the same a-priori model each time), so that each robot
# swaps in the version made from its own exploration.
MODELS = {"stage": "phantom-stage", "psm": "phantom-psm", "laser": "phantom-laser",
          "stage_adaptive": "phantom-stage-adaptive", "psm_adaptive": "phantom-psm-adaptive"}

# The robots' explorations (`vfreg-robot --scenario full`), by key: the slave and the method.
# The raster runs are the paper's (Fig. 12a); the adaptive ones are issue 29's (a coarse raster
# seed, then touches chosen from the provisional versions' confidence until the stop rule).
EXPLORATIONS = {"stage": ("stage", "raster"), "psm": ("psm", "raster"),
                "stage_adaptive": ("stage", "adaptive"), "psm_adaptive": ("psm", "adaptive")}

# Fig. 16's iterations of the deformable registration.
SNAPSHOT_ITERATIONS = [1, 3, 5, 10, 20, 50, 100]


@dataclass
class Settings:
    build_dir: str
    report_dir: str  # demo-report/: report.json, index.html, the figures and their data
    work_dir: str    # the run's own files: phantom, server data, scans, recordings, logs
    short: bool = False
    # The slave follows the raster to within ~1.5 mm at 10 mm/s; at 20-30 mm/s it cuts the corners
    # of the raster by several mm (perf/RESULTS.md, "demo").
    scan_spacing_mm: float = 12.0
    scan_speed_mm_s: float = 10.0
    trials: int = 5
    workers: int = 4  # trial processes at once (each runs its loops on the last core)
    speed_factor: float = 1.0
    force_N: float = 0.7  # the contact force the slave holds (section 5: 0.7 N)
    target_error_mm: float = 0.5    # adaptive: stop at this predicted curve error (the robot's default)
    explore_budget_s: float = 300.0  # adaptive: exploration loop time at most (the robot's default)
    phantom_args: list = field(default_factory=list)
    quiet: bool = False

    @staticmethod
    def make(build_dir, report_dir, work_dir, short=False, quiet=False):
        s = Settings(build_dir=build_dir, report_dir=report_dir, work_dir=work_dir, short=short,
                     quiet=quiet)
        if short:  # the test suite's run: a coarse phantom, a coarse scan, two quick trials each
            s.phantom_args = ["--cell", "2", "--laser-points", "4000", "--model-spacing", "2"]
            s.scan_spacing_mm, s.scan_speed_mm_s = 15.0, 12.0
            s.trials, s.speed_factor = 2, 1.6
            s.explore_budget_s = 120.0
        return s

    def program(self, name):
        paths = {"vfreg": "client/cli/vfreg", "vfreg-server": "server/vfreg-server",
                 "vfreg-robot": "robot/app/vfreg-robot"}
        override = os.environ.get("VFREG_DEMO_" + name.upper().replace("-", "_"))
        return override or os.path.join(self.build_dir, paths[name])

    def work(self, *parts):
        return os.path.join(self.work_dir, *parts)

    def data(self, *parts):
        return os.path.join(self.report_dir, "data", *parts)
