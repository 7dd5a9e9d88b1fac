// Links the installed AquaVis::planner and runs a tiny end-to-end check; exit code says if it held.
#include <cstdio>

#include "aquavis/planner/collision_world.h"
#include "aquavis/planner/objective_extractor.h"
#include "aquavis/planner/robot_model.h"
#include "aquavis/planner/trajectory_evaluator.h"
#include "aquavis/planner/warm_starts.h"
#include "aquavis/scenes/builtin_scenes.h"

int main() {
  const aquavis::BuiltinScene s = aquavis::PillarsScene();
  auto world = aquavis::CollisionWorld::Create(s.scene);
  if (!world.ok()) return 1;
  aquavis::ObjectiveMemory memory;
  if (!aquavis::ExtractObjectives(s.scene.feature_cloud, {}, &memory).ok()) return 2;
  aquavis::TrajectoryEvaluator e(aquavis::RobotModel::Aqua2(), *world);
  auto m = e.Evaluate(aquavis::StraightLine(s.start, s.goal, 20), memory.Positions());
  if (!m.ok() || !m->collision_free || memory.size() != 3) return 3;
  std::printf("consumer: %zu objectives, straight-line M = %.3f\n", memory.size(), m->m);
  return 0;
}
