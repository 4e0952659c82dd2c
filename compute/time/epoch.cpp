#include "compute/time/epoch.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace apsis::compute {
namespace {

constexpr int64_t kUnixAtJ2000 = 946684800;  // 2000-01-01T00:00:00 UTC in Unix time [s]

bool is_leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(int y, int m) {
  static const int d[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap(y) ? 29 : d[m - 1];
}

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (H. Hinnant's algorithm).
int64_t days_from_civil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

void civil_from_days(int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t yy = static_cast<int64_t>(yoe) + era * 400;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(yy + (m <= 2));
}

// Reads exactly n digits at text[pos]; advances pos.
bool digits(std::string_view t, size_t& pos, int n, int& out) {
  if (pos + n > t.size()) return false;
  int v = 0;
  for (int i = 0; i < n; ++i) {
    const char c = t[pos + i];
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  pos += n;
  out = v;
  return true;
}

bool fail(std::string* why, const std::string& msg) {
  if (why) *why = msg;
  return false;
}

}  // namespace

double Epoch::seconds_since(const Epoch& o) const {
  return static_cast<double>(seconds - o.seconds) + (fraction - o.fraction);
}

Epoch Epoch::plus(double dt) const {
  const double whole = std::floor(dt);
  Epoch e{seconds + static_cast<int64_t>(whole), fraction + (dt - whole)};
  if (e.fraction >= 1.0) {
    e.seconds += 1;
    e.fraction -= 1.0;
  }
  return e;
}

double Epoch::julian_date() const {
  return 2451544.5 + (static_cast<double>(seconds) + fraction) / 86400.0;
}

int64_t Epoch::unix_seconds() const { return seconds + kUnixAtJ2000; }

std::string Epoch::iso(int decimals) const {
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  // Round the fraction to the requested digits first, carrying into the seconds.
  const double scale = std::pow(10.0, decimals);
  int64_t ticks = static_cast<int64_t>(std::llround(fraction * scale));
  int64_t secs = seconds;
  if (ticks >= static_cast<int64_t>(scale)) {
    ticks -= static_cast<int64_t>(scale);
    secs += 1;
  }
  const CalendarTime c = calendar_from_epoch(Epoch{secs, 0.0});
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d", c.year, c.month, c.day, c.hour,
                c.minute, static_cast<int>(c.second));
  std::string out = buf;
  if (decimals > 0) {
    std::snprintf(buf, sizeof buf, ".%0*lld", decimals, static_cast<long long>(ticks));
    out += buf;
  }
  return out;
}

Epoch epoch_from_calendar(const CalendarTime& c) {
  const int64_t days = days_from_civil(c.year, c.month, c.day) - days_from_civil(2000, 1, 1);
  const double whole = std::floor(c.second);
  Epoch e;
  e.seconds = days * 86400 + c.hour * 3600 + c.minute * 60 + static_cast<int64_t>(whole);
  e.fraction = c.second - whole;
  return e;
}

CalendarTime calendar_from_epoch(const Epoch& e) {
  int64_t days = e.seconds / 86400;
  int64_t rem = e.seconds % 86400;
  if (rem < 0) {
    rem += 86400;
    days -= 1;
  }
  CalendarTime c;
  civil_from_days(days + days_from_civil(2000, 1, 1), c.year, c.month, c.day);
  c.hour = static_cast<int>(rem / 3600);
  c.minute = static_cast<int>((rem % 3600) / 60);
  c.second = static_cast<double>(rem % 60) + e.fraction;
  return c;
}

Epoch epoch_from_unix(int64_t unix_seconds) { return Epoch{unix_seconds - kUnixAtJ2000, 0.0}; }

std::optional<Epoch> parse_epoch(std::string_view t, std::string* why) {
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  if (!t.empty() && t.back() == 'Z') t.remove_suffix(1);
  size_t p = 0;
  CalendarTime c;
  if (!digits(t, p, 4, c.year) || p >= t.size() || t[p] != '-') {
    fail(why, "expected a date YYYY-MM-DDThh:mm:ss or YYYY-DDDThh:mm:ss, got '" +
                  std::string(t.substr(0, 40)) + "'");
    return std::nullopt;
  }
  ++p;
  // Day-of-year form has three digits then 'T'; calendar form has MM-DD.
  const bool doy_form = p + 3 < t.size() && t[p + 3] == 'T';
  if (doy_form) {
    int doy = 0;
    if (!digits(t, p, 3, doy)) {
      fail(why, "bad day of year");
      return std::nullopt;
    }
    const int ndays = is_leap(c.year) ? 366 : 365;
    if (doy < 1 || doy > ndays) {
      fail(why, "non-existent date: day " + std::to_string(doy) + " of " + std::to_string(c.year) +
                    " (" + std::to_string(ndays) + " days)");
      return std::nullopt;
    }
    c.month = 1;
    c.day = doy;
    while (c.day > days_in_month(c.year, c.month)) {
      c.day -= days_in_month(c.year, c.month);
      ++c.month;
    }
  } else {
    if (!digits(t, p, 2, c.month) || p >= t.size() || t[p] != '-' || !digits(t, ++p, 2, c.day)) {
      fail(why, "expected a date YYYY-MM-DDThh:mm:ss or YYYY-DDDThh:mm:ss, got '" +
                    std::string(t.substr(0, 40)) + "'");
      return std::nullopt;
    }
    if (c.month < 1 || c.month > 12 || c.day < 1 || c.day > days_in_month(c.year, c.month)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "non-existent date %04d-%02d-%02d", c.year, c.month, c.day);
      fail(why, buf);
      return std::nullopt;
    }
  }
  int sec = 0;
  if (p >= t.size() || t[p] != 'T' || !digits(t, ++p, 2, c.hour) || p >= t.size() || t[p] != ':' ||
      !digits(t, ++p, 2, c.minute) || p >= t.size() || t[p] != ':' || !digits(t, ++p, 2, sec)) {
    fail(why, "expected a time of day Thh:mm:ss after the date in '" +
                  std::string(t.substr(0, 40)) + "'");
    return std::nullopt;
  }
  double frac = 0;
  if (p < t.size() && t[p] == '.') {
    ++p;
    double scale = 0.1;
    size_t n = 0;
    while (p < t.size() && t[p] >= '0' && t[p] <= '9') {
      if (n < 15) frac += (t[p] - '0') * scale;  // digits beyond 1e-15 s carry no meaning
      scale *= 0.1;
      ++p;
      ++n;
    }
    if (n == 0) {
      fail(why, "a decimal point must be followed by digits");
      return std::nullopt;
    }
  }
  if (p != t.size()) {
    fail(why, "unexpected text after the time: '" + std::string(t.substr(p, 20)) + "'");
    return std::nullopt;
  }
  if (c.hour > 23 || c.minute > 59 || sec > 60) {
    fail(why, "non-existent time of day");
    return std::nullopt;
  }
  c.second = sec + frac;
  return epoch_from_calendar(c);
}

}  // namespace apsis::compute

namespace apsis::compute {

std::optional<int64_t> source_date_epoch() {
  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  if (!sde) return std::nullopt;
  char* end = nullptr;
  const long long v = std::strtoll(sde, &end, 10);
  if (end == sde || *end != '\0') return std::nullopt;
  return v;
}

}  // namespace apsis::compute
