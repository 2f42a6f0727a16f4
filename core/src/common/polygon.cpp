#include "rstep/core/common/polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace rstep {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

/// The point of segment ab nearest to p.
Eigen::Vector2d nearestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& p) noexcept {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

std::array<Eigen::Vector2d, 4> soleCorners(const FootOutline& o, Side side,
                                           const Eigen::Vector2d& position, double yaw) noexcept {
  const double s = sign(side);
  const double c = std::cos(yaw);
  const double sn = std::sin(yaw);
  const std::array<Eigen::Vector2d, 4> local{
      Eigen::Vector2d{o.front, s * o.outer}, Eigen::Vector2d{o.front, -s * o.inner},
      Eigen::Vector2d{-o.back, -s * o.inner}, Eigen::Vector2d{-o.back, s * o.outer}};
  std::array<Eigen::Vector2d, 4> world;
  for (std::size_t i = 0; i < local.size(); ++i) {
    world[i] = position + Eigen::Vector2d{c * local[i].x() - sn * local[i].y(),
                                          sn * local[i].x() + c * local[i].y()};
  }
  return world;
}

int convexHull(std::span<const Eigen::Vector2d> points, std::span<Eigen::Vector2d> hull) noexcept {
  const std::size_t n = points.size();
  if (n > static_cast<std::size_t>(kMaxHullInput) || hull.size() < n + 1 || n == 0) return 0;
  std::array<Eigen::Vector2d, kMaxHullInput> sorted;
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) return 0;
    sorted[i] = points[i];
  }
  std::sort(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
              return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
            });
  // Lower hull, then upper hull.
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], sorted[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = sorted[i];
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = n - 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], sorted[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = sorted[i];
  }
  return static_cast<int>(k > 1 ? k - 1 : k);  // the last point repeats the first
}

double distanceOutside(std::span<const Eigen::Vector2d> polygon,
                       const Eigen::Vector2d& point) noexcept {
  const std::size_t n = polygon.size();
  if (n < 3) return std::numeric_limits<double>::infinity();
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) area += cross(polygon[i], polygon[(i + 1) % n]);
  const double orientation = area >= 0.0 ? 1.0 : -1.0;
  bool inside = true;
  for (std::size_t i = 0; i < n && inside; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    if (orientation * cross(b - a, point - a) < 0.0) inside = false;
  }
  if (inside) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    best =
        std::min(best, (nearestOnSegment(polygon[i], polygon[(i + 1) % n], point) - point).norm());
  }
  return best;
}

Eigen::Vector2d projectIntoPolygon(std::span<const Eigen::Vector2d> polygon,
                                   const Eigen::Vector2d& point) noexcept {
  if (polygon.size() < 3 || distanceOutside(polygon, point) <= 0) return point;
  Eigen::Vector2d best = point;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d q =
        nearestOnSegment(polygon[i], polygon[(i + 1) % polygon.size()], point);
    const double d = (point - q).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = q;
    }
  }
  return best;
}

}  // namespace rstep
