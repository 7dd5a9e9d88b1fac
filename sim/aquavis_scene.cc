// aquavis-scene: writes a built-in scene as an aquavis.v1.PlanRequest in protobuf's JSON mapping,
// ready for `aquavis plan --request FILE`.
//   aquavis-scene NAME [--out FILE]      (`aquavis-scene --help` lists the names)
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "aquavis/convert/convert.h"
#include "aquavis/program/flag_table.h"
#include "aquavis/scenes/builtin_scenes.h"

int main(int argc, char** argv) {
  std::string name, out;
  std::string names;
  for (const std::string& n : aquavis::BuiltinSceneNames())
    names += (names.empty() ? "" : ", ") + n;
  aquavis::program::FlagTable t("aquavis-scene",
                                "Write a built-in scene as an aquavis.v1.PlanRequest in protobuf's "
                                "JSON mapping, ready for aquavis plan --request FILE.");
  t.Positional("NAME", &name, "the scene: " + names);
  t.String("--out", &out, "FILE", "write the request here, not to stdout");
  t.ExitCode(0, "the request was written");
  t.ExitCode(1, "the request could not be encoded");
  t.Section("Examples", "aquavis-scene pillars --out pillars.json\naquavis-scene clutter:7");
  t.ParseOrExit(argc, argv);
  const auto scene = aquavis::MakeBuiltinScene(name);
  if (!scene) t.Fail("NAME: unknown scene '" + name + "' (" + names + ")");
  std::string json;
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  if (!google::protobuf::util::MessageToJsonString(aquavis::convert::ToPlanRequest(*scene), &json,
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
  if (!f) t.Fail("--out " + out + ": cannot write");
  return 0;
}
