#include "svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace dmvr {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string value_text(double v) {
  if (std::isinf(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string tick_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string tooltip(const ChartGroup& g, const ChartPoint& p, const std::string& series,
                    double v) {
  std::string s = g.label;
  if (!p.label.empty()) s += ", " + p.label;
  s += ": ";
  if (!series.empty()) s += series + " ";
  return s + value_text(v);
}

const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"};

}  // namespace

std::string svg_bar_chart(const BarChart& chart) {
  const std::size_t n_series = std::max<std::size_t>(chart.series.size(), 1);
  // Geometry (pixels).
  const double bar_w = 9, point_gap = 6, group_gap = 22, inf_band = 26;
  const double left = 70, right = 20, top = 70, plot_h = 280;
  const double point_w = bar_w * static_cast<double>(n_series);
  // A group is as wide as its bars or its label, whichever is wider.
  const auto bars_width = [&](const ChartGroup& g) {
    return static_cast<double>(g.points.size()) * (point_w + point_gap) - point_gap;
  };
  const auto group_width = [&](const ChartGroup& g) {
    return std::max(bars_width(g), 7.0 * static_cast<double>(g.label.size()));
  };
  std::size_t longest_label = 0;
  double plot_w = group_gap;
  for (const ChartGroup& g : chart.groups) {
    plot_w += group_width(g) + group_gap;
    for (const ChartPoint& p : g.points) longest_label = std::max(longest_label, p.label.size());
  }
  double legend_w = 0;
  for (const std::string& s : chart.series) legend_w += 17 + 6.5 * static_cast<double>(s.size()) + 24;
  plot_w = std::max({plot_w, legend_w, 380.0});
  const double label_h = 6.0 * static_cast<double>(longest_label) * 0.8;  // text at -55 degrees
  const double bottom = 16 + label_h + 24 + 26;
  const double width = left + plot_w + right, height = top + plot_h + bottom;
  const double x0 = left, y0 = top + plot_h;  // the origin

  // y scale: 0 .. y_max for finite values; the band above it holds infinite ones.
  double finite_max = 0;
  for (const ChartGroup& g : chart.groups)
    for (const ChartPoint& p : g.points)
      for (double v : p.values)
        if (std::isfinite(v)) finite_max = std::max(finite_max, v);
  double step = 5;
  for (double s : {5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0}) {
    step = s;
    if (std::ceil(finite_max / s) <= 8) break;
  }
  const double y_max = std::max(step, step * std::ceil(finite_max / step));
  const auto y_of = [&](double v) { return y0 - v / y_max * (plot_h - inf_band); };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width) << "\" height=\""
    << num(height) << "\" viewBox=\"0 0 " << num(width) << " " << num(height)
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << num(left) << "\" y=\"22\" font-size=\"15\" font-weight=\"bold\">"
    << xml_escape(chart.title) << "</text>\n";

  // Legend, one entry per series, under the title.
  double lx = left;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    o << "<rect x=\"" << num(lx) << "\" y=\"36\" width=\"12\" height=\"12\" fill=\""
      << kColours[s % 5] << "\"/>\n";
    o << "<text x=\"" << num(lx + 17) << "\" y=\"46\">" << xml_escape(chart.series[s])
      << "</text>\n";
    lx += 17 + 6.5 * static_cast<double>(chart.series[s].size()) + 24;
  }

  // Grid, y ticks, the infinity band and the axes.
  for (double v = 0; v <= y_max + 1e-9; v += step) {
    o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(y_of(v)) << "\" x2=\"" << num(x0 + plot_w)
      << "\" y2=\"" << num(y_of(v)) << "\" stroke=\"#dddddd\"/>\n";
    o << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(y_of(v) + 4)
      << "\" text-anchor=\"end\">" << tick_text(v) << "</text>\n";
  }
  o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(top) << "\" x2=\"" << num(x0 + plot_w)
    << "\" y2=\"" << num(top) << "\" stroke=\"#999999\" stroke-dasharray=\"4 3\"/>\n";
  o << "<text x=\"" << num(x0 - 6) << "\" y=\"" << num(top + 4)
    << "\" text-anchor=\"end\">inf</text>\n";
  o << "<text x=\"" << num(x0 + plot_w) << "\" y=\"" << num(top - 5)
    << "\" text-anchor=\"end\" font-size=\"10\" fill=\"#666666\">"
       "bars reaching the dashed line: identical images (infinite PSNR)</text>\n";
  o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(top) << "\" x2=\"" << num(x0) << "\" y2=\""
    << num(y0) << "\" stroke=\"black\"/>\n";
  o << "<line x1=\"" << num(x0) << "\" y1=\"" << num(y0) << "\" x2=\"" << num(x0 + plot_w)
    << "\" y2=\"" << num(y0) << "\" stroke=\"black\"/>\n";
  o << "<text transform=\"translate(18," << num(top + plot_h / 2) << ") rotate(-90)\""
       " text-anchor=\"middle\">"
    << xml_escape(chart.y_label) << "</text>\n";

  // Bars, point labels, group labels.
  double x = x0 + group_gap;
  for (const ChartGroup& g : chart.groups) {
    const double gx = x, gx_end = x + group_width(g);
    x += (group_width(g) - bars_width(g)) / 2;
    for (const ChartPoint& p : g.points) {
      for (std::size_t s = 0; s < p.values.size(); ++s) {
        const double v = p.values[s];
        if (std::isnan(v)) continue;
        const double yt = std::isinf(v) ? top : y_of(v);
        o << "<rect x=\"" << num(x + bar_w * static_cast<double>(s)) << "\" y=\"" << num(yt)
          << "\" width=\"" << num(bar_w - 1) << "\" height=\"" << num(y0 - yt) << "\" fill=\""
          << kColours[s % 5] << "\"><title>"
          << xml_escape(tooltip(g, p, s < chart.series.size() ? chart.series[s] : "", v))
          << "</title></rect>\n";
      }
      const double cx = x + point_w / 2;
      o << "<text transform=\"translate(" << num(cx + 3) << "," << num(y0 + 10)
        << ") rotate(-55)\" text-anchor=\"end\" font-size=\"10\">" << xml_escape(p.label)
        << "</text>\n";
      x += point_w + point_gap;
    }
    const double ly = y0 + 16 + label_h;
    o << "<line x1=\"" << num(gx) << "\" y1=\"" << num(ly) << "\" x2=\"" << num(gx_end)
      << "\" y2=\"" << num(ly) << "\" stroke=\"#444444\"/>\n";
    o << "<text x=\"" << num((gx + gx_end) / 2) << "\" y=\"" << num(ly + 15)
      << "\" text-anchor=\"middle\" font-weight=\"bold\">" << xml_escape(g.label) << "</text>\n";
    x = gx_end + group_gap;
  }
  o << "<text x=\"" << num(x0 + plot_w / 2) << "\" y=\"" << num(height - 8)
    << "\" text-anchor=\"middle\">" << xml_escape(chart.x_label) << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace dmvr
