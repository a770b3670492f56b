// BuildJobs' records (jobs/<id>.job): Start, on the caller's thread, and Run, on a pool
// thread, both write a job's record, through the same temporary file name. Builds that
// fail at once make the two writes overlap; every record must still end as the job
// ended, with no temporary left, and a restart must report that end, not "interrupted".
#include "build_jobs.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "collection_registry.h"
#include "collection_store.h"
#include "server_options.h"

namespace cmaps::server {
namespace {

namespace fs = std::filesystem;

fs::path TestDir() {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("build_jobs_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Waits (at most 60 s in all) for every job to end.
bool AllFinished(const std::vector<std::shared_ptr<BuildJob>>& jobs) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (const auto& job : jobs) {
    while (!job->finished()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  return true;
}

TEST(BuildJobsTest, RecordsEndAsTheJobsEndedWhenWritesOverlap) {
  ServerOptions options;
  options.data_dir = TestDir();
  options.limits.max_concurrent_builds = 4;
  options.limits.max_queued_builds = 4;
  const CollectionStore store(options.data_dir);
  ASSERT_TRUE(store.Prepare().ok());
  CollectionRegistry registry;

  constexpr int kRounds = 25;
  std::vector<std::string> ids;
  {
    BuildJobs jobs(store, registry, options);
    for (int round = 0; round < kRounds; ++round) {
      std::vector<std::shared_ptr<BuildJob>> started;
      for (int k = 0; k < options.limits.max_queued_builds; ++k) {
        BuildRequest request;
        // StrCat, not "c" + std::to_string(k): GCC 12 -O3 reports a false -Wrestrict
        // there.
        request.collection = absl::StrCat("c", k);  // no meshes: fails at once
        absl::StatusOr<std::shared_ptr<BuildJob>> job = jobs.Start(std::move(request));
        ASSERT_TRUE(job.ok()) << job.status();
        started.push_back(*job);
        ids.push_back((*job)->id());
      }
      ASSERT_TRUE(AllFinished(started));
      for (const auto& job : started) ASSERT_EQ(job->state(), v1::JOB_STATE_FAILED);
    }
  }  // joined: every write is done

  for (const fs::directory_entry& entry : fs::directory_iterator(store.jobs_dir())) {
    EXPECT_EQ(entry.path().extension(), ".job") << "left behind: " << entry.path();
  }
  BuildJobs restarted(store, registry, options);
  ASSERT_TRUE(restarted.RecoverRecords().ok());
  for (const std::string& id : ids) {
    absl::StatusOr<std::shared_ptr<BuildJob>> job = restarted.Find(id);
    ASSERT_TRUE(job.ok()) << id << ": " << job.status();
    const v1::BuildEvent event = (*job)->Event(0, nullptr);
    EXPECT_EQ(event.state(), v1::JOB_STATE_FAILED) << id;
    EXPECT_NE(event.error().code(), static_cast<int>(absl::StatusCode::kAborted))
        << id << " was recorded as interrupted: " << event.error().message();
  }
}

}  // namespace
}  // namespace cmaps::server
