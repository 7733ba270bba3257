#include "robot_process.hpp"

#include <unistd.h>

#include <sstream>

#include "vfreg/robot/control/vf_law.hpp"
#include <stdexcept>

namespace vfreg::robot::app {
namespace {

rt::RtThreadOptions thread_options(const char* name, double rate, const ProcessOptions& o,
                                   int priority) {
  rt::RtThreadOptions t;
  t.name = name;
  t.rate_hz = rate;
  t.realtime = o.realtime;
  t.priority = priority;
  t.cpu = o.realtime ? (o.rt_cpu >= 0 ? o.rt_cpu : default_rt_cpu()) : -1;
  return t;
}

// Counts cycles in which a device's timestamp did not move; trips the latch past the limit.
struct Freshness {
  rt::FaultReason reason;
  int source;
  double last = -1.0;
  int unchanged = 0;
  void check(double time, int limit, rt::FaultLatch& latch, std::int64_t now_ns) {
    unchanged = time == last ? unchanged + 1 : 0;
    last = time;
    if (unchanged >= limit) latch.trip(reason, now_ns, source);
  }
};

}  // namespace

int default_rt_cpu() {  // the last core for the loops; the server's arena keeps the others
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 1 ? static_cast<int>(n - 1) : -1;
}

// The master's LLC at 1.5 kHz (sim): the operator's hand and the MTM's dynamics, which render
// the last servo_ci with Algorithm 1 at this rate.
struct RobotProcess::MasterLlc final : rt::CycleTask {
  explicit MasterLlc(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  void cycle(const rt::CycleContext& c) override {
    const Vec3 x = p.mtm_.measured_cp().translation(), v = p.mtm_.measured_cv().linear;
    Vec3 hand = Vec3::Zero();
    if (OperatorModel* op = p.operator_.load(std::memory_order_acquire)) {
      const double t = c.time_s - p.operator_t0_.load(std::memory_order_relaxed);
      hand = op->hand_force(t, x, v);
      if (op->finished(t)) p.operator_done_.store(true, std::memory_order_relaxed);
    } else {
      hand = 150.0 * (Vec3::Zero() - x) - 4.0 * v;  // a resting hand holds the handle still
    }
    p.mtm_.step(hand);
  }
};

// The master's MLC at 500 Hz: state out to TeleOp, its impedance in to the device; zero force in
// the safe state.
struct RobotProcess::MasterMlc final : rt::CycleTask {
  explicit MasterMlc(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  Freshness fresh{rt::FaultReason::stale_master, 1};
  void cycle(const rt::CycleContext& c) override {
    MasterArm& m = *p.master_;
    m.read(c.time_s);
    fresh.check(m.measured_time(), p.o_.stale_cycles, p.fault_, c.now_ns);
    if (m.operating_state() != OperatingState::enabled)
      p.fault_.trip(rt::FaultReason::device_fault, c.now_ns, 1);
    MasterCommand cmd;
    p.master_cmd_.read(cmd);
    MasterState s;
    s.p = m.measured_cp().translation();
    s.v = m.measured_cv().linear;
    // What the motors applied (sim), or what the console renders of the last spec (hardware).
    s.force = p.master_ == &p.mtm_ ? p.mtm_.rendered_force()
              : p.fault_.tripped()  ? Vec3::Zero()
                                    : vf_force(cmd.spec, s.p, s.v);
    s.time = c.time_s;
    s.clutch = p.clutch_.load(std::memory_order_relaxed);
    s.operator_present = p.present_.load(std::memory_order_relaxed);
    p.master_state_.write(s);
    p.loop_time_.store(c.time_s, std::memory_order_relaxed);
    const Status st = p.fault_.tripped() || !cmd.spec.enabled ? m.servo_cf(Wrench{}) : m.servo_ci(cmd.spec);
    if (st == Status::invalid) p.fault_.trip(rt::FaultReason::non_finite, c.now_ns, 1);
    m.write(c.time_s);
  }
};

// The slave's LLC at 1 kHz. Sim: integrate the arm under its last command and the tissue's
// force, sample the F/T sensor, read the arm. Hardware: sample the sensor, read the arm, hand
// its command to the backend (the device runs its own LLC).
struct RobotProcess::SlaveLlc final : rt::CycleTask {
  explicit SlaveLlc(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  void cycle(const rt::CycleContext& c) override {
    if (!p.tissue_) {
      p.force_->read(c.time_s);
      p.slave_->read(c.time_s);
      p.slave_->write(c.time_s);
      return;
    }
    const Vec3 tip = p.psm_ ? p.psm_->true_tip() : p.stage_->position();
    const Vec3 vel = p.psm_ ? p.psm_->true_tip_velocity() : p.stage_->velocity();
    const ContactState contact = p.tissue_->contact(tip, vel);
    if (p.psm_) {
      p.psm_->apply_tip_force(contact.wrench.force);
    } else {
      p.stage_->apply_tip_force(contact.wrench.force);
    }
    p.sensor_.set_true_wrench(contact.wrench);
    p.sensor_.read(c.time_s);
    p.slave_->read(c.time_s);
    p.slave_->write(c.time_s);
    if (p.psm_) {
      p.psm_->step();
    } else {
      p.stage_->step();
    }
  }
};

// Contact and normal estimation at 1 kHz (section 3.1), in the task frame.
struct RobotProcess::ContactTask final : rt::CycleTask {
  explicit ContactTask(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  Freshness fresh{rt::FaultReason::stale_sensor, 3};
  void cycle(const rt::CycleContext& c) override {
    const StampedWrench w = p.force_->measured_cf();
    fresh.check(w.time, p.o_.stale_cycles, p.fault_, c.now_ns);
    p.supervisor_.check_force(w.wrench.force, c.now_ns);  // where it enters
    SlaveState& s = p.slave_state_;
    p.mlc_->measure(*p.slave_, &s.p, &s.v);
    s.sensor_force = w.wrench.force;
    // A tool-mounted sensor measures in the tip's frame (NetFtOptions::T_sensor_tip done).
    const Vec3 f_base = p.o_.sensor_on_tool ? Vec3(p.slave_->measured_cp().linear() * w.wrench.force)
                                            : w.wrench.force;
    s.force = p.mlc_->to_task_vector(f_base);
    s.contact = p.estimator_.update(s.force, s.p, s.v);
    s.time = c.time_s;
  }
};

// TeleOp at 500 Hz: one fixture snapshot for the whole cycle.
struct RobotProcess::TeleOpTask final : rt::CycleTask {
  explicit TeleOpTask(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  void cycle(const rt::CycleContext& c) override {
    Command cmd;
    while (p.commands_.try_pop(cmd)) {
      if (cmd.kind == Command::Kind::hold_at) {
        p.teleop_.hold_at(cmd.point);
      } else if (cmd.kind == Command::Kind::scan_next) {
        p.scan_next_wanted_ = true;
      } else {
        p.teleop_.request(cmd.behavior);
      }
    }
    // The scan start_scan() offered: never in the middle of a scan (a request that came during
    // one waits for its end), and only once it is there to take.
    if (p.scan_next_wanted_ && p.teleop_.behavior() != Behavior::scan)
      if (ScanController* next = p.scan_next_.take()) {
        p.scan_next_wanted_ = false;
        p.scan_active_ = next;
        ++p.scan_serial_;
        p.teleop_.set_scan(next);
        p.teleop_.request(Behavior::scan);
      }
    TeleOpInput in;
    in.t = c.time_s;
    in.dt = c.dt_s;
    p.master_state_.read(in.master);
    in.slave = p.slave_state_;
    in.fault = p.fault_.tripped();
    in.fixture = p.fixtures_.acquire(0);
    TeleOpOutput out = p.teleop_.update(in);
    p.fixtures_.release(0);
    p.supervisor_.gate(out.master, in.master, out.slave, in.slave, c.now_ns);
    p.master_cmd_.write(out.master);
    p.slave_cmd_ = out.slave;
    if (out.contact_recorded) p.contacts_.try_push(out.contact);
    RecordSample r;
    r.time = c.time_s;
    r.master_p = in.master.p;
    r.master_force = in.master.force;
    r.slave_p = in.slave.p;
    r.slave_cmd = out.slave.x_des;
    r.slave_force = in.slave.force;
    r.sensor_force = in.slave.sensor_force;
    r.behavior = out.behavior;
    r.fixture_version = out.fixture_version;
    r.in_contact = in.slave.contact.in_contact;
    r.fault = in.fault;
    p.records_.try_push(r);
    TeleOpStatus st;
    st.behavior = out.behavior;
    st.scan_phase = p.scan_active_ ? p.scan_active_->phase() : ScanPhase::idle;
    st.fixture_version = out.fixture_version;
    st.slave_p = in.slave.p;
    st.in_contact = in.slave.contact.in_contact;
    st.stiffness_N_m = p.scan_active_ ? p.scan_active_->stiffness_N_m() : 0.0;
    st.stiffness_estimated = p.scan_active_ && p.scan_active_->stiffness_estimated();
    st.stiffness_fit_r2 = p.scan_active_ ? p.scan_active_->fit_r2() : 0.0;
    st.scan_missed_tissue = p.scan_active_ && p.scan_active_->missed_tissue();
    st.scan_raster_s = p.scan_active_ ? p.scan_active_->raster_s() : 0.0;
    st.scan_serial = p.scan_serial_;
    st.scan_speed_fraction = p.scan_active_ ? p.scan_active_->speed_fraction() : 1.0;
    st.time = c.time_s;
    p.status_.write(st);
  }
};

// The slave's MLC at 500 Hz.
struct RobotProcess::SlaveMlcTask final : rt::CycleTask {
  explicit SlaveMlcTask(RobotProcess& p) : p(p) {}
  RobotProcess& p;
  Freshness fresh{rt::FaultReason::stale_slave, 5};
  void cycle(const rt::CycleContext& c) override {
    fresh.check(p.slave_->measured_time(), p.o_.stale_cycles, p.fault_, c.now_ns);
    if (p.slave_->operating_state() != OperatingState::enabled) {
      p.fault_.trip(rt::FaultReason::device_fault, c.now_ns, 5);
      p.mlc_->reset();  // the first command after re-enable starts from the measured state
      return;
    }
    if (p.mlc_->update(p.slave_cmd_, p.slave_state_, c.dt_s) == Status::invalid)
      p.fault_.trip(rt::FaultReason::non_finite, c.now_ns, 5);  // never a silent hold
  }
};

RobotProcess::RobotProcess(ProcessOptions options)
    : o_(std::move(options)),
      mtm_(),
      sensor_(o_.psm ? FtSensorOptions::gamma() : FtSensorOptions::nano17()),
      teleop_(o_.teleop),
      estimator_([&] {
        ContactEstimatorOptions e;
        e.probe_radius_m = o_.contact.probe_radius_m;
        return e;
      }()),
      supervisor_([&] {
        SafetyOptions so = o_.safety;
        so.has_force_sensor = !o_.slave || o_.sensor;  // the simulators always have one
        return so;
      }(), fault_),
      master_thread_(thread_options("vfreg-master", 1500, o_, rt::priority::master)),
      slave_thread_(thread_options("vfreg-slave", 1000, o_, rt::priority::slave)),
      baseline_thread_(thread_options("vfreg-baseline", 1000, o_, rt::priority::baseline)),
      executive_(o_.clock) {
  // Hardware keeps its own time: loops run faster than real time would command it wrongly.
  if (o_.clock == rt::ClockKind::sim && (o_.master || o_.slave || o_.sensor))
    throw std::invalid_argument("RobotProcess: the simulated clock runs simulated devices only");
  master_ = o_.master ? o_.master : &mtm_;
  Pose T_base_task = Pose::Identity();
  if (o_.slave) {
    slave_ = o_.slave;
    force_ = o_.sensor ? o_.sensor : &no_sensor_;
  } else if (o_.psm) {
    psm_ = std::make_unique<SimPsm>(PsmSimOptions{}, o_.psm_kinematics);
    slave_ = psm_.get();
    force_ = &sensor_;
  } else {
    stage_ = std::make_unique<SimStage>();
    slave_ = stage_.get();
    force_ = &sensor_;
  }
  slave_->read(0.0);
  if (o_.psm) {
    // The task frame: at the tool's start, z back up the shaft (out of the tissue below it).
    const Pose T0 = slave_->measured_cp();
    const Vec3 z = -T0.linear().col(2);
    Mat3 R;
    R.col(2) = z;
    R.col(0) = (Vec3::UnitX() - Vec3::UnitX().dot(z) * z).normalized();
    R.col(1) = z.cross(R.col(0));
    T_base_task.linear() = R;
    T_base_task.translation() = T0.translation();
    mlc_ = std::make_unique<PsmSlaveMlc>(*slave_, o_.psm_kinematics, T_base_task);
  } else {
    mlc_ = std::make_unique<StageSlaveMlc>(*slave_);
  }
  geometry::TriangleMesh base = o_.tissue_task_m;
  base.vertices = (base.vertices * T_base_task.linear().transpose()).rowwise() +
                  T_base_task.translation().transpose();
  base.vertex_normals.resize(0, 3);
  base.face_normals.resize(0, 3);
  if (!o_.slave) tissue_ = std::make_unique<PhantomContact>(std::move(base), o_.contact);
  if (o_.plan) {
    scan_ = std::make_unique<ScanController>(*o_.plan, o_.tissue_top_z_m, o_.scan);
    teleop_.set_scan(scan_.get());
    scan_active_ = scan_.get();
  }
  if (master_ == &mtm_) {  // a real master runs its own LLC
    tasks_.push_back(std::make_unique<MasterLlc>(*this));
    master_thread_.add(tasks_.back().get(), &master_llc_stats_, 1);
  }
  tasks_.push_back(std::make_unique<MasterMlc>(*this));
  master_thread_.add(tasks_.back().get(), &master_mlc_stats_, 3);
  tasks_.push_back(std::make_unique<SlaveLlc>(*this));
  slave_thread_.add(tasks_.back().get(), &slave_llc_stats_, 1);
  tasks_.push_back(std::make_unique<ContactTask>(*this));
  slave_thread_.add(tasks_.back().get(), &contact_stats_, 1);
  tasks_.push_back(std::make_unique<TeleOpTask>(*this));
  slave_thread_.add(tasks_.back().get(), &teleop_stats_, 2);
  tasks_.push_back(std::make_unique<SlaveMlcTask>(*this));
  slave_thread_.add(tasks_.back().get(), &slave_mlc_stats_, 2);
  baseline_thread_.add(&noop_, &baseline_stats_, 1);
  // At equal deadlines (every 2 ms) the master's cycles run first on the simulated clock, as its
  // higher priority does on the wall clock.
  executive_.add(master_thread_);
  executive_.add(slave_thread_);
  executive_.add(baseline_thread_);
  // The simulated clock has no deadline to miss and no thread to stall; its loops check their
  // devices' freshness themselves, as on the wall clock.
  if (!executive_.simulated())
    watchdog_ = std::make_unique<rt::Watchdog>(loops(), fault_, o_.watchdog, &baseline_stats_);
}

RobotProcess::~RobotProcess() {
  stop();
}

void RobotProcess::start() {
  executive_.start();
  if (watchdog_) watchdog_->start();
}

void RobotProcess::stop() {
  if (watchdog_) watchdog_->stop();
  executive_.stop();
}

void RobotProcess::advance(double dt_s) {
  executive_.advance(dt_s);
}

bool RobotProcess::start_scan(std::unique_ptr<ScanController> next) {
  scan_next_.reclaim();
  if (!supervisor_.allows(Behavior::scan)) {
    refused_.fetch_add(1);
    return false;
  }
  if (status().behavior == Behavior::scan || !scan_next_.offer(std::move(next))) return false;
  return commands_.try_push({Command::Kind::scan_next, Behavior::scan, Vec3::Zero()});
}

bool RobotProcess::send(const Command& c) {
  if (c.kind == Command::Kind::behavior && !supervisor_.allows(c.behavior)) {
    refused_.fetch_add(1);
    return false;
  }
  return commands_.try_push(c);
}

SafeStopReport RobotProcess::safe_stop(StopReason why) {
  if (stopped_) return *stopped_;
  stop();  // the devices are this thread's from here
  stopped_ = robot::safe_stop(why, *master_, *slave_, o_.safe_stop);
  return *stopped_;
}

void RobotProcess::start_operator(geometry::Points path_master, const OperatorOptions& o) {
  if (master_ != &mtm_) throw std::logic_error("start_operator: the master is real");
  if (operator_owned_) throw std::logic_error("start_operator: once per run");
  operator_owned_ = std::make_unique<OperatorModel>(std::move(path_master), o);
  operator_t0_.store(loop_time());
  operator_.store(operator_owned_.get(), std::memory_order_release);
}

bool RobotProcess::operator_finished() const {
  return operator_done_.load();
}

double RobotProcess::loop_time() const {
  return loop_time_.load(std::memory_order_relaxed);
}

void RobotProcess::drain(std::vector<ContactSample>* contacts, std::vector<RecordSample>* records) {
  ContactSample c;
  while (contacts_.try_pop(c))
    if (contacts) contacts->push_back(c);
  RecordSample r;
  while (records_.try_pop(r))
    if (records) records->push_back(r);
}

std::vector<const rt::LoopStats*> RobotProcess::loops() const {
  return {&master_llc_stats_, &master_mlc_stats_, &slave_llc_stats_,
          &contact_stats_,    &teleop_stats_,     &slave_mlc_stats_};
}

std::string RobotProcess::grants() const {
  if (executive_.simulated()) return "simulated clock: the loops run in order on the main thread";
  std::ostringstream s;
  const rt::ThreadGrants m = master_thread_.granted(), sl = slave_thread_.granted();
  s << "SCHED_FIFO " << (m.fifo && sl.fifo ? "granted" : "refused (normal scheduling)")
    << ", CPU affinity " << (m.affinity && sl.affinity ? "granted" : "not set");
  return s.str();
}

void RobotProcess::stall_slave(bool s) {
  if (psm_) psm_->stall(s);
  if (stage_) stage_->stall(s);
}

}  // namespace vfreg::robot::app
