// Saving and restoring a Scene's mutable state (state.h).

#include "spatial/state.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <unordered_map>
#include <utility>

#include "common/error.h"
#include "spatial/pose.h"
#include "spatial/scene.h"
#include "spatial/scene_impl.h"

namespace cogbaxter::spatial {

using Body = detail::Body;
using Gripper = detail::Gripper;
using Role = detail::Role;

namespace {

// A rigid body's motion as Bullet holds it, in Bullet's own precision so that a restore puts
// back exactly what was saved.
struct Motion {
  btTransform X;
  btVector3 v;
  btVector3 w;
  int activation = ACTIVE_TAG;
  btScalar deactivation_time = 0;

  static Motion of(const btRigidBody& rb) {
    return {rb.getWorldTransform(), rb.getLinearVelocity(), rb.getAngularVelocity(),
            rb.getActivationState(), rb.getDeactivationTime()};
  }

  void apply(btRigidBody& rb, btDiscreteDynamicsWorld& world) const {
    rb.setWorldTransform(X);
    rb.setInterpolationWorldTransform(X);
    rb.setLinearVelocity(v);
    rb.setAngularVelocity(w);
    rb.setInterpolationLinearVelocity(v);
    rb.setInterpolationAngularVelocity(w);
    rb.clearForces();
    rb.forceActivationState(activation);
    rb.setDeactivationTime(deactivation_time);
    world.updateSingleAabb(&rb);
  }
};

}  // namespace

struct SceneState::Data {
  struct Block {
    std::string id;
    BlockSpec spec;
    Glyphs glyphs{};
    Motion motion;
  };
  struct Table {
    std::string id;
    TableSpec spec;
    btTransform X;
  };
  struct Robot {
    std::string id;
    btTransform X;
    Eigen::Isometry3d X_start;
    Eigen::Isometry3d X_target;
  };
  struct Hand {
    std::string arm;
    Eigen::Isometry3d X_start;
    Eigen::Isometry3d X_target;
    Motion body;
    btTransform X_anchor;
    bool closing = false;
    double travel = 0;
    std::string held;
    Eigen::Vector3d effort = Eigen::Vector3d::Zero();
  };
  double time = 0;
  std::vector<Table> tables;
  std::vector<Block> blocks;
  std::vector<Robot> robots;
  std::vector<Hand> grippers;
};

SceneState::SceneState() : data_(std::make_shared<const Data>()) {}
SceneState::SceneState(std::shared_ptr<const Data> data) : data_(std::move(data)) {}

double SceneState::time() const { return data_->time; }

std::vector<std::string> SceneState::block_ids() const {
  std::vector<std::string> ids;
  ids.reserve(data_->blocks.size());
  for (const auto& block : data_->blocks) ids.push_back(block.id);
  return ids;
}

std::size_t SceneState::block_count() const { return data_->blocks.size(); }

SceneState Scene::save_state() const {
  std::lock_guard lock(impl_->mutex);
  auto data = std::make_shared<SceneState::Data>();
  data->time = impl_->time;
  for (const auto& body : impl_->bodies) {
    const btRigidBody* rb = body->body.get();
    if (body->role == Role::kTable) {
      TableSpec spec;
      spec.size = body->size;
      spec.friction = rb->getFriction();
      spec.color = body->color;
      data->tables.push_back({body->id, spec, rb->getWorldTransform()});
    } else if (body->role == Role::kBlock) {
      BlockSpec spec;
      spec.size = body->size.x();
      spec.mass = rb->getInvMass() > 0 ? 1.0 / rb->getInvMass() : 0.0;
      spec.friction = rb->getFriction();
      spec.color = body->color;
      data->blocks.push_back({body->id, spec, body->glyphs, Motion::of(*rb)});
    } else if (body->role == Role::kRobot) {
      data->robots.push_back({body->id, rb->getWorldTransform(), body->X_start, body->X_target});
    }
  }
  for (const auto& gripper : impl_->grippers) {
    data->grippers.push_back({gripper->arm, gripper->X_start, gripper->X_target,
                              Motion::of(*gripper->body), gripper->anchor->getWorldTransform(),
                              gripper->closing, gripper->travel,
                              gripper->held ? gripper->held->id : std::string(), gripper->effort});
  }
  return SceneState(std::move(data));
}

void Scene::restore_state(const SceneState& state) {
  std::lock_guard lock(impl_->mutex);
  Impl& impl = *impl_;
  const SceneState::Data& data = *state.data_;

  // Check first, so that a state that does not fit leaves the scene as it was.
  std::size_t robots = 0;
  for (const auto& body : impl.bodies) robots += body->role == Role::kRobot;
  for (const auto& robot : data.robots) impl.find(robot.id, Role::kRobot);
  if (robots != data.robots.size()) {
    throw Error("restore_state: the scene has " + std::to_string(robots) +
                " robot bodies, the state " + std::to_string(data.robots.size()));
  }
  for (const auto& hand : data.grippers) impl.find_gripper(hand.arm);
  if (impl.grippers.size() != data.grippers.size()) {
    throw Error("restore_state: the scene has " + std::to_string(impl.grippers.size()) +
                " grippers, the state " + std::to_string(data.grippers.size()));
  }
  for (const auto& block : data.blocks) {
    const auto it = impl.by_id.find(block.id);
    if (it != impl.by_id.end() && it->second->role != Role::kBlock) {
      throw Error("restore_state: '" + block.id + "' is a block in the state but not here");
    }
  }
  for (const auto& table : data.tables) {
    const auto it = impl.by_id.find(table.id);
    if (it != impl.by_id.end() && it->second->role != Role::kTable) {
      throw Error("restore_state: '" + table.id + "' is a table in the state but not here");
    }
  }

  for (auto& gripper : impl.grippers) impl.release(*gripper);

  // The tables: static, so only those added or removed since the state was saved change.
  {
    std::unordered_map<std::string, const SceneState::Data::Table*> tables;
    for (const auto& table : data.tables) tables.emplace(table.id, &table);
    std::vector<Body*> gone;
    for (const auto& body : impl.bodies) {
      if (body->role != Role::kTable) continue;
      const auto it = tables.find(body->id);
      if (it == tables.end() || it->second->spec.size != body->size ||
          !(it->second->X == body->body->getWorldTransform())) {
        gone.push_back(body.get());
      }
    }
    for (Body* body : gone) impl.erase(*body);
    for (const auto& table : data.tables) {
      if (impl.by_id.count(table.id)) continue;
      // Exactly the saved transform, so that the next restore finds the table unchanged.
      btRigidBody& rb = *impl.insert_table(table.id, from_bullet(table.X), table.spec).body;
      rb.setWorldTransform(table.X);
      rb.setInterpolationWorldTransform(table.X);
      impl.world->updateSingleAabb(&rb);
    }
  }

  // The blocks: remove those the state lacks or holds with another shape, add the missing.
  std::unordered_map<std::string, const SceneState::Data::Block*> wanted;
  for (const auto& block : data.blocks) wanted.emplace(block.id, &block);
  std::vector<Body*> stale;
  for (const auto& body : impl.bodies) {
    if (body->role != Role::kBlock) continue;
    const auto it = wanted.find(body->id);
    if (it == wanted.end() || it->second->spec.size != body->size.x() ||
        it->second->spec.mass != 1.0 / body->body->getInvMass()) {
      stale.push_back(body.get());
    }
  }
  for (Body* body : stale) impl.erase(*body);
  for (const auto& block : data.blocks) {
    Body* body = impl.by_id.count(block.id) ? impl.by_id.at(block.id) : nullptr;
    if (!body) {
      body = &impl.insert_block(block.id, from_bullet(block.motion.X), block.spec, block.glyphs);
    }
    body->color = block.spec.color;
    body->glyphs = block.glyphs;
    body->body->setFriction(static_cast<btScalar>(block.spec.friction));
    block.motion.apply(*body->body, *impl.world);
  }

  for (const auto& robot : data.robots) {
    Body& body = impl.find(robot.id, Role::kRobot);
    body.body->setWorldTransform(robot.X);
    body.body->setInterpolationWorldTransform(robot.X);
    body.X_start = robot.X_start;
    body.X_target = robot.X_target;
    impl.world->updateSingleAabb(body.body.get());
  }

  for (const auto& hand : data.grippers) {
    Gripper& gripper = impl.find_gripper(hand.arm);
    gripper.X_start = hand.X_start;
    gripper.X_target = hand.X_target;
    gripper.closing = hand.closing;
    impl.set_finger_travel(gripper, hand.travel);
    hand.body.apply(*gripper.body, *impl.world);
    gripper.anchor->setWorldTransform(hand.X_anchor);
    gripper.anchor->setInterpolationWorldTransform(hand.X_anchor);
    impl.world->updateSingleAabb(gripper.anchor.get());
    gripper.effort = hand.effort;
    if (!hand.held.empty()) impl.grasp(gripper, impl.find(hand.held, Role::kBlock));
  }

  // Drop the contact caches of everything that moves, so that what follows depends on the
  // state alone.
  btOverlappingPairCache* pairs = impl.world->getBroadphase()->getOverlappingPairCache();
  for (const auto& body : impl.bodies) {
    if (body->role == Role::kBlock) {
      pairs->cleanProxyFromPairs(body->body->getBroadphaseHandle(), impl.dispatcher.get());
    }
  }
  for (const auto& gripper : impl.grippers) {
    pairs->cleanProxyFromPairs(gripper->body->getBroadphaseHandle(), impl.dispatcher.get());
  }
  impl.time = data.time;
}

}  // namespace cogbaxter::spatial
