// A grouped bar chart as a standalone SVG document, written by hand (no plotting library):
// one bar per series and point, points grouped along x, a y axis with ticks and grid, a title,
// a legend, and a <title> tooltip on every bar. Infinite values are drawn to the top of the
// plot and labelled "inf"; NaN values draw no bar.
#pragma once

#include <string>
#include <vector>

namespace dmvr {

struct ChartPoint {
  std::string label;           // under the point's bars (may be empty)
  std::vector<double> values;  // one per series
};

struct ChartGroup {
  std::string label;  // under the group
  std::vector<ChartPoint> points;
};

struct BarChart {
  std::string title, x_label, y_label;
  std::vector<std::string> series;  // legend entries, one colour each
  std::vector<ChartGroup> groups;
};

// Values must be >= 0 (or infinite); the y axis starts at 0.
std::string svg_bar_chart(const BarChart& chart);

}  // namespace dmvr
