#include "vision/square_pose.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cogbaxter::vision {

namespace {

// The homography taking the unit square's corners (0, 0), (1, 0), (1, 1), (0, 1) to p[0..3],
// in closed form (the projective map of a square onto a quadrilateral). False when three of
// the points are (nearly) collinear: no homography of full rank maps a square onto them.
bool unit_square_to(const std::array<Eigen::Vector2d, 4>& p, Eigen::Matrix3d* H) {
  const double x0 = p[0].x(), y0 = p[0].y(), x1 = p[1].x(), y1 = p[1].y();
  const double x2 = p[2].x(), y2 = p[2].y(), x3 = p[3].x(), y3 = p[3].y();
  const double dx1 = x1 - x2, dx2 = x3 - x2, dx3 = x0 - x1 + x2 - x3;
  const double dy1 = y1 - y2, dy2 = y3 - y2, dy3 = y0 - y1 + y2 - y3;
  const double den = dx1 * dy2 - dx2 * dy1;
  // Collinearity, relative to the quadrilateral's size: the cross product of the two sides at
  // each corner against the squared extent.
  const double extent =
      std::max({std::abs(x2 - x0) + std::abs(y2 - y0), std::abs(x3 - x1) + std::abs(y3 - y1)});
  const double tiny = 1e-9 * extent * extent;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d a = p[(k + 1) % 4] - p[k], b = p[(k + 3) % 4] - p[k];
    if (!(std::abs(a.x() * b.y() - a.y() * b.x()) > tiny)) return false;
  }
  const double g = (dx3 * dy2 - dx2 * dy3) / den;
  const double h = (dx1 * dy3 - dx3 * dy1) / den;
  *H << x1 - x0 + g * x1, x3 - x0 + h * x3, x0, y1 - y0 + g * y1, y3 - y0 + h * y3, y0, g, h, 1.0;
  return H->allFinite();
}

// The rotation taking the optical axis e_z onto the unit vector s.
Eigen::Matrix3d rotation_onto(const Eigen::Vector3d& s) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(s);
  const double sin_angle = axis.norm();
  if (sin_angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(std::atan2(sin_angle, s.z()), axis / sin_angle).toRotationMatrix();
}

// The translation minimising the algebraic projection error for a fixed rotation: each point
// gives the two linear equations (R m + t)_x = q_x (R m + t)_z, and likewise for y.
Eigen::Vector3d best_translation(const Eigen::Matrix3d& R, const Eigen::Vector2d* model,
                                 const Eigen::Vector2d* image, int n) {
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d Rm = R.col(0) * model[i].x() + R.col(1) * model[i].y();
    const double qx = image[i].x(), qy = image[i].y();
    const Eigen::Vector3d ax(1.0, 0.0, -qx), ay(0.0, 1.0, -qy);
    AtA += ax * ax.transpose() + ay * ay.transpose();
    Atb += ax * (qx * Rm.z() - Rm.x()) + ay * (qy * Rm.z() - Rm.y());
  }
  return AtA.llt().solve(Atb);
}

// Reprojection RMS; infinity if a point is not in front of the camera.
double reprojection_rms(const Eigen::Isometry3d& X, const Eigen::Vector2d* model,
                        const Eigen::Vector2d* image, int n) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d P = X * Eigen::Vector3d(model[i].x(), model[i].y(), 0.0);
    if (!(P.z() > 0.0)) return std::numeric_limits<double>::infinity();
    sum += (P.head<2>() / P.z() - image[i]).squaredNorm();
  }
  return std::sqrt(sum / n);
}

void gauss_newton(Eigen::Isometry3d* X, const Eigen::Vector2d* model, const Eigen::Vector2d* image,
                  int n, int iterations) {
  for (int iteration = 0; iteration < iterations; ++iteration) {
    Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    const Eigen::Matrix3d R = X->linear();
    const Eigen::Vector3d t = X->translation();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d Rm = R.col(0) * model[i].x() + R.col(1) * model[i].y();
      const Eigen::Vector3d P = Rm + t;
      if (!(P.z() > 0.0)) return;
      const double iz = 1.0 / P.z();
      const double x = P.x() * iz, y = P.y() * iz;
      // The two rows of d(projection)/d(w, t), written out: a rotation perturbation exp(w) R
      // moves Rm by w x Rm, and the projection's derivative is (1/z) [1, 0, -x; 0, 1, -y].
      // Spelt out rather than as Eigen's 2x3 times 3x6 product, which does not fold away the
      // zeros; this runs for every point of every Gauss-Newton step.
      const double a = Rm.x(), b = Rm.y(), c = Rm.z();
      Eigen::Matrix<double, 6, 1> ju, jv;
      ju << -x * b * iz, (c + x * a) * iz, -b * iz, iz, 0.0, -x * iz;
      jv << (-c - y * b) * iz, y * a * iz, a * iz, 0.0, iz, -y * iz;
      const double ru = x - image[i].x(), rv = y - image[i].y();
      JtJ.noalias() += ju * ju.transpose() + jv * jv.transpose();
      Jtr.noalias() += ju * ru + jv * rv;
    }
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(JtJ);
    if (llt.info() != Eigen::Success) return;
    const Eigen::Matrix<double, 6, 1> step = llt.solve(-Jtr);
    if (!step.allFinite()) return;
    const Eigen::Vector3d w = step.head<3>();
    const double angle = w.norm();
    if (angle > 0.0) {
      X->linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R;
    }
    X->translation() = t + step.tail<3>();
    // Converged: steps of 1e-10 (metres, radians) change nothing that matters, and from the
    // analytic pose Gauss-Newton gets there in two or three steps.
    if (step.squaredNorm() < 1e-20) return;
  }
}

}  // namespace

bool homography_from_4(const std::array<Eigen::Vector2d, 4>& model,
                       const std::array<Eigen::Vector2d, 4>& image, Eigen::Matrix3d* H) {
  Eigen::Matrix3d from_model, from_image;
  if (!unit_square_to(model, &from_model) || !unit_square_to(image, &from_image)) return false;
  // Model -> unit square (the inverse, up to scale the adjugate) -> image.
  const Eigen::Matrix3d to_unit = from_model.inverse();
  *H = from_image * to_unit;
  if (!H->allFinite() || std::abs((*H)(2, 2)) < 1e-300) return false;
  *H /= (*H)(2, 2);
  return H->allFinite();
}

std::array<Eigen::Vector2d, 4> square_corners(double side) {
  const double h = side / 2.0;
  return {Eigen::Vector2d(-h, h), Eigen::Vector2d(h, h), Eigen::Vector2d(h, -h),
          Eigen::Vector2d(-h, -h)};
}

PlanarPose planar_pose(const Eigen::Vector2d* model, const Eigen::Vector2d* image, int n,
                       int iterations) {
  PlanarPose result;
  if (n < 4) return result;
  Eigen::Matrix3d H;
  if (!homography_from_4({model[0], model[1], model[2], model[3]},
                         {image[0], image[1], image[2], image[3]}, &H)) {
    return result;
  }
  // The image v of the model origin and the Jacobian J of the homography there.
  const double w = H(2, 2);
  if (std::abs(w) < 1e-15) return result;
  const Eigen::Vector2d v(H(0, 2) / w, H(1, 2) / w);
  Eigen::Matrix2d J;
  J << H(0, 0) - H(2, 0) * v.x(), H(0, 1) - H(2, 1) * v.x(), H(1, 0) - H(2, 0) * v.y(),
      H(1, 1) - H(2, 1) * v.y();
  J /= w;
  // In a camera turned to look straight at v, the projection's derivative at the origin is
  // (1/depth) times the top-left 2x2 block of the model's rotation.
  const Eigen::Matrix3d Rv = rotation_onto(Eigen::Vector3d(v.x(), v.y(), 1.0).normalized());
  Eigen::Matrix<double, 2, 3> M;
  M << 1.0, 0.0, -v.x(), 0.0, 1.0, -v.y();
  const Eigen::Matrix2d B = (M * Rv).leftCols<2>();
  if (std::abs(B.determinant()) < 1e-15) return result;
  const Eigen::Matrix2d A = B.inverse() * J;
  // The top-left 2x2 block of a rotation has largest singular value 1, which fixes the depth.
  const double a = A(0, 0), b = A(0, 1), c = A(1, 0), d = A(1, 1);
  const double s2 = a * a + b * b + c * c + d * d;
  const double disc = std::sqrt((a * a + b * b - c * c - d * d) * (a * a + b * b - c * c - d * d) +
                                4.0 * (a * c + b * d) * (a * c + b * d));
  const double gamma = std::sqrt(0.5 * (s2 + disc));
  if (!(gamma > 0.0)) return result;
  const Eigen::Matrix2d R22 = A / gamma;
  // Complete the two columns to unit length and mutual orthogonality; the sign of the third row
  // is the planar ambiguity.
  const double e2 = std::max(0.0, 1.0 - R22(0, 0) * R22(0, 0) - R22(1, 0) * R22(1, 0));
  const double f2 = std::max(0.0, 1.0 - R22(0, 1) * R22(0, 1) - R22(1, 1) * R22(1, 1));
  const double dot = R22(0, 0) * R22(0, 1) + R22(1, 0) * R22(1, 1);
  double e, f;
  if (e2 >= f2) {
    e = std::sqrt(e2);
    f = e > 1e-12 ? -dot / e : 0.0;
  } else {
    f = std::sqrt(f2);
    e = f > 1e-12 ? -dot / f : 0.0;
  }
  Eigen::Isometry3d candidates[2];
  for (int branch = 0; branch < 2; ++branch) {
    const double sign = branch == 0 ? 1.0 : -1.0;
    Eigen::Vector3d c1(R22(0, 0), R22(1, 0), sign * e);
    Eigen::Vector3d c2(R22(0, 1), R22(1, 1), sign * f);
    c1.normalize();
    c2 = (c2 - c1.dot(c2) * c1).normalized();
    Eigen::Matrix3d Rp;
    Rp << c1, c2, c1.cross(c2);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Rv * Rp;
    X.translation() = best_translation(X.linear(), model, image, n);
    gauss_newton(&X, model, image, n, iterations);
    candidates[branch] = X;
  }
  const double rms0 = reprojection_rms(candidates[0], model, image, n);
  const double rms1 = reprojection_rms(candidates[1], model, image, n);
  const int best = rms1 < rms0 ? 1 : 0;
  result.X_CameraModel = candidates[best];
  result.rms = best == 0 ? rms0 : rms1;
  result.rms_alternative = best == 0 ? rms1 : rms0;
  result.X_CameraModel_alternative = candidates[1 - best];
  result.ok = std::isfinite(result.rms);
  return result;
}

PlanarPose square_pose(const std::array<Eigen::Vector2d, 4>& corners, double side, int iterations) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(side);
  return planar_pose(model.data(), corners.data(), 4, iterations);
}

}  // namespace cogbaxter::vision
