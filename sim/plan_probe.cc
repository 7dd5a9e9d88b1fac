// Development probe: plans the named built-in scenes in AquaVis and AquaNav mode and prints each
// outcome and attempt. Flags: --lbfgs, --gn (Hessian mode), --penalty, --gn-its=N. Option
// overrides for sweeps (environment): AQV_BETA (collision_temperature), AQV_STALL
// (stall_iterations), AQV_MAXIT (max_iterations), AQV_ISTALL / AQV_IRATIO (infeasible stall).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "aquavis/planner/builtin_scenes.h"
#include "aquavis/planner/planner.h"

int main(int argc, char** argv) {
  bool lbfgs = false, penalty = false, gn = false;
  int gn_its = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::string(argv[a]) == "--gn") {
      gn = true;
      continue;
    }
    if (std::string(argv[a]).rfind("--gn-its=", 0) == 0) {
      gn_its = std::atoi(argv[a] + 9);
      continue;
    }
    if (std::string(argv[a]) == "--lbfgs") {
      lbfgs = true;
      continue;
    }
    if (std::string(argv[a]) == "--penalty") {
      penalty = true;
      continue;
    }
    const auto s = aquavis::MakeBuiltinScene(argv[a]);
    if (!s) return 2;
    for (bool nav : {false, true}) {
      aquavis::PlanRequest r;
      r.start = s->start;
      r.goal = s->goal;
      r.scene = s->scene;
      r.aquanav_mode = nav;
      if (lbfgs) r.optimizer.hessian = aquavis::HessianMode::kLimitedMemory;
      if (gn) r.optimizer.hessian = aquavis::HessianMode::kGaussNewton;
      if (const char* e = std::getenv("AQV_BETA")) r.optimizer.collision_temperature = std::atof(e);
      if (const char* e = std::getenv("AQV_STALL")) r.optimizer.stall_iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_MAXIT")) r.optimizer.max_iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_ISTALL"))
        r.optimizer.infeasible_stall_iterations = std::atoi(e);
      if (const char* e = std::getenv("AQV_IRATIO"))
        r.optimizer.infeasible_stall_ratio = std::atof(e);
      if (gn_its > 0) r.optimizer.gauss_newton_iterations = gn_its;
      if (penalty) r.optimizer.collision = aquavis::CollisionForm::kPenalty;
      const aquavis::PlanResult p = aquavis::Planner::Plan(r);
      double max_roll = 0;
      for (const auto& w : p.waypoints) max_roll = std::max(max_roll, std::abs(w.roll));
      std::printf(
          "%-16s %-8s %-22s init=%-12s M=%.3f len=%.2f clr=%.3f roll=%.0f it=%d t=%.0fms "
          "(opt %.0f eval %.0f ws %.0f) obj=%zu %s\n",
          argv[a], nav ? "aquanav" : "aquavis", aquavis::ToString(p.outcome),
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
