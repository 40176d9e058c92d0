#include "hand_eye.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <stdexcept>

namespace graspflow::calibration {

HandEyeSetup parse_hand_eye_setup(const std::string& text) {
  if (text == "eye-in-hand") return HandEyeSetup::EyeInHand;
  if (text == "eye-to-hand") return HandEyeSetup::EyeToHand;
  throw std::invalid_argument("setup '" + text + "': expected eye-in-hand (camera on the tool) or eye-to-hand (camera fixed)");
}

const char* to_string(HandEyeSetup s) { return s == HandEyeSetup::EyeInHand ? "eye-in-hand" : "eye-to-hand"; }

double rotation_deg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI;
}

namespace {

cv::Mat cv_rotation(const Eigen::Isometry3d& T) {
  cv::Mat R;
  cv::eigen2cv(Eigen::Matrix3d(T.linear()), R);
  return R;
}
cv::Mat cv_translation(const Eigen::Isometry3d& T) {
  cv::Mat t;
  cv::eigen2cv(Eigen::Vector3d(T.translation()), t);
  return t;
}
Eigen::Isometry3d isometry(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d r;
  Eigen::Vector3d v;
  cv::cv2eigen(R, r);
  cv::cv2eigen(t.reshape(1, 3), v);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = r;
  T.translation() = v;
  return T;
}

// Rigid mean: translations averaged, rotations by the normalised sum of sign-aligned quaternions
// (the chordal L2 mean, exact enough for the spreads of a calibration).
Eigen::Isometry3d mean(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond q0(poses.front().linear());
  for (const Eigen::Isometry3d& p : poses) {
    t += p.translation();
    Eigen::Quaterniond qi(p.linear());
    if (qi.dot(q0) < 0) qi.coeffs() *= -1;
    q += qi.coeffs();
  }
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = t / static_cast<double>(poses.size());
  m.linear() = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  return m;
}

// The robot side of the chain as one transform A_i with Z = A_i * X * cam_T_board_i in both
// setups: base_T_tool (eye-in-hand), tool_T_base (eye-to-hand).
Eigen::Isometry3d robot_side(const HandEyeView& v, HandEyeSetup s) {
  return s == HandEyeSetup::EyeInHand ? v.base_T_tool : v.base_T_tool.inverse();
}

// All corners' reprojection residuals (px) through cam_T_board_i = X^-1 A_i^-1 Z.
Eigen::VectorXd residuals(const std::vector<HandEyeView>& views, HandEyeSetup setup, const cv::Mat& K, const cv::Mat& dist,
                          const Eigen::Isometry3d& X, const Eigen::Isometry3d& Z) {
  std::size_t n = 0;
  for (const HandEyeView& v : views) n += 2 * v.corners.size();
  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  Eigen::Index k = 0;
  for (const HandEyeView& v : views) {
    const Eigen::Isometry3d predicted = X.inverse() * robot_side(v, setup).inverse() * Z;
    cv::Mat rvec;
    cv::Rodrigues(cv_rotation(predicted), rvec);
    std::vector<cv::Point2f> px;
    cv::projectPoints(v.object, rvec, cv_translation(predicted), K, dist, px);
    for (std::size_t j = 0; j < px.size(); ++j) {
      r[k++] = px[j].x - v.corners[j].x;
      r[k++] = px[j].y - v.corners[j].y;
    }
  }
  return r;
}

// Scores a solution: Z (when `solve_z`) as the mean of the per-view estimates, their spread, and
// the reprojection of every view's corners through cam_T_board = X^-1 A_i^-1 Z.
void score(HandEyeSolution& s, const std::vector<HandEyeView>& views, HandEyeSetup setup, const cv::Mat& K, const cv::Mat& dist,
           bool solve_z) {
  std::vector<Eigen::Isometry3d> z;
  for (const HandEyeView& v : views) z.push_back(robot_side(v, setup) * s.X * v.cam_T_board);
  if (solve_z) s.Z = mean(z);
  double t2 = 0, r2 = 0;
  for (const Eigen::Isometry3d& zi : z) {
    const Eigen::Isometry3d d = s.Z.inverse() * zi;
    t2 += d.translation().squaredNorm();
    r2 += std::pow(rotation_deg(d.linear()), 2);
  }
  const double n = static_cast<double>(views.size());
  s.spread_mm = std::sqrt(t2 / n) * 1000.0;
  s.spread_deg = std::sqrt(r2 / n);
  const Eigen::VectorXd e = residuals(views, setup, K, dist, s.X, s.Z);  // x and y of every corner
  s.reprojection_rms = std::sqrt(e.squaredNorm() / (static_cast<double>(e.size()) / 2));
  s.ok = std::isfinite(s.reprojection_rms) && s.X.matrix().allFinite() && s.Z.matrix().allFinite();
  if (!s.ok) s.error = "no finite solution";
}

struct Method {
  const char* name;
  bool robot_world;
  int flag;
};
const Method kMethods[] = {
    {"tsai", false, cv::CALIB_HAND_EYE_TSAI},          {"park", false, cv::CALIB_HAND_EYE_PARK},
    {"horaud", false, cv::CALIB_HAND_EYE_HORAUD},      {"andreff", false, cv::CALIB_HAND_EYE_ANDREFF},
    {"daniilidis", false, cv::CALIB_HAND_EYE_DANIILIDIS}, {"shah", true, cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH},
    {"li", true, cv::CALIB_ROBOT_WORLD_HAND_EYE_LI},
};

// X, Z moved by a 12-vector: rotation vector and translation of each, applied on the right of
// the rotation and added to the translation.
void perturb(const Eigen::Matrix<double, 12, 1>& d, Eigen::Isometry3d& X, Eigen::Isometry3d& Z) {
  auto apply = [](Eigen::Isometry3d& T, const Eigen::Vector3d& w, const Eigen::Vector3d& t) {
    if (w.norm() > 0) T.linear() = T.linear() * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    T.translation() += t;
  };
  apply(X, d.segment<3>(0), d.segment<3>(3));
  apply(Z, d.segment<3>(6), d.segment<3>(9));
}

// Levenberg-Marquardt on X and Z together over every corner's reprojection error (numeric
// Jacobian, 12 unknowns): the closed-form methods each minimise an algebraic error of the
// motions, which weighs the noisy depth of a small board's PnP pose as much as its well-seen
// image position; this minimises what the camera actually measured.
void refine(HandEyeSolution& s, const std::vector<HandEyeView>& views, HandEyeSetup setup, const cv::Mat& K, const cv::Mat& dist) {
  double lambda = 1e-3;
  Eigen::VectorXd r = residuals(views, setup, K, dist, s.X, s.Z);
  double cost = r.squaredNorm();
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd J(r.size(), 12);
    for (int c = 0; c < 12; ++c) {
      Eigen::Matrix<double, 12, 1> d = Eigen::Matrix<double, 12, 1>::Zero();
      const double h = (c % 6) < 3 ? 1e-6 : 1e-7;  // rad, m
      d[c] = h;
      Eigen::Isometry3d X = s.X, Z = s.Z;
      perturb(d, X, Z);
      J.col(c) = (residuals(views, setup, K, dist, X, Z) - r) / h;
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal();
      const Eigen::Matrix<double, 12, 1> step = A.ldlt().solve(-g);
      Eigen::Isometry3d X = s.X, Z = s.Z;
      perturb(step, X, Z);
      const Eigen::VectorXd rn = residuals(views, setup, K, dist, X, Z);
      if (rn.squaredNorm() < cost) {
        const double gain = cost - rn.squaredNorm();
        s.X = X, s.Z = Z, r = rn, cost = rn.squaredNorm();
        lambda = std::max(lambda / 10, 1e-9);
        improved = true;
        if (gain < 1e-10 * cost) it = 50;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  // Orthonormalise what the small steps left of the rotations.
  s.X.linear() = Eigen::Quaterniond(s.X.linear()).normalized().toRotationMatrix();
  s.Z.linear() = Eigen::Quaterniond(s.Z.linear()).normalized().toRotationMatrix();
}

}  // namespace

void board_pose(HandEyeView& v, const cv::Mat& K, const cv::Mat& dist) {
  if (v.object.size() != v.corners.size() || v.object.size() < 4)
    throw std::invalid_argument(v.name + ": " + std::to_string(v.corners.size()) + " corners for " +
                                std::to_string(v.object.size()) + " board points (at least 4 are needed)");
  cv::Mat rvec, tvec;
  if (!cv::solvePnP(v.object, v.corners, K, dist, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE))
    throw std::runtime_error(v.name + ": the board's pose could not be solved");
  cv::solvePnPRefineLM(v.object, v.corners, K, dist, rvec, tvec);
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  v.cam_T_board = isometry(R, tvec);
  std::vector<cv::Point2f> px;
  cv::projectPoints(v.object, rvec, tvec, K, dist, px);
  double e2 = 0;
  for (std::size_t j = 0; j < px.size(); ++j) {
    const cv::Point2f e = px[j] - v.corners[j];
    e2 += e.x * e.x + e.y * e.y;
  }
  v.pnp_rms = std::sqrt(e2 / static_cast<double>(px.size()));
}

HandEyeResult solve_hand_eye(const std::vector<HandEyeView>& views, HandEyeSetup setup, const cv::Mat& K, const cv::Mat& dist,
                             const HandEyeOptions& o) {
  if (static_cast<int>(views.size()) < std::max(3, o.min_views))
    throw std::runtime_error(std::to_string(views.size()) + " views with the board found; hand-eye calibration needs at least " +
                             std::to_string(std::max(3, o.min_views)) + " (the paper's procedure takes 30)");
  const bool all = o.method.empty() || o.method == "auto";
  bool known = all;
  for (const Method& m : kMethods) known = known || o.method == m.name;
  known = known || o.method == "refined";
  if (!known)
    throw std::invalid_argument("method '" + o.method + "': expected auto, tsai, park, horaud, andreff, daniilidis, shah, li or refined");

  HandEyeResult r;
  r.setup = setup;
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t j = i + 1; j < views.size(); ++j)
      r.rotation_range_deg = std::max(
          r.rotation_range_deg, rotation_deg(views[i].base_T_tool.linear().transpose() * views[j].base_T_tool.linear()));
  if (r.rotation_range_deg < o.min_rotation_range_deg)
    r.warnings.push_back("the robot poses turn the tool by at most " + std::to_string(r.rotation_range_deg) +
                         " deg between views: with so little rotation the result is poorly determined; tilt the tool more "
                         "(about different axes) between pictures");

  std::vector<cv::Mat> RA, tA, RAinv, tAinv, RB, tB;
  for (const HandEyeView& v : views) {
    const Eigen::Isometry3d A = robot_side(v, setup);
    RA.push_back(cv_rotation(A)), tA.push_back(cv_translation(A));
    RAinv.push_back(cv_rotation(A.inverse())), tAinv.push_back(cv_translation(A.inverse()));
    RB.push_back(cv_rotation(v.cam_T_board)), tB.push_back(cv_translation(v.cam_T_board));
  }
  const bool refine_only = o.method == "refined";
  for (const Method& m : kMethods) {
    if (!all && !refine_only && o.method != m.name) continue;
    HandEyeSolution s;
    s.method = m.name;
    try {
      if (!m.robot_world) {
        // AX = XB with A_i = the robot side, B_i = cam_T_board_i: X is "cam2gripper".
        cv::Mat R, t;
        cv::calibrateHandEye(RA, tA, RB, tB, R, t, static_cast<cv::HandEyeCalibrationMethod>(m.flag));
        s.X = isometry(R, t);
        score(s, views, setup, K, dist, true);
      } else {
        // cam_T_board_i = X^-1 A_i^-1 Z is OpenCV's cam_T_world = cam_T_gripper gripper_T_base base_T_world
        // with gripper_T_base = A_i^-1: its outputs are world_T_base = Z^-1 and cam_T_gripper = X^-1.
        cv::Mat Rw, tw, Rg, tg;
        cv::calibrateRobotWorldHandEye(RB, tB, RAinv, tAinv, Rw, tw, Rg, tg,
                                       static_cast<cv::RobotWorldHandEyeCalibrationMethod>(m.flag));
        s.Z = isometry(Rw, tw).inverse();
        s.X = isometry(Rg, tg).inverse();
        score(s, views, setup, K, dist, false);
      }
    } catch (const cv::Exception& e) {
      s.ok = false;
      s.error = e.err;
    }
    r.solutions.push_back(s);
  }
  // The solution with the lowest reprojection; -1 when none is ok.
  auto lowest = [&r] {
    int best = -1;
    for (std::size_t i = 0; i < r.solutions.size(); ++i)
      if (r.solutions[i].ok && (best < 0 || r.solutions[i].reprojection_rms < r.solutions[static_cast<std::size_t>(best)].reprojection_rms))
        best = static_cast<int>(i);
    return best;
  };
  // "refined": the best closed-form solution polished on the reprojection error.
  const int seed = lowest();
  if (seed >= 0 && (all || o.method == "refined")) {
    HandEyeSolution s = r.solutions[static_cast<std::size_t>(seed)];
    s.method = "refined";
    refine(s, views, setup, K, dist);
    score(s, views, setup, K, dist, false);
    r.solutions.push_back(s);
  }
  r.best = lowest();
  if (r.best < 0) throw std::runtime_error("no hand-eye method gave a solution (" + r.solutions.front().error + ")");
  return r;
}

}  // namespace graspflow::calibration
