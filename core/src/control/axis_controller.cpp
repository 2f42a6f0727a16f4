#include "rstep/core/control/axis_controller.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace rstep {

Expected<AxisController> AxisController::create(const PreviewGains& gains) {
  auto buffer = PreviewBuffer::create(gains.preview() + 1);
  if (!buffer)
    return Error{"preview.preview", std::to_string(gains.preview()), "must be >= 1 (frames)"};
  AxisController out;
  out.gains_ = &gains;
  out.buffer_ = std::move(buffer).value();
  out.reset(Eigen::Vector3d::Zero(), 0);
  return out;
}

void AxisController::reset(const Eigen::Vector3d& state, std::int64_t frame) noexcept {
  xh_ = state;
  v_ = 0;
  frame_ = frame;
  buffer_.clear(frame + 1);
}

bool AxisController::previewReady() const noexcept {
  return buffer_.frontFrame() == frame_ + 1 && buffer_.size() >= gains_->preview();
}

unsigned AxisController::step(const AxisMeasurement* measurement, AxisFrame& out) noexcept {
  out.frame = frame_;
  out.observed = xh_;
  if (!previewReady()) {
    out.error.setZero();
    out.u = 0;
    out.next = xh_;
    out.integrated_error = v_;
    out.reference_zmp = xh_(2);  // no reference known: the current ZMP, never stale or NaN
    return kPreviewIncomplete;
  }
  const PreviewGains& g = *gains_;
  const LipmModel& model = g.model;
  const int n = g.preview();
  unsigned status = kFrameOk;

  // Observer error, eq. (8): e = L (y - Cm xh). No (or a non-finite) measurement: open loop.
  if (measurement != nullptr && std::isfinite(measurement->com) &&
      std::isfinite(measurement->zmp) &&
      (!measurement->has_velocity || std::isfinite(measurement->com_velocity))) {
    if (measurement->has_velocity) {
      const Eigen::Vector3d innovation(
          measurement->com - xh_(0), measurement->com_velocity - xh_(1), measurement->zmp - xh_(2));
      out.error = g.l_velocity * innovation;
    } else {
      const Eigen::Vector2d innovation(measurement->com - xh_(0), measurement->zmp - xh_(2));
      out.error = g.l * innovation;
    }
  } else {
    out.error.setZero();
    if (measurement != nullptr) status |= kMeasurementRejected;
  }

  // Control law, eq. (5): the preview sum is one dot product over p_ref[k+1..k+N].
  const Eigen::Map<const Eigen::VectorXd> preview(buffer_.data(), n);
  out.u = -g.gi * v_ - g.gx.dot(xh_) - g.gd.dot(preview);

  // Observer/model update, eq. (8): xh[k+1] = A0 xh[k] + e + b u.
  xh_ = model.a0 * xh_ + out.error + model.b * out.u;
  out.reference_zmp = buffer_.at(frame_ + 1);
  v_ += model.c.dot(xh_) - out.reference_zmp;

  out.next = xh_;
  out.integrated_error = v_;
  buffer_.pop();
  ++frame_;
  return status;
}

}  // namespace rstep
