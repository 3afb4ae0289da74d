#include "vision/square_pose.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace cogbaxter::vision {

namespace {

// Hartley normalisation: moves the centroid to the origin and scales the mean distance to
// sqrt(2), so the DLT system is well conditioned whatever the units.
Eigen::Matrix3d normalizing_transform(const std::array<Eigen::Vector2d, 4>& p) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& q : p) centroid += q;
  centroid /= 4.0;
  double mean = 0.0;
  for (const auto& q : p) mean += (q - centroid).norm();
  mean /= 4.0;
  const double s = mean > 0.0 ? std::sqrt(2.0) / mean : 1.0;
  Eigen::Matrix3d T;
  T << s, 0.0, -s * centroid.x(), 0.0, s, -s * centroid.y(), 0.0, 0.0, 1.0;
  return T;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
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
  return AtA.ldlt().solve(Atb);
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
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << iz, 0.0, -P.x() * iz * iz, 0.0, iz, -P.y() * iz * iz;
      // A rotation perturbation exp(w) R moves Rm by w x Rm.
      Eigen::Matrix<double, 3, 6> dP;
      dP << -skew(Rm), Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 2, 6> J = dproj * dP;
      const Eigen::Vector2d r = P.head<2>() * iz - image[i];
      JtJ += J.transpose() * J;
      Jtr += J.transpose() * r;
    }
    const Eigen::Matrix<double, 6, 1> step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return;
    const Eigen::Vector3d w = step.head<3>();
    const double angle = w.norm();
    if (angle > 0.0) {
      X->linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R;
    }
    X->translation() = t + step.tail<3>();
    if (step.squaredNorm() < 1e-24) return;
  }
}

}  // namespace

bool homography_from_4(const std::array<Eigen::Vector2d, 4>& model,
                       const std::array<Eigen::Vector2d, 4>& image, Eigen::Matrix3d* H) {
  const Eigen::Matrix3d Tm = normalizing_transform(model);
  const Eigen::Matrix3d Ti = normalizing_transform(image);
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d m = Tm * model[i].homogeneous();
    const Eigen::Vector3d q = Ti * image[i].homogeneous();
    const double mx = m.x(), my = m.y(), qx = q.x(), qy = q.y();
    A.row(2 * i) << mx, my, 1.0, 0.0, 0.0, 0.0, -qx * mx, -qx * my;
    A.row(2 * i + 1) << 0.0, 0.0, 0.0, mx, my, 1.0, -qy * mx, -qy * my;
    b(2 * i) = qx;
    b(2 * i + 1) = qy;
  }
  // Partial pivoting is enough for Hartley-normalised points; degenerate configurations show
  // as a (near) singular system, caught by the determinant.
  const Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (!(std::abs(lu.determinant()) > 1e-12)) return false;
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  *H = Ti.inverse() * Hn * Tm;
  return H->allFinite() && std::abs(H->determinant()) > 0.0;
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

PlanarPose square_pose(const std::array<Eigen::Vector2d, 4>& corners, double side,
                       int iterations) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(side);
  return planar_pose(model.data(), corners.data(), 4, iterations);
}

}  // namespace cogbaxter::vision
