// The scene's read-only queries: what rests on what, what touches what, ray casts, camera
// visibility and the box-scene snapshot.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include "spatial/pose.h"
#include "spatial/scene.h"
#include "spatial/scene_impl.h"

namespace cogbaxter::spatial {

using detail::body_of;
using detail::part_of;
using Body = detail::Body;
using Role = detail::Role;

namespace {

// Whether `p_World` lies inside `shape` posed at `X_WorldShape` (the scene's shapes: boxes,
// z-axis cylinders and the grippers' compounds of boxes).
bool contains(const btCollisionShape& shape, const btTransform& X_WorldShape,
              const btVector3& p_World) {
  const btVector3 p = X_WorldShape.invXform(p_World);
  switch (shape.getShapeType()) {
    case BOX_SHAPE_PROXYTYPE: {
      const btVector3 half = static_cast<const btBoxShape&>(shape).getHalfExtentsWithMargin();
      return std::abs(p.x()) < half.x() && std::abs(p.y()) < half.y() && std::abs(p.z()) < half.z();
    }
    case CYLINDER_SHAPE_PROXYTYPE: {
      const btVector3 half = static_cast<const btCylinderShape&>(shape).getHalfExtentsWithMargin();
      return p.x() * p.x() + p.y() * p.y() < half.x() * half.x() && std::abs(p.z()) < half.z();
    }
    case COMPOUND_SHAPE_PROXYTYPE: {
      const auto& compound = static_cast<const btCompoundShape&>(shape);
      for (int i = 0; i < compound.getNumChildShapes(); ++i) {
        if (contains(*compound.getChildShape(i), X_WorldShape * compound.getChildTransform(i),
                     p_World)) {
          return true;
        }
      }
      return false;
    }
    default: return false;
  }
}

// Where a segment first enters one of the scene's shapes, computed exactly in double precision
// (slabs for boxes, a quadratic for z-axis cylinders). Bullet's convex-cast ray test stops
// millimetres short of a face or misses a thin box it meets at a grazing angle (a hand camera
// looking along its own gripper's fingers), so visibility would disagree with what the renderer
// draws of the same poses.
struct Entry {
  double t = std::numeric_limits<double>::infinity();  // segment parameter, 0..1
  Eigen::Vector3d normal_Shape = Eigen::Vector3d::Zero();
};

// Entry into the box |x_i| <= half_i of a segment p + t d, t in [0, 1].
std::optional<Entry> enter_box(const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                               const Eigen::Vector3d& half) {
  double enter = 0.0, leave = 1.0;
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(p[i]) > half[i]) return std::nullopt;
      continue;
    }
    double t0 = (-half[i] - p[i]) / d[i], t1 = (half[i] - p[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) {
      enter = t0;
      axis = i;
    }
    leave = std::min(leave, t1);
    if (enter > leave) return std::nullopt;
  }
  if (axis < 0) return std::nullopt;  // starts inside: such bodies are skipped anyway
  Entry entry;
  entry.t = enter;
  entry.normal_Shape[axis] = d[axis] > 0 ? -1.0 : 1.0;
  return entry;
}

// Entry into the cylinder x^2 + y^2 <= r^2, |z| <= h of a segment p + t d, t in [0, 1].
std::optional<Entry> enter_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& d, double r,
                                    double h) {
  double enter = 0.0, leave = 1.0;
  bool from_side = false, from_cap = false;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = p.x() * d.x() + p.y() * d.y();
  const double c = p.x() * p.x() + p.y() * p.y() - r * r;
  if (a < 1e-30) {
    if (c > 0) return std::nullopt;
  } else {
    const double disc = b * b - a * c;
    if (disc < 0) return std::nullopt;
    const double root = std::sqrt(disc);
    const double t0 = (-b - root) / a, t1 = (-b + root) / a;
    if (t0 > enter) {
      enter = t0;
      from_side = true;
    }
    leave = std::min(leave, t1);
  }
  if (std::abs(d.z()) < 1e-15) {
    if (std::abs(p.z()) > h) return std::nullopt;
  } else {
    double t0 = (-h - p.z()) / d.z(), t1 = (h - p.z()) / d.z();
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) {
      enter = t0;
      from_cap = true;
      from_side = false;
    }
    leave = std::min(leave, t1);
  }
  if (enter > leave || !(from_side || from_cap)) return std::nullopt;
  Entry entry;
  entry.t = enter;
  if (from_cap) {
    entry.normal_Shape.z() = d.z() > 0 ? -1.0 : 1.0;
  } else {
    const Eigen::Vector3d q = p + enter * d;
    entry.normal_Shape = Eigen::Vector3d(q.x(), q.y(), 0).normalized();
  }
  return entry;
}

Eigen::Vector3d to_eigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// Exact entry into `shape` posed at X_WorldShape of the segment from -> to (world frame), with
// the entry normal in the world frame and, for a compound, the child entered. False if the
// shape is not one of the scene's kinds (then Bullet's own test is used).
bool enter_shape(const btCollisionShape& shape, const btTransform& X_WorldShape,
                 const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                 std::optional<Entry>& entry, Eigen::Vector3d& normal_World, int& child) {
  const btMatrix3x3& basis = X_WorldShape.getBasis();
  Eigen::Matrix3d R_WorldShape;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R_WorldShape(i, j) = basis[i][j];
  }
  const Eigen::Vector3d p = R_WorldShape.transpose() * (from - to_eigen(X_WorldShape.getOrigin()));
  const Eigen::Vector3d d = R_WorldShape.transpose() * (to - from);
  switch (shape.getShapeType()) {
    case BOX_SHAPE_PROXYTYPE:
      entry = enter_box(p, d,
                        to_eigen(static_cast<const btBoxShape&>(shape).getHalfExtentsWithMargin()));
      break;
    case CYLINDER_SHAPE_PROXYTYPE: {
      const btVector3 half = static_cast<const btCylinderShape&>(shape).getHalfExtentsWithMargin();
      entry = enter_cylinder(p, d, half.x(), half.z());
      break;
    }
    case COMPOUND_SHAPE_PROXYTYPE: {
      const auto& compound = static_cast<const btCompoundShape&>(shape);
      entry.reset();
      for (int i = 0; i < compound.getNumChildShapes(); ++i) {
        std::optional<Entry> part;
        Eigen::Vector3d normal;
        int unused = -1;
        if (!enter_shape(*compound.getChildShape(i), X_WorldShape * compound.getChildTransform(i),
                         from, to, part, normal, unused)) {
          return false;
        }
        if (part && (!entry || part->t < entry->t)) {
          entry = part;
          entry->normal_Shape = normal;  // already in the world frame
          child = i;
        }
      }
      if (entry) normal_World = entry->normal_Shape;
      return true;
    }
    default: return false;
  }
  if (entry) normal_World = R_WorldShape * entry->normal_Shape;
  return true;
}

// The closest hit along a ray, skipping a given set of objects and any object the ray starts
// inside (Bullet's convex cast is unreliable there: it reports such a body or not depending on
// where inside it the ray starts). The scene's shapes are entered exactly (enter_shape) and kept
// here; Bullet's own test runs only for shapes enter_shape does not know.
struct ClosestHitIgnoring : btCollisionWorld::ClosestRayResultCallback {
  ClosestHitIgnoring(const btVector3& from, const btVector3& to,
                     const std::vector<const btCollisionObject*>& ignored,
                     const Eigen::Vector3d& from_World, const Eigen::Vector3d& to_World)
      : ClosestRayResultCallback(from, to), ignore(ignored), from_(from_World), to_(to_World) {
    m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  }

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (std::find(ignore.begin(), ignore.end(), object) != ignore.end()) return false;
    if (contains(*object->getCollisionShape(), object->getWorldTransform(), m_rayFromWorld)) {
      return false;
    }
    if (!ClosestRayResultCallback::needsCollision(proxy)) return false;
    std::optional<Entry> entry;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    int part = -1;
    if (!enter_shape(*object->getCollisionShape(), object->getWorldTransform(), from_, to_, entry,
                     normal, part)) {
      return true;
    }
    if (entry && entry->t < exact_t) {
      exact_t = entry->t;
      exact_normal = normal;
      exact_object = object;
      exact_child = part;
    }
    return false;
  }

  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result,
                           bool normal_in_world) override {
    child = result.m_localShapeInfo ? result.m_localShapeInfo->m_triangleIndex : -1;
    return ClosestRayResultCallback::addSingleResult(result, normal_in_world);
  }

  const std::vector<const btCollisionObject*>& ignore;
  Eigen::Vector3d from_, to_;
  int child = -1;
  // The exact hit (needsCollision is const in Bullet's interface, hence mutable).
  mutable double exact_t = std::numeric_limits<double>::infinity();
  mutable Eigen::Vector3d exact_normal = Eigen::Vector3d::Zero();
  mutable const btCollisionObject* exact_object = nullptr;
  mutable int exact_child = -1;
};

RayHit cast(const btDiscreteDynamicsWorld& world, const Eigen::Vector3d& p_WorldFrom,
            const Eigen::Vector3d& p_WorldTo, const std::vector<const btCollisionObject*>& ignore) {
  const btVector3 from = to_bullet(p_WorldFrom);
  const btVector3 to = to_bullet(p_WorldTo);
  ClosestHitIgnoring callback(from, to, ignore, p_WorldFrom, p_WorldTo);
  world.rayTest(from, to, callback);
  const double length = (p_WorldTo - p_WorldFrom).norm();
  RayHit hit;
  const bool bullet = callback.hasHit() && callback.m_closestHitFraction < callback.exact_t;
  if (bullet) {
    const Body* body = part_of(callback.m_collisionObject, callback.child);
    if (!body) return hit;
    hit.hit = true;
    hit.id = body->id;
    hit.p_World = from_bullet(callback.m_hitPointWorld);
    hit.normal = from_bullet(callback.m_hitNormalWorld).normalized();
    hit.distance = callback.m_closestHitFraction * length;
    return hit;
  }
  if (!callback.exact_object) return hit;
  const Body* body = part_of(callback.exact_object, callback.exact_child);
  if (!body) return hit;
  hit.hit = true;
  hit.id = body->id;
  hit.p_World = p_WorldFrom + callback.exact_t * (p_WorldTo - p_WorldFrom);
  hit.normal = callback.exact_normal;
  hit.distance = callback.exact_t * length;
  return hit;
}

void require_finite(const Eigen::Vector3d& p, const char* name) {
  if (!p.allFinite()) throw std::invalid_argument(std::string(name) + ": point is not finite");
}

}  // namespace

std::vector<Support> Scene::supports() const {
  std::lock_guard lock(impl_->mutex);
  const Impl& impl = *impl_;
  const double tolerance = impl.config.contact_tolerance;
  const double min_vertical = std::cos(impl.config.support_max_tilt);
  // Keyed by (upper, lower) in scene order, so the result does not depend on manifold order.
  std::map<std::pair<std::size_t, std::size_t>, Support> found;
  std::map<const Body*, std::size_t> order;
  for (std::size_t i = 0; i < impl.bodies.size(); ++i) order[impl.bodies[i].get()] = i;
  const int manifolds = impl.dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = impl.dispatcher->getManifoldByIndexInternal(m);
    const Body* a = body_of(manifold->getBody0());
    const Body* b = body_of(manifold->getBody1());
    const auto supportable = [](const Body* body) {
      return body && (body->role == Role::kBlock || body->role == Role::kTable);
    };
    if (!supportable(a) || !supportable(b)) continue;
    if (a->role != Role::kBlock && b->role != Role::kBlock) continue;
    Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();  // pointing into body 0
    double impulse = 0;
    int points = 0;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      if (point.getDistance() > tolerance) continue;
      normal_sum += from_bullet(point.m_normalWorldOnB);
      impulse += point.m_appliedImpulse;
      ++points;
    }
    if (points == 0) continue;
    const Eigen::Vector3d normal = normal_sum.normalized();
    if (std::abs(normal.z()) < min_vertical) continue;
    // The normal points into body 0: body 0 is on top when it points up.
    const Body* upper = normal.z() > 0 ? a : b;
    const Body* lower = normal.z() > 0 ? b : a;
    if (upper->role != Role::kBlock) continue;  // a table resting on a block
    Support& support = found[{order[upper], order[lower]}];
    support.upper = upper->id;
    support.lower = lower->id;
    support.normal = normal.z() > 0 ? normal : Eigen::Vector3d(-normal);
    support.force += impulse / impl.dt;
  }
  std::vector<Support> result;
  result.reserve(found.size());
  for (auto& entry : found) result.push_back(std::move(entry.second));
  return result;
}

std::vector<std::string> Scene::touching(const std::string& id) const {
  std::lock_guard lock(impl_->mutex);
  const Impl& impl = *impl_;
  const Body* body = &impl.find(id);
  std::vector<const Body*> others;
  const int manifolds = impl.dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = impl.dispatcher->getManifoldByIndexInternal(m);
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      if (point.getDistance() > impl.config.contact_tolerance) continue;
      const Body* a = part_of(manifold->getBody0(), point.m_index0);
      const Body* b = part_of(manifold->getBody1(), point.m_index1);
      if (a == body && b) others.push_back(b);
      if (b == body && a) others.push_back(a);
    }
  }
  std::vector<std::string> ids;
  for (const auto& candidate : impl.bodies) {
    if (std::find(others.begin(), others.end(), candidate.get()) != others.end()) {
      ids.push_back(candidate->id);
    }
  }
  return ids;
}

RayHit Scene::ray_cast(const Eigen::Vector3d& p_WorldFrom, const Eigen::Vector3d& p_WorldTo,
                       const std::vector<std::string>& ignore) const {
  std::lock_guard lock(impl_->mutex);
  require_finite(p_WorldFrom, "ray_cast: p_WorldFrom");
  require_finite(p_WorldTo, "ray_cast: p_WorldTo");
  return cast(*impl_->world, p_WorldFrom, p_WorldTo, impl_->objects_of(ignore));
}

Visibility Scene::visibility(
    const Eigen::Matrix4d& X_WorldCamera, const CameraIntrinsics& intrinsics,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& p_World,
    const std::vector<std::string>& ignore) const {
  std::lock_guard lock(impl_->mutex);
  const Eigen::Isometry3d X_WC = checked_pose(X_WorldCamera, "visibility: X_WorldCamera");
  intrinsics.validate();
  const auto ignored = impl_->objects_of(ignore);
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  const Eigen::Vector3d p_WorldEye = X_WC.translation();
  const auto n = static_cast<std::size_t>(p_World.rows());
  Visibility result;
  result.status.assign(n, ViewStatus::kOutside);
  result.uv.assign(2 * n, std::numeric_limits<double>::quiet_NaN());
  result.occluder.assign(n, std::string());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p_WorldPoint = p_World.row(static_cast<Eigen::Index>(i)).transpose();
    if (!p_WorldPoint.allFinite()) {
      throw std::invalid_argument("visibility: p_World[" + std::to_string(i) + "] is not finite");
    }
    const auto uv = intrinsics.project(X_CW * p_WorldPoint);
    if (!uv) continue;
    result.uv[2 * i] = uv->x();
    result.uv[2 * i + 1] = uv->y();
    if (!intrinsics.in_image(*uv)) continue;
    const RayHit hit = cast(*impl_->world, p_WorldEye, p_WorldPoint, ignored);
    const double range = (p_WorldPoint - p_WorldEye).norm();
    if (hit.hit && hit.distance < range - impl_->config.contact_tolerance) {
      result.status[i] = ViewStatus::kOccluded;
      result.occluder[i] = hit.id;
    } else {
      result.status[i] = ViewStatus::kVisible;
    }
  }
  return result;
}

BoxScene Scene::snapshot() const {
  std::lock_guard lock(impl_->mutex);
  const auto& bodies = impl_->bodies;
  BoxScene scene;
  const std::size_t n = bodies.size();
  scene.ids.reserve(n);
  scene.pose.reserve(16 * n);
  scene.size.reserve(3 * n);
  scene.color.reserve(3 * n);
  scene.glyphs.reserve(6 * n);
  scene.kind.reserve(n);
  for (const auto& body : bodies) {
    scene.ids.push_back(body->id);
    const Eigen::Matrix4d X = impl_->pose_of(*body).matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) scene.pose.push_back(X(r, c));
    }
    scene.size.insert(scene.size.end(), body->size.data(), body->size.data() + 3);
    scene.color.insert(scene.color.end(), body->color.begin(), body->color.end());
    scene.glyphs.insert(scene.glyphs.end(), body->glyphs.begin(), body->glyphs.end());
    scene.kind.push_back(static_cast<std::int32_t>(body->kind));
  }
  return scene;
}

}  // namespace cogbaxter::spatial
