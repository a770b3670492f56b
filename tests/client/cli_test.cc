// End-to-end tests of the `cmaps` binary on a small default collection: exit status,
// messages, output files, and the query commands on the snapshot it writes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "cmaps/collection/default_collection.h"
#include "testing/command_runner.h"
#include "testing/sanitizers.h"

namespace cmaps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using test::CommandResult;

// The 300 s bound is stretched under a sanitizer (testing/sanitizers.h): under ASan, on
// the loaded 2-core machine, the suite's build of 8 shapes outlasted it (exit 124).
CommandResult RunCmaps(const std::string& args) {
  return test::RunCommand(std::string(CMAPS_BINARY) + " " + args,
                          300 * test::kSanitizerSlowdown);
}

// One small collection and one build, shared by the suite.
class CliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test in its own process, possibly at the same time: one folder
    // per process.
    root_ = new fs::path(fs::path(testing::TempDir()) /
                         ("cli_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    DefaultCollectionOptions options;
    options.num_shapes = 8;
    options.min_vertices = 400;
    options.max_vertices = 600;
    const absl::StatusOr<GeneratedCollection> collection =
        GenerateDefaultCollection(options);
    ASSERT_TRUE(collection.ok()) << collection.status();
    ASSERT_TRUE(WriteCollection(*collection, shapes()).ok());
    build_ = new CommandResult(RunCmaps(
        "build --quiet --samples 64 --shapes " + shapes().string() + " --out " +
        snapshot().string() + " --summary " + (*root_ / "summary.json").string()));
  }
  static void TearDownTestSuite() {
    delete build_;
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path shapes() { return *root_ / "shapes"; }
  static fs::path snapshot() { return *root_ / "built.cmaps"; }
  // A copy of the collection plus one extra file.
  static fs::path WithExtraFile(const std::string& name, const std::string& bytes) {
    const fs::path dir = *root_ / ("extra_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& entry : fs::directory_iterator(shapes())) {
      if (entry.is_regular_file())
        fs::copy_file(entry.path(), dir / entry.path().filename());
    }
    std::ofstream(dir / name) << bytes;
    return dir;
  }
  static fs::path* root_;
  static CommandResult* build_;
};
fs::path* CliTest::root_ = nullptr;
CommandResult* CliTest::build_ = nullptr;

TEST_F(CliTest, BuildRunsThePipelineAndWritesSnapshotAndSummary) {
  EXPECT_EQ(build_->exit_status, 0) << build_->output;
  EXPECT_THAT(build_->output, HasSubstr("8 shapes"));
  EXPECT_TRUE(fs::exists(snapshot()));
  const std::string summary = test::ReadFileBytes(*root_ / "summary.json");
  for (const char* key :
       {"\"load\"", "\"preprocess\"", "\"initial_maps\"", "\"soft_maps\"",
        "\"joint_maps\"", "\"network\"", "\"index\"", "\"base_shapes\"", "\"quality\"",
        "\"neighbor_mean\"", "\"cycle_mean\""}) {
    EXPECT_THAT(summary, HasSubstr(key));
  }
}

TEST_F(CliTest, MalformedInputFailsNamingTheFileAndWritesNothing) {
  const fs::path dir = WithExtraFile("broken.off", "OFF\n5000 10 0\n0 0 0\n1 1 1\n");
  const fs::path out = dir / "out.cmaps";
  const CommandResult run = RunCmaps("build --quiet --samples 64 --shapes " +
                                     dir.string() + " --out " + out.string());
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("broken.off"));
  EXPECT_FALSE(fs::exists(out));
}

// In a folder, entries named like meshes that are no regular file (a dangling link, a
// FIFO, a link to a device, a folder) are refused as they are when given by name: the
// build fails naming one, or --skip-invalid lists each with its reason.
TEST_F(CliTest, SkipInvalidLeavesBadShapesOutAndListsThem) {
  const fs::path dir = WithExtraFile("broken.ply", "this is not a mesh");
  fs::create_symlink("no_such_target.off", dir / "dangling.off");
  ASSERT_EQ(::mkfifo((dir / "pipe.off").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir / "zero.off");
  fs::create_directories(dir / "folder.off");
  const fs::path out = dir / "out.cmaps";
  const CommandResult strict = RunCmaps("build --quiet --samples 32 --shapes " +
                                        dir.string() + " --out " + out.string());
  EXPECT_EQ(strict.exit_status, 1) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr("broken.ply"));  // the first by name
  EXPECT_FALSE(fs::exists(out));
  const fs::path summary = dir / "summary.json";
  const CommandResult run = RunCmaps(
      "build --quiet --skip-invalid --samples 32 --max-bases 1 --shapes " + dir.string() +
      " --out " + out.string() + " --summary " + summary.string());
  EXPECT_EQ(run.exit_status, 0) << run.output;
  for (const char* name :
       {"broken.ply", "dangling.off", "pipe.off", "zero.off", "folder.off"}) {
    EXPECT_THAT(run.output, HasSubstr(absl::StrCat("skipped ", (dir / name).string())))
        << name;
    EXPECT_THAT(test::ReadFileBytes(summary), HasSubstr(name));
  }
  EXPECT_THAT(run.output, HasSubstr("8 shapes"));
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(CliTest, ExportWritesEveryOrderedPair) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path csv = *root_ / "maps.csv";
  const CommandResult run = RunCmaps("export --network " + snapshot().string() +
                                     " --level samples --out " + csv.string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "source_shape,target_shape,source_vertex,target_vertex");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 8 * 7 * 64);  // every ordered pair, every sample
  const fs::path initial = *root_ / "initial.csv";
  EXPECT_EQ(RunCmaps("export --network " + snapshot().string() + " --initial --out " +
                     initial.string())
                .exit_status,
            0);
  EXPECT_TRUE(fs::exists(initial));
}

// The suite's initial maps, one row in four kept (sparse), guide the matcher.
TEST_F(CliTest, BuildRefinesSparseInitialMapsWithTheMatcher) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path all = *root_ / "refine_all.csv", sparse = *root_ / "refine_sparse.csv";
  ASSERT_EQ(RunCmaps("export --network " + snapshot().string() + " --initial --out " +
                     all.string())
                .exit_status,
            0);
  {
    std::ifstream in(all);
    std::ofstream out(sparse);
    std::string line;
    for (int row = 0; std::getline(in, line); ++row) {
      if (row == 0 || row % 4 == 1) out << line << "\n";  // the header, and 1 in 4
    }
  }
  const std::string build = "build --quiet --samples 64 --max-bases 1 --shapes " +
                            shapes().string() + " --initial-maps " + sparse.string() +
                            " --refine-with-matcher";
  const fs::path out = *root_ / "refined.cmaps", summary = *root_ / "refined.json";
  const CommandResult run =
      RunCmaps(build + " --out " + out.string() + " --summary " + summary.string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_THAT(test::ReadFileBytes(summary), HasSubstr("csv, guiding the matcher"));
  // Usage errors: without initial maps, and with a work directory.
  const CommandResult alone = RunCmaps("build --quiet --shapes " + shapes().string() +
                                       " --refine-with-matcher --out " + out.string());
  EXPECT_EQ(alone.exit_status, 2) << alone.output;
  EXPECT_THAT(alone.output, HasSubstr("--refine-with-matcher needs --initial-maps"));
  const CommandResult staged =
      RunCmaps(build + " --work-dir " + (*root_ / "refine_work").string() + " --out " +
               out.string());
  EXPECT_EQ(staged.exit_status, 2) << staged.output;
  EXPECT_THAT(staged.output, HasSubstr("not supported with --work-dir"));
}

// The matcher guided by extremities, with its two usage errors.
TEST_F(CliTest, BuildMatchesExtremities) {
  const std::string build = "build --quiet --samples 64 --max-bases 1 --shapes " +
                            shapes().string() + " --match-extremities";
  const fs::path out = *root_ / "extremities.cmaps";
  const CommandResult run = RunCmaps(build + " --out " + out.string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_TRUE(fs::exists(out));
  const fs::path csv = *root_ / "extremities.csv";
  ASSERT_EQ(RunCmaps("export --network " + snapshot().string() + " --initial --out " +
                     csv.string())
                .exit_status,
            0);
  const CommandResult with_maps =
      RunCmaps(build + " --initial-maps " + csv.string() + " --out " + out.string());
  EXPECT_EQ(with_maps.exit_status, 2) << with_maps.output;
  EXPECT_THAT(with_maps.output, HasSubstr("not with --initial-maps"));
  const CommandResult staged =
      RunCmaps(build + " --work-dir " + (*root_ / "extremities_work").string() +
               " --out " + out.string());
  EXPECT_EQ(staged.exit_status, 2) << staged.output;
  EXPECT_THAT(staged.output, HasSubstr("not supported with --work-dir"));
}

// Vertex count from an OFF file's header.
int OffVertexCount(const fs::path& path) {
  std::ifstream in(path);
  std::string magic;
  int vertices = -1;
  in >> magic >> vertices;
  return vertices;
}

TEST_F(CliTest, ExportVerticesGivesEveryVertexADenseImage) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path pairs = *root_ / "pairs.csv";
  std::ofstream(pairs) << "figure_00,figure_01\nfigure_00,figure_00\n";
  const fs::path dense = *root_ / "dense.csv";
  const fs::path samples = *root_ / "samples.csv";
  const std::string common = "export --network " + snapshot().string() + " --pairs " +
                             pairs.string() + " --out ";
  const CommandResult run = RunCmaps(common + dense.string() + " --level vertices");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  // The snapshot's per-shape data: no eigensolve ("spectra" stage) at export time.
  EXPECT_THAT(run.output, HasSubstr("dense maps"));
  EXPECT_THAT(run.output, Not(HasSubstr("spectra")));
  ASSERT_EQ(RunCmaps(common + samples.string() + " --level samples").exit_status, 0);

  const int source_vertices = OffVertexCount(shapes() / "figure_00.off");
  const int target_vertices = OffVertexCount(shapes() / "figure_01.off");
  ASSERT_GT(source_vertices, 0);
  ASSERT_GT(target_vertices, 0);
  // Images of the sample-level map: sample vertices of figure_01 only.
  std::set<int> sample_images;
  std::ifstream sample_in(samples);
  std::string line;
  std::getline(sample_in, line);
  while (std::getline(sample_in, line)) {
    if (line.rfind("figure_00,figure_01,", 0) == 0) {
      sample_images.insert(std::stoi(line.substr(line.rfind(',') + 1)));
    }
  }
  ASSERT_FALSE(sample_images.empty());

  std::ifstream in(dense);
  std::getline(in, line);
  EXPECT_EQ(line, "source_shape,target_shape,source_vertex,target_vertex");
  std::set<int> sources_to_01, sources_to_00;
  int off_sample_images = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string source, target, a, b;
    std::getline(fields, source, ',');
    std::getline(fields, target, ',');
    std::getline(fields, a, ',');
    std::getline(fields, b, ',');
    const int v = std::stoi(a), w = std::stoi(b);
    ASSERT_EQ(source, "figure_00");
    ASSERT_GE(v, 0);
    ASSERT_LT(v, source_vertices);
    if (target == "figure_00") {
      EXPECT_EQ(w, v) << "a shape maps to itself by the identity";
      sources_to_00.insert(v);
    } else {
      ASSERT_EQ(target, "figure_01");
      ASSERT_GE(w, 0);
      ASSERT_LT(w, target_vertices);
      sources_to_01.insert(v);
      off_sample_images += sample_images.count(w) == 0;
    }
  }
  // One row per source vertex and pair.
  EXPECT_EQ(static_cast<int>(sources_to_01.size()), source_vertices);
  EXPECT_EQ(static_cast<int>(sources_to_00.size()), source_vertices);
  // Dense: most images are not sample vertices (64 samples of ~500 vertices).
  EXPECT_GT(off_sample_images, source_vertices / 2);
  for (const auto& entry : fs::directory_iterator(*root_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << entry.path();
  }
}

// Writes `bytes` to `path` (binary, so NUL bytes stay).
void WriteBytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Every output is checked before any work: the build never reaches its report line.
TEST_F(CliTest, BuildRefusesAnOutputThatIsOneOfItsInputs) {
  const fs::path dir = WithExtraFile("maps.csv", "not read");
  const std::string mesh_before = test::ReadFileBytes(dir / "figure_00.off");
  const std::string build = "build --quiet --samples 16 --max-bases 1 --shapes ";
  const CommandResult mesh =
      RunCmaps(build + dir.string() + " --out " + (dir / "figure_00.off").string());
  EXPECT_EQ(mesh.exit_status, 1) << mesh.output;
  EXPECT_THAT(mesh.output, HasSubstr("same file as the input"));
  EXPECT_THAT(mesh.output, Not(HasSubstr("8 shapes")));
  EXPECT_EQ(test::ReadFileBytes(dir / "figure_00.off"), mesh_before);
  // Through another spelling of the path, and for the initial maps.
  const CommandResult dotted =
      RunCmaps(build + dir.string() + " --out " + (dir / "." / "figure_01.off").string());
  EXPECT_EQ(dotted.exit_status, 1) << dotted.output;
  const CommandResult csv =
      RunCmaps(build + dir.string() + " --initial-maps " + (dir / "maps.csv").string() +
               " --out " + (dir / "maps.csv").string());
  EXPECT_EQ(csv.exit_status, 1) << csv.output;
  EXPECT_THAT(csv.output, HasSubstr("--initial-maps"));
  EXPECT_EQ(test::ReadFileBytes(dir / "maps.csv"), "not read");
}

TEST_F(CliTest, BuildRefusesBadOutputsBeforeAnyWork) {
  const fs::path dir = *root_ / "bad_outputs";
  fs::create_directories(dir / "folder.cmaps");
  const fs::path fifo = dir / "pipe.cmaps";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_symlink("pipe.cmaps", dir / "link_to_pipe.cmaps");
  const std::string build =
      "build --quiet --samples 16 --max-bases 1 --shapes " + shapes().string();
  const struct {
    std::string flags;
    const char* says;
  } cases[] = {
      {" --out " + (dir / "o.cmaps").string() + " --summary " +
           (dir / "o.cmaps").string(),
       "same file as --out"},
      {" --out " + (dir / "folder.cmaps").string(), "a folder"},
      {" --out " + fifo.string(), "a FIFO"},
      {" --out " + (dir / "link_to_pipe.cmaps").string(), "a FIFO"},
      {" --out " + (dir / "missing" / "o.cmaps").string(), "missing"},
      {" --out " + (dir / "o.cmaps").string() + " --summary " +
           (dir / "missing" / "s.json").string(),
       "--summary"},
  };
  for (const auto& c : cases) {
    const CommandResult run = RunCmaps(build + c.flags);
    EXPECT_EQ(run.exit_status, 1) << c.flags << "\n" << run.output;
    EXPECT_THAT(run.output, HasSubstr(c.says)) << c.flags;
    EXPECT_THAT(run.output, Not(HasSubstr("8 shapes"))) << "the build ran: " << c.flags;
    EXPECT_FALSE(fs::exists(dir / "o.cmaps")) << c.flags;
  }
  EXPECT_EQ(fs::symlink_status(fifo).type(), fs::file_type::fifo);
  EXPECT_TRUE(fs::is_directory(dir / "folder.cmaps"));
  EXPECT_TRUE(fs::is_symlink(dir / "link_to_pipe.cmaps"));
}

TEST_F(CliTest, ExportRefusesToWriteOverItsInputs) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path dir = *root_ / "export_inputs";
  fs::create_directories(dir);
  const fs::path network = dir / "net.cmaps";
  fs::copy_file(snapshot(), network);
  const fs::path pairs = dir / "pairs.txt";
  WriteBytes(pairs, "figure_00,figure_01\n");
  const std::string snapshot_before = test::ReadFileBytes(network);
  const CommandResult over_network =
      RunCmaps("export --network " + network.string() + " --level samples --out " +
               network.string());
  EXPECT_EQ(over_network.exit_status, 1) << over_network.output;
  EXPECT_THAT(over_network.output, HasSubstr("--network"));
  EXPECT_EQ(test::ReadFileBytes(network), snapshot_before);
  const CommandResult over_pairs =
      RunCmaps("export --network " + network.string() + " --pairs " + pairs.string() +
               " --out " + pairs.string());
  EXPECT_EQ(over_pairs.exit_status, 1) << over_pairs.output;
  EXPECT_THAT(over_pairs.output, HasSubstr("--pairs"));
  EXPECT_EQ(test::ReadFileBytes(pairs), "figure_00,figure_01\n");
}

TEST_F(CliTest, TransferRefusesToWriteOverItsAttribute) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path attribute = *root_ / "values.csv";
  WriteBytes(attribute, "vertex,value\n0,1\n");
  const CommandResult run =
      RunCmaps("transfer --network " + snapshot().string() +
               " --source figure_00 --target figure_01 --attribute " +
               attribute.string() + " --out " + attribute.string());
  EXPECT_EQ(run.exit_status, 1) << run.output;
  EXPECT_THAT(run.output, HasSubstr("(--attribute)"));
  EXPECT_EQ(test::ReadFileBytes(attribute), "vertex,value\n0,1\n");
}

TEST_F(CliTest, OutputThroughASymbolicLinkReplacesTheLinksTarget) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path dir = *root_ / "link_output";
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "maps.csv") << "old";
  fs::create_symlink("real/maps.csv", dir / "latest.csv");
  const CommandResult run = RunCmaps("export --network " + snapshot().string() +
                                     " --initial --out " + (dir / "latest.csv").string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_TRUE(fs::is_symlink(dir / "latest.csv"));
  EXPECT_THAT(test::ReadFileBytes(dir / "real" / "maps.csv"),
              ::testing::StartsWith("source_shape,target_shape"));
}

TEST_F(CliTest, ExportWritesARepeatedPairOnce) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path pairs = *root_ / "repeated_pairs.txt";
  std::string text = "\xEF\xBB\xBFsource_shape,target_shape\r\n";  // a BOM and CRLF
  for (int i = 0; i < 5000; ++i) text += "figure_00,figure_01\r\n";
  text += "figure_01,figure_00\n";
  WriteBytes(pairs, text);
  const fs::path csv = *root_ / "repeated.csv";
  const CommandResult run =
      RunCmaps("export --network " + snapshot().string() + " --level samples --pairs " +
               pairs.string() + " --out " + csv.string());
  ASSERT_EQ(run.exit_status, 0) << run.output;
  EXPECT_THAT(run.output,
              HasSubstr("4999 repeated pair(s) exported once (first at line 3)"));
  std::ifstream in(csv);
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 1 + 2 * 64);  // header, two distinct pairs of 64 samples
}

TEST_F(CliTest, PairsErrorsAreShortAndWhole) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path huge = *root_ / "huge_line.txt";
  WriteBytes(huge, "figure_00," + std::string(10'000'000, 'x') + "\n");
  const std::string common = "export --network " + snapshot().string() + " --out " +
                             (*root_ / "never.csv").string() + " --pairs ";
  const CommandResult long_line = RunCmaps(common + huge.string());
  EXPECT_EQ(long_line.exit_status, 1);
  EXPECT_THAT(long_line.output, HasSubstr("huge_line.txt:1: longer than 4096"));
  EXPECT_LT(long_line.output.size(), 400u);
  const fs::path wide = *root_ / "wide_name.txt";
  WriteBytes(wide, "figure_00," + std::string(3000, 'y') + "\n");
  const CommandResult unknown = RunCmaps(common + wide.string());
  EXPECT_EQ(unknown.exit_status, 1);
  EXPECT_THAT(unknown.output, HasSubstr("wide_name.txt:1: unknown shape 'yyy"));
  EXPECT_LT(unknown.output.size(), 400u);
  const fs::path nul = *root_ / "nul.txt";
  WriteBytes(nul, std::string("figure_00,figure_01\nfigure_00,fig\0ure_02\n", 41));
  const CommandResult with_nul = RunCmaps(common + nul.string());
  EXPECT_EQ(with_nul.exit_status, 1);
  EXPECT_THAT(with_nul.output, HasSubstr("nul.txt:2: unknown shape 'fig\\0ure_02'"));
  EXPECT_FALSE(fs::exists(*root_ / "never.csv"));
}

TEST_F(CliTest, LookupChecksEveryIdBeforePrintingAnyRow) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const CommandResult run =
      RunCmaps("lookup --network " + snapshot().string() +
               " --source figure_00 --target figure_01 --vertex 1 2 99999");
  EXPECT_EQ(run.exit_status, 1);
  EXPECT_THAT(run.output, HasSubstr("99999"));
  EXPECT_THAT(run.output, Not(HasSubstr("figure_00>"))) << run.output;
  EXPECT_THAT(run.output, Not(HasSubstr("source_vertex"))) << run.output;
}

TEST_F(CliTest, NamesThatCsvCannotHoldAreRefused) {
  const std::string mesh = test::ReadFileBytes(shapes() / "figure_00.off");
  int k = 0;
  for (const std::string name : {"a,b", "line\nbreak", "ctl\x01"}) {
    const fs::path dir = WithExtraFile("bad_name_" + std::to_string(k++) + ".txt", "");
    WriteBytes(dir / (name + ".off"), mesh);
    const CommandResult run =
        RunCmaps("build --quiet --samples 16 --max-bases 1 --shapes " + dir.string() +
                 " --out " + (dir / "o.cmaps").string());
    EXPECT_EQ(run.exit_status, 1) << run.output;
    EXPECT_THAT(run.output, HasSubstr("shape name '")) << name;
    EXPECT_THAT(run.output, HasSubstr("written unquoted in CSV")) << name;
    EXPECT_FALSE(fs::exists(dir / "o.cmaps"));
  }
}

TEST_F(CliTest, StatsAndLookup) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const CommandResult stats = RunCmaps("stats --network " + snapshot().string());
  EXPECT_EQ(stats.exit_status, 0) << stats.output;
  EXPECT_THAT(stats.output, HasSubstr("(base)"));
  const CommandResult json = RunCmaps("stats --json --network " + snapshot().string());
  EXPECT_THAT(json.output, HasSubstr("\"per_shape\""));
  const CommandResult lookup =
      RunCmaps("lookup --network " + snapshot().string() +
               " --source figure_00 --target figure_01 --vertex 0 5 --sample 3");
  EXPECT_EQ(lookup.exit_status, 0) << lookup.output;
  EXPECT_THAT(lookup.output, HasSubstr("figure_00>"));
  const CommandResult bad =
      RunCmaps("lookup --network " + snapshot().string() +
               " --source figure_00 --target figure_01 --vertex 999999");
  EXPECT_EQ(bad.exit_status, 1);
  EXPECT_THAT(bad.output, HasSubstr("not a vertex"));
}

TEST_F(CliTest, CorruptSnapshotIsRefusedClearly) {
  ASSERT_EQ(build_->exit_status, 0) << build_->output;
  const fs::path corrupt = *root_ / "corrupt.cmaps";
  std::string bytes = test::ReadFileBytes(snapshot());
  bytes.resize(bytes.size() / 2);
  std::ofstream(corrupt, std::ios::binary) << bytes;
  const CommandResult run = RunCmaps("stats --network " + corrupt.string());
  EXPECT_EQ(run.exit_status, 1);
  EXPECT_THAT(run.output, HasSubstr("corrupt.cmaps"));
}

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(RunCmaps("build --shapes x").exit_status, 2);
  EXPECT_EQ(RunCmaps("build --out y --bogus").exit_status, 2);
  EXPECT_EQ(RunCmaps("export --network x").exit_status, 2);
  EXPECT_EQ(RunCmaps("frobnicate").exit_status, 2);
  EXPECT_EQ(RunCmaps("help").exit_status, 0);
}

TEST_F(CliTest, MissingInputFailsWithOne) {
  const CommandResult run = RunCmaps("build --shapes /nonexistent/q.off --out " +
                                     (*root_ / "o.cmaps").string());
  EXPECT_EQ(run.exit_status, 1);
  EXPECT_THAT(run.output, HasSubstr("/nonexistent/q.off"));
}

}  // namespace
}  // namespace cmaps
