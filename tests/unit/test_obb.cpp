// The separating-axis proof the collision checker uses to skip FCL: it must never call apart
// two boxes FCL finds touching, and it must find what FCL's distance finds.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <random>

#include "obb.hpp"

using namespace porthos::planning;

namespace {

Isometry random_pose(std::mt19937& random, double spread) {
  std::uniform_real_distribution<double> offset(-spread, spread);
  std::normal_distribution<double> normal;
  Eigen::Quaterniond rotation(normal(random), normal(random), normal(random), normal(random));
  Isometry pose = Isometry::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(offset(random), offset(random), offset(random));
  return pose;
}

}  // namespace

TEST(Obb, ApartIsAProofAndFindsWhatFclFinds) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> extent(0.005, 0.08);
  int proved = 0;
  int touching = 0;
  for (int t = 0; t < 20000; ++t) {
    const Eigen::Vector3d ha(extent(random), extent(random), extent(random));
    const Eigen::Vector3d hb(extent(random), extent(random), extent(random));
    const Isometry pa = random_pose(random, 0.01);
    // Some exactly axis-aligned, as the OctoMap's cells are.
    const Isometry pb =
        t % 4 == 0 ? Isometry(Eigen::Translation3d(random_pose(random, 0.15).translation()))
                   : random_pose(random, 0.15);
    fcl::CollisionObjectd a(std::make_shared<fcl::Boxd>(2 * ha), pa);
    fcl::CollisionObjectd b(std::make_shared<fcl::Boxd>(2 * hb), pb);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    const bool collide = fcl::collide(&a, &b, request, result) > 0;
    const bool is_apart = apart(place(ha, pa), place(hb, pb));
    ASSERT_FALSE(collide && is_apart) << "trial " << t;
    // A sphere around b, as the voxel grid proves its cells apart.
    ASSERT_FALSE(collide && point_apart(place(ha, pa), pb.translation(), hb.norm()))
        << "trial " << t;
    touching += collide ? 1 : 0;
    if (!collide) {
      fcl::DistanceRequestd distance_request;
      fcl::DistanceResultd distance;
      fcl::distance(&a, &b, distance_request, distance);
      // The best of the 15 axes separates by the boxes' distance: a proof wherever there is room.
      if (distance.min_distance > 1e-4) {
        EXPECT_TRUE(is_apart) << "trial " << t << ", distance " << distance.min_distance;
      }
      // The gap is a lower bound on the distance (not the distance: a vertex nearest a vertex
      // is nearest along none of the 15 axes), and positive where there is room.
      const double gap = box_gap(place(ha, pa), place(hb, pb));
      ASSERT_LE(gap, distance.min_distance + 1e-9) << "trial " << t;
      if (distance.min_distance > 1e-4) {
        EXPECT_GT(gap, 0.0) << "trial " << t;
      }
    }
    proved += is_apart ? 1 : 0;
  }
  EXPECT_GT(touching, 2000);
  EXPECT_GT(proved, 2000);
}

TEST(Obb, BoundingBoxesHoldTheirShapes) {
  Shape cylinder{Shape::Type::cylinder, Eigen::Vector3d(0.03, 0.05, 0), Isometry::Identity(), ""};
  EXPECT_TRUE(bounding_half_extents(cylinder, 0.01)->isApprox(Eigen::Vector3d(0.04, 0.04, 0.06)));
  Shape capsule{Shape::Type::capsule, Eigen::Vector3d(0.03, 0.05, 0), Isometry::Identity(), ""};
  EXPECT_TRUE(bounding_half_extents(capsule, 0.01)->isApprox(Eigen::Vector3d(0.04, 0.04, 0.09)));
  Shape plane{Shape::Type::plane, Eigen::Vector3d::Zero(), Isometry::Identity(), ""};
  EXPECT_FALSE(bounding_half_extents(plane, 0.0).has_value());
}
