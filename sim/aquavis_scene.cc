// aquavis-scene: writes a built-in scene as an aquavis.v1.PlanRequest in protobuf's JSON mapping,
// ready for `aquavis plan --request FILE`.
//   aquavis-scene pillars|open_water|shipwreck|clutter[:SEED]|narrow_passage [--out FILE]
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "aquavis/planner/builtin_scenes.h"
#include "convert.h"

int main(int argc, char** argv) {
  std::string name, out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (name.empty() && a.rfind("--", 0) != 0) {
      name = a;
    } else {
      std::fprintf(stderr, "aquavis-scene: %s: unexpected argument\n", a.c_str());
      return 2;
    }
  }
  const auto scene = aquavis::MakeBuiltinScene(name);
  if (!scene) {
    std::fprintf(stderr,
                 "aquavis-scene: unknown scene '%s' (pillars, open_water, shipwreck, "
                 "clutter[:SEED], narrow_passage)\n",
                 name.c_str());
    return 2;
  }
  std::string json;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  if (!google::protobuf::util::MessageToJsonString(aquavis::service::ToPlanRequest(*scene), &json,
                                                   o)
           .ok()) {
    return 1;
  }
  if (out.empty()) {
    std::fputs(json.c_str(), stdout);
    return 0;
  }
  std::ofstream f(out);
  f << json;
  if (!f) {
    std::fprintf(stderr, "aquavis-scene: --out %s: cannot write\n", out.c_str());
    return 2;
  }
  return 0;
}
