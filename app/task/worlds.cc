// Worlds from scenes: the Bullet arm world for a robot scene, the point
// world for the point scene.

#include "app/task/worlds.h"

#include "app/task/data_dir.h"
#include "app/task/io.h"
#include "app/task/scene_file.h"
#include "base/printable.h"

namespace agrl::task {

std::unique_ptr<sim::World> MakeWorld(const std::string& env, int horizon) {
  sim::SceneSpec scene = env == "point"
                             ? sim::PaperScene(sim::RobotSpec::Type::kPoint)
                             : sim::PaperScene(sim::RobotSpec::Type::kUrdf,
                                               DataPath("robots/baxter_arm/baxter_arm.urdf"));
  scene.horizon = horizon;
  return WorldOf(scene);
}

std::unique_ptr<sim::World> WorldOf(const sim::SceneSpec& scene) {
  try {
    return sim::MakeWorld(scene);
  } catch (const sim::ModelError& e) {
    throw InputError(e);
  } catch (const sim::SceneError& e) {
    throw InputError(e.what());
  }
}

}  // namespace agrl::task
