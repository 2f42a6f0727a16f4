// Convex support polygons in the ground plane (world x, y): hull, distance, projection.
// One implementation for the walking engine (the ZMP hold, the fall guard) and the simulators.
// Allocation-free, no exceptions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>

#include "rstep/core/common/side.hpp"
#include "rstep/core/robot/robot_description.hpp"

namespace rstep {

/// The four corners of a sole in the ground plane: `outline` (about the sole origin; inner and
/// outer mirrored for `side`) placed at `position` with `yaw` [m, rad].
std::array<Eigen::Vector2d, 4> soleCorners(const FootOutline& outline, Side side,
                                           const Eigen::Vector2d& position, double yaw) noexcept;

/// The largest input of convexHull.
inline constexpr int kMaxHullInput = 32;

/// The convex hull (counter-clockwise, Andrew's monotone chain) of up to kMaxHullInput points
/// into `hull`, which must hold points.size() + 1 entries; returns the vertex count (0 if the
/// input is empty, too large or not finite, or `hull` too small).
int convexHull(std::span<const Eigen::Vector2d> points, std::span<Eigen::Vector2d> hull) noexcept;

/// Distance of `point` from a convex polygon (either orientation) [m]: 0 inside or on the
/// boundary; infinity for fewer than 3 vertices.
double distanceOutside(std::span<const Eigen::Vector2d> convex_polygon,
                       const Eigen::Vector2d& point) noexcept;

/// The point of a convex polygon nearest to `point` (the point itself if inside, or if the
/// polygon has fewer than 3 vertices).
Eigen::Vector2d projectIntoPolygon(std::span<const Eigen::Vector2d> convex_polygon,
                                   const Eigen::Vector2d& point) noexcept;

}  // namespace rstep
