// The world's run-time changes: compose_scene rebuilds the scene file with added and held
// objects into a model that compiles, keeps its keyframes by joint name and its robot.

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "world/model_composer.hpp"

using namespace porthos;

namespace {

world::SceneObject box(const std::string& name, std::array<double, 3> position, bool dynamic) {
  world::SceneObject object;
  object.name = name;
  object.position = position;
  object.dynamic = dynamic;
  object.mass = 0.2;
  world::ObjectShape shape;
  shape.size = {0.05, 0.04, 0.03};
  object.shapes.push_back(shape);
  return object;
}

int home_key(const mjModel& m) { return mj_name2id(&m, mjOBJ_KEY, "home"); }

}  // namespace

TEST(ComposeScene, AddedObjectsBecomeBodiesAndKeyframesKeepTheirJoints) {
  const auto base = test::scene("table_can");
  world::Composition composition;
  composition.objects = {box("crate", {1.5, 0.5, 0.03}, true),
                         box("post", {-1.0, 0.0, 0.5}, false)};
  const auto scene = world::compose_scene(base->path, PORTHOS_MJCF_DIR, composition, base.get());
  const mjModel& m = *scene->model;
  const int crate = mj_name2id(&m, mjOBJ_BODY, "crate");
  const int post = mj_name2id(&m, mjOBJ_BODY, "post");
  ASSERT_GE(crate, 0);
  ASSERT_GE(post, 0);
  EXPECT_EQ(m.body_jntnum[crate], 1);  // a free joint: it can be pushed and grasped
  EXPECT_EQ(m.body_jntnum[post], 0);   // static
  EXPECT_NEAR(m.body_mass[crate], 0.2, 1e-12);
  const int geom = mj_name2id(&m, mjOBJ_GEOM, "crate/0");
  ASSERT_GE(geom, 0);
  EXPECT_NEAR(m.geom_size[3 * geom], 0.05, 1e-12);
  // The robot and the scene's own free body keep their home pose by name.
  const int key = home_key(m);
  ASSERT_GE(key, 0);
  const int can = mj_name2id(&m, mjOBJ_JOINT, "can");
  EXPECT_NEAR(m.key_qpos[key * m.nq + m.jnt_qposadr[can]], 0.48, 1e-12);
  EXPECT_EQ(scene->robot.joints().size(), base->robot.joints().size());
  EXPECT_EQ(scene->planning_robot, base->planning_robot);  // reused, not recomputed
}

TEST(ComposeScene, AHeldBodyMovesUnderItsLinkWithoutItsFreeJoint) {
  const auto base = test::scene("table_can");
  world::Composition composition;
  world::Attachment held;
  held.object = "can";
  held.link = "link7";
  held.position = {0.0, 0.0, 0.07};
  held.touch_links = {"link7", "claw1", "claw2"};
  composition.attachments.push_back(held);
  const auto scene = world::compose_scene(base->path, PORTHOS_MJCF_DIR, composition, base.get());
  const mjModel& m = *scene->model;
  const int can = mj_name2id(&m, mjOBJ_BODY, "can");
  ASSERT_GE(can, 0);
  EXPECT_EQ(m.body_parentid[can], mj_name2id(&m, mjOBJ_BODY, "link7"));
  EXPECT_EQ(m.body_jntnum[can], 0);
  EXPECT_LT(mj_name2id(&m, mjOBJ_JOINT, "can"), 0);
  EXPECT_NEAR(m.body_pos[3 * can + 2], 0.07, 1e-12);
  EXPECT_EQ(m.nexclude, base->model->nexclude + 3);  // the fingers and link7 may touch it
  ASSERT_EQ(scene->attached.size(), 1u);
  EXPECT_EQ(scene->attached[0].name, "can");
  // The keyframe lost the can's joint and still compiles with the robot's values.
  EXPECT_EQ(m.nq, base->model->nq - 7);
  EXPECT_GE(home_key(m), 0);
}

TEST(ComposeScene, OverridesPlaceAFreeBodyAndBadCompositionsFailWithTheReason) {
  const auto base = test::scene("table_can");
  world::Composition composition;
  composition.keyframe_overrides["can"] = {0.6, 0.1, 0.44, 1, 0, 0, 0};
  const auto scene = world::compose_scene(base->path, PORTHOS_MJCF_DIR, composition, base.get());
  const mjModel& m = *scene->model;
  const int adr = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "can")];
  EXPECT_NEAR(m.key_qpos[home_key(m) * m.nq + adr], 0.6, 1e-12);

  world::Composition bad;
  world::Attachment held;
  held.object = "no_such_object";
  bad.attachments.push_back(held);
  EXPECT_THROW(world::compose_scene(base->path, PORTHOS_MJCF_DIR, bad, base.get()),
               std::runtime_error);
  world::Composition duplicate;
  duplicate.objects = {box("table", {2, 2, 0.1}, false)};  // the scene has a body 'table'
  EXPECT_THROW(world::compose_scene(base->path, PORTHOS_MJCF_DIR, duplicate, base.get()),
               std::runtime_error);
}
