// The shipped robot descriptions, parsed with urdfdom (what robot_state_publisher reads) and
// checked against REP-103 / REP-105 / REP-120 and the robots' real dimensions. Every pose is
// composed from the joint chain, so the tests check what tf will publish, not what the file
// happens to spell.
#include "../support/datasets.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace sar_slam::test {
namespace {

constexpr double kExact = 1e-12;  // what is left of composing exact rotations in double precision

urdf::ModelInterfaceSharedPtr LoadRobot(const std::string& robot) {
  return urdf::parseURDFFile(SourcePath("urdf/" + robot + ".urdf"));
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translate(Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
  const urdf::Rotation& q = pose.rotation;
  out.rotate(Eigen::Quaterniond(q.w, q.x, q.y, q.z));
  return out;
}

/// Pose of `link` in the root link's frame: the product of the joint origins from the root down.
Eigen::Isometry3d PoseInRoot(const urdf::ModelInterface& model, const std::string& link) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  urdf::LinkConstSharedPtr current = model.getLink(link);
  while (current && current->parent_joint) {
    pose = ToIsometry(current->parent_joint->parent_to_joint_origin_transform) * pose;
    current = model.getLink(current->parent_joint->parent_link_name);
  }
  return pose;
}

/// Pose of `child` in the frame of `parent`.
Eigen::Isometry3d Relative(const urdf::ModelInterface& model, const std::string& parent,
                           const std::string& child) {
  return PoseInRoot(model, parent).inverse() * PoseInRoot(model, child);
}

struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());

  void Extend(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extent) {
    min = min.cwiseMin(centre - half_extent);
    max = max.cwiseMax(centre + half_extent);
  }
  Eigen::Vector3d Size() const { return max - min; }
};

/// Axis-aligned bounds, in base_footprint (z = 0 is the floor), of the collision geometry of `link`
/// (exact for boxes, spheres and cylinders in any orientation). The shipped robots use no meshes.
Bounds CollisionBounds(const urdf::ModelInterface& model, const std::string& link_name) {
  Bounds bounds;
  const urdf::LinkConstSharedPtr link = model.getLink(link_name);
  for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
    const Eigen::Isometry3d pose =
        Relative(model, "base_footprint", link_name) * ToIsometry(collision->origin);
    const Eigen::Matrix3d r = pose.linear();
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    if (auto box = std::dynamic_pointer_cast<urdf::Box>(collision->geometry)) {
      const Eigen::Vector3d dim(box->dim.x, box->dim.y, box->dim.z);
      half = 0.5 * (r.cwiseAbs() * dim);
    } else if (auto sphere = std::dynamic_pointer_cast<urdf::Sphere>(collision->geometry)) {
      half.setConstant(sphere->radius);
    } else if (auto cylinder = std::dynamic_pointer_cast<urdf::Cylinder>(collision->geometry)) {
      // Along world axis i the axis a reaches |a_i| L/2 and the rim r sqrt(1 - a_i^2).
      const Eigen::Vector3d axis = r.col(2);
      for (int i = 0; i < 3; ++i) {
        half[i] = std::abs(axis[i]) * cylinder->length / 2.0 +
                  cylinder->radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      }
    } else {
      ADD_FAILURE() << link_name << " has collision geometry other than box, sphere or cylinder";
      continue;
    }
    bounds.Extend(pose.translation(), half);
  }
  return bounds;
}

Bounds RobotBounds(const urdf::ModelInterface& model) {
  Bounds all;
  for (const auto& [name, link] : model.links_) {
    if (link->collision_array.empty()) continue;
    const Bounds b = CollisionBounds(model, name);
    all.min = all.min.cwiseMin(b.min);
    all.max = all.max.cwiseMax(b.max);
  }
  return all;
}

::testing::AssertionResult RotationIsNearly(const Eigen::Matrix3d& actual,
                                            const Eigen::Matrix3d& expected, double tol) {
  if ((actual - expected).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << "rotation\n" << actual << "\nis not within " << tol << " of\n" << expected;
  return ::testing::AssertionFailure() << msg.str();
}

::testing::AssertionResult VectorIsNearly(const Eigen::Vector3d& actual,
                                          const Eigen::Vector3d& expected, double tol) {
  if ((actual - expected).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << "vector (" << actual.transpose() << ") is not within " << tol << " of ("
      << expected.transpose() << ")";
  return ::testing::AssertionFailure() << msg.str();
}

// The rotation from a REP-103 body frame (x forward, y left, z up) to an optical frame (z forward,
// x right, y down): its columns are the optical axes written in the body frame.
Eigen::Matrix3d OpticalRotation() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return r;
}

class RobotDescriptionTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = LoadRobot(GetParam());
    ASSERT_NE(model_, nullptr) << "urdfdom could not parse urdf/" << GetParam() << ".urdf";
  }
  urdf::ModelInterfaceSharedPtr model_;
};

TEST_P(RobotDescriptionTest, RootIsBaseLinkWithBaseFootprintOnTheFloorBelowIt) {
  // base_link is the root because odometry publishes odom->base_link (REP-105): a link above it
  // in the URDF would give base_link a second parent in tf.
  ASSERT_NE(model_->getRoot(), nullptr);
  EXPECT_EQ(model_->getRoot()->name, "base_link");
  const urdf::LinkConstSharedPtr footprint = model_->getLink("base_footprint");
  ASSERT_NE(footprint, nullptr);
  ASSERT_NE(footprint->parent_joint, nullptr);
  EXPECT_EQ(footprint->parent_joint->parent_link_name, "base_link");
  EXPECT_EQ(footprint->parent_joint->type, urdf::Joint::FIXED);
  // REP-120: base_footprint is base_link's projection onto the floor: straight below, no rotation.
  const Eigen::Isometry3d base = Relative(*model_, "base_footprint", "base_link");
  EXPECT_EQ(base.translation().x(), 0.0);
  EXPECT_EQ(base.translation().y(), 0.0);
  EXPECT_GT(base.translation().z(), 0.0);
  EXPECT_TRUE(RotationIsNearly(base.linear(), Eigen::Matrix3d::Identity(), 0.0));
}

TEST_P(RobotDescriptionTest, HasTheSensorFramesTheNodesUse) {
  for (const char* frame : {"base_laser", "stereo_link", "stereo_left_optical_frame",
                            "stereo_right_optical_frame"}) {
    EXPECT_NE(model_->getLink(frame), nullptr) << "missing frame " << frame;
  }
}

TEST_P(RobotDescriptionTest, RestsOnTheFloorOfBaseFootprint) {
  // The lowest collision point of the whole robot is z = 0 of base_footprint.
  EXPECT_NEAR(RobotBounds(*model_).min.z(), 0.0, kExact);
}

TEST_P(RobotDescriptionTest, LaserIsLevelAndAtTheFront) {
  const Eigen::Isometry3d laser = Relative(*model_, "base_link", "base_laser");
  EXPECT_GT(laser.translation().x(), 0.0);
  EXPECT_EQ(laser.translation().y(), 0.0);
  // A 2-D scan plane parallel to the floor: the mappers assume it.
  EXPECT_TRUE(RotationIsNearly(laser.linear(), Eigen::Matrix3d::Identity(), 0.0));
  // Nothing of the robot itself rises into the scan plane in front of the laser, or the laser
  // would see the robot.
  EXPECT_LT(CollisionBounds(*model_, "chassis").max.z(),
            Relative(*model_, "base_footprint", "base_laser").translation().z());
}

TEST_P(RobotDescriptionTest, OpticalFramesFollowRep103) {
  const Eigen::Matrix3d left =
      Relative(*model_, "base_link", "stereo_left_optical_frame").linear();
  const Eigen::Matrix3d right =
      Relative(*model_, "base_link", "stereo_right_optical_frame").linear();
  EXPECT_TRUE(RotationIsNearly(left, OpticalRotation(), kExact));
  EXPECT_TRUE(RotationIsNearly(right, OpticalRotation(), kExact));
  // Spelled out: the cameras look forward, image x points to the robot's right, image y down.
  EXPECT_TRUE(VectorIsNearly(left * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), kExact));
  EXPECT_TRUE(VectorIsNearly(left * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), kExact));
  EXPECT_TRUE(VectorIsNearly(left * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ(), kExact));
  // The camera body frame keeps the body convention.
  EXPECT_TRUE(RotationIsNearly(Relative(*model_, "base_link", "stereo_link").linear(),
                               Eigen::Matrix3d::Identity(), 0.0));
}

TEST_P(RobotDescriptionTest, StereoBaselineIsTwelveCentimetresAlongImageX) {
  // The right camera at (+B, 0, 0) in the left optical frame: what the stereo pipeline's
  // projection matrix P_right = [fx 0 cx -fx*B; ...] assumes.
  const Eigen::Vector3d right_in_left =
      Relative(*model_, "stereo_left_optical_frame", "stereo_right_optical_frame").translation();
  EXPECT_TRUE(VectorIsNearly(right_in_left, Eigen::Vector3d(0.12, 0.0, 0.0), kExact));
  EXPECT_TRUE(RotationIsNearly(
      Relative(*model_, "stereo_left_optical_frame", "stereo_right_optical_frame").linear(),
      Eigen::Matrix3d::Identity(), kExact));
}

TEST_P(RobotDescriptionTest, EveryBodyHasAPhysicalInertia) {
  int bodies = 0;
  for (const auto& [name, link] : model_->links_) {
    if (link->collision_array.empty()) {
      // A pure frame (base_link, base_footprint, the optical frames) has no geometry and no
      // mass: KDL refuses an inertia on the root.
      EXPECT_TRUE(link->visual_array.empty()) << name << " is drawn but cannot collide";
      EXPECT_EQ(link->inertial, nullptr) << name << " is a frame but has an inertia";
      continue;
    }
    ++bodies;
    EXPECT_FALSE(link->visual_array.empty()) << name << " collides but is not drawn";
    ASSERT_NE(link->inertial, nullptr) << name << " has no inertial";
    const urdf::Inertial& in = *link->inertial;
    EXPECT_GT(in.mass, 0.0) << name;
    EXPECT_LT(in.mass, 30.0) << name;
    Eigen::Matrix3d tensor;
    tensor << in.ixx, in.ixy, in.ixz,  //
        in.ixy, in.iyy, in.iyz,        //
        in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d principal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();
    EXPECT_GT(principal.minCoeff(), 0.0) << name;
    // A real body's principal moments obey the triangle inequality (I1 + I2 >= I3).
    EXPECT_GE(principal[0] + principal[1], principal[2]) << name;
    // The inertia fits the body's size: a point mass at the farthest corner of the collision
    // bounds bounds every moment from above.
    const Bounds b = CollisionBounds(*model_, name);
    const double reach = (0.5 * b.Size()).squaredNorm();
    EXPECT_LE(principal.maxCoeff(), in.mass * reach) << name;
  }
  EXPECT_GE(bodies, 5);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, RobotDescriptionTest,
                         ::testing::Values("pioneer3dx", "crawler"));

TEST(Pioneer3dxDescription, MatchesTheSpecSheet) {
  const auto model = LoadRobot("pioneer3dx");
  ASSERT_NE(model, nullptr);
  // Drive wheels: 0.195 m diameter on a 0.33 m axle, centred on base_link (the diff-drive model's
  // centre of rotation) and touching the floor.
  for (const char* wheel : {"left_wheel", "right_wheel"}) {
    const Bounds b = CollisionBounds(*model, wheel);
    EXPECT_NEAR(b.Size().x(), 0.195, kExact) << wheel;
    EXPECT_NEAR(b.Size().z(), 0.195, kExact) << wheel;
    EXPECT_NEAR(b.Size().y(), 0.0475, kExact) << wheel;
    EXPECT_NEAR(b.min.z(), 0.0, kExact) << wheel;
  }
  const Eigen::Vector3d left = Relative(*model, "base_link", "left_wheel").translation();
  const Eigen::Vector3d right = Relative(*model, "base_link", "right_wheel").translation();
  EXPECT_TRUE(VectorIsNearly(left, Eigen::Vector3d(0.0, 0.165, 0.0), kExact));
  EXPECT_TRUE(VectorIsNearly(right, Eigen::Vector3d(0.0, -0.165, 0.0), kExact));
  // Body: 0.455 m long, top deck 0.237 m above the floor; over the wheels 0.3775 m wide (the spec
  // sheet's 0.381 m includes the hub caps).
  const Bounds body = CollisionBounds(*model, "chassis");
  EXPECT_NEAR(body.Size().x(), 0.455, kExact);
  EXPECT_NEAR(body.max.z(), 0.237, kExact);
  const Bounds all = RobotBounds(*model);
  EXPECT_NEAR(all.Size().x(), 0.455, kExact);
  EXPECT_NEAR(all.Size().y(), 0.3775, kExact);
  // The laser sits on the deck: its housing starts at the deck's height.
  EXPECT_NEAR(CollisionBounds(*model, "base_laser").min.z(), 0.237, kExact);
}

TEST(CrawlerDescription, LaserIsThirtyFiveCentimetresAboveTheFloor) {
  const auto model = LoadRobot("crawler");
  ASSERT_NE(model, nullptr);
  EXPECT_NEAR(Relative(*model, "base_footprint", "base_laser").translation().z(), 0.35, 0.02);
  // The footprint of the tracked base: 0.6 m long and 0.45 m wide over the tracks.
  const Bounds all = RobotBounds(*model);
  EXPECT_NEAR(all.Size().x(), 0.6, kExact);
  EXPECT_NEAR(all.Size().y(), 0.45, kExact);
  for (const char* track : {"left_track", "right_track"}) {
    EXPECT_NEAR(CollisionBounds(*model, track).min.z(), 0.0, kExact) << track;
    EXPECT_NEAR(CollisionBounds(*model, track).Size().x(), 0.6, kExact) << track;
  }
}

TEST(FootprintDescription, IsOneLinkOnBaseLinkThatPointsForward) {
  // replay.launch's robot:=none: rviz draws it on the bag's own base_link, and nothing is published
  // for it, so it must not hold a joint (a joint's frame would need robot_state_publisher).
  const auto model = LoadRobot("footprint");
  ASSERT_NE(model, nullptr);
  EXPECT_EQ(model->getRoot()->name, "base_link");
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  EXPECT_EQ(links.size(), 1u);
  EXPECT_TRUE(model->joints_.empty());
  const urdf::LinkConstSharedPtr base = model->getLink("base_link");
  ASSERT_EQ(base->visual_array.size(), 2u);
  // The disc lies on base_link's plane; the wedge sits ahead of the centre (+x, REP-103 forward).
  EXPECT_EQ(base->visual_array[0]->geometry->type, urdf::Geometry::CYLINDER);
  EXPECT_GT(base->visual_array[1]->origin.position.x, 0.0);
  EXPECT_NEAR(base->visual_array[1]->origin.position.y, 0.0, kExact);
}

TEST(RobotDescription, MissingFileIsRejected) {
  // What robot_state_publisher gets when the launch file names a robot that does not exist.
  EXPECT_EQ(LoadRobot("no_such_robot"), nullptr);
}

}  // namespace
}  // namespace sar_slam::test
