// Tests that the curve plot is a well-formed SVG with the series, axes and legend.
#include "cmaps/eval/curve_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace cmaps {
namespace {

using ::testing::HasSubstr;

// A minimal XML well-formedness check: balanced, properly nested tags, quoted
// attributes, no stray '<' or '&' in text. Returns the element names in document
// order and the concatenated (still escaped) text, or an error message.
struct ParsedXml {
  std::string error;
  std::vector<std::string> elements;
  std::map<std::string, int> counts;
  std::string text;
};

ParsedXml ParseXml(const std::string& xml) {
  ParsedXml out;
  std::vector<std::string> stack;
  size_t i = 0;
  if (xml.rfind("<?xml", 0) == 0) i = xml.find("?>") + 2;
  while (i < xml.size()) {
    if (xml[i] != '<') {
      const size_t next = xml.find('<', i);
      const std::string text = xml.substr(i, next - i);
      for (size_t a = text.find('&'); a != std::string::npos; a = text.find('&', a + 1)) {
        const size_t semi = text.find(';', a);
        const std::string entity = text.substr(a, semi - a + 1);
        if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" &&
            entity != "&quot;" && entity != "&apos;") {
          out.error = "bad entity " + entity;
          return out;
        }
      }
      if (text.find('>') != std::string::npos) {
        out.error = "stray '>' in text";
        return out;
      }
      out.text += text;
      if (next == std::string::npos) break;
      i = next;
      continue;
    }
    const size_t close = xml.find('>', i);
    if (close == std::string::npos) {
      out.error = "unterminated tag";
      return out;
    }
    std::string tag = xml.substr(i + 1, close - i - 1);
    i = close + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) {
        out.error = "mismatched </" + name + ">";
        return out;
      }
      stack.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    const size_t name_end = tag.find_first_of(" \t\n");
    const std::string name = tag.substr(0, name_end);
    if (name.empty()) {
      out.error = "empty tag name";
      return out;
    }
    // Attributes: name="value" pairs separated by blanks.
    size_t p = name_end == std::string::npos ? tag.size() : name_end;
    while (p < tag.size()) {
      while (p < tag.size() && isspace(static_cast<unsigned char>(tag[p]))) ++p;
      if (p >= tag.size()) break;
      const size_t eq = tag.find('=', p);
      if (eq == std::string::npos || eq + 1 >= tag.size() || tag[eq + 1] != '"') {
        out.error = "unquoted attribute in <" + name + ">";
        return out;
      }
      const size_t end_quote = tag.find('"', eq + 2);
      if (end_quote == std::string::npos) {
        out.error = "unterminated attribute in <" + name + ">";
        return out;
      }
      if (tag.substr(eq + 2, end_quote - eq - 2).find('<') != std::string::npos) {
        out.error = "'<' in attribute";
        return out;
      }
      p = end_quote + 1;
    }
    if (stack.empty() && !out.elements.empty()) {
      out.error = "more than one root element";
      return out;
    }
    out.elements.push_back(name);
    ++out.counts[name];
    if (!self_closing) stack.push_back(name);
  }
  if (!stack.empty()) out.error = "unclosed <" + stack.back() + ">";
  return out;
}

std::vector<CurveSeries> TwoSeries() {
  ErrorSummary good, bad;
  for (int i = 0; i <= kCurveSteps; ++i) {
    good.thresholds.push_back(CurveThreshold(i));
    good.cumulative.push_back(std::min(1.0, 8.0 * CurveThreshold(i)));
  }
  bad = good;
  for (double& c : bad.cumulative) c *= 0.5;
  return {CurveFromSummary("Ours <sync> & co", good),
          CurveFromSummary("initial maps", bad)};
}

TEST(CurvePlotTest, WellFormedSvgWithSeriesAxesAndLegend) {
  CurvePlotOptions options;
  options.title = "faust5k, 300 pairs";
  absl::StatusOr<std::string> svg = RenderCurvesSvg(TwoSeries(), options);
  ASSERT_TRUE(svg.ok()) << svg.status();
  const ParsedXml xml = ParseXml(*svg);
  ASSERT_EQ(xml.error, "") << *svg;
  ASSERT_FALSE(xml.elements.empty());
  EXPECT_EQ(xml.elements.front(), "svg");
  EXPECT_EQ(xml.counts.at("polyline"), 2);
  EXPECT_THAT(*svg, HasSubstr("xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(xml.text, HasSubstr("Ours &lt;sync&gt; &amp; co"));
  EXPECT_THAT(xml.text, HasSubstr("initial maps"));
  EXPECT_THAT(xml.text, HasSubstr("geodesic error / sqrt(area)"));
  EXPECT_THAT(xml.text, HasSubstr("% correspondences"));
  EXPECT_THAT(xml.text, HasSubstr("faust5k, 300 pairs"));
  // Ticks: 0, 0.05, ..., 0.25 on x and 0..100 on y.
  for (const char* tick : {">0.05<", ">0.25<", ">100<", ">60<"}) {
    EXPECT_THAT(*svg, HasSubstr(tick));
  }
  EXPECT_THAT(*svg, HasSubstr("class=\"legend\""));
}

TEST(CurvePlotTest, PointsStayInsideThePlotArea) {
  CurveSeries series{"wide", {0.0, 0.1, 0.5}, {-0.2, 0.5, 1.7}};
  CurvePlotOptions options;
  options.width = 400;
  options.height = 300;
  absl::StatusOr<std::string> svg = RenderCurvesSvg({&series, 1}, options);
  ASSERT_TRUE(svg.ok()) << svg.status();
  const size_t at = svg->find("points=\"");
  ASSERT_NE(at, std::string::npos);
  const std::string points = svg->substr(at + 8, svg->find('"', at + 8) - at - 8);
  // 0.5 is beyond max_error: two points remain, with coordinates inside the canvas.
  std::istringstream in(points);
  std::string point;
  int n = 0;
  while (in >> point) {
    const double x = std::stod(point.substr(0, point.find(',')));
    const double y = std::stod(point.substr(point.find(',') + 1));
    EXPECT_GE(x, 0);
    EXPECT_LE(x, 400);
    EXPECT_GE(y, 0);
    EXPECT_LE(y, 300);
    ++n;
  }
  EXPECT_EQ(n, 2);
}

TEST(CurvePlotTest, RejectsBadInput) {
  EXPECT_TRUE(CurvePlotOptions{}.Validate().ok());
  CurvePlotOptions tiny;
  tiny.width = 10;
  EXPECT_FALSE(tiny.Validate().ok());
  CurvePlotOptions no_range;
  no_range.max_error = 0.0;
  EXPECT_FALSE(RenderCurvesSvg({}, no_range).ok());
  CurveSeries mismatched{"m", {0.0, 0.1}, {0.5}};
  EXPECT_FALSE(RenderCurvesSvg({&mismatched, 1}).ok());
  CurveSeries empty{"e", {}, {}};
  EXPECT_FALSE(RenderCurvesSvg({&empty, 1}).ok());
  CurveSeries nan{"n", {0.0}, {std::nan("")}};
  EXPECT_FALSE(RenderCurvesSvg({&nan, 1}).ok());
  // No series at all is still a valid (empty) plot.
  absl::StatusOr<std::string> svg = RenderCurvesSvg({});
  ASSERT_TRUE(svg.ok());
  EXPECT_EQ(ParseXml(*svg).error, "");
}

TEST(CurvePlotTest, WritesTheFile) {
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "cmaps_curves.svg";
  const std::vector<CurveSeries> series = TwoSeries();
  ASSERT_TRUE(WriteCurvesSvg(path, series).ok());
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(ParseXml(text).error, "");
  EXPECT_THAT(text, HasSubstr("initial maps"));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cmaps
