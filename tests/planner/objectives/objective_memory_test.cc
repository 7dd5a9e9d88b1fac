#include "aquavis/planner/objective_memory.h"

#include <gtest/gtest.h>

namespace aquavis {
namespace {

using V = Eigen::Vector3d;

ObjectiveMemory Memory(std::size_t capacity, double radius = 0.5) {
  return ObjectiveMemory(ObjectiveMemoryOptions{capacity, radius});
}

TEST(ObjectiveMemoryTest, AddsWhileThereIsRoom) {
  ObjectiveMemory m = Memory(3);
  auto r = m.Update({V(0, 0, 0), V(2, 0, 0), V(4, 0, 0)});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->added, 3);
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m.stored()[0].stamp, 1u);
  EXPECT_EQ(m.stored()[2].stamp, 3u);
}

TEST(ObjectiveMemoryTest, NearbyCentroidReplacesTheClosestAndBecomesNewest) {
  ObjectiveMemory m = Memory(5);
  ASSERT_TRUE(m.Update({V(0, 0, 0), V(0.6, 0, 0)}).ok());
  // (0.35,0,0) is within 0.5 of both; the closer is (0.6,0,0) at 0.25.
  auto r = m.Update({V(0.35, 0, 0)});
  EXPECT_EQ(r->merged, 1);
  EXPECT_EQ(r->added, 0);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.stored()[0].position, V(0, 0, 0));
  EXPECT_EQ(m.stored()[1].position, V(0.35, 0, 0));  // centre updated
  EXPECT_EQ(m.stored()[1].stamp, 3u);                // and stamped newest
}

TEST(ObjectiveMemoryTest, MergeRadiusIsInclusiveAndTiesGoToLowestIndex) {
  ObjectiveMemory m = Memory(5, 0.5);
  ASSERT_TRUE(m.Update({V(-0.5, 0, 0), V(0.5, 0, 0)}).ok());
  EXPECT_EQ(m.Update({V(0, 0, 0)})->merged, 1);  // both exactly at the radius
  EXPECT_EQ(m.stored()[0].position, V(0, 0, 0));
  EXPECT_EQ(m.stored()[1].position, V(0.5, 0, 0));
  EXPECT_EQ(m.Update({V(1.0001, 0, 0)})->added, 1);  // just outside of (0.5,0,0)
}

TEST(ObjectiveMemoryTest, FullMemoryReplacesTheOldest) {
  ObjectiveMemory m = Memory(3);
  ASSERT_TRUE(m.Update({V(0, 0, 0), V(2, 0, 0), V(4, 0, 0)}).ok());
  // Refresh (0,0,0): now (2,0,0) is the oldest.
  ASSERT_EQ(m.Update({V(0.1, 0, 0)})->merged, 1);
  auto r = m.Update({V(10, 0, 0)});
  EXPECT_EQ(r->replaced, 1);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m.stored()[0].position, V(0.1, 0, 0));
  EXPECT_EQ(m.stored()[1].position, V(10, 0, 0));
  EXPECT_EQ(m.stored()[2].position, V(4, 0, 0));
  // Next eviction takes (4,0,0), then (0.1,0,0).
  ASSERT_EQ(m.Update({V(20, 0, 0), V(30, 0, 0)})->replaced, 2);
  EXPECT_EQ(m.stored()[2].position, V(20, 0, 0));
  EXPECT_EQ(m.stored()[0].position, V(30, 0, 0));
}

TEST(ObjectiveMemoryTest, CentroidsOfOneBatchCanMergeIntoEachOther) {
  ObjectiveMemory m = Memory(15);
  auto r = m.Update({V(0, 0, 0), V(0.2, 0, 0)});
  EXPECT_EQ(r->added, 1);
  EXPECT_EQ(r->merged, 1);
  EXPECT_EQ(m.stored()[0].position, V(0.2, 0, 0));
}

TEST(ObjectiveMemoryTest, RoundTripsThroughPlainDataAndStaysDeterministic) {
  ObjectiveMemory a = Memory(4);
  ASSERT_TRUE(a.Update({V(0, 0, 0), V(3, 0, 0), V(6, 0, 0), V(9, 0, 0)}).ok());
  auto b = ObjectiveMemory::FromStored(a.stored(), a.options());
  ASSERT_TRUE(b.ok());
  const std::vector<V> next = {V(12, 0, 0), V(3.2, 0, 0), V(15, 0, 0)};
  ASSERT_TRUE(a.Update(next).ok());
  ASSERT_TRUE(b->Update(next).ok());
  ASSERT_EQ(a.size(), b->size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.stored()[i].position, b->stored()[i].position);
    EXPECT_EQ(a.stored()[i].stamp, b->stored()[i].stamp);
  }
}

TEST(ObjectiveMemoryTest, BadStoredDataIsRejectedWithTheField) {
  const ObjectiveMemoryOptions opt{2, 0.5};
  EXPECT_EQ(ObjectiveMemory::FromStored(
                {{V(0, 0, 0), 1, {}, {}}, {V(1, 0, 0), 2, {}, {}}, {V(2, 0, 0), 3, {}, {}}}, opt)
                .status()
                .message(),
            "objective_memory: holds 3 objectives, more than capacity 2");
  EXPECT_EQ(ObjectiveMemory::FromStored({{V(0, 0, 0), 4, {}, {}}, {V(1, 0, 0), 4, {}, {}}}, opt)
                .status()
                .message(),
            "objective_memory[1].stamp: duplicate stamp 4");
  EXPECT_EQ(
      ObjectiveMemory::FromStored({{V(0, std::nan(""), 0), 1, {}, {}}}, opt).status().message(),
      "objective_memory[0].position: coordinates must be finite");
  EXPECT_EQ(ObjectiveMemory::FromStored({}, {0, 0.5}).status().message(),
            "memory_options.capacity: must be >= 1, got 0");
  EXPECT_EQ(ObjectiveMemory::FromStored({}, {3, -1}).status().message(),
            "memory_options.merge_radius: must be finite and >= 0, got -1");
  ObjectiveMemory m = Memory(3);
  EXPECT_EQ(m.Update({V(0, 0, 0), V(INFINITY, 0, 0)}).status().message(),
            "centroids[1]: coordinates must be finite");
  EXPECT_EQ(m.size(), 0u);  // nothing applied from a rejected batch
}

TEST(ObjectiveMemoryTest, NormalsAreStoredReplacedAndChecked) {
  ObjectiveMemory m = Memory(3);
  ObjectivePoints o{V(0, 0, 0), {V(0.1, 0, 0)}, {V(0, 0, 1)}};
  ASSERT_TRUE(m.Update(std::vector<ObjectivePoints>{o}).ok());
  EXPECT_EQ(m.stored()[0].normals, std::vector<V>{V(0, 0, 1)});
  EXPECT_EQ(m.Objectives()[0].normals, std::vector<V>{V(0, 0, 1)});
  // Merged (within the radius): the new cluster's points and normals replace the old.
  o.centre = V(0.1, 0, 0);
  o.normals = {V(1, 0, 0)};
  ASSERT_TRUE(m.Update(std::vector<ObjectivePoints>{o}).ok());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.stored()[0].normals, std::vector<V>{V(1, 0, 0)});
  o.normals = {V(0, 0, 3)};
  EXPECT_EQ(m.Update(std::vector<ObjectivePoints>{o}).status().message(),
            "centroids[0].normals[0]: must be a unit vector or zero (no normal), got length 3");
  EXPECT_EQ(ObjectiveMemory::FromStored({{V(0, 0, 0), 1, {V(0, 0, 0)}, {V(0, 0, 1), V(0, 1, 0)}}},
                                        {3, 0.5})
                .status()
                .message(),
            "objective_memory[0].normals: has 2 normals for 1 points (empty or one each)");
}

TEST(ObjectiveMemoryTest, RestoredStampsContinueAfterTheLargest) {
  auto m =
      ObjectiveMemory::FromStored({{V(0, 0, 0), 7, {}, {}}, {V(5, 0, 0), 3, {}, {}}}, {3, 0.5});
  ASSERT_TRUE(m->Update({V(9, 0, 0)}).ok());
  EXPECT_EQ(m->stored()[2].stamp, 8u);
  ASSERT_TRUE(m->Update({V(20, 0, 0)}).ok());  // full: evicts stamp 3
  EXPECT_EQ(m->stored()[1].position, V(20, 0, 0));
}

}  // namespace
}  // namespace aquavis
