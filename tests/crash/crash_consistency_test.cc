// Crash consistency of cmaps' outputs: `cmaps build` and `cmaps export` are killed with
// SIGKILL at many moments (random ones over the whole run, and moments while their
// temporary file is being written), and after each kill the output path must hold
// either the previous complete file or the complete new one, byte for byte, never a
// part of either; a rerun after the kills must succeed and leave no FILE.tmp-<pid> of
// the killed runs (base/atomic_file removes the stale temporaries of a path it writes).
//
// cmaps-server is killed the same way at random moments of builds over RPC; after each
// restart the previous version is still served with the same maps, every stored
// version loads, the interrupted job is reported failed, and after the next successful
// build no temporary is left under --data-dir.
//
// CMAPS_CRASH_KILLS=N (default 24) is the number of kills over the three commands, a
// third each (build and export: a third of theirs while the file is written, at least
// 4). CMAPS_CRASH_KILLS=100 is the run of issue 12 (docs/SNAPSHOT.md gives its time).
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/tiny_collection.h"
#include "cmaps/pipeline/build_pipeline.h"
#include "cmaps/pipeline/snapshot_conversion.h"
#include "cmaps/store/snapshot_file.h"
#include "server/server_child.h"
#include "server/server_fixture.h"
#include "server/test_collection.h"
#include "testing/sanitizers.h"

extern char** environ;

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Starts `cmaps args...` with its output discarded; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings = {CMAPS_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_strings) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Exit status, or -signal when killed.
int Wait(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int RunCmaps(const std::vector<std::string>& args) { return Wait(Spawn(args)); }

bool HasTemporaryOf(const fs::path& path, pid_t pid) {
  return fs::exists(path.string() + ".tmp-" + std::to_string(pid));
}

// The temporary files writers left in `dir` and below (FILE.tmp-<pid>).
std::vector<std::string> StrayTemporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp-") != std::string::npos) {
      found.push_back(entry.path().string());
    }
  }
  return found;
}

struct KillReport {
  int kills = 0;         // runs killed before they finished
  int during_write = 0;  // of which while their temporary file existed
  int old_file = 0;      // outcomes: the path held the previous file
  int new_file = 0;      //           the complete new one
};

// Runs `args` (which write `out`) `random_kills` times killed at a random moment in
// [0, 1.2 x the duration of a full run], and `write_kills` times killed 0-2 ms after
// its temporary file appears; after each, `out` must be `old_bytes` or `new_bytes`.
KillReport KillRepeatedly(const std::vector<std::string>& args, const fs::path& out,
                          const std::string& old_bytes, const std::string& new_bytes,
                          double full_run_seconds, int random_kills, int write_kills,
                          uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * full_run_seconds);
  std::uniform_int_distribution<int> after_temp_us(0, 2000);
  KillReport report;
  for (int k = 0; k < random_kills + write_kills; ++k) {
    {
      std::ofstream reset(out, std::ios::binary | std::ios::trunc);
      reset << old_bytes;
    }
    const pid_t pid = Spawn(args);
    bool saw_temporary = false;
    if (k < random_kills) {
      std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
      saw_temporary = HasTemporaryOf(out, pid);
    } else {
      // Poll for the temporary file (bounded: 3 full runs), then kill soon after.
      const auto deadline =
          Clock::now() + std::chrono::duration<double>(3 * full_run_seconds + 1);
      while (!(saw_temporary = HasTemporaryOf(out, pid)) && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
      std::this_thread::sleep_for(std::chrono::microseconds(after_temp_us(rng)));
    }
    ::kill(pid, SIGKILL);
    const int status = Wait(pid);
    if (status == -SIGKILL) {
      ++report.kills;
      if (saw_temporary) ++report.during_write;
    } else {
      EXPECT_EQ(status, 0) << "kill " << k << ": the run failed on its own";
    }
    const std::string bytes = ReadBytes(out);
    if (bytes == old_bytes) {
      ++report.old_file;
    } else if (bytes == new_bytes) {
      ++report.new_file;
    } else {
      ADD_FAILURE() << "kill " << k << " left " << bytes.size() << " bytes at " << out
                    << ", neither the old file (" << old_bytes.size()
                    << ") nor the new one (" << new_bytes.size() << ")";
    }
  }
  return report;
}

// The kills of one of the three commands: a third of CMAPS_CRASH_KILLS (default 24).
int KillsPerCommand() {
  const char* value = std::getenv("CMAPS_CRASH_KILLS");
  const int total = value != nullptr ? std::max(3, std::atoi(value)) : 24;
  return (total + 2) / 3;
}
// Of those, the kills aimed at the moment the file is written (at least 4).
int WriteKills() { return std::max(4, KillsPerCommand() / 3); }
int RandomKills() { return std::max(1, KillsPerCommand() - WriteKills()); }

class CrashConsistencyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("crash_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_ / "shapes");
    testing_client::MakeTinyCollection(*root_ / "shapes", *root_ / "maps.csv");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::vector<std::string> BuildArgs(int samples, const fs::path& out) {
    return {"build",          "--quiet",
            "--samples",      std::to_string(samples),
            "--shapes",       (*root_ / "shapes").string(),
            "--initial-maps", (*root_ / "maps.csv").string(),
            "--out",          out.string()};
  }
  // A complete run into `out`: its bytes and duration.
  static std::pair<std::string, double> CompleteRun(const std::vector<std::string>& args,
                                                    const fs::path& out) {
    const auto start = Clock::now();
    EXPECT_EQ(RunCmaps(args), 0);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return {ReadBytes(out), seconds};
  }
  static fs::path* root_;
};

fs::path* CrashConsistencyTest::root_ = nullptr;

TEST_F(CrashConsistencyTest, KilledBuildsLeaveTheOldSnapshotOrTheNewOne) {
  fs::create_directories(*root_ / "build_out");  // its own folder: temporaries counted
  const fs::path out = *root_ / "build_out" / "built.cmaps";
  const auto [old_bytes, old_seconds] = CompleteRun(BuildArgs(24, out), out);
  const auto [new_bytes, seconds] = CompleteRun(BuildArgs(32, out), out);
  ASSERT_FALSE(old_bytes.empty());
  ASSERT_NE(old_bytes, new_bytes);
  // The build is deterministic, so "the new one" means these very bytes.
  ASSERT_EQ(CompleteRun(BuildArgs(32, out), out).first, new_bytes);

  const KillReport report = KillRepeatedly(BuildArgs(32, out), out, old_bytes, new_bytes,
                                           seconds, RandomKills(), WriteKills(), 1);
  std::printf("build (%.2f s): %d killed, %d while writing; old %d, new %d\n", seconds,
              report.kills, report.during_write, report.old_file, report.new_file);
  EXPECT_GE(report.during_write, 4) << "too few kills landed while the file was written";
  EXPECT_GE(report.old_file, 1);

  std::printf("stray temporaries after the kills: %zu\n",
              StrayTemporaries(out.parent_path()).size());
  EXPECT_EQ(RunCmaps(BuildArgs(32, out)), 0);
  EXPECT_EQ(ReadBytes(out), new_bytes);
  EXPECT_THAT(StrayTemporaries(out.parent_path()), ::testing::IsEmpty());
}

TEST_F(CrashConsistencyTest, KilledExportsLeaveTheOldCsvOrTheNewOne) {
  const fs::path snapshot = *root_ / "export_source.cmaps";
  ASSERT_EQ(RunCmaps(BuildArgs(32, snapshot)), 0);
  fs::create_directories(*root_ / "export_out");
  const fs::path out = *root_ / "export_out" / "maps_out.csv";
  const std::vector<std::string> args = {"export",    "--network", snapshot.string(),
                                         "--level",   "vertices",  "--out",
                                         out.string()};
  const std::vector<std::string> old_args = {"export",    "--network", snapshot.string(),
                                             "--level",   "samples",   "--out",
                                             out.string()};
  const auto [old_bytes, old_seconds] = CompleteRun(old_args, out);
  const auto [new_bytes, seconds] = CompleteRun(args, out);
  ASSERT_FALSE(old_bytes.empty());
  ASSERT_NE(old_bytes, new_bytes);
  ASSERT_EQ(CompleteRun(args, out).first, new_bytes);

  const KillReport report = KillRepeatedly(args, out, old_bytes, new_bytes, seconds,
                                           RandomKills(), WriteKills(), 2);
  std::printf("export (%.2f s): %d killed, %d while writing; old %d, new %d\n", seconds,
              report.kills, report.during_write, report.old_file, report.new_file);
  EXPECT_GE(report.during_write, 4) << "too few kills landed while the file was written";
  EXPECT_GE(report.old_file, 1);

  std::printf("stray temporaries after the kills: %zu\n",
              StrayTemporaries(out.parent_path()).size());
  EXPECT_EQ(RunCmaps(args), 0);
  EXPECT_EQ(ReadBytes(out), new_bytes);
  EXPECT_THAT(StrayTemporaries(out.parent_path()), ::testing::IsEmpty());
}

using testing_server::ReadMap;
using testing_server::Ref;
using testing_server::ServerProcess;
using testing_server::Stubs;

// Every version stored for `collection` under `data` (collections/<name>/v*.cmaps) must
// load as a whole collection: none is half-written or corrupt. Returns their files'
// names (the server keeps the last --keep-versions, 2 by default).
std::vector<std::string> CheckStoredVersions(const fs::path& data,
                                             const std::string& collection) {
  std::vector<std::string> versions;
  for (const auto& entry : fs::directory_iterator(data / "collections" / collection)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) continue;  // a temporary, not a version
    EXPECT_EQ(entry.path().extension(), ".cmaps") << name;
    const absl::StatusOr<SnapshotFile> file = SnapshotFile::Read(entry.path());
    EXPECT_TRUE(file.ok() && FromSnapshot(*file).ok())
        << name << " does not load: " << file.status();
    versions.push_back(name);
  }
  return versions;
}

// The map between the first two shapes of `files` in version `version` of "c".
v1::GetMapRequest MapOfVersion(const std::vector<testing_server::UploadFile>& files,
                               uint64_t version) {
  v1::GetMapRequest request;
  *request.mutable_ref() = Ref("c", version);
  request.set_source(fs::path(files[0].name).stem().string());
  request.set_target(fs::path(files[1].name).stem().string());
  request.set_level(v1::MAP_LEVEL_SAMPLES);
  return request;
}

// Starts a build of `files` over RPC and returns its job id once the upload is taken.
std::string StartBuild(Stubs& stubs,
                       const std::vector<testing_server::UploadFile>& files) {
  v1::BuildJob job;
  auto context = testing_server::Context();
  auto writer = stubs.collections->BuildCollection(context.get(), &job);
  for (const auto& message : testing_server::UploadMessages("c", files, 48)) {
    writer->Write(message);
  }
  writer->WritesDone();
  EXPECT_TRUE(writer->Finish().ok());
  return job.job_id();
}

// The final state of job `id` as the server reports it (WatchBuild's last event).
v1::BuildEvent FinalEvent(Stubs& stubs, const std::string& id) {
  v1::WatchBuildRequest watch;
  watch.set_job_id(id);
  auto context = testing_server::Context();
  // Stretched under a sanitizer: under ASan, on the loaded machine, a build of the
  // meshes alone outlasted the 120 s and the job was still RUNNING.
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::seconds(120) * test::kSanitizerSlowdown);
  auto reader = stubs.collections->WatchBuild(context.get(), watch);
  v1::BuildEvent event, last;
  while (reader->Read(&event)) last = event;
  reader->Finish();
  return last;
}

TEST_F(CrashConsistencyTest, KilledServersKeepThePreviousVersionAndFailTheJob) {
  const fs::path data = *root_ / "server_data";
  const testing_server::TestCollection collection =
      testing_server::MakeTestCollection(*root_ / "server_shapes", 3);
  // The builds killed: the meshes alone (the slow built-in matcher), so that a random
  // moment of the build often falls inside it.
  const std::vector<testing_server::UploadFile> meshes(collection.files.begin(),
                                                       collection.files.end() - 1);
  std::map<uint64_t, std::vector<int>> served;  // each version's map, when first read
  double build_seconds = 0;
  {
    ServerProcess server(CMAPS_SERVER_BINARY, data, 1.0);
    Stubs stubs(server.address());
    ASSERT_TRUE(testing_server::WaitServing(stubs));
    ASSERT_EQ(BuildOverRpc(stubs, "c", collection.files).final.state(),
              v1::JOB_STATE_SUCCEEDED);
    const auto start = Clock::now();
    ASSERT_EQ(FinalEvent(stubs, StartBuild(stubs, meshes)).state(),
              v1::JOB_STATE_SUCCEEDED);
    build_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const testing_server::MapResult map =
        ReadMap(stubs, MapOfVersion(collection.files, 2));
    ASSERT_TRUE(map.status.ok()) << map.status.error_message();
    served[2] = map.target_vertices;
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * build_seconds);
  uint64_t current = 2;  // versions 1 and 2 are complete
  int killed = 0, interrupted = 0, finished = 0;
  std::string job_id;
  for (int k = 0; k <= KillsPerCommand(); ++k) {
    ServerProcess server(CMAPS_SERVER_BINARY, data, 1.0);
    const pid_t server_pid = server.pid();
    Stubs stubs(server.address());
    ASSERT_TRUE(testing_server::WaitServing(stubs)) << "restart " << k;
    if (!job_id.empty()) {  // the job of the previous kill
      const v1::BuildEvent event = FinalEvent(stubs, job_id);
      if (event.state() == v1::JOB_STATE_SUCCEEDED) {
        ++finished;
        ++current;
      } else {
        EXPECT_EQ(event.state(), v1::JOB_STATE_FAILED) << "restart " << k;
        EXPECT_THAT(event.error().message(), ::testing::HasSubstr("interrupted"));
        ++interrupted;
      }
    }
    v1::GetCollectionRequest get;
    *get.mutable_ref() = Ref("c");
    v1::CollectionInfo info;
    ASSERT_TRUE(
        stubs.collections->GetCollection(testing_server::Context().get(), get, &info)
            .ok());
    EXPECT_EQ(info.current_version(), current) << "restart " << k;
    char current_file[32];
    std::snprintf(current_file, sizeof current_file, "v%08llu.cmaps",
                  static_cast<unsigned long long>(current));
    EXPECT_THAT(CheckStoredVersions(data, "c"), ::testing::Contains(current_file));
    // The current version serves the map it served when it was made.
    const testing_server::MapResult map =
        ReadMap(stubs, MapOfVersion(collection.files, current));
    EXPECT_TRUE(map.status.ok()) << map.status.error_message();
    if (!served.count(current)) served[current] = map.target_vertices;
    EXPECT_EQ(map.target_vertices, served[current]) << "restart " << k;
    if (k == KillsPerCommand()) {
      // The next successful build: no temporary of the killed ones is left.
      ASSERT_EQ(FinalEvent(stubs, StartBuild(stubs, meshes)).state(),
                v1::JOB_STATE_SUCCEEDED);
      // Stopped first: the job's last record may still be being written when its
      // final event is sent.
      server.Signal(SIGTERM);
      EXPECT_EQ(server.Wait(), 0);
      EXPECT_THAT(StrayTemporaries(data), ::testing::IsEmpty())
          << "the last server was pid " << server_pid;
      break;
    }
    job_id = StartBuild(stubs, meshes);
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
    server.Signal(SIGKILL);
    EXPECT_EQ(server.Wait(), -1);
    ++killed;
  }
  std::printf("server (build %.2f s): %d killed; jobs interrupted %d, finished %d\n",
              build_seconds, killed, interrupted, finished);
  EXPECT_GE(interrupted, 1) << "no kill landed inside a build";
}

}  // namespace
}  // namespace cmaps
