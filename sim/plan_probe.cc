// Development probe: plans the named built-in scenes in AquaVis and AquaNav mode and prints each
// outcome and attempt. Flags and the environment overrides: `plan_probe --help`.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "aquavis/planner/planner.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/scenes/builtin_scenes.h"

int main(int argc, char** argv) {
  bool lbfgs = false, penalty = false, gn = false;
  int gn_its = 0;
  std::vector<std::string> scenes;
  aquavis::program::FlagTable t("plan_probe",
                                "Development probe: plan built-in scenes in AquaVis and AquaNav "
                                "mode; print each outcome and attempt.");
  t.Rest("SCENE", &scenes, "built-in scenes to plan");
  t.Switch("--lbfgs", &lbfgs, "limited-memory Hessian");
  t.Switch("--gn", &gn, "Gauss-Newton Hessian");
  t.Switch("--penalty", &penalty, "collision as a penalty, not a constraint");
  t.Int("--gn-its", &gn_its, 0, 100000, "N", "Gauss-Newton iterations before L-BFGS");
  t.Section("Environment",
            "AQV_BETA (collision_temperature), AQV_STALL (stall.iterations), AQV_MAXIT\n"
            "(max_iterations), AQV_ISTALL / AQV_IRATIO (infeasible stall): option overrides.");
  t.ExitCode(0, "every scene was planned");
  t.ParseOrExit(argc, argv);
  for (const std::string& name : scenes) {
    const auto s = aquavis::MakeBuiltinScene(name);
    if (!s) t.Fail("SCENE: unknown scene '" + name + "'");
    for (bool nav : {false, true}) {
      aquavis::PlanRequest r;
      r.start = s->start;
      r.goal = s->goal;
      r.scene = s->scene;
      r.aquanav_mode = nav;
      if (lbfgs) r.optimizer.hessian = aquavis::HessianMode::kLimitedMemory;
      if (gn) r.optimizer.hessian = aquavis::HessianMode::kGaussNewton;
      if (const char* e = std::getenv("AQV_BETA")) r.optimizer.collision_temperature = std::atof(e);
      if (const char* e = std::getenv("AQV_STALL")) r.optimizer.stall.iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_MAXIT")) r.optimizer.max_iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_ISTALL"))
        r.optimizer.stall.infeasible_iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_IRATIO"))
        r.optimizer.stall.infeasible_ratio = std::atof(e);
      if (gn_its > 0) r.optimizer.gauss_newton_iterations = gn_its;
      if (penalty) r.optimizer.collision = aquavis::CollisionForm::kPenalty;
      const aquavis::PlanResult p = aquavis::Planner::Plan(r);
      double max_roll = 0;
      for (const auto& w : p.waypoints) max_roll = std::max(max_roll, std::abs(w.roll));
      std::printf(
          "%-16s %-8s %-22s init=%-12s M=%.3f len=%.2f clr=%.3f roll=%.0f it=%d t=%.0fms "
          "(opt %.0f eval %.0f ws %.0f) obj=%zu %s\n",
          name.c_str(), nav ? "aquanav" : "aquavis", aquavis::ToString(p.outcome),
          p.initialization.c_str(), p.metrics.m, p.metrics.path_length,
          p.metrics.min_segment_clearance, max_roll * 57.3, p.iterations, p.timings.total * 1e3,
          p.timings.optimization * 1e3, p.timings.evaluation * 1e3, p.timings.warm_start * 1e3,
          p.objectives.size(), p.reason.c_str());
      for (const auto& at : p.attempts) {
        std::printf("    %-12s %-16s it=%d safe=%d clr=%.3f cost=%.3f\n", at.initialization.c_str(),
                    aquavis::ToString(at.solve), at.iterations, at.safe, at.min_clearance, at.cost);
      }
    }
  }
}
