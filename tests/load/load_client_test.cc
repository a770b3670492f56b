// cmaps-load's parts: only loopback addresses are accepted, the histogram's buckets
// and quantiles, the options' rules, and the --tls-ca file's checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "histogram.h"
#include "load_options.h"
#include "loopback.h"
#include "testing/fifo.h"
#include "testing/mesh_files.h"
#include "tls_credentials.h"

namespace cmaps::load {
namespace {

TEST(LoopbackTest, AcceptsLoopbackOnly) {
  for (const char* ok : {"127.0.0.1:50051", "127.9.8.7:1", "localhost:80", "[::1]:50051",
                         "ipv4:127.0.0.1:5", "ipv6:[::1]:5"}) {
    EXPECT_TRUE(CheckLoopbackAddress(ok).ok()) << ok;
  }
  for (const char* bad :
       {"10.0.0.1:50051", "192.168.1.2:80", "172.16.0.1:1", "8.8.8.8:53", "0.0.0.0:1",
        "[::]:1", "[fe80::1]:1", "example.com:80", "127.0.0.1", "127.0.0.1:0",
        "127.0.0.1:70000", "unix:/tmp/socket", "localhost.evil.com:1", "[::1]"}) {
    EXPECT_FALSE(CheckLoopbackAddress(bad).ok()) << bad;
  }
}

TEST(HistogramTest, BucketsCoverEveryValueWithSmallRelativeError) {
  for (uint64_t value : {0ull, 1ull, 127ull, 128ull, 129ull, 1000ull, 123456789ull,
                         (1ull << 40) + 12345, ~0ull}) {
    const int bucket = LogHistogram::BucketOf(value);
    EXPECT_LE(LogHistogram::BucketLow(bucket), value);
    EXPECT_GE(LogHistogram::BucketHigh(bucket), value);
    EXPECT_LE(LogHistogram::BucketHigh(bucket) - LogHistogram::BucketLow(bucket),
              value / 64 + 1);
  }
}

TEST(HistogramTest, QuantilesAndMerge) {
  LogHistogram a, b;
  for (uint64_t v = 1; v <= 1000; ++v) a.Record(v * 1000);  // 1 us .. 1 ms
  for (uint64_t v = 1; v <= 1000; ++v) b.Record(v * 1000 + 1'000'000);
  EXPECT_NEAR(a.Quantile(0.5), 500'000, 500'000 * 0.02);
  EXPECT_NEAR(a.Quantile(0.99), 990'000, 990'000 * 0.02);
  a.Merge(b);
  EXPECT_EQ(a.count(), 2000u);
  EXPECT_EQ(a.max(), 2'000'000u);
  EXPECT_NEAR(a.Quantile(0.5), 1'000'000, 1'000'000 * 0.02);
  EXPECT_NEAR(a.Quantile(0.999), 1'998'000, 1'998'000 * 0.02);
  EXPECT_EQ(LogHistogram().Quantile(0.5), 0u);
}

TEST(LoadOptionsTest, RefusesNonLoopbackAndBadCombinations) {
  bool help = false;
  EXPECT_FALSE(ParseLoadOptions({"--server", "10.1.2.3:50051"}, &help).ok());
  EXPECT_FALSE(ParseLoadOptions({}, &help).ok());  // neither --server nor --spawn-server
  EXPECT_FALSE(
      ParseLoadOptions({"--server", "127.0.0.1:1", "--spawn-server"}, &help).ok());
  EXPECT_FALSE(ParseLoadOptions({"--server", "127.0.0.1:1", "--verify"}, &help).ok());
  EXPECT_FALSE(
      ParseLoadOptions({"--server", "127.0.0.1:1", "--swap-at", "1"}, &help).ok());
  EXPECT_FALSE(ParseLoadOptions({"--spawn-server", "--scenario", "nope"}, &help).ok());
  const absl::StatusOr<LoadOptions> options = ParseLoadOptions(
      {"--spawn-server", "--scenario", "lookup,transfer", "--swap-at", "2"}, &help);
  ASSERT_TRUE(options.ok()) << options.status();
  EXPECT_EQ(options->scenarios, (std::vector<std::string>{"lookup", "transfer"}));
  EXPECT_TRUE(options->build);
  EXPECT_EQ(ParseLoadOptions({"--spawn-server"}, &help)->scenarios.size(), 6u);
}

TEST(TlsCredentialsTest, AFifoIsRefusedAtOnceNamingIt) {
  const std::filesystem::path fifo = test::TestDir() / "ca.pem";
  const absl::Status status = test::ReadFromFifo(
      fifo, [](const auto& path) { return ChannelCredentials(path).status(); });
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()),
              ::testing::HasSubstr("--tls-ca " + fifo.string() +
                                   ": not a regular file (a FIFO)"));
}

TEST(TlsCredentialsTest, AMissingFileOrOneWithoutACertificateIsRefused) {
  const std::filesystem::path missing = test::TestDir() / "missing.pem";
  absl::Status status = ChannelCredentials(missing).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound) << status;
  EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr(missing.string()));

  const std::filesystem::path key = test::TestDir() / "key.pem";
  std::ofstream(key) << "-----BEGIN PRIVATE KEY-----\nAAAA\n-----END PRIVATE KEY-----\n";
  status = ChannelCredentials(key).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;
  EXPECT_THAT(std::string(status.message()), ::testing::HasSubstr("no PEM certificate"));

  status = ChannelCredentials(test::TestDir()).status();  // a folder
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << status;

  EXPECT_TRUE(ChannelCredentials("").ok());  // plaintext
}

}  // namespace
}  // namespace cmaps::load
