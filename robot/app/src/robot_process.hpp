#pragma once
// The running robot: the simulated devices (MTM with a simulated operator, PSM or Cartesian stage,
// F/T sensor, the tissue's contact) behind the CRTK interfaces, and the loops at the paper's
// rates on three real-time threads — master (LLC 1.5 kHz, MLC 500 Hz), slave (LLC 1 kHz, contact
// estimation 1 kHz, TeleOp 500 Hz, MLC 500 Hz) and the bare 1 kHz baseline — plus the watchdog.
// On the simulated clock (ProcessOptions::clock) the same loops run on the caller's thread inside
// advance(), in deadline order, with no watchdog (there is no deadline to miss).
// Everything between the loops and the rest of the process goes through latest-value buffers and
// SPSC queues; the fixture through the FixtureSlot. The non-real-time methods below may allocate
// and block; nothing in a cycle does.

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "vfreg/robot/model/fixture_slot.hpp"
#include "vfreg/robot/rt/executive.hpp"
#include "vfreg/robot/rt/fault.hpp"
#include "vfreg/robot/rt/handoff.hpp"
#include "vfreg/robot/rt/latest_value.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"
#include "vfreg/robot/rt/spsc_queue.hpp"
#include "vfreg/robot/rt/watchdog.hpp"
#include "vfreg/robot/safety/safe_stop.hpp"
#include "vfreg/robot/safety/supervisor.hpp"
#include "vfreg/robot/sim/contact.hpp"
#include "vfreg/robot/sim/ft_sensor_sim.hpp"
#include "vfreg/robot/sim/mtm_sim.hpp"
#include "vfreg/robot/sim/operator_model.hpp"
#include "vfreg/robot/sim/psm_sim.hpp"
#include "vfreg/robot/sim/stage_sim.hpp"
#include "vfreg/robot/teleop/slave_mlc.hpp"
#include "vfreg/robot/teleop/teleop.hpp"

namespace vfreg::robot::app {

struct ProcessOptions {
  bool psm = true;                          // slave: PSM (else the Cartesian stage)
  // Hardware in place of the simulators, owned by the caller and started before the process is
  // built (a PSM's task frame and its MLC start from its measured state). Null: simulated.
  MasterArm* master = nullptr;   // a real master: the surgeon's hand moves it, no operator model
  SlaveArm* slave = nullptr;     // a real slave: no simulated tissue; `psm` picks its MLC
  ForceSensor* sensor = nullptr; // with a real slave; null: none (zero force, always valid)
  bool sensor_on_tool = false;   // the sensor turns with the tool: its frame is the tip's
  PsmKinematics psm_kinematics = PsmKinematics::large_needle_driver();
  geometry::TriangleMesh tissue_task_m;     // the simulated tissue, task frame, m
  ContactOptions contact;
  TeleOpOptions teleop;
  ScanOptions scan;
  std::optional<RasterPlan> plan;           // the scan to run on Behavior::scan
  double tissue_top_z_m = 0.0;
  bool realtime = true;
  rt::ClockKind clock = rt::ClockKind::wall;  // sim: simulated devices only (scenario.cpp refuses hardware)
  int rt_cpu = -1;  // the loops' core; -1: the last one (default_rt_cpu)
  int stale_cycles = 20;
  rt::WatchdogOptions watchdog;
  SafetyOptions safety;        // has_force_sensor is set from the devices
  SafeStopOptions safe_stop;
};

int default_rt_cpu();  // the last core, or -1 on a one-core machine

// What TeleOp tells the rest of the process each cycle.
struct TeleOpStatus {
  Behavior behavior = Behavior::hold;
  ScanPhase scan_phase = ScanPhase::idle;
  int fixture_version = -1;
  Vec3 slave_p = Vec3::Zero();
  bool in_contact = false;
  double stiffness_N_m = 0.0;
  bool stiffness_estimated = false;
  double stiffness_fit_r2 = 0.0;
  bool scan_missed_tissue = false;  // the approach found nothing above the floor
  double scan_raster_s = 0.0;        // loop time in the raster so far
  double scan_speed_fraction = 1.0;  // the governor's g (scan_governor.hpp)
  int scan_serial = 0;               // scans started by start_scan() so far (0: the configured one)
  double time = 0.0;
};

struct Command {
  // scan_next: run the scan start_scan() offered (its `behavior` is ignored).
  enum class Kind : std::uint8_t { behavior, hold_at, scan_next } kind = Kind::behavior;
  Behavior behavior = Behavior::hold;
  Vec3 point = Vec3::Zero();
};

class RobotProcess {
 public:
  explicit RobotProcess(ProcessOptions options);
  ~RobotProcess();

  void start();
  void stop();
  // Lets `dt_s` of loop time pass: on the wall clock a sleep while the loops run on their threads;
  // on the simulated clock the loops' cycles of that time, run here (the caller's thread).
  void advance(double dt_s);
  bool simulated() const { return executive_.simulated(); }
  std::int64_t now_ns() const { return executive_.now_ns(); }  // the loops' clock (faults' stamps)

  // --- from the non-real-time side
  // False when the queue is full or the supervisor refuses the behaviour (allows()).
  bool send(const Command& c);
  const Supervisor& supervisor() const { return supervisor_; }
  const ProcessOptions& options() const { return o_; }
  std::uint64_t behaviours_refused() const { return refused_.load(); }
  // Every way out: stops the loops, then the supervisor commands the devices into their hold
  // and waits for them to confirm (safe_stop.hpp). Once; later calls return the first report.
  SafeStopReport safe_stop(StopReason why);
  // Operator inputs (the console's footpedals, keys, the simulated operator): read by the
  // master's MLC each cycle. Any thread.
  void set_clutch(bool pressed) { clutch_.store(pressed, std::memory_order_relaxed); }
  void set_operator_present(bool present) { present_.store(present, std::memory_order_relaxed); }
  bool operator_present() const { return present_.load(std::memory_order_relaxed); }
  // When the loops' first deadline was, on their clock: fault times are relative to it.
  std::int64_t started_ns() const { return executive_.started_ns(); }
  TeleOpStatus status() { return status_.read(); }
  // The operator starts tracing `path_master` (m, master frame) now. Once per run.
  void start_operator(geometry::Points path_master, const OperatorOptions& o);
  bool operator_finished() const;
  FixtureSlot& fixtures() { return fixtures_; }
  bool can_scan() const { return scan_ != nullptr; }  // a scan plan was given
  // Runs `next` (one segment of an adaptive exploration, built here off the loops) in place of
  // the scan that ran before: TeleOp takes it at its next cycle and starts it, and the one it
  // replaces is freed here later, never on a loop's thread. False while the slave is still
  // scanning, while an earlier one waits to be taken, or when the supervisor refuses scanning;
  // status().scan_serial counts the ones started.
  bool start_scan(std::unique_ptr<ScanController> next);
  rt::FaultLatch& fault() { return fault_; }
  // Seconds of loop time so far: the nominal time (CycleContext::time_s) of the master MLC's last
  // cycle, the clock of the records and of the operator, deadlines a stall skipped included.
  double loop_time() const;
  // Drains what the loops produced since the last call.
  void drain(std::vector<ContactSample>* contacts, std::vector<RecordSample>* records);
  std::uint64_t dropped_samples() const { return contacts_.dropped() + records_.dropped(); }

  // --- statistics
  std::vector<const rt::LoopStats*> loops() const;  // in the order of the stats' `loops`
  const rt::LoopStats& baseline() const { return baseline_stats_; }
  std::string grants() const;  // what the system granted, for the log

  // --- tests
  void stall_slave(bool s);   // the slave arm stops delivering data
  void freeze_slave_thread(bool f) { slave_thread_.freeze(f); }
  const Pose& T_base_task() const { return mlc_->T_base_task(); }
  SimPsm* psm() { return psm_.get(); }  // null unless simulated
  SimStage* stage() { return stage_.get(); }
  SimForceSensor& sensor() { return sensor_; }

 private:
  struct MasterLlc;
  struct MasterMlc;
  struct SlaveLlc;
  struct ContactTask;
  struct TeleOpTask;
  struct SlaveMlcTask;
  struct NoOp final : rt::CycleTask {
    void cycle(const rt::CycleContext&) override {}
  };

  ProcessOptions o_;
  // A force sensor for a real slave without one: zero force, valid at every read.
  struct NoForceSensor final : ForceSensor {
    double time = 0.0;
    double rate_hz() const override { return 1000.0; }
    void read(double t) override { time = t; }
    StampedWrench measured_cf() const override { return {Wrench{}, time}; }
  };
  // Devices: the simulators, or what the options lent.
  SimMtm mtm_;
  MasterArm* master_ = nullptr;
  std::unique_ptr<SimPsm> psm_;
  std::unique_ptr<SimStage> stage_;
  SlaveArm* slave_ = nullptr;
  SimForceSensor sensor_;
  NoForceSensor no_sensor_;
  ForceSensor* force_ = nullptr;
  std::unique_ptr<PhantomContact> tissue_;
  std::unique_ptr<OperatorModel> operator_owned_;
  std::atomic<OperatorModel*> operator_{nullptr};
  std::atomic<double> operator_t0_{0.0};
  std::atomic<double> loop_time_{0.0};
  std::atomic<bool> operator_done_{false};
  // Control.
  std::unique_ptr<ScanController> scan_;  // the configured plan's
  rt::Handoff<ScanController> scan_next_;   // start_scan()'s
  ScanController* scan_active_ = nullptr;   // TeleOp's (slave thread only)
  int scan_serial_ = 0;                     // slave thread only
  bool scan_next_wanted_ = false;           // a scan_next command came (slave thread only)
  TeleOp teleop_;
  std::unique_ptr<SlaveMlc> mlc_;
  ContactEstimator estimator_;
  // Hand-over between loops and out of them.
  rt::LatestValue<MasterState> master_state_;
  rt::LatestValue<MasterCommand> master_cmd_;
  rt::LatestValue<TeleOpStatus> status_;
  rt::SpscQueue<Command, 64> commands_;
  rt::SpscQueue<ContactSample, 16384> contacts_;
  rt::SpscQueue<RecordSample, 16384> records_;
  SlaveState slave_state_;   // slave thread only
  SlaveCommand slave_cmd_;   // slave thread only
  FixtureSlot fixtures_;
  rt::FaultLatch fault_;
  Supervisor supervisor_;
  std::optional<SafeStopReport> stopped_;
  std::atomic<bool> clutch_{false}, present_{true};
  std::atomic<std::uint64_t> refused_{0};
  // Loops.
  rt::LoopStats master_llc_stats_{"master_llc", 1500}, master_mlc_stats_{"master_mlc", 500},
      slave_llc_stats_{"slave_llc", 1000}, contact_stats_{"contact", 1000},
      teleop_stats_{"teleop", 500}, slave_mlc_stats_{"slave_mlc", 500},
      baseline_stats_{"baseline", 1000};
  std::vector<std::unique_ptr<rt::CycleTask>> tasks_;
  NoOp noop_;
  rt::RtThread master_thread_, slave_thread_, baseline_thread_;
  rt::Executive executive_;
  std::unique_ptr<rt::Watchdog> watchdog_;  // wall clock only
};

}  // namespace vfreg::robot::app
