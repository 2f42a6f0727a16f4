// ZMP generator (paper section V, Fig. 3, block 2): the reference ZMP (world frame) on the
// footstep timeline of the PatternGenerator.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/planning/pattern_generator.hpp"
#include "rstep/core/planning/walking_parameters.hpp"

namespace rstep {

/// The reference ZMP at any frame of the timeline, by entry (see Footstep):
///
/// - single support on a foot, tau = (k - ss_begin) / (end - ss_begin) in [0, 1), in that
///   foot's frame (so rotated by its yaw when turning):
///     x(tau) = x_c + travel (tau - 1/2),   travel = clamp(vx t_ss, +-min(zmp_x_travel_max,
///              sole length - 2 margin))   (constant speed: vx_ss = min(vx, travel_max / t_ss))
///     y(tau) = -s B(tau),  B = cubic Bezier with control points (y0, y1, y1, y0), y0 =
///              zmp_y_transfer, y1 = zmp_y_peak, inward positive, s = sign of the foot;
///   x_c = zmp_x_offset, moved so that the whole travel stays inside the sole minus margin.
/// - double support, t = (k - begin) / (ss_begin - begin): a straight line from the previous
///   entry's end point (on the foot that is about to lift) to this entry's start point (on the
///   foot that landed): inside the convex hull of the two soles. After a modification of the
///   entry (Footstep::modification_world = s) the line starts at the previous end point + s,
///   the sample the preview buffer holds after Theorem 1's whole shift; with |s| <= mmax that
///   point stays on the old sole (see docs/walking.md).
/// - standing: the midpoint of the ankles (a stop first moves there in double support; a
///   start leaves it in double support).
///
/// Both end points of every segment lie inside a sole minus zmp_margin, so every sample is
/// inside the support polygon. Nothing allocates; referenceAt is O(timeline length), fill is
/// O(count + timeline length).
class ZmpGenerator {
 public:
  [[nodiscard]] static Expected<ZmpGenerator> create(const WalkingParameters& parameters);

  /// The reference ZMP at `frame`, world frame [m]. Outside the timeline: the nearest end.
  [[nodiscard]] Eigen::Vector2d referenceAt(const PatternGenerator& plan,
                                            std::int64_t frame) const noexcept;

  /// Samples of frames first_frame, first_frame + 1, ... into x and y (the same length):
  /// e.g. the whole preview window after a modification. Returns the number written.
  int fill(const PatternGenerator& plan, std::int64_t first_frame, std::span<double> x_world,
           std::span<double> y_world) const noexcept;

  /// The single-support ZMP of a step at tau in [0, 1], world frame.
  [[nodiscard]] Eigen::Vector2d singleSupportPoint(const Footstep& step, double tau) const noexcept;
  /// Where the ZMP is when the entry's single support (or standing) begins / ends.
  [[nodiscard]] Eigen::Vector2d startPoint(const Footstep& step) const noexcept;
  [[nodiscard]] Eigen::Vector2d endPoint(const Footstep& step) const noexcept;

  [[nodiscard]] const WalkingParameters& parameters() const noexcept { return parameters_; }

 private:
  explicit ZmpGenerator(const WalkingParameters& parameters) : parameters_(parameters) {}
  [[nodiscard]] Eigen::Vector2d sample(const PatternGenerator& plan, int index,
                                       std::int64_t frame) const noexcept;

  WalkingParameters parameters_;
};

}  // namespace rstep
