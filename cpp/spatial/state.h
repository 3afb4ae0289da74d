#pragma once
// A copy of a Scene's mutable state as a value, so that a scene can be put back exactly where
// it was: the Spatial node keeps each belief as a SceneState and runs its predictions on a
// scratch scene restored from one.
//
// What a state holds: the simulated time; every table (static: its id, size and pose, so that
// tables added or removed since are put back); every block (its specification, pose, velocities,
// sleeping state); every robot body's pose and the pose it is moving to; every gripper's
// commanded poses, the pose and velocities of its body on the mount, the fingers' travel and
// command, the block it holds (the grip constraint is made again on restore) and its last
// effort.
//
// What it does not hold: Bullet's contact caches (the warm-starting impulses of touching
// pairs). Restoring drops the caches of every dynamic body, so stepping after a restore does
// not depend on impulses cached by what the scene did before. Bullet still orders contact pairs
// by its own history, so two scenes restored from one state agree to rounding, not to the bit
// (a chaotic motion, a tower struck, may then diverge by millimetres). supports() answers only
// for pairs that have touched since the restore (Bullet does not re-examine two sleeping bodies).

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace cogbaxter::spatial {

class SceneState {
 public:
  /// An empty state (no blocks, time 0); restoring it into a scene with robot bodies or
  /// grippers fails.
  SceneState();

  /// Simulated time when the state was saved (s).
  double time() const;
  /// The ids of the blocks it holds, in the scene's order.
  std::vector<std::string> block_ids() const;
  /// The number of blocks it holds.
  std::size_t block_count() const;

  struct Data;  // defined in state.cc; immutable once made

 private:
  friend class Scene;
  explicit SceneState(std::shared_ptr<const Data> data);
  std::shared_ptr<const Data> data_;  // shared: copying a state copies a pointer
};

}  // namespace cogbaxter::spatial
