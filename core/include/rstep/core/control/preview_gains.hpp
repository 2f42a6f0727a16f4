// Gains of the ZMP preview controller with integral action (paper eq. 5), of the observer
// (eq. 8) and of the closed-form step modification (Theorem 1, eq. 26), computed from
// physical parameters at initialisation.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "rstep/core/common/expected.hpp"
#include "rstep/core/common/parameter_declaration.hpp"
#include "rstep/core/control/lipm.hpp"

namespace rstep {

/// Parameters of the preview controller and observer. Defaults: the "Nao2012" set of the
/// paper's published example (docs/parameters.md lists every field with unit and range).
struct PreviewParameters {
  double g = 9.8;     ///< gravity [m/s^2], > 0
  double zc = 0.26;   ///< CoM height of the LIPM [m], > 0
  double dt = 0.01;   ///< control period [s], > 0
  int preview = 100;  ///< preview length N [frames], 2..10000
  double qe = 10.0;   ///< weight on the integrated ZMP error, >= 0
  double qx = 1e-10;  ///< weight on the ZMP (C^T Qx C on the state increment), >= 0
  double r = 1e-10;   ///< weight on the input (ZMP rate), > 0
  Eigen::Matrix3d ql = Eigen::Matrix3d::Identity();  ///< observer state weight, symmetric PSD
  Eigen::Matrix2d ro = Eigen::Matrix2d::Identity();  ///< observer measurement weight, SPD
  /// Observer measurement weight of a measured CoM velocity, > 0: the third output of the
  /// observer that PreviewGains::l_velocity is computed for (an rstep addition).
  double rv = 1000.0;
  /// The model's discretisation: the paper's Euler step (4) (default, reproduces the published
  /// example) or the exact one (the walking engine's default: no model error on a real LIPM).
  LipmDiscretization discretization = LipmDiscretization::kEuler;
};

inline constexpr std::array<std::string_view, 2> kDiscretizationNames{"euler", "exact"};

/// The declaration of every field (parameter_declaration.hpp), in the file's order.
template <class V>
void visit(PreviewParameters& p, V& v) {
  v.number({"g", "m/s^2", Range::positive(), "gravity"}, p.g);
  v.number({"zc", "m", Range::positive(), "height of the LIPM's CoM over the ground"}, p.zc);
  v.number({"dt", "s", Range::positive(), "control period (100 Hz)"}, p.dt);
  v.integer({"preview", "frames", Range::closed(2, 10000),
             "preview length N: the future reference ZMP samples eq. (5) uses"},
            p.preview);
  v.number({"qe", "",
            Range::positive("qe = 0 leaves the integrated ZMP error unpenalised and the "
                            "controller has no stabilising solution"),
            "weight Qe of the integrated ZMP error"},
           p.qe);
  v.number({"qx", "", Range::nonNegative(), "weight Qx of the state increment (C^T Qx C)"}, p.qx);
  v.number({"r", "", Range::positive(), "weight R of the input (ZMP rate increment)"}, p.r);
  v.numbers({"ql", "", Range::nonNegative(),
             "diagonal of the observer's state weight Ql (c, c', p); L = dlqr(A0^T, Cm^T, Ql, "
             "RO)^T"},
            diagonalOf(p.ql));
  v.numbers(
      {"ro", "", Range::positive(), "diagonal of the observer's measurement weight RO (CoM, ZMP)"},
      diagonalOf(p.ro));
  v.number({"rv", "", Range::positive(),
            "observer weight of the gyro's CoM velocity, the third output of engine.feedback: "
            "velocity (rstep)"},
           p.rv);
  v.choice("discretization",
           "the LIPM's discretisation: the paper's Euler step (4) or the exact step (rstep)",
           p.discretization, kDiscretizationNames);
}

/// Refuses non-finite, out-of-range or non-(semi)definite parameters: the first problem found,
/// or nothing when every parameter is allowed.
std::optional<Error> validate(const PreviewParameters& p);

/// All gains for one axis (x and y share them: the LIPM is the same on both axes).
///
/// Control law (5):  u[k] = -gi * v[k] - gx * xh[k] - sum_{j=1..N} gd[j-1] * p_ref[k+j]
/// Observer (8):     e[k] = l * (y[k] - Cm xh[k]),  xh[k+1] = A0 xh[k] + e[k] + b u[k]
/// Theorem 1 (26):   m = ge(t0) * e shifts the reference from frame T+t0 on, t0 = 2..N+1.
struct PreviewGains {
  PreviewParameters parameters;
  LipmModel model;

  double gi = 0;                  ///< integral gain Gi
  Eigen::RowVector3d gx;          ///< state gain Gx
  Eigen::VectorXd gd;             ///< preview gains Gd_1..Gd_N (gd[j-1] = Gd_j)
  Eigen::Matrix<double, 3, 2> l;  ///< observer gain L
  /// Observer gain for the measurement (c, c', p), Cm = I, weights (ro_cc, rv, ro_pp) (an rstep
  /// addition: a measured CoM velocity as a third output; e = l_velocity (y - xh)).
  Eigen::Matrix3d l_velocity;
  /// Step-modification gains: row (t0 - 2) is Ge(t0), t0 = 2..N+1 (N rows).
  Eigen::Matrix<double, Eigen::Dynamic, 3> ge_table;

  Eigen::Matrix4d p;                    ///< Riccati solution of the augmented system
  double residual = 0;                  ///< relative residual of the controller DARE
  double observer_residual = 0;         ///< relative residual of the observer DARE
  double spectral_radius = 0;           ///< of Ac = At - Bt K At (closed loop, < 1)
  double observer_spectral_radius = 0;  ///< of A0 - L Cm (< 1)

  [[nodiscard]] int preview() const { return parameters.preview; }
  /// Ge(t0) for 2 <= t0 <= N+1 (the caller checks the range; see StepModifier).
  [[nodiscard]] auto ge(int t0) const { return ge_table.row(t0 - 2); }
};

/// Computes every gain from the parameters: two DAREs (controller and observer), the preview
/// recursion and the N Ge(t0). Errors name the parameter. Allocates: call at initialisation.
Expected<PreviewGains> computePreviewGains(const PreviewParameters& parameters);

}  // namespace rstep
