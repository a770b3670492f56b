// SharedCache: loads once while a value is held or within capacity, drops a value when
// its last expected use is released, and beyond capacity drops the least recently used
// value that no caller holds (and loads it again when asked).
#include "pipeline/internal/shared_cache.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace cmaps::pipeline_internal {
namespace {

struct Counted {
  std::vector<int> loaded;  // keys in load order
  SharedCache<int>::Load Loader() {
    return [this](int key) -> absl::StatusOr<int> {
      if (key < 0) return absl::NotFoundError("no such key");
      loaded.push_back(key);
      return key * 10;
    };
  }
};

TEST(SharedCacheTest, LoadsOnceWithinCapacityAndDropsAfterTheLastUse) {
  Counted c;
  SharedCache<int> cache(c.Loader(), 4);
  cache.Expect(1);
  cache.Expect(1);
  EXPECT_EQ(**cache.Get(1), 10);
  EXPECT_EQ(**cache.Get(1), 10);
  EXPECT_EQ(cache.loads(), 1);
  cache.Release(1);
  EXPECT_EQ(**cache.Get(1), 10);  // one use left: still cached
  EXPECT_EQ(cache.loads(), 1);
  cache.Release(1);
  EXPECT_EQ(**cache.Get(1), 10);  // no use left: dropped, loaded again
  EXPECT_EQ(cache.loads(), 2);
}

TEST(SharedCacheTest, BeyondCapacityDropsTheLeastRecentlyUsedFreeValue) {
  Counted c;
  SharedCache<int> cache(c.Loader(), 2);
  for (int key : {1, 2, 3}) cache.Expect(key);
  {
    const std::shared_ptr<const int> held = *cache.Get(1);
    ASSERT_TRUE(cache.Get(2).ok());
    ASSERT_TRUE(cache.Get(3).ok());  // over capacity: 1 is held, so 2 goes
    EXPECT_EQ(*held, 10);
    ASSERT_TRUE(cache.Get(1).ok());
    ASSERT_TRUE(cache.Get(3).ok());
    EXPECT_EQ(cache.loads(), 3);
    ASSERT_TRUE(cache.Get(2).ok());  // 2 again; 1 is still held, so 3 goes
    EXPECT_EQ(cache.loads(), 4);
  }
  ASSERT_TRUE(cache.Get(2).ok());
  EXPECT_EQ(cache.loads(), 4);
  ASSERT_TRUE(cache.Get(3).ok());  // loaded again; 1 (used before 2) goes
  ASSERT_TRUE(cache.Get(2).ok());
  EXPECT_EQ(cache.loads(), 5);
  ASSERT_TRUE(cache.Get(1).ok());
  EXPECT_EQ(c.loaded, (std::vector<int>{1, 2, 3, 2, 3, 1}));
}

TEST(SharedCacheTest, KeepsEveryHeldValueEvenOverCapacity) {
  Counted c;
  SharedCache<int> cache(c.Loader(), 1);
  std::vector<std::shared_ptr<const int>> held;
  for (int key = 0; key < 5; ++key) held.push_back(*cache.Get(key));
  for (int key = 0; key < 5; ++key) EXPECT_EQ(*held[key], key * 10);
  for (int key = 0; key < 5; ++key) ASSERT_TRUE(cache.Get(key).ok());
  EXPECT_EQ(cache.loads(), 5);  // all held, none dropped
}

TEST(SharedCacheTest, ALoadErrorIsReturnedAndNotCached) {
  Counted c;
  SharedCache<int> cache(c.Loader(), 2);
  EXPECT_EQ(cache.Get(-1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(cache.Get(-1).status().code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(cache.loads(), 2);
}

}  // namespace
}  // namespace cmaps::pipeline_internal
