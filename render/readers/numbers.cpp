#include "render/readers/numbers.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "csg/base/input_error.h"

namespace csgrt {

namespace {

// from_chars reports both overflow and underflow as out of range; underflow (a tiny number, all
// of whose significant digits are below the smallest double) is zero, not an error.
bool Underflows(std::string_view s) {
  const size_t e = s.find_first_of("eE");
  if (e != std::string_view::npos) return e + 1 < s.size() && s[e + 1] == '-';
  for (char c : s) {
    if (c == '.') return true;  // no non-zero digit before the point
    if (c >= '1' && c <= '9') return false;
  }
  return true;
}

}  // namespace

NumberStatus ScanNumber(std::string_view text, double* out) {
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  // from_chars takes no sign of its own here, so "+-1" and "--1" stay malformed.
  if (s.empty() || s[0] == '+' || s[0] == '-') return NumberStatus::kMalformed;
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ptr != s.data() + s.size() || r.ec == std::errc::invalid_argument)
    return NumberStatus::kMalformed;
  if (r.ec == std::errc::result_out_of_range) {
    if (!Underflows(s)) return NumberStatus::kOutOfRange;
    v = 0;
  }
  if (!std::isfinite(v)) return NumberStatus::kNotFinite;
  *out = negative ? -v : v;
  return NumberStatus::kOk;
}

double ParseNumber(std::string_view text, const SourceLoc& where, std::string_view what) {
  double v = 0;
  switch (ScanNumber(text, &v)) {
    case NumberStatus::kOk:
      return v;
    case NumberStatus::kMalformed:
      throw InputError(where,
                       "expected a number for " + std::string(what) + ", found " + Quote(text));
    case NumberStatus::kOutOfRange:
      throw InputError(where, "expected a finite number for " + std::string(what) + ", found " +
                                  Quote(text) + " (out of range)");
    case NumberStatus::kNotFinite:
      break;
  }
  throw InputError(where,
                   "expected a finite number for " + std::string(what) + ", found " + Quote(text));
}

uint64_t ParseCount(std::string_view text, const SourceLoc& where, std::string_view what,
                    uint64_t max) {
  uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec == std::errc::result_out_of_range ||
      (r.ec == std::errc() && v > max && r.ptr == text.data() + text.size()))
    throw InputError(where, "expected " + std::string(what) + " (a whole number from 0 to " +
                                std::to_string(max) + "), found " + Quote(text));
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw InputError(where, "expected " + std::string(what) +
                                " (a non-negative whole number), found " + Quote(text));
  return v;
}

int64_t ParseInteger(std::string_view text, const SourceLoc& where, std::string_view what,
                     int64_t min, int64_t max) {
  std::string_view s = text;
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ptr != s.data() + s.size() || r.ec == std::errc::invalid_argument)
    throw InputError(where,
                     "expected " + std::string(what) + " (a whole number), found " + Quote(text));
  if (r.ec != std::errc() || v < min || v > max)
    throw InputError(where, "expected " + std::string(what) + " (a whole number from " +
                                std::to_string(min) + " to " + std::to_string(max) + "), found " +
                                Quote(text));
  return v;
}

std::string FormatNumber(double d) {
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  if (std::isnan(d)) return "nan";
  // Whole numbers as written ("100000", not "1e+05"); others in the shortest exact form.
  if (d == std::trunc(d) && std::fabs(d) < 1e15) return std::to_string(static_cast<int64_t>(d));
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, r.ptr);
}

std::string Quote(std::string_view s) {
  std::string q = "\"";
  for (char c : s.substr(0, 60)) q += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (s.size() > 60) q += "...";
  return q + "\"";
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

}  // namespace csgrt
