#include "facecap/core/rigid3.h"

#include <gtest/gtest.h>

#include <random>

#include "facecap/core/look_at.h"

namespace facecap {
namespace {

Rigid3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return Rigid3d(q.normalized(), Eigen::Vector3d(n(rng), n(rng), n(rng)));
}

TEST(Rigid3d, ComposesLeftToRightByName) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Rigid3d a_from_b = random_pose(rng), b_from_c = random_pose(rng);
    const Eigen::Vector3d p_c(0.3, -0.2, 0.9);
    const Rigid3d a_from_c = a_from_b * b_from_c;
    EXPECT_NEAR((a_from_c * p_c - a_from_b * (b_from_c * p_c)).norm(), 0, 1e-12);
  }
}

TEST(Rigid3d, InverseUndoes) {
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Rigid3d a_from_b = random_pose(rng);
    const Rigid3d identity = a_from_b * a_from_b.inverse();
    EXPECT_NEAR(identity.angle(), 0, 1e-9);
    EXPECT_NEAR(identity.translation.norm(), 0, 1e-12);
    const Eigen::Vector3d p(1, 2, 3);
    EXPECT_NEAR((a_from_b.inverse() * (a_from_b * p) - p).norm(), 0, 1e-12);
  }
}

TEST(Rigid3d, CompositionIsAssociative) {
  std::mt19937 rng(3);
  const Rigid3d a = random_pose(rng), b = random_pose(rng), c = random_pose(rng);
  const Rigid3d left = (a * b) * c, right = a * (b * c);
  EXPECT_NEAR(rotation_error(left, right), 0, 1e-9);
  EXPECT_NEAR(translation_error(left, right), 0, 1e-12);
}

// A device toed in from the left towards a point ahead: its optical axis reaches the target, its
// x axis stays level (no roll) and points right, its y axis points down like the rig's.
TEST(LookingAt, PointsTheOpticalAxisAtTheTargetWithoutRoll) {
  const Eigen::Vector3d position(-0.12, 0.03, 0), target(0.05, 0, 0.7);
  const Rigid3d rig_from_device = looking_at(position, target);
  EXPECT_NEAR((rig_from_device.translation - position).norm(), 0, 1e-15);
  const Eigen::Vector3d target_in_device = rig_from_device.inverse() * target;
  EXPECT_NEAR(target_in_device.x(), 0, 1e-12);
  EXPECT_NEAR(target_in_device.y(), 0, 1e-12);
  EXPECT_NEAR(target_in_device.z(), (target - position).norm(), 1e-12);
  const Eigen::Matrix3d axes = rig_from_device.rotation.toRotationMatrix();
  EXPECT_NEAR(axes.col(0).y(), 0, 1e-12);  // no roll
  EXPECT_GT(axes.col(0).x(), 0.9);         // right
  EXPECT_GT(axes.col(1).y(), 0.9);         // down
  // Straight ahead from the origin is the identity.
  EXPECT_LT(rotation_error(looking_at(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 2)), Rigid3d()), 1e-12);
}

TEST(Rigid3d, MatrixRoundTrip) {
  std::mt19937 rng(4);
  const Rigid3d t = random_pose(rng);
  std::string why;
  const Rigid3d back = Rigid3d::from_matrix(t.matrix(), &why);
  EXPECT_EQ(why, "");
  EXPECT_NEAR(rotation_error(t, back), 0, 1e-12);
  EXPECT_NEAR(translation_error(t, back), 0, 1e-12);
  const Eigen::Vector4d p(0.1, 0.2, 0.3, 1);
  EXPECT_NEAR(((t.matrix() * p).head<3>() - t * p.head<3>()).norm(), 0, 1e-12);
}

TEST(Rigid3d, FromMatrixRefusesWhatIsNotRigid) {
  std::string why;
  Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
  scaled(0, 0) = 1.1;
  Rigid3d::from_matrix(scaled, &why);
  EXPECT_NE(why.find("orthonormal"), std::string::npos);
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(2, 2) = -1;
  Rigid3d::from_matrix(mirror, &why);
  EXPECT_NE(why.find("reflection"), std::string::npos);
  Eigen::Matrix4d bottom = Eigen::Matrix4d::Identity();
  bottom(3, 0) = 0.5;
  Rigid3d::from_matrix(bottom, &why);
  EXPECT_NE(why.find("bottom row"), std::string::npos);
  Eigen::Matrix4d nan = Eigen::Matrix4d::Identity();
  nan(0, 3) = NAN;
  Rigid3d::from_matrix(nan, &why);
  EXPECT_NE(why.find("finite"), std::string::npos);
}

TEST(Rigid3d, ErrorsMeasureAngleAndDistance) {
  const Rigid3d a;
  const Rigid3d b(Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(0, 0.002, 0));
  EXPECT_NEAR(rotation_error(a, b), 0.01, 1e-12);
  EXPECT_NEAR(translation_error(a, b), 0.002, 1e-15);
}

}  // namespace
}  // namespace facecap
