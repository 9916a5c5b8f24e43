#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "chart.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::overlays {
namespace {

constexpr char kMinus[] = "\u2212";

std::string with_unicode_minus(std::string text) {
  if (!text.empty() && text[0] == '-') text.replace(0, 1, kMinus);
  return text;
}

// "12345" -> "12,345" for the digits before any decimal point.
std::string group_digits(const std::string& digits) {
  std::size_t start = digits[0] == '-' ? 1 : 0;
  std::size_t end = digits.find('.');
  if (end == std::string::npos) end = digits.size();
  std::string out = digits.substr(0, start);
  for (std::size_t i = start; i < end; ++i) {
    out += digits[i];
    const std::size_t left = end - i - 1;
    if (left > 0 && left % 3 == 0) out += ',';
  }
  return out + digits.substr(end);
}

std::string format_linear(double value, double step, bool scientific, bool grouped) {
  if (std::abs(value) < step * 1e-6) return "0";
  char text[64];
  if (scientific) {
    const int digits = std::clamp(static_cast<int>(std::floor(std::log10(std::abs(value)) + 1e-9) -
                                                   std::floor(std::log10(step) + 1e-9)) +
                                      1,
                                  1, 15);
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    return with_unicode_minus(text);
  }
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return with_unicode_minus(grouped ? group_digits(text) : std::string(text));
}

std::string format_g(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%g", value);
  return with_unicode_minus(text);
}

}  // namespace

std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks, double min_step) {
  GS_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi, "linear_ticks needs lo < hi");
  max_ticks = std::max(max_ticks, 2);
  const auto count = [&](double step) {
    return static_cast<long long>(std::floor(hi / step + 1e-9) - std::ceil(lo / step - 1e-9)) + 1;
  };
  // Candidate steps ascending from a tenth of the raw step (or min_step); the first with few
  // enough ticks, or the one before it when that leaves fewer than two.
  const double raw = (hi - lo) / max_ticks;
  double power = std::pow(10.0, std::floor(std::log10(raw)) - 1);
  if (min_step > 0) power = std::max(power, std::pow(10.0, std::floor(std::log10(min_step))));
  double step = 0, previous = 0;
  for (int decade = 0; decade < 5 && step == 0; ++decade) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double candidate = m * power * std::pow(10.0, decade);
      if (candidate < min_step * (1 - 1e-9)) continue;
      if (count(candidate) <= max_ticks) {
        step = (count(candidate) < 2 && previous > 0) ? previous : candidate;
        break;
      }
      previous = candidate;
    }
  }
  GS_CHECK(step > 0, "no tick step found");
  const long long first = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const long long last = static_cast<long long>(std::floor(hi / step + 1e-9));
  const double largest = std::max(std::abs(first * step), std::abs(last * step));
  const bool scientific = step < 1e-4 || largest >= 1e7;
  const bool grouped = largest >= 1e4;
  std::vector<Tick> ticks;
  for (long long k = first; k <= last; ++k) {
    const double value = k * step;
    ticks.push_back({value, format_linear(value, step, scientific, grouped)});
  }
  return ticks;
}

std::vector<Tick> log_ticks(double lo, double hi, int max_ticks) {
  GS_CHECK(lo > 0 && lo < hi && std::isfinite(hi), "log_ticks needs 0 < lo < hi");
  max_ticks = std::max(max_ticks, 2);
  const auto inside = [&](double v) { return v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9); };
  const int d_low = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  const int d0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int d1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  const int decades = d1 - d0 + 1;
  std::vector<Tick> ticks;
  const auto add_minors = [&](const std::vector<double>& skip) {
    for (int d = d_low; d <= d1; ++d) {
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, d);
        const bool labelled = std::any_of(skip.begin(), skip.end(),
                                          [&](double s) { return std::abs(s - v) <= v * 1e-9; });
        if (inside(v) && !labelled) ticks.push_back({v, ""});
      }
    }
  };
  // Narrow ranges: 1, 2 and 5 times powers of ten, or every mantissa, where they fit.
  if (std::log10(hi / lo) < 2.5) {
    for (const auto& mantissas :
         {std::vector<double>{1, 2, 5}, std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
      std::vector<double> labelled;
      for (int d = d_low; d <= d1; ++d) {
        for (double m : mantissas) {
          const double v = m * std::pow(10.0, d);
          if (inside(v)) labelled.push_back(v);
        }
      }
      if (labelled.size() >= 2 && static_cast<int>(labelled.size()) <= max_ticks) {
        for (double v : labelled) ticks.push_back({v, format_g(v)});
        add_minors(labelled);
        break;
      }
    }
  }
  // Wider ones: every decade, or every n-th.
  if (ticks.empty() && decades >= 2) {
    const int stride = (decades + max_ticks - 1) / max_ticks;
    std::vector<double> labelled;
    for (int d = d0; d <= d1; ++d) {
      const double v = std::pow(10.0, d);
      if (d % stride == 0) {
        ticks.push_back({v, format_g(v)});
        labelled.push_back(v);
      } else {
        ticks.push_back({v, ""});
      }
    }
    if (decades <= 8) add_minors(labelled);
  }
  if (ticks.empty()) return linear_ticks(lo, hi, max_ticks);
  // Thousands grouped as on a linear axis, while %g writes the numbers out in full.
  double largest = 0;
  for (const Tick& t : ticks) {
    if (!t.label.empty()) largest = std::max(largest, t.value);
  }
  if (largest >= 1e4 && largest < 1e6) {
    for (Tick& t : ticks) {
      if (!t.label.empty() && t.value >= 1) t.label = group_digits(t.label);
    }
  }
  std::sort(ticks.begin(), ticks.end(),
            [](const Tick& a, const Tick& b) { return a.value < b.value; });
  return ticks;
}

std::string format_count(std::int64_t count) {
  return with_unicode_minus(group_digits(std::to_string(count)));
}

}  // namespace graspscope::overlays
