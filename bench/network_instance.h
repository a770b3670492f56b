// The synthetic collections of the network benchmarks (network_bench, network_scale):
// noisy, re-ordered copies of one random 3D point cloud with M = 512 samples and
// Euclidean distances, base maps from the ground truth with random errors and torn
// (scrambled) regions.
#ifndef CMAPS_BENCH_NETWORK_INSTANCE_H_
#define CMAPS_BENCH_NETWORK_INSTANCE_H_

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "cmaps/network/network.h"
#include "cmaps/shape/shape.h"
#include "testing/network_collections.h"

namespace cmaps::bench {

inline constexpr int kSamples = 512;

struct Instance {
  std::vector<Shape> shapes;
  std::vector<BaseMaps> bases;
  double sigma = 0.0;
  std::unique_ptr<Network> network;
  NetworkSummary summary;
};

// n shapes, |B| = 3 (n <= 20) or 5 bases; 2% random errors per map, and on every
// second base a scrambled region of 10% (consistent X/Y, so align_2 likes it).
inline Instance MakeInstance(int n) {
  std::mt19937_64 rng(42 + n);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 0.01);
  Eigen::MatrixX3d cloud(kSamples, 3);
  for (int p = 0; p < kSamples; ++p) {
    for (int d = 0; d < 3; ++d) cloud(p, d) = unit(rng);
  }
  Instance inst;
  std::vector<std::vector<int>> truth(n), inverse(n);
  for (int i = 0; i < n; ++i) {
    truth[i].resize(kSamples);
    std::iota(truth[i].begin(), truth[i].end(), 0);
    std::shuffle(truth[i].begin(), truth[i].end(), rng);
    inverse[i].resize(kSamples);
    Eigen::MatrixX3d x(kSamples, 3);
    for (int p = 0; p < kSamples; ++p) {
      inverse[i][truth[i][p]] = p;
      for (int d = 0; d < 3; ++d) x(p, d) = cloud(truth[i][p], d) + gauss(rng);
    }
    inst.shapes.push_back(test::ShapeFromPoints(x));
  }
  inst.sigma = CollectionSigma(inst.shapes);
  const int num_bases = n <= 20 ? 3 : 5;
  for (int k = 0; k < num_bases; ++k) {
    BaseMaps maps;
    maps.base = k * (n / num_bases);
    const int b = maps.base;
    maps.x.resize(n);
    maps.y.resize(n);
    for (int j = 0; j < n; ++j) {
      if (j == b) continue;
      auto image = [&](int from, int p, int to) {
        return unit(rng) < 0.02 ? static_cast<int>(rng() % kSamples)
                                : inverse[to][truth[from][p]];
      };
      for (int u = 0; u < kSamples; ++u) maps.x[j].push_back(image(b, u, j));
      for (int s = 0; s < kSamples; ++s) maps.y[j].push_back(image(j, s, b));
      if (k % 2 == 1) {  // torn region: the 51 samples nearest to a random centre
        const int centre = static_cast<int>(rng() % kSamples);
        std::vector<int> region(kSamples);
        std::iota(region.begin(), region.end(), 0);
        std::partial_sort(region.begin(), region.begin() + 51, region.end(),
                          [&](int a, int c) {
                            return inst.shapes[b].distances(centre, a) <
                                   inst.shapes[b].distances(centre, c);
                          });
        region.resize(51);
        std::vector<int> images;
        for (int u : region) images.push_back(maps.x[j][u]);
        std::shuffle(images.begin(), images.end(), rng);
        for (size_t q = 0; q < region.size(); ++q) {
          maps.x[j][region[q]] = images[q];
          maps.y[j][images[q]] = region[q];
        }
      }
    }
    inst.bases.push_back(std::move(maps));
  }
  return inst;
}

}  // namespace cmaps::bench

#endif  // CMAPS_BENCH_NETWORK_INSTANCE_H_
