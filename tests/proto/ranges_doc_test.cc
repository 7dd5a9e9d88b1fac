// docs/architecture.md's "Request field ranges" table, checked against the code: every row's
// field set (by protobuf reflection, on a request that is otherwise valid) to the value the row
// gives is refused by convert::FromProto with exactly "field: error". A range changed in the code
// and not in the table, or a row whose field no longer exists, fails here.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aquavis/convert/convert.h"

namespace aquavis::convert {
namespace {

struct Row {
  std::string field, value, error;
};

// The rows of the table under "### Request field ranges": | `field` | value | error |.
std::vector<Row> TableRows(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### ", 0) == 0) inside = line == "### Request field ranges";
    if (!inside || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) {
      const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    }
    if (cells.size() < 3) continue;
    rows.push_back({cells[0].substr(1, cells[0].size() - 2), cells[1], cells[2]});
  }
  return rows;
}

// Sets the scalar at `path` ("options.states") of `msg` from `value`; false if there is none.
bool SetByPath(google::protobuf::Message* msg, const std::string& path, const std::string& value) {
  using google::protobuf::FieldDescriptor;
  std::stringstream ss(path);
  std::vector<std::string> parts;
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const FieldDescriptor* f = msg->GetDescriptor()->FindFieldByName(parts[i]);
    if (f == nullptr || f->is_repeated()) return false;
    const google::protobuf::Reflection* r = msg->GetReflection();
    if (i + 1 < parts.size()) {
      if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return false;
      msg = r->MutableMessage(msg, f);
      continue;
    }
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_INT32:
        r->SetInt32(msg, f, std::stoi(value));
        return true;
      case FieldDescriptor::CPPTYPE_UINT32:
        r->SetUInt32(msg, f, static_cast<std::uint32_t>(std::stoul(value)));
        return true;
      case FieldDescriptor::CPPTYPE_DOUBLE:
        r->SetDouble(msg, f, std::stod(value));
        return true;
      default:
        return false;
    }
  }
  return false;
}

TEST(RangesDocTest, EveryDocumentedRangeIsTheCodes) {
  const std::vector<Row> rows = TableRows(AQUAVIS_ARCHITECTURE_MD);
  ASSERT_GE(rows.size(), 20u) << "the table was not found in " << AQUAVIS_ARCHITECTURE_MD;
  Scene scene;  // an obstacle cloud, so that voxel_size and the interpretation are checked
  for (int i = 0; i < 50; ++i) scene.obstacle_cloud.emplace_back(0.1f * float(i), 3.0f, 0.0f);
  const v1::PlanRequest base = ToPlanRequest(Pose(), Eigen::Vector3d(5, 0, 0), scene);
  ASSERT_TRUE(FromProto(base, Limits()).ok());
  for (const Row& row : rows) {
    SCOPED_TRACE(row.field + " = " + row.value);
    v1::PlanRequest req = base;
    ASSERT_TRUE(SetByPath(&req, row.field, row.value)) << "no such scalar field in PlanRequest";
    EXPECT_EQ(FromProto(req, Limits()).status().message(), row.field + ": " + row.error);
  }
}

}  // namespace
}  // namespace aquavis::convert
