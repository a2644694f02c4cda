#include "spray/coverage_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "util/error.hpp"

namespace sa {

namespace {

struct Rgb {
  std::uint8_t r, g, b;
};
// Okabe and Ito's colour-blind-safe sky blue and bluish green: cold colours that inferno (black,
// purple, red, orange, yellow) does not have, so they stand out on any thickness.
constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0}, kSkyBlue{86, 180, 233}, kBluishGreen{0, 158, 115};

// matplotlib's inferno at 17 evenly spaced points: perceptually uniform, black to pale yellow.
constexpr std::array<Rgb, 17> kInferno{{{0, 0, 4},
                                        {11, 7, 36},
                                        {33, 12, 74},
                                        {61, 9, 101},
                                        {87, 16, 110},
                                        {113, 25, 110},
                                        {138, 34, 106},
                                        {163, 44, 97},
                                        {188, 55, 84},
                                        {210, 70, 68},
                                        {228, 90, 49},
                                        {241, 115, 29},
                                        {249, 142, 9},
                                        {252, 172, 17},
                                        {249, 203, 53},
                                        {242, 234, 105},
                                        {252, 255, 164}}};

Rgb inferno(double t) {
  const double x = std::clamp(t, 0.0, 1.0) * (kInferno.size() - 1);
  const size_t k = std::min(static_cast<size_t>(x), kInferno.size() - 2);
  const double f = x - static_cast<double>(k);
  const auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  return {mix(kInferno[k].r, kInferno[k + 1].r), mix(kInferno[k].g, kInferno[k + 1].g),
          mix(kInferno[k].b, kInferno[k + 1].b)};
}

// A 5x7 bitmap font for tick labels: rows top-down, bit 4 the leftmost column.
struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}}, {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}}, {'u', {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D}},
    {'v', {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04}}, {'a', {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F}},
    {'c', {0x00, 0x00, 0x0E, 0x10, 0x10, 0x11, 0x0E}}, {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}},
    {'g', {0x00, 0x00, 0x0F, 0x11, 0x0F, 0x01, 0x0E}}, {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'n', {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11}}, {'p', {0x00, 0x00, 0x1E, 0x11, 0x1E, 0x10, 0x10}},
    {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}}, {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}}, {'y', {0x00, 0x00, 0x11, 0x11, 0x0F, 0x01, 0x0E}},
};
constexpr int kFontScale = 2;
constexpr int kGlyphW = 5 * kFontScale, kGlyphH = 7 * kFontScale, kAdvance = kGlyphW + kFontScale;

// Layout, in pixels.
constexpr int kMargin = 12;
constexpr int kTop = kMargin + kGlyphH + 8;  // room for the unit above the bar and "v"
constexpr int kRow = kGlyphH + 8;            // below the map: the scale bar and "u", then the legend
constexpr int kBottom = 2 * kRow + kMargin;
constexpr int kBarGap = 24, kBarW = 16, kTick = 5, kLabelGap = 4;
constexpr double kDash = 8;  // px, each of the input line's black and white dashes
constexpr double kInputR = 2.0, kSprayedR = 1.0, kTargetR = 0.75;  // line half-widths, px
// The legend: a line sample of each kind (0 input, 1 sprayed, 2 target) and its name.
constexpr std::pair<const char*, int> kLegend[] = {{"input", 0}, {"sprayed", 1}, {"target", 2}};
constexpr int kSample = 24;

void put(Image& img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = &img.rgb[(static_cast<size_t>(y) * img.width + x) * 3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

int text_width(const std::string& s) { return static_cast<int>(s.size()) * kAdvance - kFontScale; }

void draw_text(Image& img, int x, int y, const std::string& s, Rgb col) {
  for (char ch : s) {
    for (const Glyph& g : kFont) {
      if (g.c != ch) continue;
      for (int r = 0; r < 7; ++r)
        for (int c = 0; c < 5; ++c)
          if (g.rows[r] >> (4 - c) & 1)
            for (int dy = 0; dy < kFontScale; ++dy)
              for (int dx = 0; dx < kFontScale; ++dx) put(img, x + c * kFontScale + dx, y + r * kFontScale + dy, col);
    }
    x += kAdvance;
  }
}

// Pixels whose centre lies within r of the segment ab, inside the clip box [x0, x1) x [y0, y1),
// coloured by col(arc length along the polyline at the nearest point); ab starts at arc length s0.
struct Box {
  int x0, y0, x1, y1;
};
template <class Colour>
void draw_segment(Image& img, const Vec2& a, const Vec2& b, double r, const Box& clip, double s0, Colour col) {
  const auto lo = [r](double p, double q) { return static_cast<int>(std::floor(std::min(p, q) - r)); };
  const auto hi = [r](double p, double q) { return static_cast<int>(std::ceil(std::max(p, q) + r)); };
  const int xa = std::max(clip.x0, lo(a.x(), b.x())), xb = std::min(clip.x1 - 1, hi(a.x(), b.x()));
  const int ya = std::max(clip.y0, lo(a.y(), b.y())), yb = std::min(clip.y1 - 1, hi(a.y(), b.y()));
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int y = ya; y <= yb; ++y)
    for (int x = xa; x <= xb; ++x) {
      const Vec2 p(x + 0.5, y + 0.5);
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((p - (a + t * ab)).squaredNorm() <= r * r) put(img, x, y, col(s0 + t * std::sqrt(len2)));
    }
}

void draw_line(Image& img, const Vec2& a, const Vec2& b, double r, Rgb col, const Box& clip) {
  draw_segment(img, a, b, r, clip, 0.0, [col](double) { return col; });
}

// The polyline in image pixels.
std::vector<Vec2> to_pixels(const SprayGrid& g, const CoverageImageOptions& opt, std::span<const Vec2> pts) {
  std::vector<Vec2> px;
  for (const Vec2& p : pts) px.push_back(coverage_pixel(g, opt, p.x(), p.y()));
  return px;
}

// The operator input: a band of black and white dashes, visible on every colour of the map and
// on the sprayed trajectory, which is drawn on top of it, thinner.
void draw_dashed(Image& img, const std::vector<Vec2>& px, double r, const Box& clip) {
  const auto dash = [](double s) { return static_cast<long>(std::floor(s / kDash)) % 2 ? kWhite : kBlack; };
  double s = 0;
  for (size_t k = 0; k < px.size(); ++k) {
    const Vec2& a = k ? px[k - 1] : px[k];
    draw_segment(img, a, px[k], r, clip, s, dash);
    s += (px[k] - a).norm();
  }
}

void draw_polyline(Image& img, const std::vector<Vec2>& px, double r, Rgb col, const Box& clip) {
  for (size_t k = 0; k < px.size(); ++k) draw_line(img, k ? px[k - 1] : px[k], px[k], r, col, clip);
}

// Ticks at 0, s, 2 s, ... <= hi with s a "nice" step (1, 2, 2.5 or 5 times a power of ten), and
// the decimals s needs.
std::vector<double> nice_ticks(double hi, int& decimals) {
  const double raw = hi / 5, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm <= 1 ? 1 : norm <= 2 ? 2 : norm <= 2.5 ? 2.5 : norm <= 5 ? 5 : 10) * mag;
  decimals = 0;
  while (decimals < 9) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) break;
    ++decimals;
  }
  std::vector<double> ticks;
  for (int k = 0; k * step <= hi * (1 + 1e-9); ++k) ticks.push_back(k * step);
  return ticks;
}

// The scale bar: the longest 1, 2 or 5 times a power of ten of metres that is at most a fifth of
// the map's width, and its label ("10 cm", "5 mm", "1 m").
std::pair<double, std::string> scale_bar(double width_m) {
  const double mag = std::pow(10.0, std::floor(std::log10(width_m / 5)));
  double len = mag;
  for (double f : {2.0, 5.0})
    if (f * mag <= width_m / 5) len = f * mag;
  char buf[32];
  if (len >= 1) std::snprintf(buf, sizeof buf, "%g m", len);
  else if (len >= 0.01) std::snprintf(buf, sizeof buf, "%g cm", len * 100);
  else std::snprintf(buf, sizeof buf, "%g mm", len * 1000);
  return {len, buf};
}

std::string format_tick(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

Vec2 coverage_pixel(const SprayGrid& g, const CoverageImageOptions& opt, double u, double v) {
  const double s = opt.px_per_cell;
  return {kMargin + (u - g.u0) / g.du * s, kTop + (g.v0 + g.nv * g.dv - v) / g.dv * s};
}

Image coverage_image(const SprayGrid& g, const Rect& target, std::span<const Vec2> input, std::span<const Vec2> sprayed,
                     const CoverageImageOptions& opt) {
  if (opt.px_per_cell < 1 || opt.px_per_cell > 16 || g.nu < 1 || g.nv < 1)
    throw RuntimeError("coverage_image: expected a non-empty grid and 1..16 pixels per cell");
  const int s = opt.px_per_cell, map_w = g.nu * s, map_h = g.nv * s;
  double h_max = opt.h_max;
  if (!(h_max > 0)) h_max = *std::max_element(g.h.begin(), g.h.end());
  if (!(h_max > 0)) h_max = 1e-3;  // empty grid: any scale will do

  int decimals = 0;
  const std::vector<double> ticks = nice_ticks(h_max * 1e3, decimals);  // labels in mm
  int label_w = text_width("mm");
  for (double t : ticks) label_w = std::max(label_w, text_width(format_tick(t, decimals)));
  const int bar_x = kMargin + map_w + kBarGap;

  Image img;
  int legend_w = 0;
  for (const auto& [name, kind] : kLegend) legend_w += kSample + 6 + text_width(name) + 16;
  img.width = std::max(bar_x + kBarW + kTick + kLabelGap + label_w, kMargin + legend_w) + kMargin;
  img.height = kTop + map_h + kBottom;
  img.rgb.assign(static_cast<size_t>(img.width) * img.height * 3, 255);

  // The map: row 0 of the image is the highest v.
  for (int y = 0; y < map_h; ++y)
    for (int x = 0; x < map_w; ++x)
      put(img, kMargin + x, kTop + y, inferno(g.h[g.index(x / s, g.nv - 1 - y / s)] / h_max));

  const Box map{kMargin, kTop, kMargin + map_w, kTop + map_h};
  const Vec2 t00 = coverage_pixel(g, opt, target.u_min, target.v_min);
  const Vec2 t11 = coverage_pixel(g, opt, target.u_max, target.v_max);
  const Vec2 t01(t00.x(), t11.y()), t10(t11.x(), t00.y());
  for (const auto& [a, b] : {std::pair{t00, t10}, std::pair{t10, t11}, std::pair{t11, t01}, std::pair{t01, t00}})
    draw_line(img, a, b, kTargetR, kBluishGreen, map);
  draw_dashed(img, to_pixels(g, opt, input), kInputR, map);
  draw_polyline(img, to_pixels(g, opt, sprayed), kSprayedR, kSkyBlue, map);

  // Below the map: the scale bar, then the legend.
  const auto [bar_m, bar_label] = scale_bar(g.nu * g.du);
  const int bar_px = static_cast<int>(std::lround(bar_m / g.du * s));
  const Box all{0, 0, img.width, img.height};  // for the legend's samples
  const int y1 = kTop + map_h + kRow / 2, x1 = kMargin;
  // bar_px pixels long exactly, 2 high, with end ticks inside that length.
  for (int y = y1 - 1; y <= y1; ++y)
    for (int x = x1; x < x1 + bar_px; ++x) put(img, x, y, kBlack);
  for (int x : {x1, x1 + bar_px - 1})
    for (int y = y1 - 5; y <= y1 + 4; ++y) put(img, x, y, kBlack);
  draw_text(img, x1 + bar_px + 8, y1 - kGlyphH / 2, bar_label, kBlack);
  int lx = kMargin;
  const int y2 = y1 + kRow;
  for (const auto& [name, kind] : kLegend) {
    const Vec2 a(lx, y2), b(lx + kSample, y2);
    if (kind == 0) draw_dashed(img, {a, b}, kInputR, all);
    if (kind == 1) draw_line(img, a, b, kSprayedR, kSkyBlue, all);
    if (kind == 2) draw_line(img, a, b, kTargetR, kBluishGreen, all);
    draw_text(img, lx + kSample + 6, y2 - kGlyphH / 2, name, kBlack);
    lx += kSample + 6 + text_width(name) + 16;
  }

  // Axis names, the colour bar with ticks, and the unit.
  draw_text(img, kMargin + map_w - kGlyphW, kTop + map_h + 6, "u", kBlack);  // beside the scale bar
  draw_text(img, kMargin, kTop - kGlyphH - 6, "v", kBlack);
  for (int y = 0; y < map_h; ++y)
    for (int x = 0; x < kBarW; ++x) put(img, bar_x + x, kTop + y, inferno(1.0 - (y + 0.5) / map_h));
  for (double t : ticks) {
    const int y = kTop + static_cast<int>(std::lround((1.0 - t / (h_max * 1e3)) * (map_h - 1)));
    for (int x = 0; x < kTick; ++x) put(img, bar_x + kBarW + x, y, kBlack);
    const int ty = std::clamp(y - kGlyphH / 2, 0, img.height - kGlyphH);
    draw_text(img, bar_x + kBarW + kTick + kLabelGap, ty, format_tick(t, decimals), kBlack);
  }
  draw_text(img, bar_x, kTop - kGlyphH - 6, "mm", kBlack);
  return img;
}

std::vector<Marker> coverage_markers(const SprayGrid& g, const Wall& w, double cell, double h_max) {
  if (h_max <= 0)
    for (double h : g.h) h_max = std::max(h_max, h);
  std::vector<Marker> out;
  if (!(h_max > 0)) return out;
  const int su = std::max(1, static_cast<int>(std::lround(cell / g.du)));
  const int sv = std::max(1, static_cast<int>(std::lround(cell / g.dv)));
  for (int j0 = 0; j0 < g.nv; j0 += sv)
    for (int i0 = 0; i0 < g.nu; i0 += su) {
      double sum = 0;
      int n = 0;
      for (int j = j0; j < std::min(g.nv, j0 + sv); ++j)
        for (int i = i0; i < std::min(g.nu, i0 + su); ++i, ++n) sum += g.h[g.index(i, j)];
      const double h = sum / n;
      if (h < 0.02 * h_max) continue;
      const double u = g.u0 + (i0 + 0.5 * std::min(su, g.nu - i0)) * g.du;
      const double v = g.v0 + (j0 + 0.5 * std::min(sv, g.nv - j0)) * g.dv;
      // The surface frame at (u, v): tangents by central differences (the chart is isometric).
      const double e = 1e-4;
      const Vec3 tu = (wall_point(w, u + e, v) - wall_point(w, u - e, v)).normalized();
      const Vec3 tv = (wall_point(w, u, v + e) - wall_point(w, u, v - e)).normalized();
      const Vec3 n_ = wall_normal(w, u, v);
      const Vec3 p = wall_point(w, u, v) + 0.002 * n_;
      const Rgb c = inferno(h / h_max);
      Marker k{};
      for (int r = 0; r < 3; ++r) {
        k.pos[r] = p[r];
        k.mat[3 * r] = tu[r];
        k.mat[3 * r + 1] = tv[r];
        k.mat[3 * r + 2] = n_[r];
      }
      k.size[0] = 0.5 * std::min(su, g.nu - i0) * g.du;
      k.size[1] = 0.5 * std::min(sv, g.nv - j0) * g.dv;
      k.size[2] = 0.0005;
      k.rgba[0] = c.r / 255.0f;
      k.rgba[1] = c.g / 255.0f;
      k.rgba[2] = c.b / 255.0f;
      k.rgba[3] = 1;
      out.push_back(k);
    }
  return out;
}

}  // namespace sa
