#pragma once
// The Bullet rigid-body scene of the blocks world, used twice: as the simulated world's physics
// and as the Spatial node's "mind's eye" (the blocks it believes exist, predicted by physics).
//
// Frames and units: one world frame W (in the Baxter world, W is the robot's `base`: x forward,
// y left, z up, gravity along -z), metres, kilograms, seconds, newtons. Poses are 4x4 rigid
// transforms X_WorldBody of the body's centre frame.
//
// Bodies share one namespace of string ids and come in four roles:
//  - tables: static boxes;
//  - blocks: dynamic cubes (5 cm, 0.1 kg by default), usually named by their letter;
//  - robot bodies: kinematic boxes or cylinders posed from outside (arm links, the human's hand),
//    moving at constant velocity to a target pose over the substeps of one step() call, so that
//    what they hit sees an honest velocity;
//  - grippers: one per arm, a palm and two fingers forming one dynamic body that hangs on a
//    spring mount from a tip pose set from outside, opened and closed by the scene itself
//    (see gripper.h).
// Robot bodies and grippers collide with blocks and (grippers only) tables, never with each
// other: an arm's links cannot fight its own gripper. The scene spans +-10 m about W's origin.
//
// Stepping follows the stacking settings measured for Bullet 3.24 with 5 cm cubes: fixed
// 240 Hz substeps, two friction directions with direction caching, and sleeping of settled
// blocks (with thresholds low enough that a leaning block falls rather than freezing).
//
// Contact queries (supports, touching, gripper state, effort) describe the scene as of the last
// substep. A Scene may be used from several threads; its methods serialise on an internal mutex,
// so a long step() on one thread makes the others wait.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spatial/box_scene.h"
#include "spatial/camera.h"
#include "spatial/gripper.h"
#include "spatial/state.h"

namespace cogbaxter::spatial {

/// The scene's fixed settings (the "model"; the Scene is the mutable state).
struct SceneConfig {
  double substep_rate = 240.0;  ///< physics substeps per simulated second (Hz)
  int solver_iterations = 10;   ///< sequential-impulse iterations per substep
  /// Two friction directions per contact with direction caching: what keeps tall towers
  /// standing. False gives Bullet's default solver mode (the benchmarks' baseline).
  bool stacking_solver = true;
  bool sleeping = true;                 ///< let settled blocks sleep until something touches them
  double sleep_linear_velocity = 0.02;  ///< m/s below which a block may fall asleep (2 s rule)
  double sleep_angular_velocity = 0.2;  ///< rad/s below which a block may fall asleep
  double gravity = 9.81;                ///< m/s^2 along -z of W
  double contact_tolerance = 1e-3;      ///< separation (m) up to which two bodies touch
  /// Largest angle (rad) between a support contact's normal and vertical for the contact to
  /// count as one body resting on another.
  double support_max_tilt = 0.35;
  /// Height (m, along z of W) below which a falling block has left the scene: it is stopped
  /// there and simulated no more until moved. The scene spans +-10 m about W's origin.
  double fall_limit = -5.0;

  /// @throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// A dynamic block: a cube.
struct BlockSpec {
  double size = 0.05;     ///< edge length (m)
  double mass = 0.1;      ///< kg
  double friction = 0.6;  ///< Bullet friction coefficient (pairs multiply: 0.36 block on block)
  Rgb color{214, 178, 122};
  /// Symbols printed on the faces; by default the block's id on all six faces when the id is
  /// a single character, blank otherwise.
  std::optional<Glyphs> glyphs;

  /// @throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// A static table: a box.
struct TableSpec {
  Eigen::Vector3d size{0.6, 0.9, 0.05};  ///< full edge lengths (m)
  double friction = 0.6;
  Rgb color{150, 115, 80};

  /// @throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// Collision shape of a robot body; the box scene draws either as its bounding box.
enum class Shape : std::int32_t { kBox = 0, kCylinder = 1 };

/// A kinematic body posed from outside: an arm link, or the human's hand.
struct RobotBodySpec {
  Shape shape = Shape::kBox;
  /// Bounding box edges (m); a cylinder runs along its z axis with diameter size.x == size.y.
  Eigen::Vector3d size{0.1, 0.1, 0.1};
  BodyKind kind = BodyKind::kRobot;  ///< kRobot or kHand (the renderer draws them apart)
  /// Whether it pushes blocks. A body that is not solid still hides what lies behind it from
  /// ray casts and visibility queries (a hand passing in front of a camera).
  bool solid = true;
  double friction = 0.6;
  Rgb color{175, 40, 40};

  /// @throws std::invalid_argument naming the first field out of range.
  void validate() const;
};

/// One body resting on another: a supporting contact whose normal is within the configured
/// tilt of vertical, the upper body a block, the lower a block or a table.
struct Support {
  std::string upper;
  std::string lower;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< contact normal, pointing into upper
  double force = 0;  ///< normal force (N) as last solved (kept while both sleep)
};

/// The first body a ray meets; `hit` false (and the rest meaningless) if it meets none.
struct RayHit {
  bool hit = false;
  std::string id;
  Eigen::Vector3d p_World = Eigen::Vector3d::Zero();  ///< where the ray meets the surface
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();   ///< surface normal there
  double distance = 0;                                ///< from the ray's start (m)
};

/// Whether a camera sees a point.
enum class ViewStatus : std::int32_t {
  kVisible = 0,   ///< projects onto the image and nothing lies between
  kOutside = 1,   ///< behind the camera or projects off the image
  kOccluded = 2,  ///< on the image but another body lies between
};

/// The answer to a visibility query over N points.
struct Visibility {
  std::vector<ViewStatus> status;     ///< N statuses
  std::vector<double> uv;             ///< N x 2 pixel coordinates; NaN behind the camera
  std::vector<std::string> occluder;  ///< N ids: the first body in the way, "" if none
};

class Scene {
 public:
  /// @throws std::invalid_argument if `config` is invalid.
  explicit Scene(const SceneConfig& config = SceneConfig());
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  const SceneConfig& config() const;
  /// Simulated seconds stepped so far.
  double time() const;
  /// Length of one substep (s): 1 / substep_rate.
  double substep() const;

  /// Adds a static table.
  /// @throws cogbaxter::Error if a body named `id` exists.
  /// @throws std::invalid_argument for an empty id, a non-rigid pose or an invalid spec.
  void add_table(const std::string& id, const Eigen::Matrix4d& X_WorldTable,
                 const TableSpec& spec = TableSpec());

  /// Adds a dynamic block at rest. Overlaps are allowed: the next steps push bodies apart.
  /// @throws cogbaxter::Error if a body named `id` exists.
  /// @throws std::invalid_argument for an empty id, a non-rigid pose or an invalid spec.
  void add_block(const std::string& id, const Eigen::Matrix4d& X_WorldBlock,
                 const BlockSpec& spec = BlockSpec());

  /// Moves a block to a pose at rest (a hand placing it, or a revised belief), waking it and
  /// whatever touched it. A block held by a gripper is taken out of the gripper.
  /// @throws cogbaxter::Error if `id` is unknown or not a block.
  /// @throws std::invalid_argument for a non-rigid pose.
  void move_block(const std::string& id, const Eigen::Matrix4d& X_WorldBlock);

  /// Removes a table, a block or a robot body, waking whatever rested on it.
  /// @throws cogbaxter::Error if `id` is unknown or names a gripper part.
  void remove(const std::string& id);

  /// Adds a kinematic robot body at `X_WorldBody`, at rest.
  /// @throws cogbaxter::Error if a body named `id` exists.
  /// @throws std::invalid_argument for an empty id, a non-rigid pose or an invalid spec.
  void add_robot_body(const std::string& id, const Eigen::Matrix4d& X_WorldBody,
                      const RobotBodySpec& spec = RobotBodySpec());

  /// Sets the pose each robot body reaches at the end of the next step() call; it moves there
  /// at constant velocity over that call's substeps. With `teleport` it is put there at once,
  /// at rest. `X_WorldBody` holds one row-major 4x4 pose per id.
  /// @throws cogbaxter::Error if an id is unknown or not a robot body (nothing is changed).
  /// @throws std::invalid_argument if the counts differ or a pose is not rigid.
  void set_robot_body_poses(
      const std::vector<std::string>& ids,
      const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>>&
          X_WorldBody,
      bool teleport = false);

  /// Adds arm `arm`'s gripper with its tip frame at `X_WorldGripper`, open. Its palm and
  /// fingers are bodies named `<arm>_gripper_palm`, `<arm>_gripper_l_finger` and
  /// `<arm>_gripper_r_finger`.
  /// @throws cogbaxter::Error if the arm has a gripper or a part's id is taken.
  /// @throws std::invalid_argument for an empty arm name, a non-rigid pose, an invalid spec or
  ///   a mount stiffer than mass * (substep_rate / 4)^2 (Bullet cannot step it stably).
  void add_gripper(const std::string& arm, const Eigen::Matrix4d& X_WorldGripper,
                   const GripperSpec& spec = GripperSpec());

  /// Sets the tip pose the gripper reaches at the end of the next step() call (constant
  /// velocity over its substeps), or at once with `teleport`.
  /// @throws cogbaxter::Error if `arm` has no gripper.
  /// @throws std::invalid_argument for a non-rigid pose.
  void set_gripper_pose(const std::string& arm, const Eigen::Matrix4d& X_WorldGripper,
                        bool teleport = false);

  /// Commands the fingers to close (they stop when both press on the same block, which is
  /// then held) or to open (releasing what they hold). Takes effect over the next steps.
  /// @throws cogbaxter::Error if `arm` has no gripper.
  void command_gripper(const std::string& arm, bool close);

  /// The gripper's sensor reading after the last step.
  /// @throws cogbaxter::Error if `arm` has no gripper.
  GripperReading gripper(const std::string& arm) const;

  /// Advances the scene by `substeps` fixed substeps of 1/substep_rate s each.
  /// @throws std::invalid_argument if `substeps` is negative.
  void step(int substeps = 1);

  /// Whether a body named `id` exists.
  bool has(const std::string& id) const;
  /// Every body's id, in the scene's order (the order they were added).
  std::vector<std::string> ids() const;
  /// The blocks' ids, in the scene's order.
  std::vector<std::string> block_ids() const;
  /// The current pose of any body.
  /// @throws cogbaxter::Error if `id` is unknown.
  Eigen::Matrix4d pose(const std::string& id) const;
  /// Whether a block is awake (false once it has settled and fallen asleep, or fallen below
  /// the fall limit).
  /// @throws cogbaxter::Error if `id` is unknown or not a block.
  bool is_awake(const std::string& id) const;

  /// Every block resting on a block or a table, as of the last substep.
  std::vector<Support> supports() const;
  /// The ids of the bodies touching `id` (within the contact tolerance) at the last substep.
  /// @throws cogbaxter::Error if `id` is unknown.
  std::vector<std::string> touching(const std::string& id) const;

  /// The first body on the segment from `p_WorldFrom` to `p_WorldTo`, skipping `ignore`
  /// (naming any part of a gripper skips the whole gripper) and any body the segment starts
  /// inside.
  /// @throws cogbaxter::Error if an id in `ignore` is unknown.
  /// @throws std::invalid_argument if a point is not finite.
  RayHit ray_cast(const Eigen::Vector3d& p_WorldFrom, const Eigen::Vector3d& p_WorldTo,
                  const std::vector<std::string>& ignore = {}) const;

  /// Whether a camera at `X_WorldCamera` (OpenCV optical frame: z forward, x right, y down)
  /// sees each of the points `p_World` (N x 3): the point projects onto the image and the
  /// first body on the line of sight lies no nearer than the point (less the contact
  /// tolerance), bodies in `ignore` not counting. A point on a body's surface facing the
  /// camera is visible; to ask about a body's inside (its centre) pass its id in `ignore`.
  /// A camera inside a body (a link modelled around the camera's mount) sees out through it.
  /// @throws cogbaxter::Error if an id in `ignore` is unknown.
  /// @throws std::invalid_argument for a non-rigid pose or invalid intrinsics.
  Visibility visibility(
      const Eigen::Matrix4d& X_WorldCamera, const CameraIntrinsics& intrinsics,
      const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& p_World,
      const std::vector<std::string>& ignore = {}) const;

  /// Every body's pose and shape as boxes, for the renderer.
  BoxScene snapshot() const;

  /// The scene's mutable state as a value (defined in state.cc; see state.h).
  SceneState save_state() const;
  /// Puts the scene back into `state`: blocks it lacks are added, blocks it does not hold are
  /// removed, and every block, robot body and gripper takes its saved pose, velocities,
  /// sleeping state, travel and grip. Contact caches of dynamic bodies are dropped.
  /// @throws cogbaxter::Error if the scene lacks a robot body or gripper of the state, or has
  ///   one the state lacks (nothing is changed).
  void restore_state(const SceneState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cogbaxter::spatial
