// Spectrum and matcher options small enough for the matcher's tests: 60 eigenpairs,
// reduced operators of 30 functions, 400 ZoomOut points, ZoomOut up to 60 functions.
#ifndef CMAPS_TESTS_TESTING_SMALL_SPECTRA_H_
#define CMAPS_TESTS_TESTING_SMALL_SPECTRA_H_

#include "cmaps/initial/pairwise_matcher.h"
#include "cmaps/initial/shape_spectrum.h"

namespace cmaps::test {

inline SpectrumOptions SmallSpectrum() {
  SpectrumOptions options;
  options.eigen.num_eigenpairs = 60;
  options.operator_size = 30;
  options.num_points = 400;
  return options;
}

inline MatcherOptions SmallMatcher() {
  MatcherOptions options;
  options.zoomout.final_size = 60;
  return options;
}

}  // namespace cmaps::test

#endif  // CMAPS_TESTS_TESTING_SMALL_SPECTRA_H_
