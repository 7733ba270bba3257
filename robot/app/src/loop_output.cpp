#include "loop_output.hpp"

#include <cmath>

namespace vfreg::robot::app {

LoopOutput::LoopOutput(const std::string& record_path) {
  if (!record_path.empty()) writer_ = std::make_unique<RecordingWriter>(record_path);
  batch_.reserve(4096);
}

void LoopOutput::drain(RobotProcess& robot) {
  batch_.clear();
  robot.drain(&contacts_, &batch_);
  for (const RecordSample& r : batch_) {
    if (writer_) writer_->add(r);
    if (keep_) kept_.push_back(r);
    ++rows_;  // Welford's running mean and sum of squared deviations
    const Vec3 d = r.sensor_force - mean_;
    mean_ += d / static_cast<double>(rows_);
    m2_ += d.cwiseProduct(r.sensor_force - mean_);
  }
}

void LoopOutput::keep_records(bool keep) {
  keep_ = keep;
  if (!keep) std::vector<RecordSample>().swap(kept_);
}

std::array<MeanSd, 3> LoopOutput::sensor_force() const {
  std::array<MeanSd, 3> out{};
  if (rows_ == 0) return out;
  for (int i = 0; i < 3; ++i) {  // the sample standard deviation, as mean_sd gives it
    out[i].mean = mean_[i];
    out[i].sd = rows_ > 1 ? std::sqrt(m2_[i] / static_cast<double>(rows_ - 1)) : 0.0;
  }
  return out;
}

void LoopOutput::close() {
  if (writer_) writer_->close();
}

}  // namespace vfreg::robot::app
