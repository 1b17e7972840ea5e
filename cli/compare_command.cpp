#include "cli/compare_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/compare_options.h"
#include "core/error.h"
#include "core/error_ramp.h"
#include "core/image_compare.h"
#include "core/image_io.h"

namespace pbgi::cli {
namespace {

// A size mismatch: its own exit status (3), unlike the other errors (4).
struct SizeMismatch : InputError {
  using InputError::InputError;
};

// One failed or warned threshold, for the report and the JSON.
struct Verdict {
  int status = kComparePass;
  std::vector<std::string> reasons;  // e.g. "relative L2 0.321 > --fail-l2 0.2"
};

void check(Verdict& v, const char* figure, double value, const Thresholds& t, const char* option) {
  char line[256];
  if (t.fail >= 0 && value > t.fail) {
    std::snprintf(line, sizeof line, "%s %.4g > --fail-%s %.4g", figure, value, option, t.fail);
    v.status = kCompareFail;
  } else if (t.warn >= 0 && value > t.warn) {
    std::snprintf(line, sizeof line, "%s %.4g > --warn-%s %.4g", figure, value, option, t.warn);
    if (v.status == kComparePass) v.status = kCompareWarn;
  } else {
    return;
  }
  v.reasons.push_back(line);
}

Verdict judge(const ImageComparison& c, const CompareOptions& o) {
  Verdict v;
  check(v, "relative L2", c.relative_l2, o.l2, "l2");
  check(v, "exposure-matched relative L2", c.matched_relative_l2, o.matched_l2, "matched-l2");
  check(v, "|mean ratio - 1|", std::fabs(c.mean_ratio - 1.0), o.mean, "mean");
  // Failures first: the line that decided the status leads.
  std::stable_partition(v.reasons.begin(), v.reasons.end(), [](const std::string& r) { return r.find("--fail-") != std::string::npos; });
  return v;
}

const char* status_word(int status) {
  return status == kCompareFail ? "FAILURE" : status == kCompareWarn ? "WARNING" : "PASS";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", ch);
      out += esc;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return text;
}

void print_json(const CompareOptions& o, const Image& b, const ImageComparison& c, const Verdict& v) {
  std::string j = "{\"a\":" + json_string(o.a) + ",\"b\":" + json_string(o.b);
  j += ",\"width\":" + std::to_string(b.width) + ",\"height\":" + std::to_string(b.height);
  j += ",\"pixels\":" + std::to_string(c.pixels) + ",\"excluded\":" + std::to_string(b.pixels.size() - c.pixels);
  j += ",\"mean_ratio\":" + json_number(c.mean_ratio);
  j += ",\"channel_mean_ratio\":[" + json_number(c.channel_mean_ratio[0]) + "," + json_number(c.channel_mean_ratio[1]) +
       "," + json_number(c.channel_mean_ratio[2]) + "]";
  j += ",\"relative_l2\":" + json_number(c.relative_l2);
  j += ",\"exposure_scale\":" + json_number(c.exposure_scale);
  j += ",\"matched_relative_l2\":" + json_number(c.matched_relative_l2);
  j += ",\"relative_floor\":" + json_number(c.relative_floor);
  j += ",\"block\":" + std::to_string(o.block) + ",\"worst\":[";
  for (std::size_t k = 0; k < c.worst.size(); ++k) {
    const RegionError& r = c.worst[k];
    j += (k ? ",{" : "{");
    j += "\"x0\":" + std::to_string(r.rect.x0) + ",\"y0\":" + std::to_string(r.rect.y0) + ",\"x1\":" +
         std::to_string(r.rect.x1) + ",\"y1\":" + std::to_string(r.rect.y1);
    j += ",\"pixels\":" + std::to_string(r.pixels) + ",\"relative_error\":" + json_number(r.relative_error) +
         ",\"mean_ratio\":" + json_number(r.mean_ratio) + "}";
  }
  j += "],\"error_image\":" + (o.error_image.empty() ? std::string("null") : json_string(o.error_image));
  j += ",\"error_scale\":" + json_number(o.error_scale);
  j += ",\"status\":" + json_string(v.status == kCompareFail ? "fail" : v.status == kCompareWarn ? "warn" : "pass");
  j += ",\"exit_code\":" + std::to_string(v.status) + ",\"reasons\":[";
  for (std::size_t k = 0; k < v.reasons.size(); ++k) {
    if (k) j += ",";
    j += json_string(v.reasons[k]);
  }
  j += "]}\n";
  std::fputs(j.c_str(), stdout);
}

void print_report(const CompareOptions& o, const Image& b, const ImageComparison& c, const Verdict& v) {
  std::printf("%s vs reference %s: %dx%d, %zu of %zu pixels compared\n", o.a.c_str(), o.b.c_str(), b.width, b.height,
              c.pixels, b.pixels.size());
  std::printf("  mean ratio A/B                 %.4f  (luminance; per channel R %.4f G %.4f B %.4f)\n", c.mean_ratio,
              c.channel_mean_ratio[0], c.channel_mean_ratio[1], c.channel_mean_ratio[2]);
  std::printf("  relative L2 |A-B|/|B|          %.4f\n", c.relative_l2);
  std::printf("  exposure-matched relative L2   %.4f  (A scaled by s = %.4f)\n", c.matched_relative_l2, c.exposure_scale);
  if (!c.worst.empty()) {
    std::printf("  worst %dx%d blocks, relative L2 in the block (pixels x0-x1, y0-y1, ends exclusive):\n", o.block, o.block);
    for (std::size_t k = 0; k < c.worst.size(); ++k) {
      const RegionError& r = c.worst[k];
      std::printf("    %2zu  %.4f  x %d-%d  y %d-%d  mean ratio %.3f\n", k + 1, r.relative_error, r.rect.x0, r.rect.x1,
                  r.rect.y0, r.rect.y1, r.mean_ratio);
    }
  }
  if (!o.error_image.empty()) {
    const double s = o.error_scale;
    std::printf("  error image %s: relative error per pixel, black 0, blue %g, green %g, yellow %g, red %g, white above, grey left out\n",
                o.error_image.c_str(), 0.25 * s, 0.5 * s, 0.75 * s, s);
  }
  std::printf("%s", status_word(v.status));
  for (std::size_t k = 0; k < v.reasons.size(); ++k) std::printf("%s%s", k ? "; " : ": ", v.reasons[k].c_str());
  std::printf("\n");
}

int compare(const CompareOptions& o) {
  const Image a = read_linear_image(o.a);
  const Image b = read_linear_image(o.b);
  if (a.width != b.width || a.height != b.height)
    throw SizeMismatch(o.a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but " + o.b + " is " +
                       std::to_string(b.width) + "x" + std::to_string(b.height) + ": the images must have one size");

  // The mask: emitters, then the excluded rectangles.
  std::vector<std::uint8_t> mask;
  if (o.mask_emitters) mask = emitter_mask(a, b, o.emitter_threshold);
  for (const PixelRect& r : o.exclude) {
    if (r.x0 >= b.width || r.y0 >= b.height)
      throw InputError("--exclude " + std::to_string(r.x0) + "," + std::to_string(r.y0) + "," + std::to_string(r.x1) +
                       "," + std::to_string(r.y1) + ": outside the " + std::to_string(b.width) + "x" +
                       std::to_string(b.height) + " images");
    exclude_rect(mask, b.width, b.height, r);
  }

  const ImageComparison c = compare_images(a, b, mask, o.block, o.worst);
  if (c.pixels == 0) throw InputError(o.a + ", " + o.b + ": every pixel is left out: nothing to compare");
  if (c.norm_b == 0.0)
    throw InputError(o.b + ": the reference is black in every compared pixel: relative errors are undefined");
  if (!o.error_image.empty())
    write_png8(o.error_image,
               error_ramp_image(relative_error_per_pixel(a, b, mask, c.relative_floor), b.width, b.height, o.error_scale));
  const Verdict v = judge(c, o);
  if (o.json) print_json(o, b, c, v);
  else print_report(o, b, c, v);
  return v.status;
}

}  // namespace

int run_compare(int argc, const char* const* argv) {
  try {
    const CompareOptions options = parse_compare_options(argc, argv);
    if (options.help) {
      std::fputs(compare_usage_text().c_str(), stdout);
      return kComparePass;
    }
    return compare(options);
  } catch (const SizeMismatch& e) {
    std::fprintf(stderr, "pbgi compare: error: %s\n", e.what());
    return kCompareSizeMismatch;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pbgi compare: error: %s\n", e.what());
    return kCompareError;
  }
}

}  // namespace pbgi::cli
