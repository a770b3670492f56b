// End-to-end tests of `cmaps --server ADDR ...` against a real cmaps-server started
// by the test on loopback: the remote commands give the files and output of the
// in-process commands run on the snapshot the server wrote (byte for byte), and the
// exit status and messages of failures and usage errors.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/server_process.h"
#include "client/tiny_collection.h"
#include "cmaps/v1/collections.grpc.pb.h"
#include "testing/command_runner.h"
#include "testing/fifo.h"
#include "testing/sanitizers.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_client::ServerProcess;

using test::CommandResult;
using test::RunCommand;

// Every wait of these tests is stretched under a sanitizer (testing/sanitizers.h): under
// TSan a remote build of the tiny collection outlasted the 300 s sized for Release.
constexpr int kSlowdown = test::kSanitizerSlowdown;

CommandResult RunCmaps(const std::string& args) {
  return RunCommand(std::string(CMAPS_BINARY) + " " + args, 300 * kSlowdown);
}

// The cmaps binary as a child process (stdout and stderr into one pipe), for tests
// that signal it; bounded waits only.
class CmapsProcess {
 public:
  explicit CmapsProcess(const std::vector<std::string>& args) {
    int out[2];
    if (pipe(out) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      dup2(out[1], STDERR_FILENO);
      close(out[0]);
      close(out[1]);
      std::vector<char*> argv = {const_cast<char*>(CMAPS_BINARY)};
      for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
      argv.push_back(nullptr);
      execv(CMAPS_BINARY, argv.data());
      _exit(127);
    }
    close(out[1]);
    fd_ = out[0];
  }
  ~CmapsProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  // Reads output until it contains `text` or the stream ends or `seconds` pass.
  bool ReadUntil(const std::string& text, double seconds) {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(seconds * 1000));
    while (output_.find(text) == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd wait = {fd_, POLLIN, 0};
      if (poll(&wait, 1, static_cast<int>(left.count())) <= 0) continue;
      char buffer[4096];
      const ssize_t got = read(fd_, buffer, sizeof buffer);
      if (got <= 0) return false;
      output_.append(buffer, static_cast<size_t>(got));
    }
    return true;
  }
  void Signal(int number) const { kill(pid_, number); }
  // The exit status once the output has ended (at most `seconds`): -1 when killed by
  // a signal or still running.
  int Wait(double seconds) {
    ReadUntil(std::string(1, '\0'), seconds);  // to the end of the output
    int status = 0;
    for (int k = 0; k < 100 && waitpid(pid_, &status, WNOHANG) == 0; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!WIFEXITED(status)) return -1;
    pid_ = -1;
    return WEXITSTATUS(status);
  }
  const std::string& output() const { return output_; }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
};

// One tiny collection, one server and one remote build per test process (ctest runs
// every test in a process of its own).
class RemoteCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(testing::TempDir()) /
                         ("remote_cli_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    fs::create_directories(*root_ / "data");
    collection_ = new testing_client::TinyCollection(
        testing_client::MakeTinyCollection(*root_ / "shapes", *root_ / "initial.csv"));
    server_ = new ServerProcess(CMAPS_SERVER_BINARY, *root_ / "data");
    ASSERT_TRUE(server_->ok()) << server_->startup_output();
    build_ = new CommandResult(RunCmaps(Remote(
        "build --quiet --samples 48 --collection tiny --shapes " + shapes().string() +
        " --initial-maps " + (*root_ / "initial.csv").string() + " --summary " +
        (*root_ / "summary.json").string())));
  }
  static void TearDownTestSuite() {
    delete server_;  // stops it
    delete build_;
    delete collection_;
    fs::remove_all(*root_);
    delete root_;
  }

  static std::string Remote(const std::string& args) {
    return "--server " + server_->address() + " " + args;
  }
  static fs::path shapes() { return *root_ / "shapes"; }
  static fs::path path(const std::string& name) { return *root_ / name; }
  // The snapshot of the version the server built: what the local commands read.
  static fs::path snapshot() {
    for (const auto& entry : fs::directory_iterator(*root_ / "data/collections/tiny"))
      if (entry.path().extension() == ".cmaps") return entry.path();
    return {};
  }
  static void ExpectBuilt() { ASSERT_EQ(build_->exit_status, 0) << build_->output; }

  static fs::path* root_;
  static testing_client::TinyCollection* collection_;
  static ServerProcess* server_;
  static CommandResult* build_;
};
fs::path* RemoteCliTest::root_ = nullptr;
testing_client::TinyCollection* RemoteCliTest::collection_ = nullptr;
ServerProcess* RemoteCliTest::server_ = nullptr;
CommandResult* RemoteCliTest::build_ = nullptr;

TEST_F(RemoteCliTest, BuildUploadsWatchesAndWritesTheSummary) {
  ExpectBuilt();
  EXPECT_THAT(build_->output, HasSubstr("built tiny version 1: 6 shapes"));
  const std::string summary = test::ReadFileBytes(path("summary.json"));
  for (const char* key : {"\"load\"", "\"joint_maps\"", "\"base_shapes\"", "\"quality\""})
    EXPECT_THAT(summary, HasSubstr(key));
  EXPECT_FALSE(snapshot().empty());
  // Progress on stderr unless --quiet, as `cmaps build` shows it.
  const CommandResult again = RunCmaps(
      Remote("build --samples 48 --collection tiny --shapes " + shapes().string() +
             " --initial-maps " + path("initial.csv").string()));
  EXPECT_EQ(again.exit_status, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("[preprocess]"));
  EXPECT_THAT(again.output, HasSubstr("built tiny version 2"));
}

TEST_F(RemoteCliTest, ExportEqualsLocalExportByteForByte) {
  ExpectBuilt();
  const std::string network = " --network " + snapshot().string();
  ASSERT_EQ(
      RunCmaps("export --level samples --out " + path("local.csv").string() + network)
          .exit_status,
      0);
  const CommandResult remote = RunCmaps(Remote(
      "export --collection tiny --level samples --out " + path("remote.csv").string()));
  ASSERT_EQ(remote.exit_status, 0) << remote.output;
  EXPECT_THAT(remote.output, HasSubstr("for 30 pairs"));
  const std::string local = test::ReadFileBytes(path("local.csv"));
  EXPECT_GT(local.size(), 1000u);
  EXPECT_TRUE(local == test::ReadFileBytes(path("remote.csv"))) << "sample maps differ";

  // Dense maps of listed pairs, a repeated pair and a shape to itself included.
  std::ofstream(path("pairs.txt"))
      << "figure_00,figure_01\nfigure_02,figure_00\nfigure_00,figure_01\n"
         "figure_03,figure_03\n";
  const std::string pairs = " --level vertices --pairs " + path("pairs.txt").string();
  const CommandResult dense_local =
      RunCmaps("export" + network + pairs + " --out " + path("local_dense.csv").string());
  ASSERT_EQ(dense_local.exit_status, 0) << dense_local.output;
  const CommandResult dense_remote =
      RunCmaps(Remote("export --collection tiny" + pairs + " --out " +
                      path("remote_dense.csv").string()));
  ASSERT_EQ(dense_remote.exit_status, 0) << dense_remote.output;
  const std::string dense = test::ReadFileBytes(path("local_dense.csv"));
  EXPECT_GT(dense.size(), 10000u);
  EXPECT_TRUE(dense == test::ReadFileBytes(path("remote_dense.csv")))
      << "dense maps differ";
  for (const auto& entry : fs::directory_iterator(*root_))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

// As the local commands: an output that is one of the inputs is refused before anything
// is asked of the server (the address below has no server), and the input is kept.
TEST_F(RemoteCliTest, OutputsThatAreInputsAreRefusedBeforeTheServerIsAsked) {
  std::ofstream(path("keep.txt")) << "figure_00,figure_01\n";
  const std::string keep = path("keep.txt").string();
  const CommandResult exported = RunCmaps(
      "--server 127.0.0.1:1 export --collection tiny --pairs " + keep + " --out " + keep);
  EXPECT_EQ(exported.exit_status, 1) << exported.output;
  EXPECT_THAT(exported.output, HasSubstr("is the same file as the input"));
  std::ofstream(path("colour.csv")) << "vertex,value\n0,1\n";
  const std::string colour = path("colour.csv").string();
  const CommandResult transferred = RunCmaps(
      "--server 127.0.0.1:1 transfer --collection tiny --source figure_00 "
      "--target figure_01 --attribute " +
      colour + " --kind scalar --out " + colour);
  EXPECT_NE(transferred.exit_status, 0) << transferred.output;
  EXPECT_THAT(transferred.output, HasSubstr("is the same file as the input"));
  EXPECT_EQ(test::ReadFileBytes(path("keep.txt")), "figure_00,figure_01\n");
  EXPECT_EQ(test::ReadFileBytes(path("colour.csv")), "vertex,value\n0,1\n");
}

// --initial: the initial maps the version was built from, all of them or the listed
// pairs (one without an initial map, one repeated), the bytes `cmaps export --initial`
// writes from the snapshot.
TEST_F(RemoteCliTest, ExportInitialEqualsLocalExportByteForByte) {
  ExpectBuilt();
  const std::string network = " --network " + snapshot().string();
  const CommandResult local = RunCmaps("export --initial --level samples --out " +
                                       path("local_initial.csv").string() + network);
  ASSERT_EQ(local.exit_status, 0) << local.output;
  const CommandResult remote =
      RunCmaps(Remote("export --collection tiny --initial --level vertices --out " +
                      path("remote_initial.csv").string()));
  ASSERT_EQ(remote.exit_status, 0) << remote.output;
  const std::string expected = test::ReadFileBytes(path("local_initial.csv"));
  EXPECT_GT(expected.size(), 1000u);
  EXPECT_TRUE(expected == test::ReadFileBytes(path("remote_initial.csv")))
      << "initial maps differ";
  EXPECT_EQ(remote.output.substr(0, remote.output.find(" to ")),
            local.output.substr(0, local.output.find(" to ")));  // rows and pairs
  // They are not the consistent maps.
  ASSERT_EQ(RunCmaps("export --level samples --out " + path("consistent.csv").string() +
                     network)
                .exit_status,
            0);
  EXPECT_FALSE(expected == test::ReadFileBytes(path("consistent.csv")));

  std::ofstream(path("initial_pairs.txt"))
      << "figure_00,figure_01\nfigure_02,figure_02\nfigure_00,figure_01\n"
         "figure_04,figure_03\n";
  const std::string pairs = " --initial --pairs " + path("initial_pairs.txt").string();
  const CommandResult listed_local = RunCmaps("export --level samples" + network + pairs +
                                              " --out " + path("local_ip.csv").string());
  ASSERT_EQ(listed_local.exit_status, 0) << listed_local.output;
  const CommandResult listed_remote = RunCmaps(Remote(
      "export --collection tiny" + pairs + " --out " + path("remote_ip.csv").string()));
  ASSERT_EQ(listed_remote.exit_status, 0) << listed_remote.output;
  EXPECT_GT(test::ReadFileBytes(path("local_ip.csv")).size(), 100u);
  EXPECT_TRUE(test::ReadFileBytes(path("local_ip.csv")) ==
              test::ReadFileBytes(path("remote_ip.csv")));
}

TEST_F(RemoteCliTest, LookupOfSamplesPrintsWhatTheLocalCommandPrints) {
  ExpectBuilt();
  const std::string points =
      " --source figure_02 --target figure_05 --vertex 3 --sample 0 11 47";
  const CommandResult local =
      RunCmaps("lookup --network " + snapshot().string() + points);
  ASSERT_EQ(local.exit_status, 0) << local.output;
  const CommandResult remote = RunCmaps(Remote("lookup --collection tiny" + points));
  ASSERT_EQ(remote.exit_status, 0) << remote.output;
  EXPECT_EQ(remote.output, local.output);
  EXPECT_EQ(std::count(remote.output.begin(), remote.output.end(), '\n'), 5);
  // A sample out of range: the local command's message, exit 1.
  const CommandResult bad = RunCmaps(Remote(
      "lookup --collection tiny --source figure_02 --target figure_05 --sample 48"));
  EXPECT_EQ(bad.exit_status, 1);
  EXPECT_THAT(bad.output, HasSubstr("--sample 48 is not a sample of figure_02 (0..47)"));
}

TEST_F(RemoteCliTest, LookupAndStatsPrintWhatTheLocalCommandsPrint) {
  ExpectBuilt();
  const std::string points = " --source figure_01 --target figure_04 --vertex 0 7 123";
  const CommandResult local =
      RunCmaps("lookup --network " + snapshot().string() + points);
  ASSERT_EQ(local.exit_status, 0) << local.output;
  const CommandResult remote = RunCmaps(Remote("lookup --collection tiny" + points));
  ASSERT_EQ(remote.exit_status, 0) << remote.output;
  EXPECT_EQ(remote.output, local.output);
  EXPECT_THAT(remote.output, HasSubstr("figure_01>"));

  const CommandResult stats_local = RunCmaps("stats --network " + snapshot().string());
  ASSERT_EQ(stats_local.exit_status, 0) << stats_local.output;
  const CommandResult stats_remote = RunCmaps(Remote("stats --collection tiny"));
  ASSERT_EQ(stats_remote.exit_status, 0) << stats_remote.output;
  EXPECT_EQ(stats_remote.output, stats_local.output);
  EXPECT_THAT(stats_remote.output, HasSubstr("(base)"));
  const CommandResult json = RunCmaps(Remote("stats --json --collection tiny"));
  EXPECT_EQ(json.exit_status, 0) << json.output;
  EXPECT_THAT(json.output, HasSubstr("\"per_shape\""));
}

TEST_F(RemoteCliTest, TransferEqualsLocalTransfer) {
  ExpectBuilt();
  const std::string colors = path("colors.ply").string();
  testing_client::WriteColoredPly(collection_->meshes[0], colors);
  const std::string common =
      " --source figure_00 --target figure_01 --attribute " + colors;
  const CommandResult local =
      RunCmaps("transfer --network " + snapshot().string() + common + " --out " +
               path("local.ply").string() + " --picture " + path("local.svg").string());
  ASSERT_EQ(local.exit_status, 0) << local.output;
  const CommandResult remote = RunCmaps(
      Remote("transfer --collection tiny" + common + " --target-mesh " +
             (shapes() / "figure_01.off").string() + " --out " +
             path("remote.ply").string() + " --picture " + path("remote.png").string()));
  ASSERT_EQ(remote.exit_status, 0) << remote.output;
  const std::string ply = test::ReadFileBytes(path("local.ply"));
  EXPECT_THAT(ply, HasSubstr("property uchar red"));
  EXPECT_TRUE(ply == test::ReadFileBytes(path("remote.ply")))
      << "transferred meshes differ";
  EXPECT_THAT(test::ReadFileBytes(path("local.svg")), HasSubstr("<polygon"));
  EXPECT_EQ(test::ReadFileBytes(path("remote.png")).substr(1, 3), "PNG");

  // Labels through a CSV: the target's values are the source's, gathered through the
  // dense map phi_ji that `cmaps export --level vertices` writes.
  const int n = collection_->meshes[0].num_vertices();
  {
    std::ofstream csv(path("labels.csv"));
    csv << "vertex,label\n";
    for (int v = 0; v < n; ++v) csv << v << "," << (v * 7) % 5 << "\n";
  }
  const std::string labels =
      " --source figure_00 --target figure_01 --attribute " + path("labels.csv").string();
  ASSERT_EQ(RunCmaps(Remote("transfer --collection tiny" + labels + " --out " +
                            path("remote_labels.csv").string()))
                .exit_status,
            0);
  ASSERT_EQ(RunCmaps("transfer --network " + snapshot().string() + labels + " --out " +
                     path("local_labels.csv").string())
                .exit_status,
            0);
  const std::string carried = test::ReadFileBytes(path("remote_labels.csv"));
  EXPECT_EQ(carried, test::ReadFileBytes(path("local_labels.csv")));
  std::ofstream(path("back.txt")) << "figure_01,figure_00\n";
  ASSERT_EQ(
      RunCmaps("export --network " + snapshot().string() + " --level vertices --pairs " +
               path("back.txt").string() + " --out " + path("back.csv").string())
          .exit_status,
      0);
  std::istringstream map(test::ReadFileBytes(path("back.csv"))), values(carried);
  std::string row, value;
  std::getline(map, row);
  std::getline(values, value);
  EXPECT_EQ(value, "vertex,label");
  int rows = 0;
  while (std::getline(map, row) && std::getline(values, value)) {
    const int target_vertex = std::stoi(row.substr(row.find(',', row.find(',') + 1) + 1));
    const int source_vertex = std::stoi(row.substr(row.rfind(',') + 1));
    EXPECT_EQ(value, std::to_string(target_vertex) + "," +
                         std::to_string((source_vertex * 7) % 5));
    ++rows;
  }
  EXPECT_EQ(rows, collection_->meshes[1].num_vertices());
}

TEST_F(RemoteCliTest, FailuresExitWithOneNamingTheCode) {
  ExpectBuilt();
  const CommandResult missing = RunCmaps(
      Remote("export --collection nope --level samples --out " + path("x.csv").string()));
  EXPECT_EQ(missing.exit_status, 1) << missing.output;
  EXPECT_THAT(missing.output, HasSubstr("NOT_FOUND"));
  EXPECT_THAT(missing.output, HasSubstr("nope"));
  EXPECT_FALSE(fs::exists(path("x.csv")));

  const CommandResult shape = RunCmaps(
      Remote("lookup --collection tiny --source figure_00 --target zz --vertex 1"));
  EXPECT_EQ(shape.exit_status, 1);
  EXPECT_THAT(shape.output, HasSubstr("unknown shape 'zz'"));
  const CommandResult vertex = RunCmaps(
      Remote("lookup --collection tiny --source figure_00 --target figure_01 --vertex "
             "999999"));
  EXPECT_EQ(vertex.exit_status, 1);
  EXPECT_THAT(vertex.output, HasSubstr("not a vertex"));
  const CommandResult stats = RunCmaps(Remote("stats --collection Bad!Name"));
  EXPECT_EQ(stats.exit_status, 1);
  EXPECT_THAT(stats.output, HasSubstr("INVALID_ARGUMENT"));

  // A malformed upload fails the job, naming the file, as `cmaps build` fails.
  fs::create_directories(path("broken"));
  fs::copy_file(shapes() / "figure_00.off", path("broken") / "figure_00.off");
  fs::copy_file(shapes() / "figure_01.off", path("broken") / "figure_01.off");
  std::ofstream(path("broken") / "broken.off") << "OFF\n5000 10 0\n0 0 0\n";
  const CommandResult broken =
      RunCmaps(Remote("build --quiet --samples 32 --collection other --shapes " +
                      path("broken").string()));
  EXPECT_EQ(broken.exit_status, 1) << broken.output;
  EXPECT_THAT(broken.output, HasSubstr("broken.off"));

  // No server there: UNAVAILABLE.
  const CommandResult down = RunCmaps("--server 127.0.0.1:1 stats --collection tiny");
  EXPECT_EQ(down.exit_status, 1);
  EXPECT_THAT(down.output, HasSubstr("UNAVAILABLE"));
}

TEST_F(RemoteCliTest, UsageErrorsExitWithTwo) {
  const std::string s = "--server " + server_->address() + " ";
  EXPECT_EQ(RunCmaps("--server").exit_status, 2);
  EXPECT_EQ(RunCmaps(s).exit_status, 2);
  EXPECT_EQ(RunCmaps(s + "frobnicate").exit_status, 2);
  EXPECT_EQ(RunCmaps(s + "export --level samples --out x.csv").exit_status, 2);
  EXPECT_EQ(RunCmaps(s + "stats --collection tiny --bogus").exit_status, 2);
  EXPECT_EQ(RunCmaps(s + "stats --collection tiny --version zero").exit_status, 2);
  EXPECT_EQ(RunCmaps(s + "lookup --collection tiny --source a --target b").exit_status,
            2);  // neither --vertex nor --sample
  EXPECT_EQ(RunCmaps(s + "build --collection tiny --shapes x --samples 1").exit_status,
            2);
  EXPECT_EQ(RunCmaps(s + "transfer --collection tiny --source a --target b "
                         "--attribute a.csv --out t.ply")
                .exit_status,
            2);  // a mesh output needs --target-mesh
  EXPECT_EQ(RunCmaps(s + "help").exit_status, 0);
  EXPECT_EQ(RunCmaps(s + "export --help").exit_status, 0);
}

// Ctrl-C during a remote build cancels the job on the server before the command exits.
// The build is from the meshes alone (the built-in matcher), so it runs for a while.
TEST_F(RemoteCliTest, CtrlCDuringABuildCancelsTheJobOnTheServer) {
  CmapsProcess build({"--server", server_->address(), "build", "--samples", "48",
                      "--collection", "interrupted", "--shapes", shapes().string()});
  ASSERT_TRUE(build.ReadUntil("[initial maps] started", 120 * kSlowdown))
      << build.output();
  build.Signal(SIGINT);
  EXPECT_EQ(build.Wait(60 * kSlowdown), 130) << build.output();
  std::smatch job;
  const std::string output = build.output();
  ASSERT_TRUE(std::regex_search(output, job,
                                std::regex("cancelled job ([0-9a-f]{16}) on the server")))
      << output;
  EXPECT_THAT(output, HasSubstr("(JOB_STATE_CANCELLED)"));
  // The server says so too, and no version of the collection was made.
  auto channel =
      grpc::CreateChannel(server_->address(), grpc::InsecureChannelCredentials());
  auto collections = v1::Collections::NewStub(channel);
  grpc::ClientContext watch_context;
  watch_context.set_deadline(std::chrono::system_clock::now() +
                             std::chrono::seconds(30) * kSlowdown);
  v1::WatchBuildRequest watch;
  watch.set_job_id(job[1]);
  auto reader = collections->WatchBuild(&watch_context, watch);
  v1::BuildEvent event;
  ASSERT_TRUE(reader->Read(&event));
  EXPECT_EQ(event.state(), v1::JOB_STATE_CANCELLED);
  grpc::ClientContext get_context;
  v1::GetCollectionRequest get;
  get.mutable_ref()->set_collection("interrupted");
  v1::CollectionInfo info;
  EXPECT_EQ(collections->GetCollection(&get_context, get, &info).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// A key and a self-signed certificate for 127.0.0.1 made with the openssl CLI; false
// when it is missing.
bool MakeSelfSignedCertificate(const fs::path& key, const fs::path& cert) {
  const std::string command =
      "timeout 60 openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " +
      key.string() + " -out " + cert.string() + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

// The server with --tls-cert/--tls-key: `cmaps --server A --tls-ca CERT` and cmaps-load
// --tls-ca talk to it; a plaintext client, or one trusting another certificate, is
// refused with UNAVAILABLE (exit 1) at once, and the server keeps serving.
TEST(RemoteCliTlsTest, TlsClientsAreServedAndPlaintextOnesRefused) {
  const fs::path root =
      fs::path(testing::TempDir()) / ("remote_cli_tls_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "data");
  if (!MakeSelfSignedCertificate(root / "key.pem", root / "cert.pem") ||
      !MakeSelfSignedCertificate(root / "other_key.pem", root / "other.pem")) {
    GTEST_SKIP() << "the openssl command is not available";
  }
  ServerProcess server(CMAPS_SERVER_BINARY, root / "data",
                       {"--tls-cert", (root / "cert.pem").string(), "--tls-key",
                        (root / "key.pem").string()});
  ASSERT_TRUE(server.ok()) << server.startup_output();
  const std::string stats = " stats --collection none";
  const std::string tls = "--server " + server.address() + " --tls-ca ";
  const CommandResult served = RunCmaps(tls + (root / "cert.pem").string() + stats);
  EXPECT_EQ(served.exit_status, 1);
  EXPECT_THAT(served.output, HasSubstr("NOT_FOUND"));  // the server answered

  const auto start = std::chrono::steady_clock::now();
  const CommandResult plain = RunCmaps("--server " + server.address() + stats);
  EXPECT_EQ(plain.exit_status, 1);
  EXPECT_THAT(plain.output, HasSubstr("UNAVAILABLE"));
  const CommandResult untrusted = RunCmaps(tls + (root / "other.pem").string() + stats);
  EXPECT_EQ(untrusted.exit_status, 1);
  EXPECT_THAT(untrusted.output, HasSubstr("UNAVAILABLE"));
  EXPECT_LT(std::chrono::steady_clock::now() - start,
            std::chrono::seconds(60) * kSlowdown);
  const CommandResult not_pem = RunCmaps(tls + (root / "data").string() + stats);
  EXPECT_EQ(not_pem.exit_status, 1);

  // cmaps-load over TLS: builds a small collection and runs lookups without an error.
  const CommandResult load = RunCommand(
      std::string(CMAPS_LOAD_BINARY) + " --server " + server.address() + " --tls-ca " +
          (root / "cert.pem").string() +
          " --build --collection tls --shapes 2 --min-vertices 400 --max-vertices 500 "
          "--samples 32 --scenario lookup --warmup 0 --duration 1",
      300 * kSlowdown);
  EXPECT_EQ(load.exit_status, 0) << load.output;
  EXPECT_EQ(RunCmaps(tls + (root / "cert.pem").string() + " stats --collection tls")
                .exit_status,
            0);
  EXPECT_EQ(server.Stop(), 0);
  fs::remove_all(root);
}

TEST(RemoteCliTokenTest, ATokenIsSentFromTheTokenFile) {
  const fs::path root =
      fs::path(testing::TempDir()) / ("remote_cli_token_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "data");
  std::ofstream(root / "write_token") << "wr1te\n";
  std::ofstream(root / "token") << "s3cret\n";
  std::ofstream(root / "wrong") << "guess\n";
  // Reads need a token only once a read token is configured (server/auth.h).
  ServerProcess server(CMAPS_SERVER_BINARY, root / "data",
                       {"--token-file", (root / "write_token").string(),
                        "--read-token-file", (root / "token").string()});
  ASSERT_TRUE(server.ok()) << server.startup_output();
  const std::string stats = " stats --collection none";
  const CommandResult none = RunCmaps("--server " + server.address() + stats);
  EXPECT_EQ(none.exit_status, 1);
  EXPECT_THAT(none.output, HasSubstr("UNAUTHENTICATED"));
  const CommandResult wrong = RunCmaps("--server " + server.address() + " --token-file " +
                                       (root / "wrong").string() + stats);
  EXPECT_EQ(wrong.exit_status, 1);
  EXPECT_THAT(wrong.output, HasSubstr("PERMISSION_DENIED"));
  const CommandResult right = RunCmaps("--server " + server.address() + " --token-file " +
                                       (root / "token").string() + stats);
  EXPECT_EQ(right.exit_status, 1);
  EXPECT_THAT(right.output, HasSubstr("NOT_FOUND"));
  EXPECT_EQ(server.Stop(), 0);
  fs::remove_all(root);
}

// A command line's outcome for ReadFromFifo, which times it: exit status 1 (the input
// refused) as InvalidArgument with the output, anything else as Unknown.
absl::Status FailureOf(const CommandResult& result) {
  if (result.exit_status == 1) return absl::InvalidArgumentError(result.output);
  return absl::UnknownError(
      absl::StrCat("exit status ", result.exit_status, ": ", result.output));
}

// The files the remote commands and cmaps-load read before they connect (the token,
// the CA) are opened as inputs (base/input_file.h): a FIFO is refused at once, exit 1,
// naming it, instead of blocking in open() until a writer comes. Nothing connects, so
// no server is needed.
TEST(RemoteCliInputFilesTest, AFifoAsTokenOrCaFileIsRefusedAtOnceNamingIt) {
  const fs::path root =
      fs::path(testing::TempDir()) / ("remote_cli_fifo_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  struct Case {
    std::string binary, flag, command;
  };
  const std::vector<Case> cases = {
      {CMAPS_BINARY, "--token-file", " stats --collection c"},
      {CMAPS_BINARY, "--tls-ca", " stats --collection c"},
      {CMAPS_LOAD_BINARY, "--tls-ca", " --scenario lookup --duration 1"}};
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const fs::path fifo = root / ("fifo" + std::to_string(k));
    const absl::Status status = test::ReadFromFifo(
        fifo,
        [&](const fs::path& path) {
          return FailureOf(RunCommand(c.binary + " --server 127.0.0.1:1 " + c.flag + " " +
                                          path.string() + c.command,
                                      60 * kSlowdown));
        },
        std::chrono::seconds(5) * kSlowdown);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument)
        << c.binary << " " << c.flag << ": " << status;
    EXPECT_THAT(std::string(status.message()),
                HasSubstr(c.flag + " " + fifo.string() + ": not a regular file (a FIFO)"))
        << c.binary;
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace cmaps
